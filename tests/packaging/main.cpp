// Builds the PUMA 560 from its modified-DH table through the installed package and checks
// its forward kinematics against Craig's closed form at two configurations.
//
//   consumer URDF BASE TIP [MODEL.json]
// loads the URDF chain BASE -> TIP with the installed package (Robot::from_urdf), checks its
// FK against the DH model file when one is given (same robot, to 1e-9), and prints one line per
// configuration q_k (q_k[i] = sin(k + i), clamped to the limits): the n joint values and the 16
// entries of T_base_flange(q_k), row-major, at full precision. tests/packaging/compare_fk.py
// compares those lines with Python's Robot.from_urdf(...).fk to 1e-12.
#include <directik/dh.hpp>
#include <directik/kinematics.hpp>
#include <directik/model_file.hpp>
#include <directik/robot.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <optional>
#include <string>

namespace {

int urdf_fk(const std::string& urdf, const std::string& base, const std::string& tip, const char* model_file) {
  using namespace directik;
  std::vector<std::string> warnings;
  const Robot robot = Robot::from_urdf(urdf, base, tip, &warnings);
  for (const std::string& w : warnings) std::cerr << "warning: " << w << "\n";
  const Robot* table = nullptr;
  std::optional<Robot> dh;
  if (model_file) {
    dh.emplace(Robot::from_file(model_file));
    table = &*dh;
  }
  for (int k = 0; k < 10; ++k) {
    Eigen::VectorXd q(robot.dof());
    for (int i = 0; i < robot.dof(); ++i) {
      q[i] = std::min(std::max(std::sin(k + i), robot.lower()[i]), robot.upper()[i]);
    }
    const Matrix4 T = robot.fk(q).matrix();
    if (table && (T - table->fk(q).matrix()).cwiseAbs().maxCoeff() > 1e-9) {
      std::cerr << "URDF FK differs from the DH model file at q = " << q.transpose() << "\n";
      return 1;
    }
    for (int i = 0; i < q.size(); ++i) std::printf("%.17g ", q[i]);
    for (int r = 0; r < 4; ++r)
      for (int c = 0; c < 4; ++c) std::printf("%.17g%s", T(r, c), r == 3 && c == 3 ? "\n" : " ");
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  using namespace directik;
  if (argc == 4 || argc == 5) return urdf_fk(argv[1], argv[2], argv[3], argc == 5 ? argv[4] : nullptr);
  const double h = M_PI / 2;
  const std::vector<DHRow> rows = {
      {0, 0, 0.67183, 0, JointType::Revolute},      {0, h, 0, 0, JointType::Revolute},
      {0.4318, 0, 0.15005, 0, JointType::Revolute}, {0.0203, -h, 0.4318, 0, JointType::Revolute},
      {0, h, 0, 0, JointType::Revolute},            {0, -h, 0, 0, JointType::Revolute}};
  const Robot puma = Robot::from_modified_dh(rows, Eigen::VectorXd::Constant(6, -M_PI),
                                   Eigen::VectorXd::Constant(6, M_PI), Transform::identity(), Transform::identity(),
                                   Vector3(0, 0, -9.81), std::nullopt, "puma560");
  Eigen::VectorXd q = Eigen::VectorXd::Zero(6);
  const Transform T0 = puma.fk(q);
  // q = 0: flange at (a2 + a3, -d3, d1 + d4) with identity orientation.
  const Vector3 expected(0.4318 + 0.0203, -0.15005, 0.67183 + 0.4318);
  std::cout << "directik consumer: T_base_flange(0) =\n" << T0.matrix() << "\n";
  if ((T0.p - expected).norm() > 1e-12 || (T0.R - Matrix3::Identity()).norm() > 1e-12) {
    std::cerr << "FK mismatch at q = 0\n";
    return 1;
  }
  q << 0.0, 0.0, -h, 0.0, 0.0, 0.0;  // forearm turned up: wrist centre above the elbow
  const Transform T1 = puma.fk(q);
  const Vector3 expected1(0.4318 + 0.4318, -0.15005, 0.67183 - 0.0203);
  if ((T1.p - expected1).norm() > 1e-12) {
    std::cerr << "FK mismatch at q3 = -pi/2: got " << T1.p.transpose() << "\n";
    return 1;
  }
  std::cout << "directik consumer: OK\n";
  return 0;
}
