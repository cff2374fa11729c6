#include "search/search_run.hpp"

#include <algorithm>
#include <cmath>

#include "search/exploration.hpp"

namespace directik::detail {

namespace {
Clock::duration seconds(double s) {
  return std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(s));
}
}  // namespace

SearchRun::SearchRun(const Robot& robot_, const SolverOptions& options_, double c, double characteristic_length_,
                     const SolveControl& control, const Task& task_, SearchWorkspace& ws_, Eigen::VectorXd& q_,
                     std::vector<double>& history_)
    : robot(robot_),
      options(options_),
      ws(ws_),
      q(q_),
      history(history_),
      task(task_),
      error_target(detail::error_target(task_, options_.error_function, c)),
      characteristic_length(characteristic_length_),
      control_(control),
      began_(Clock::now()),
      next_poll_(began_ + seconds(control.poll_interval)) {
  const double tol = options.tolerance;
  tolerance_ = tol;
  pos_sq_tol_ = tol * tol;
  const double s = std::sin(0.5 * std::min(tol, M_PI));
  rot_sq_tol_ = 8.0 * s * s;  // |R - R_D|_F^2 = 2 |R a - d|^2 = 8 sin^2(phi / 2)
  // Bounds only add slack: the exclusion test of converged() widens by them.
  const double pos_out = std::sqrt(3.0) * (tol + task.position_slack());
  const double rot_out = std::min(M_PI, std::sqrt(3.0) * (tol + task.rotation_slack()));
  pos_sq_out_ = pos_out * pos_out;
  rot_sq_out_ = 8.0 * std::sin(0.5 * rot_out) * std::sin(0.5 * rot_out);
  const double w = error_target.weight();
  goal = w > 0 ? std::min(pos_sq_tol_, w * rot_sq_tol_) : pos_sq_tol_;
}

void SearchRun::begin_start(long cap) {
  start_first_iteration = iterations;
  start_evaluations = ws.evaluations;
  start_iteration_cap = cap;
  model = ModelStepState();
  model_phase = false;
}

std::optional<Status> SearchRun::budget_spent() const {
  const Clock::time_point now = Clock::now();
  if (control_.poll != nullptr && now >= next_poll_) {
    next_poll_ = now + seconds(control_.poll_interval);
    control_.poll(control_.poll_context);
  }
  if (control_.stop != nullptr && control_.stop->load(std::memory_order_relaxed)) return Status::Interrupted;
  if (ws.evaluations >= options.max_evaluations) return Status::MaxEvaluations;
  if (iterations >= options.max_iterations || start_iterations() >= start_iteration_cap) return Status::MaxIterations;
  if (std::chrono::duration<double>(now - began_).count() >= options.max_time) return Status::TimeLimit;
  return std::nullopt;
}

bool SearchRun::converged(const PointError& pe, const Eigen::VectorXd& at) const {
  // Every component below the tolerance (within_tolerance). Norms below it imply that; norms
  // above sqrt(3) times it exclude it; in between the pose decides.
  if (pe.position_sq >= pos_sq_out_ || pe.rotation_sq >= rot_sq_out_) return false;
  if (pe.position_sq < pos_sq_tol_ && pe.rotation_sq < rot_sq_tol_) return true;
  return task.satisfied(robot.fk(at), tolerance_);
}

double SearchRun::elapsed() const { return std::chrono::duration<double>(Clock::now() - began_).count(); }

}  // namespace directik::detail
