// Builds the PUMA 560 from its modified-DH table through the installed package and checks
// its forward kinematics against Craig's closed form at two configurations.
#include <directik/dh.hpp>
#include <directik/kinematics.hpp>

#include <cmath>
#include <iostream>

int main() {
  using namespace directik;
  const double h = M_PI / 2;
  const std::vector<DHRow> rows = {
      {0, 0, 0.67183, 0, JointType::Revolute},      {0, h, 0, 0, JointType::Revolute},
      {0.4318, 0, 0.15005, 0, JointType::Revolute}, {0.0203, -h, 0.4318, 0, JointType::Revolute},
      {0, h, 0, 0, JointType::Revolute},            {0, -h, 0, 0, JointType::Revolute}};
  const Model puma = model_from_dh(rows, DHConvention::Modified, Eigen::VectorXd::Constant(6, -M_PI),
                                   Eigen::VectorXd::Constant(6, M_PI), Transform::identity(), Transform::identity(),
                                   Vector3(0, 0, -9.81), std::nullopt, "puma560");
  Eigen::VectorXd q = Eigen::VectorXd::Zero(6);
  const Transform T0 = forward_kinematics(puma, q);
  // q = 0: flange at (a2 + a3, -d3, d1 + d4) with identity orientation.
  const Vector3 expected(0.4318 + 0.0203, -0.15005, 0.67183 + 0.4318);
  std::cout << "directik consumer: T_base_flange(0) =\n" << T0.matrix() << "\n";
  if ((T0.p - expected).norm() > 1e-12 || (T0.R - Matrix3::Identity()).norm() > 1e-12) {
    std::cerr << "FK mismatch at q = 0\n";
    return 1;
  }
  q << 0.0, 0.0, -h, 0.0, 0.0, 0.0;  // forearm turned up: wrist centre above the elbow
  const Transform T1 = forward_kinematics(puma, q);
  const Vector3 expected1(0.4318 + 0.4318, -0.15005, 0.67183 - 0.0203);
  if ((T1.p - expected1).norm() > 1e-12) {
    std::cerr << "FK mismatch at q3 = -pi/2: got " << T1.p.transpose() << "\n";
    return 1;
  }
  std::cout << "directik consumer: OK\n";
  return 0;
}
