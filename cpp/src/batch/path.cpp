#include "directik/path.hpp"
#include "batch/batch_poller.hpp"

#include <chrono>
#include <cmath>
#include <limits>

#include "robot/checks.hpp"
#include "directik/error.hpp"

namespace directik {

namespace {

double joint_distance(const Robot& robot, int i, double a, double b) {
  double d = a - b;
  if (robot.is_continuous(i)) d = std::remainder(d, 2.0 * M_PI);
  return std::abs(d);
}

}  // namespace

PathResult solve_path(const std::shared_ptr<const Robot>& robot, const SolverOptions& options,
                      const std::vector<Transform>& targets, const Eigen::Ref<const Eigen::VectorXd>& seed,
                      double max_joint_step, BatchControl* control) {
  return solve_path(robot, options, pose_tasks(targets), seed, max_joint_step, control);
}

PathResult solve_path(const std::shared_ptr<const Robot>& robot, const SolverOptions& options,
                      const std::vector<Task>& targets, const Eigen::Ref<const Eigen::VectorXd>& seed,
                      double max_joint_step, BatchControl* control) {
  if (!robot) throw InvalidArgument("solve_path: expected a robot, got null");
  const auto t0 = std::chrono::steady_clock::now();
  const long N = static_cast<long>(targets.size());
  const int n = robot->dof();
  if (!(max_joint_step > 0.0) || !std::isfinite(max_joint_step)) {
    throw InvalidArgument("max_joint_step: expected a finite value > 0, got " + detail::format_number(max_joint_step));
  }
  detail::check_seed(*robot, seed, "seed");
  Solver solver(robot, options);

  PathResult out;
  out.points.resize(N, n);
  out.jump.assign(static_cast<std::size_t>(N), 0);
  out.joint_step.resize(N);

  Eigen::VectorXd base = seed;  // the robot's current configuration: the seed, then the last solution
  SolveResult r;
  r.q.resize(n);
  r.step.resize(n);
  detail::BatchPoller poller(control);
  const SolveControl solve_control = poller.solve_control(true);  // polls during each solve too
  for (long k = 0; k < N && !poller.stopped(); ++k) {
    const auto i = static_cast<std::size_t>(k);
    solver.solve(targets[i], base, r, solve_control);
    if (r.status == Status::Interrupted) break;  // stopped mid-solve: not solved, not counted
    out.points.store(k, r);
    poller.solved();
    poller.poll(false);
    if (!r.success) {
      // No solution: the robot cannot follow this point, whatever q the search ended at. Flag it
      // as a break in the path and leave the step undefined, so no field reads as tracked.
      out.jump[i] = 1;
      out.joint_step[k] = std::numeric_limits<double>::quiet_NaN();
      continue;
    }
    double step = 0.0;
    for (int j = 0; j < n; ++j) step = std::max(step, joint_distance(*robot, j, r.q[j], base[j]));
    out.joint_step[k] = step;
    out.jump[i] = step > max_joint_step ? 1 : 0;
    base = r.q;
  }
  poller.finish("solve_path", N);
  out.total_time = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

}  // namespace directik
