#pragma once
// Models and solve scenarios shared by the C++ tests.

#include <cmath>
#include <memory>
#include <vector>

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
  bool (*ran)(const SolveResult&);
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
  // Value-only goals: a constraint that the first solution may break (restoration, restarts), an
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

}  // namespace directik::test
