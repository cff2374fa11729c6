// Dynamics and the minimum-torque rate solution from C++, checked through forward dynamics.
#include <directik/dh.hpp>
#include <directik/dynamics.hpp>
#include <directik/kinematics.hpp>
#include <directik/rates.hpp>

#include <cmath>
#include <iostream>

int main() {
  using namespace directik;
  // A spatial 3R elbow arm (base yaw, shoulder, elbow) and a 3-D position task: square.
  const std::vector<DHRow> rows = {{0, 0, 0.3, 0}, {0, M_PI / 2, 0, 0}, {1.0, 0, 0, 0}};
  std::vector<Inertia> inertias(3);
  for (auto& I : inertias) {
    I.mass = 2.0;
    I.com = Vector3(0.4, 0, 0);
    I.inertia_com = Matrix3::Identity() * 0.01;
  }
  const Robot arm = Robot::from_modified_dh(rows, Eigen::VectorXd::Constant(3, -M_PI),
                                  Eigen::VectorXd::Constant(3, M_PI), Transform::translation(0, 0, 0),
                                  Transform::translation(0.8, 0, 0), Vector3(0, 0, -9.81), inertias);
  DynamicsWorkspace dws(arm);
  RateWorkspace rws(arm);
  Eigen::VectorXd q(3), qd(3), tau(3), qdd(3), qdd_fd(3);
  q << 0.3, 0.6, -0.4;
  qd << 0.2, -0.1, 0.3;
  Eigen::VectorXd xdd(3);
  xdd << 0.5, -0.2, 0.0;  // position-only task: the first three rows of J
  const RateInfo info = min_joint_torque(arm, rws, q, qd, xdd, 0.0, tau, qdd);
  if (info.status != RateStatus::Ok) {
    std::cerr << "singular task Jacobian\n";
    return 1;
  }
  arm.forward_dynamics(dws, q, qd, tau, qdd_fd);
  Matrix6Xd J(6, 3);
  arm.jacobian(q, J);
  const Vector3 achieved = J.topRows<3>() * qdd_fd + arm.jdot_qd(q, qd).head<3>();
  std::cout << "tau = " << tau.transpose() << "\nflange acceleration " << achieved.transpose() << " (commanded "
            << xdd.transpose() << ")\n";
  return (achieved - xdd).norm() < 1e-9 ? 0 : 1;
}
