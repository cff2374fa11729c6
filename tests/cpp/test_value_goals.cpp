// Goals known by their values (C++ ValueFunction): constraints hold on the returned q, checked
// here by evaluating them again and the pose by FK; an exception thrown by one ends the solve and
// leaves the Solver usable; option checks.
#include <doctest/doctest.h>

#include <cmath>
#include <stdexcept>

#include "directik/error.hpp"
#include "directik/search.hpp"
#include "test_models.hpp"

using namespace directik;

namespace {
/// A Panda-like 7-joint arm; shoulder_offset > 0 moves joint 2's axis off joint 1's (joints 1-3
/// then no longer meet in one point).
std::shared_ptr<const Robot> arm7(double shoulder_offset = 0.0) {
  const double h = M_PI / 2;
  std::vector<DHRow> rows = {{0, 0, 0.333, 0},  {shoulder_offset, -h, 0, 0}, {0, h, 0.316, 0},       {0.0825, h, 0, 0},
                             {-0.0825, -h, 0.384, 0}, {0, h, 0, 0}, {0.088, h, 0.107, 0}};
  return std::make_shared<const Robot>(
      Robot::from_modified_dh(rows, Eigen::VectorXd::Constant(7, -2.8), Eigen::VectorXd::Constant(7, 2.8)));
}
}  // namespace

TEST_CASE("a constraint holds on every returned configuration, and is broken without it") {
  const auto robot = arm7();
  const ValueFunction g = [](const Eigen::Ref<const Eigen::VectorXd>& q) { return q[1] + 0.2; };  // q2 >= -0.2
  SolverOptions free_options;
  free_options.max_time = INFINITY;
  free_options.max_evaluations = 400000;
  SolverOptions held_options = free_options;
  held_options.constraints = {g};
  Solver free_solver(robot, free_options), held(robot, held_options);
  int broken_without = 0, checked = 0;
  for (int k = 0; k < 40 && checked < 15; ++k) {
    Eigen::VectorXd q(7);
    for (int i = 0; i < 7; ++i) q[i] = 2.4 * std::sin(1.7 * k + 2.3 * i);
    if (g(q) < 0.05) continue;  // targets from configurations that satisfy the constraint
    ++checked;
    const Transform T = robot->fk(q);
    const SolveResult a = free_solver.solve(T);
    broken_without += a.success && g(a.q) < 0.0 ? 1 : 0;
    const SolveResult r = held.solve(T);
    INFO("target ", k, ": status ", static_cast<int>(r.status), ", restarts ", r.restarts, ", evaluations ",
         r.evaluations, ", constraint ", r.constraint_value);
    REQUIRE(r.success);
    CHECK(g(r.q) >= 0.0);
    CHECK(r.constraint_value == doctest::Approx(g(r.q)));
    CHECK(Task::pose(T).satisfied(robot->fk(r.q), held_options.tolerance));
    CHECK(std::isnan(r.clearance));
  }
  CHECK(checked == 15);
  CHECK(broken_without >= 2);  // the negative control: the constraint was needed
}

TEST_CASE("an exception from a value-only goal ends the solve; the Solver stays usable") {
  const auto robot = arm7();
  SolverOptions o;
  o.max_time = INFINITY;
  o.max_evaluations = 100000;
  int calls = 0;
  o.constraints = {[&calls](const Eigen::Ref<const Eigen::VectorXd>&) -> double {
    ++calls;
    throw std::runtime_error("user constraint failed");
  }};
  Solver s(robot, o);
  Eigen::VectorXd q = Eigen::VectorXd::Constant(7, 0.3);
  CHECK_THROWS_WITH_AS(s.solve(robot->fk(q)), "user constraint failed", std::runtime_error);
  CHECK(calls == 1);
  CHECK_THROWS_AS(s.solve(robot->fk(q)), std::runtime_error);  // not left busy
}

TEST_CASE("options of the value-only goals are checked") {
  const auto robot = arm7();
  SolverOptions o;
  o.objective = Objective::Function;
  CHECK_THROWS_AS(Solver(robot, o), InvalidArgument);  // no objective_function
  o.objective_function = [](const Eigen::Ref<const Eigen::VectorXd>& q) { return q.sum(); };
  o.objective_starts = -2;  // -1 is the default per objective
  CHECK_THROWS_AS(Solver(robot, o), InvalidArgument);
  o.objective_starts = 0;
  o.clearance = -0.01;
  CHECK_THROWS_AS(Solver(robot, o), InvalidArgument);
  o.clearance = 0.0;
  o.constraints = {ValueFunction()};
  CHECK_THROWS_AS(Solver(robot, o), InvalidArgument);  // an empty function
  o.constraints.clear();
  CHECK_NOTHROW(Solver(robot, o));
}

namespace {
/// Whether b is a's image under (q1 + pi, -q2, q3 + pi) (mod 2 pi on joints 1 and 3, to 1e-9).
bool shoulder_image(const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
  const auto half_turn = [](double d) { return std::abs(std::remainder(d - M_PI, 2.0 * M_PI)) < 1e-9; };
  if (!half_turn(b[0] - a[0]) || std::abs(b[1] + a[1]) > 1e-9 || !half_turn(b[2] - a[2])) return false;
  return ((b.tail(4) - a.tail(4)).array().abs() < 1e-9).all();
}

/// Pairs (a, b) of the configurations the objective saw with b a's shoulder image.
int shoulder_pairs(const std::shared_ptr<const Robot>& robot, const Transform& target, bool& all_meet_task) {
  std::vector<Eigen::VectorXd> seen;
  SolverOptions o;
  o.tolerance = 1e-6;
  o.max_time = INFINITY;
  o.max_evaluations = 400000;
  o.objective = Objective::Function;
  o.objective_starts = 2;
  o.objective_function = [&seen](const Eigen::Ref<const Eigen::VectorXd>& q) {
    seen.emplace_back(q);
    return std::sin(q[0] - 0.3) * std::sin(q[0] - 0.3) + 0.5 * q[3] * q[3];
  };
  Solver s(robot, o);
  const SolveResult r = s.solve(target);
  REQUIRE(r.success);
  all_meet_task = true;
  for (const Eigen::VectorXd& q : seen) all_meet_task = all_meet_task && Task::pose(target).satisfied(robot->fk(q), 1e-6);
  int pairs = 0;
  for (const Eigen::VectorXd& a : seen) {
    for (const Eigen::VectorXd& b : seen) pairs += shoulder_image(a, b) ? 1 : 0;
  }
  return pairs;
}
}  // namespace

TEST_CASE("a user's objective is screened at the exact branch images of each solution, and only where they are exact") {
  // arm7's joints 1-3 meet in one point: (q1 + pi, -q2, q3 + pi) keeps the pose, and the screen
  // evaluates f there without a search. Control: the shoulder offset 5 cm, the map is no longer
  // exact and no such pair is evaluated (the trials' projections land elsewhere).
  const auto robot = arm7();
  const auto offset = arm7(0.05);
  Eigen::VectorXd q(7);
  q << 0.7, 0.4, -0.5, -1.6, 0.3, 1.2, 0.2;
  bool meet = false, meet_offset = false;
  CHECK(shoulder_pairs(robot, robot->fk(q), meet) >= 2);  // the seed's end and the screened start's
  CHECK(meet);
  CHECK(shoulder_pairs(offset, offset->fk(q), meet_offset) == 0);
  CHECK(meet_offset);
}

TEST_CASE("a violated constraint is met at an exact branch image of the start's end point, without a search") {
  // g(q) = -s q2 (s the sign of q2 at the free solution): the free solution violates it and its
  // shoulder image (q1 + pi, -q2, q3 + pi) meets it, so the first start ends there: no restart,
  // the result the exact image. Control: with the shoulder offset 5 cm the map is not exact, and
  // the result is no image (found by moves along the task's set or by restarts instead).
  const auto offset = arm7(0.05);
  Eigen::VectorXd q(7);
  q << 0.7, 0.4, -0.5, -1.6, 0.3, 1.2, 0.2;
  for (const bool exact : {true, false}) {
    INFO("exact shoulder map: " << exact);
    const auto robot = exact ? arm7() : offset;
    const Transform target = robot->fk(q);
    SolverOptions o;
    o.tolerance = 1e-7;
    o.max_time = INFINITY;
    o.max_evaluations = 400000;
    // From the solution itself (its shoulder image is within the limits: q1 - pi + 2 pi, -q2, q3 + pi).
    const SolveResult free = Solver(robot, o).solve(target, q);
    REQUIRE(free.success);
    const double s = free.q[1] > 0 ? 1.0 : -1.0;
    o.constraints = {[s](const Eigen::Ref<const Eigen::VectorXd>& x) { return -s * x[1] - 1e-3; }};
    const SolveResult r = Solver(robot, o).solve(target, q);
    REQUIRE(r.success);
    CHECK(-s * r.q[1] - 1e-3 >= 0.0);
    CHECK(Task::pose(target).satisfied(robot->fk(r.q), 1e-7));
    CHECK(shoulder_image(free.q, r.q) == exact);
    if (exact) CHECK(r.restarts == 0);
  }
}
