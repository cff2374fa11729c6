#pragma once
// Models and solve scenarios shared by the C++ tests.

#include <cmath>
#include <functional>
#include <memory>
#include <vector>

#include "directik/collision.hpp"
#include "directik/dh.hpp"
#include "directik/search.hpp"
#include "directik/task.hpp"

namespace directik::test {

/// The PUMA 560's modified-DH table, limits +-3 rad on every joint.
inline std::shared_ptr<const Robot> puma() {
  const double h = M_PI / 2;
  std::vector<DHRow> rows = {{0, 0, 0.67183, 0, JointType::Revolute},      {0, h, 0, 0, JointType::Revolute},
                             {0.4318, 0, 0.15005, 0, JointType::Revolute}, {0.0203, -h, 0.4318, 0, JointType::Revolute},
                             {0, h, 0, 0, JointType::Revolute},            {0, -h, 0, 0, JointType::Revolute}};
  return std::make_shared<const Robot>(Robot::from_modified_dh(rows, Eigen::VectorXd::Constant(6, -3),
                                                     Eigen::VectorXd::Constant(6, 3)));
}

/// A pose the robot cannot reach but inside its reach bound, so the solver searches it to the end
/// of its budget (a target beyond the bound ends at once, Status::OutOfReach): 99.5 % of
/// reach_radius from reach_center along world x. For the PUMA 560 that is 8 mm beyond the farthest
/// the arm gets (checked by the restarts in the test of the bound).
inline Transform unreachable_within_bound(const Robot& robot) {
  Transform far = Transform::identity();
  far.p = robot.reach_center() + Vector3(0.995 * robot.reach_radius(), 0, 0);
  return far;
}

/// One solve the allocation guards run (the operator-new count in test_alloc_count.cpp and the
/// live EIGEN_RUNTIME_NO_MALLOC check in test_no_malloc.cpp), with what shows its path ran.
struct SearchScenario {
  const char* name;
  SolverOptions options;
  Task task;
  bool must_succeed;
  std::function<bool(const SolveResult&)> ran;  ///< the path ran (checked after the guard)
  Eigen::VectorXd seed = Eigen::VectorXd();  ///< the scenario's own seed; empty: the caller's
};

/// Every SEARCH step on every task kind, annealing restarts, and every objective (with both
/// strategies), for a target `robot` reaches (the annealing scenario uses one it cannot reach,
/// inside its own reach bound). Budgets are counts, not the clock (sanitised builds are slow).
inline std::vector<SearchScenario> search_scenarios(const Robot& robot, const Transform& target) {
  std::vector<SearchScenario> out;
  const Task tasks[] = {Task::pose(target), Task::position(target.p), Task::pointing(target.p, target.R.col(2)),
                        Task::pose(target, (Vector6() << 0, 0, 0, 0, 0, INFINITY).finished())};
  for (const SearchStep step : {SearchStep::GaussNewton, SearchStep::Curvature, SearchStep::Secant}) {
    for (const Task& task : tasks) {
      SolverOptions o;
      o.search_step = step;
      o.search_switch = 0.0;  // the SEARCH step from the second iteration on: it surely runs
      o.tolerance = 1e-12;
      o.max_time = INFINITY;
      out.push_back({"SEARCH step", o, task, true, [](const SolveResult& r) { return r.model_steps > 0; }});
    }
  }
  const Transform far = unreachable_within_bound(robot);  // every new start is an annealing move
  SolverOptions annealing;
  annealing.strategy = Strategy::Annealing;
  annealing.max_iterations = 300;
  annealing.max_time = INFINITY;
  out.push_back({"annealing", annealing, Task::pose(far), false, [](const SolveResult& r) { return r.restarts > 0; }});
  for (const Strategy strategy : {Strategy::Restarts, Strategy::Annealing}) {
    for (const Objective objective : {Objective::Distance, Objective::Manipulability, Objective::JointCentering}) {
      SolverOptions o;
      o.objective = objective;
      o.strategy = strategy;
      o.max_evaluations = 100000;
      o.max_time = INFINITY;
      out.push_back({"objective", o, Task::pose(target), true,
                     [](const SolveResult& r) { return std::isfinite(r.objective_value); }});
    }
  }
  // Value-only goals: a constraint that the first solution may break (restarts: away from the
  // infeasible end points on a 6-joint arm), an
  // unsatisfiable one (every start ends infeasible), and a user's objective from further starts.
  SolverOptions constrained;
  constrained.constraints = {[](const Eigen::Ref<const Eigen::VectorXd>& q) { return q[0] - 0.25; }};
  constrained.max_evaluations = 200000;
  constrained.max_time = INFINITY;
  out.push_back({"constraint", constrained, Task::pose(target), true,
                 [](const SolveResult& r) { return r.constraint_value >= 0.0; }});
  SolverOptions impossible;
  impossible.constraints = {[](const Eigen::Ref<const Eigen::VectorXd>&) { return -1.0; }};
  impossible.max_evaluations = 20000;
  impossible.max_time = INFINITY;
  out.push_back({"unsatisfiable constraint", impossible, Task::pose(target), false,
                 [](const SolveResult& r) { return r.status == Status::ConstraintViolated && r.restarts > 0; }});
  SolverOptions function;
  function.objective = Objective::Function;
  function.objective_function = [](const Eigen::Ref<const Eigen::VectorXd>& q) { return q.squaredNorm(); };
  function.objective_starts = 2;
  function.max_evaluations = 200000;
  function.max_time = INFINITY;
  out.push_back({"objective function", function, Task::pose(target), true,
                 [](const SolveResult& r) { return std::isfinite(r.objective_value) && r.restarts >= 2; }});
  return out;
}

/// arm with a capsule and a cylinder per body along its link, two spheres on the base and a box
/// on the flange body: every shape kind, several bodies, self pairs (the allocation checks).
inline Robot collision_arm(const Robot& arm) {
  Robot r = arm;
  r = r.with_collision_shapes(0, {Sphere(Vector3(0, 0, 0.05), 0.1), Sphere(Vector3(-0.1, 0, 0.05), 0.1)});
  for (int b = 1; b < r.body_count(); ++b) {
    r = r.with_collision_shapes(b, {Capsule(Vector3(0, 0, -0.1), Vector3(0, 0, 0.1), 0.05),
                                    Cylinder(Transform::rot_x(0.3), 0.04, 0.05)});
  }
  return r.with_collision_shapes(r.body_count() - 1, {Box(Transform::translation(0, 0, 0.1), Vector3(0.05, 0.04, 0.03))});
}

/// A sphere, a box and a half-space: the obstacles of the allocation checks.
inline Scene collision_scene() {
  return Scene({Sphere(Vector3(0.3, 0.1, 0.4), 0.1), Box(Transform::translation(0.5, 0, 0.2), Vector3(0.1, 0.3, 0.2)),
                HalfSpace(Vector3(0, 0, 1), -0.1)});
}

/// Collision-aware solves of a collision_arm for `target`: a scene 10 m away (never active: one
/// exact query at the start's end point, whose value and frames the result reuses), the same with
/// the Distance objective (the clearance computed anew at the refined point), and a sphere on the
/// target's flange position (every solution collides: restarts, away from the infeasible end points
/// on a 6-joint arm, then InCollision).
inline std::vector<SearchScenario> collision_scenarios(const Transform& target) {
  std::vector<SearchScenario> out;
  SolverOptions far;
  far.scene = std::make_shared<const Scene>(std::vector<Shape>{Sphere(Vector3(10, 0, 0), 0.1)});
  far.clearance = 0.02;
  far.max_evaluations = 100000;
  far.max_time = INFINITY;
  out.push_back({"far scene", far, Task::pose(target), true, [](const SolveResult& r) { return r.clearance > 9.0; }});
  SolverOptions refined = far;
  refined.objective = Objective::Distance;
  out.push_back({"far scene, distance objective", refined, Task::pose(target), true,
                 [](const SolveResult& r) { return r.clearance > 9.0 && std::isfinite(r.objective_value); }});
  SolverOptions blocked;
  blocked.scene = std::make_shared<const Scene>(std::vector<Shape>{Sphere(target.p, 0.2)});
  blocked.clearance = 0.02;
  blocked.max_evaluations = 20000;
  blocked.max_time = INFINITY;
  out.push_back({"blocked target", blocked, Task::pose(target), false,
                 [](const SolveResult& r) { return r.status == Status::InCollision && r.restarts > 0; }});
  return out;
}

/// From a solution q of fk(q) (the seed) whose shoulder image (q1 + pi, -q2, q3 + pi; exact on
/// arms whose joints 1-3 meet in one point) lies within the limits: a constraint that q breaks
/// and the image meets, so the start ends at the image with no restart (ValueGoals::feasible_image).
inline std::vector<SearchScenario> constraint_image_scenarios(const Robot& robot, const Eigen::VectorXd& q) {
  SolverOptions o;
  o.max_time = INFINITY;
  o.max_evaluations = 100000;
  const double s = q[1] > 0 ? 1.0 : -1.0;
  o.constraints = {[s](const Eigen::Ref<const Eigen::VectorXd>& x) { return -s * x[1] - 1e-3; }};
  const Eigen::VectorXd first = q;
  return {{"constraint met at a branch image", o, Task::pose(robot.fk(q)), true,
           [first](const SolveResult& r) {
             return r.restarts == 0 && std::abs(r.q[1] + first[1]) < 1e-9 &&
                    ((r.q.tail(4) - first.tail(4)).array().abs() < 1e-9).all();
           },
           q}};
}

}  // namespace directik::test
