// solve_all_classes and place_classes on the PUMA 560: the generating configuration is among the
// classes found (modulo 2π), the classes are closed under the spherical wrist's map, the count
// bound ends the loop (negative control: without the estimate rule it runs every start), the
// result is deterministic, and the placements lie within the limits.

#include <doctest/doctest.h>

#include <cmath>
#include <limits>

#include "directik/dh.hpp"
#include "directik/solve_all.hpp"
#include "test_models.hpp"

namespace {

using directik::JointType;

double wrapped(double x) { return std::remainder(x, 2 * M_PI); }

bool same_mod_2pi(const Eigen::VectorXd& a, const Eigen::VectorXd& b, double tol) {
  for (int j = 0; j < a.size(); ++j)
    if (std::abs(wrapped(a[j] - b[j])) > tol) return false;
  return true;
}

bool holds(const Eigen::MatrixXd& rows, const Eigen::VectorXd& q, double tol) {
  for (long i = 0; i < rows.rows(); ++i)
    if (same_mod_2pi(rows.row(i).transpose(), q, tol)) return true;
  return false;
}

/// The PUMA 560 (as test::puma()) with the same limit on every joint.
std::shared_ptr<const directik::Robot> puma_within(double limit) {
  const double h = M_PI / 2;
  std::vector<directik::DHRow> rows = {{0, 0, 0.67183, 0, JointType::Revolute},      {0, h, 0, 0, JointType::Revolute},
                                       {0.4318, 0, 0.15005, 0, JointType::Revolute}, {0.0203, -h, 0.4318, 0, JointType::Revolute},
                                       {0, h, 0, 0, JointType::Revolute},            {0, -h, 0, 0, JointType::Revolute}};
  return std::make_shared<const directik::Robot>(
      directik::Robot::from_modified_dh(rows, Eigen::VectorXd::Constant(6, -limit), Eigen::VectorXd::Constant(6, limit)));
}

std::shared_ptr<const directik::Robot> free_puma() { return puma_within(std::numeric_limits<double>::infinity()); }

directik::SolveAllSettings puma_settings() {
  directik::SolveAllSettings s;
  s.max_starts = 384;
  s.count_bound = 8;
  s.max_time = 1e9;
  s.round_size = 12;
  directik::SolutionMap wrist;
  wrist.sign = (Eigen::VectorXd(6) << 1, 1, 1, 1, -1, 1).finished();
  wrist.shift = (Eigen::VectorXd(6) << 0, 0, 0, M_PI, 0, M_PI).finished();
  s.maps = {wrist};
  s.start_lo = Eigen::VectorXd::Constant(6, -M_PI);
  s.start_hi = Eigen::VectorXd::Constant(6, M_PI);
  return s;
}

}  // namespace

TEST_CASE("solve_all_classes finds the PUMA's 8 classes and stops at the count bound") {
  const auto robot = directik::test::puma();
  const auto free = free_puma();
  directik::SolverOptions options;
  options.max_restarts = 0;
  options.max_iterations = 500;
  options.max_time = std::numeric_limits<double>::infinity();
  const Eigen::VectorXd q0 = (Eigen::VectorXd(6) << 0.4, -0.7, 0.9, 0.5, 1.1, -0.6).finished();
  const directik::Transform T = robot->fk(q0);
  const Eigen::VectorXd seed = Eigen::VectorXd::Zero(6);
  const directik::SolveAllSettings s = puma_settings();
  const directik::SolveAllClasses r = directik::solve_all_classes(robot, free, options, T, seed, s);
  CHECK(r.classes.rows() == 8);
  CHECK(r.starts < s.max_starts);
  CHECK(holds(r.classes, q0, 1e-6));
  for (long i = 0; i < r.classes.rows(); ++i) {
    const Eigen::VectorXd q = r.classes.row(i).transpose();
    CHECK((free->fk(q).p - T.p).norm() < 1e-6);
    const Eigen::VectorXd image = s.maps[0].sign.cwiseProduct(q) + s.maps[0].shift;
    CHECK(holds(r.classes, image, 1e-6));  // closed under the wrist flip
  }
  const directik::SolveAllClasses again = directik::solve_all_classes(robot, free, options, T, seed, s);
  CHECK(again.classes == r.classes);  // deterministic

  directik::SolveAllSettings exhaust = s;
  exhaust.estimate = false;
  exhaust.max_starts = 60;
  CHECK(directik::solve_all_classes(robot, free, options, T, seed, exhaust).starts == 60);

  Eigen::MatrixXd rows;
  REQUIRE(directik::place_classes(*robot, r.classes, T, options.tolerance, seed, 4096, rows));
  CHECK(rows.rows() >= 1);
  CHECK(rows.rows() <= 8);  // limits of +-3 rad: at most one placement per class
  for (long i = 0; i < rows.rows(); ++i) {
    CHECK(robot->within_limits(rows.row(i).transpose(), 0.0));
    CHECK(holds(r.classes, rows.row(i).transpose(), 1e-12));
    if (i > 0) CHECK((rows.row(i) - seed.transpose()).norm() >= (rows.row(i - 1) - seed.transpose()).norm());  // sorted
  }
  CHECK(holds(rows, q0, 1e-6));
}

TEST_CASE("place_classes: every placement of a solution class, none of a class off the target") {
  // The PUMA with two turns of every joint: each class modulo 2π has up to 2^6 placements. A
  // placement's FK is checked through its class (whole turns change it by rounding only); the
  // negative controls are classes that are not solutions, whose placements must all be dropped.
  const auto robot = puma_within(2 * M_PI);
  const Eigen::VectorXd q0 = (Eigen::VectorXd(6) << 0.4, -0.7, 0.9, 0.5, 1.1, -0.6).finished();
  const directik::Transform T = robot->fk(q0);
  const double tol = 1e-6;
  Eigen::MatrixXd rows;
  REQUIRE(directik::place_classes(*robot, q0.transpose(), T, tol, Eigen::VectorXd::Zero(6), 4096, rows));
  CHECK(rows.rows() == 64);  // every joint in (-2π, 2π) has q and q ∓ 2π
  for (long i = 0; i < rows.rows(); ++i) {
    const Eigen::VectorXd q = rows.row(i).transpose();
    CHECK(robot->within_limits(q, 0.0));
    CHECK((robot->fk(q).p - T.p).cwiseAbs().maxCoeff() < tol);
    CHECK(same_mod_2pi(q, q0, 1e-12));
  }
  Eigen::VectorXd off = q0;
  off[1] += 1e-4;  // ~1e-4 m off the target
  REQUIRE(directik::place_classes(*robot, off.transpose(), T, tol, Eigen::VectorXd::Zero(6), 4096, rows));
  CHECK(rows.rows() == 0);
  Eigen::VectorXd near = q0;
  near[5] += 0.7 * tol;  // within the tolerance but not within half of it: each placement checked
  REQUIRE(directik::place_classes(*robot, near.transpose(), T, tol, Eigen::VectorXd::Zero(6), 4096, rows));
  CHECK(rows.rows() == 64);
  const Eigen::VectorXd bad = Eigen::VectorXd::Constant(6, std::numeric_limits<double>::quiet_NaN());
  REQUIRE(directik::place_classes(*robot, bad.transpose(), T, tol, Eigen::VectorXd::Zero(6), 4096, rows));
  CHECK(rows.rows() == 0);
}
