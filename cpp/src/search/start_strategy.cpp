// The start strategy: random restarts or simulated annealing over the starts' end points.
#include "search/start_strategy.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "search/exploration.hpp"
#include "search/local_search.hpp"
#include "search/value_goals.hpp"

namespace directik::detail {

namespace {
/// A start that ends here is followed by the next one: a local minimum, a stall, or a
/// configuration that meets the task but not the value-only goals.
bool ended_at_impasse(Status s) {
  return s == Status::LocalMinimum || s == Status::Stalled || reached_infeasible(s);
}

/// Constrained task components (6 for a pose, fewer with free or slack components; 3 for a
/// position, 5 for a pointing task): a robot with no more joints than this has isolated
/// solutions, each in a basin of its own.
int task_dimension(const Task& task) {
  switch (task.kind()) {
    case Task::Kind::Position:
      return 3;
    case Task::Kind::Pointing:
      return 5;
    case Task::Kind::Pose:
      break;
  }
  int constrained = 0;
  for (int k = 0; k < 6; ++k) constrained += task.bounds()[k] == 0.0 ? 1 : 0;
  return constrained;
}

/// Which end point is better: a feasible converged one (rank 0), then a converged one that
/// violates the value-only goals (rank 1, the lower violation better), then the rest (rank 2,
/// the lower error better).
int rank(Status s) { return s == Status::Converged ? 0 : reached_infeasible(s) ? 1 : 2; }
}  // namespace

bool reached_infeasible(Status s) { return s == Status::InCollision || s == Status::ConstraintViolated; }

Status combined_status(Status best_status, Status last_status) {
  if (best_status == Status::Converged || reached_infeasible(best_status)) return best_status;
  return ended_at_impasse(best_status) && ended_at_impasse(last_status) ? best_status : last_status;
}

Status StartStrategy::feasible_end(SearchRun& run, ValueGoals& goals, double& violation) {
  violation = goals.violation(run.q, ValueGoals::Distance::Full);  // usually the result: its clearance
  // The end point's exact branch images (constraints only; no search); else the next start runs.
  if (violation > 0.0 && goals.feasible_image(run)) violation = 0.0;
  return violation > 0.0 ? goals.infeasible_status() : Status::Converged;
}

StartStrategy::StartStrategy(const SolverOptions& options, const Robot& robot)
    : strategy_(options.strategy),
      step_(options.annealing_step),
      cooling_(options.annealing_cooling),
      current_q_(robot.dof()),
      infeasible_(robot.dof(), kRemembered),
      candidate_(robot.dof()),
      unit_(robot.dof()),
      wraps_(robot.dof()) {
  for (int i = 0; i < robot.dof(); ++i) {
    const auto [lo, hi] = robot.sample_interval(i);
    const double range = hi - lo;
    unit_[i] = std::isfinite(range) && range > 0.0 ? 1.0 / std::min(range, 2.0 * M_PI) : 0.0;
    wraps_[i] = robot.coordinate_type(i) == JointType::Revolute ? 1.0 : 0.0;
  }
}

StartsOutcome StartStrategy::run(SearchRun& run, ValueGoals& goals, std::mt19937_64& rng, Eigen::VectorXd& best_q,
                                 Eigen::VectorXd& best_step) {
  StartsOutcome out;
  bool have_best = false;
  Status status = Status::LocalMinimum;
  infeasible_count_ = 0;
  isolated_ = run.robot.dof() <= task_dimension(run.task);
  for (;;) {
    run.e = evaluate(run.robot, run.error_target, run.q, run.ws);
    run.ws.step.setZero();
    run.begin_start();
    status = local_search(run);
    double violation = 0.0;
    if (status == Status::Converged && goals.active()) status = feasible_end(run, goals, violation);
    // The first end point, then any better one (rank, then violation or error) until one is
    // converged and feasible.
    const int r = rank(status), best_r = rank(out.best_status);
    const bool better = r < best_r || (r == best_r && (r == 1 ? violation < out.best_violation : run.e.error < out.best.error));
    if (!have_best || (best_r != 0 && better)) {
      have_best = true;
      out.best = run.e;
      out.best_violation = violation;
      best_q = run.q;
      best_step = run.ws.step;
      out.best_status = status;
    }
    if (!ended_at_impasse(status) || out.restarts >= run.options.max_restarts) break;
    if (const std::optional<Status> spent = run.budget_spent()) {
      status = *spent;
      break;
    }
    ++out.restarts;
    after_infeasible_ = false;
    if (isolated_ && reached_infeasible(status)) after_infeasible(run.q);
    next_start(run.robot, run.ws, out.restarts, run.e.error, run.q, rng);
  }
  out.status = combined_status(out.best_status, status);
  return out;
}

void StartStrategy::next_start(const Robot& robot, const SearchWorkspace& ws, int restart, double error,
                               Eigen::VectorXd& q, std::mt19937_64& rng) {
  if (strategy_ == Strategy::Annealing) {
    anneal(robot, ws, restart, error, q, rng);
    return;
  }
  if (after_infeasible_) {
    diverse_start(robot, q, rng);
    return;
  }
  uniform_start(robot, q, rng);
}

void StartStrategy::after_infeasible(const Eigen::VectorXd& q) {
  infeasible_.col(infeasible_count_ % kRemembered) = q;
  ++infeasible_count_;
  after_infeasible_ = true;
}

void StartStrategy::diverse_start(const Robot& robot, Eigen::VectorXd& q, std::mt19937_64& rng) {
  constexpr double kTwoPi = 2.0 * M_PI;
  const int n = robot.dof();
  const int remembered = std::min(infeasible_count_, kRemembered);
  double farthest = -1.0;
  for (int c = 0; c < kCandidates; ++c) {
    uniform_start(robot, candidate_, rng);
    double nearest = std::numeric_limits<double>::infinity();
    for (int k = 0; k < remembered; ++k) {
      double d2 = 0.0;
      for (int i = 0; i < n; ++i) {
        double d = candidate_[i] - infeasible_(i, k);
        if (wraps_[i] != 0.0) d -= kTwoPi * std::floor(d / kTwoPi + 0.5);  // into [-π, π)
        d *= unit_[i];
        d2 += d * d;
      }
      nearest = std::min(nearest, d2);
    }
    if (nearest > farthest) {
      farthest = nearest;
      q = candidate_;
    }
  }
}

void uniform_start(const Robot& robot, Eigen::VectorXd& q, std::mt19937_64& rng) {
  for (int i = 0; i < robot.dof(); ++i) {
    const auto [lo, hi] = robot.sample_interval(i);
    const double u = uniform01(rng), range = hi - lo;
    // lo + (hi - lo) u, unless hi - lo overflows (limits beyond +-9e307): then the same point as
    // a convex combination, which cannot overflow.
    q[i] = std::isfinite(range) ? lo + range * u : std::min(hi, (1.0 - u) * lo + u * hi);
  }
}

void StartStrategy::anneal(const Robot& robot, const SearchWorkspace& ws, int restart, double error,
                           Eigen::VectorXd& q, std::mt19937_64& rng) {
  // Simulated annealing over the starts' end points (the source's chapter 4; as basin hopping):
  // the end point just reached replaces the current one if lower, or if worse with probability
  // exp(-(E - E_current) / temperature); the temperature starts at the first end point's error
  // and cools geometrically; the next start is the current point moved by a random step whose
  // size shrinks with the temperature.
  if (restart == 1 || error < current_error_ ||
      uniform01(rng) < std::exp(-(error - current_error_) / std::max(temperature_, 1e-300))) {
    current_q_ = q;
    current_error_ = error;
  }
  if (restart == 1) temperature_ = temperature0_ = std::max(error, 1e-300);
  const double size = step_ * std::max(0.1, std::sqrt(temperature_ / temperature0_));
  temperature_ *= cooling_;
  for (int i = 0; i < robot.dof(); ++i) {
    const auto [lo, hi] = robot.sample_interval(i);
    const double u = uniform01(rng), range = hi - lo;
    // (0.5 hi - 0.5 lo) (4u - 2) where hi - lo overflows (limits beyond +-9e307).
    const double move = std::isfinite(range) ? range * (2.0 * u - 1.0) : (0.5 * hi - 0.5 * lo) * (4.0 * u - 2.0);
    q[i] = trial_coordinate(robot, ws, i, current_q_[i] + size * move);
  }
}

}  // namespace directik::detail
