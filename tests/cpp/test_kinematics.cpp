// Kinematics against independent references: finite differences and a direct
// 4x4 product of Craig's modified-DH matrices (eq. 3.51 of the source).

#include <doctest/doctest.h>

#include <cmath>

#include "directik/dh.hpp"
#include "robot/kinematics_kernels.hpp"
#include "directik/error.hpp"
#include "directik/kinematics.hpp"

using namespace directik;

namespace {

// PUMA 560 modified-DH table (tests/data/robots/puma560.json).
Robot puma() {
  const double h = M_PI / 2;
  std::vector<DHRow> rows = {{0, 0, 0.67183, 0, JointType::Revolute},      {0, h, 0, 0, JointType::Revolute},
                             {0.4318, 0, 0.15005, 0, JointType::Revolute}, {0.0203, -h, 0.4318, 0, JointType::Revolute},
                             {0, h, 0, 0, JointType::Revolute},            {0, -h, 0, 0, JointType::Revolute}};
  return Robot::from_modified_dh(rows, Eigen::VectorXd::Constant(6, -3), Eigen::VectorXd::Constant(6, 3));
}

// Stanford-like chain with a prismatic joint 3.
Robot stanford() {
  const double h = M_PI / 2;
  std::vector<DHRow> rows = {{0, 0, 0.412, 0, JointType::Revolute},     {0, -h, 0.154, 0, JointType::Revolute},
                             {0, h, 0, -h, JointType::Prismatic},       {0.0203, 0, 0, 0, JointType::Revolute},
                             {0, -h, 0, 0, JointType::Revolute},        {0, h, 0, 0, JointType::Revolute}};
  return Robot::from_modified_dh(rows, Eigen::VectorXd::Constant(6, -3), Eigen::VectorXd::Constant(6, 3));
}

Matrix4 craig(double a, double alpha, double theta, double d) {
  Matrix4 T;
  const double ct = std::cos(theta), st = std::sin(theta), ca = std::cos(alpha), sa = std::sin(alpha);
  T << ct, -st, 0, a, st * ca, ct * ca, -sa, -sa * d, st * sa, ct * sa, ca, ca * d, 0, 0, 0, 1;
  return T;
}

}  // namespace

TEST_CASE("FK equals the product of Craig's eq. 3.51 matrices") {
  const Robot m = puma();
  const double h = M_PI / 2;
  const double table[6][3] = {{0, 0, 0.67183}, {0, h, 0}, {0.4318, 0, 0.15005}, {0.0203, -h, 0.4318}, {0, h, 0}, {0, -h, 0}};
  Eigen::VectorXd q(6);
  q << 0.3, -0.7, 1.1, 0.2, -0.9, 2.0;
  Matrix4 T = Matrix4::Identity();
  for (int i = 0; i < 6; ++i) T = T * craig(table[i][0], table[i][1], q[i], table[i][2]);
  CHECK((m.fk(q).matrix() - T).cwiseAbs().maxCoeff() < 1e-12);
}

TEST_CASE("Jacobian and Jdot*qd match central differences") {
  for (const Robot& m : {puma(), stanford()}) {
    Eigen::VectorXd q(6), qd(6);
    q << 0.3, -0.7, 0.4, 0.2, -0.9, 2.0;
    qd << 0.5, -1.0, 0.3, 0.8, -0.2, 1.5;
    Matrix6Xd J(6, 6);
    m.jacobian(q, J);
    const double eps = 1e-6;
    const Transform T0 = m.fk(q);
    for (int i = 0; i < 6; ++i) {
      Eigen::VectorXd qp = q, qm = q;
      qp[i] += eps;
      qm[i] -= eps;
      const Transform Tp = m.fk(qp), Tm = m.fk(qm);
      const Vector3 v = (Tp.p - Tm.p) / (2 * eps);
      const Matrix3 dR = (Tp.R - Tm.R) / (2 * eps);
      const Matrix3 W = dR * T0.R.transpose();  // skew(omega)
      const Vector3 w(W(2, 1), W(0, 2), W(1, 0));
      CHECK((J.block<3, 1>(0, i) - v).norm() < 1e-8);
      CHECK((J.block<3, 1>(3, i) - w).norm() < 1e-8);
    }
    // d/dt (J q̇) along q(t) = q + t q̇ equals J̇ q̇ when q̈ = 0.
    Matrix6Xd Jp(6, 6), Jm(6, 6);
    Eigen::VectorXd qp = q + eps * qd, qm = q - eps * qd;
    m.jacobian(qp, Jp);
    m.jacobian(qm, Jm);
    const Vector6 fd = (Jp - Jm) * qd / (2 * eps);
    CHECK((m.jdot_qd(q, qd) - fd).norm() < 1e-6);
  }
}

TEST_CASE("bad robot input throws InvalidArgument") {
  std::vector<Link> none;
  CHECK_THROWS_AS(Robot(none, Eigen::VectorXd(0), Eigen::VectorXd(0)), InvalidArgument);
  std::vector<Link> one(1);
  CHECK_THROWS_AS(Robot(one, Eigen::VectorXd::Constant(1, 1.0), Eigen::VectorXd::Constant(1, -1.0)), InvalidArgument);
  CHECK_THROWS_AS(Robot(one, Eigen::VectorXd::Constant(2, -1.0), Eigen::VectorXd::Constant(1, 1.0)), InvalidArgument);
  Transform bad;
  bad.R(0, 0) = 2.0;
  CHECK_THROWS_AS(Robot(one, Eigen::VectorXd::Constant(1, -1.0), Eigen::VectorXd::Constant(1, 1.0), bad), InvalidArgument);
}

TEST_CASE("the inlined sin/cos matches libm to 2.3e-16 absolute") {
  double worst = 0.0;
  for (int k = -200000; k <= 200000; ++k) {
    const double x = k * 1e-3 + 1e-7 * (k % 7);  // [-200, 200] rad, off the grid of pi multiples
    double s, c;
    detail::fast_sincos(x, s, c);
    worst = std::max(worst, std::max(std::abs(s - std::sin(x)), std::abs(c - std::cos(x))));
  }
  CHECK(worst <= 2.3e-16);
  for (double x : {0.0, -0.0, 1e-300, 5e-324, 1e5, -1e5, 1e6, 1e300}) {
    double s, c;
    detail::fast_sincos(x, s, c);
    CHECK(std::abs(s - std::sin(x)) <= 2.3e-16);
    CHECK(std::abs(c - std::cos(x)) <= 2.3e-16);
  }
  double s, c;
  detail::fast_sincos(std::nan(""), s, c);
  CHECK(std::isnan(s));
  CHECK(std::isnan(c));
}

TEST_CASE("a robot stores its transforms under the pose rule: float32-level rotations projected, exact ones kept") {
  Transform exact = Transform::rot_x(0.7) * Transform::rot_z(-0.4);
  exact.p = Vector3(0.1, 0.2, 0.3);
  Transform rounded = exact;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) rounded.R(r, c) = static_cast<double>(static_cast<float>(exact.R(r, c)));
  const double defect = (rounded.R.transpose() * rounded.R - Matrix3::Identity()).cwiseAbs().maxCoeff();
  REQUIRE(defect > 1e-14);  // the float32 copy really is off SO(3)
  REQUIRE(defect < kRotationTolerance);
  const Eigen::VectorXd lim = Eigen::VectorXd::Constant(1, 1.0);
  const Robot robot({Link{rounded, JointType::Revolute, "j"}}, -lim, lim, rounded, rounded);
  for (const Transform* T : {&robot.links()[0].fixed, &robot.base(), &robot.tool()}) {
    CHECK((T->R.transpose() * T->R - Matrix3::Identity()).cwiseAbs().maxCoeff() < 1e-14);
    CHECK((T->R - exact.R).cwiseAbs().maxCoeff() < 1e-6);
  }
  // Negative control: a rotation orthonormal to round-off is stored bit for bit.
  const Robot kept({Link{exact, JointType::Revolute, "j"}}, -lim, lim, exact, exact);
  CHECK(kept.links()[0].fixed.R == exact.R);
  CHECK(kept.tool().R == exact.R);
}
