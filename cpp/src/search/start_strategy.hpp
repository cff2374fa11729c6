#pragma once
/// @file search/start_strategy.hpp
/// Internal: the start strategy of the solver (Strategy::Restarts, Strategy::Annealing): runs a
/// local search from the seed and, while starts end at a local minimum or stall, from new
/// start points, keeping the best end point. Not part of the API.

#include <Eigen/Core>
#include <random>

#include "search/search_run.hpp"
#include "directik/robot.hpp"
#include "directik/solver_options.hpp"

namespace directik::detail {

/// What the starts of one solve found.
struct StartsOutcome {
  PointError best;                       ///< error at the best end point
  Status best_status = Status::LocalMinimum;  ///< how the start that found it ended
  double best_violation = 0.0;           ///< its value-only violation (ValueGoals; 0: feasible)
  Status status = Status::LocalMinimum;  ///< the solve's outcome (combined_status of the two)
  int restarts = 0;                      ///< new starts after the first
};

/// The status a solve reports: the best start's if it met the task (Converged, or InCollision /
/// ConstraintViolated when it met it only violating the value-only goals); otherwise the last
/// start's (a spent budget), unless both ended at an impasse or a stall, then the best start's.
Status combined_status(Status best_status, Status last_status);
/// InCollision or ConstraintViolated: the task was met, the value-only goals were not.
bool reached_infeasible(Status s);

class ValueGoals;

/// A point drawn uniformly within the sampling intervals (Robot::sample_interval) into q.
void uniform_start(const Robot& robot, Eigen::VectorXd& q, std::mt19937_64& rng);

class StartStrategy {
 public:
  /// Buffers for `robot`'s joints, allocated here, and the per-joint units of diverse_start.
  StartStrategy(const SolverOptions& options, const Robot& robot);

  /// Local searches from run.q, then from new starts while a start ends at a local minimum or
  /// stalls (or meets the task only violating the value-only goals, when goals.active()), the
  /// budget lasts and max_restarts allows. The best end point goes to best_q (and its last pattern
  /// step to best_step).
  StartsOutcome run(SearchRun& run, ValueGoals& goals, std::mt19937_64& rng, Eigen::VectorXd& best_q,
                    Eigen::VectorXd& best_step);
  /// For a start that met the task at run.q: Converged when it also meets the goals, after
  /// ValueGoals::feasible_image if it did not at first; else the kind of violation. `violation` receives
  /// what is left (0 when feasible).
  static Status feasible_end(SearchRun& run, ValueGoals& goals, double& violation);

  /// The next start into q, from the end point q (error `error`) the `restart`-th start (1 for the
  /// first new start) ended at: uniform within the limits (Restarts), or simulated annealing over
  /// the end points (Annealing).
  void next_start(const Robot& robot, const SearchWorkspace& ws, int restart, double error, Eigen::VectorXd& q,
                  std::mt19937_64& rng);
  /// The start that just ended at q met the task only infeasibly, on a task whose solutions are
  /// isolated: q is remembered (the last kRemembered of the solve), and the next Restarts start
  /// is drawn away from the remembered points (diverse_start). run() calls it.
  void after_infeasible(const Eigen::VectorXd& q);

  static constexpr int kCandidates = 16;
  static constexpr int kRemembered = 8;

 private:
  void anneal(const Robot& robot, const SearchWorkspace& ws, int restart, double error, Eigen::VectorXd& q,
              std::mt19937_64& rng);
  /// After a start that met the task only infeasibly, on a task whose solutions are isolated
  /// (no more joints than constrained task components): of kCandidates uniform points, the one
  /// farthest (joint space, each joint in units of its sampling interval or of one turn, revolute
  /// joints wrapped) from the infeasible end points of this solve, so that the next start tends
  /// to lie in another branch's basin. On a redundant task the feasible solutions lie on the same
  /// self-motion as the infeasible one, often near it, and the next start stays uniform.
  void diverse_start(const Robot& robot, Eigen::VectorXd& q, std::mt19937_64& rng);

  Strategy strategy_;
  double step_, cooling_;
  // Annealing: the current end point, its error, and the temperature.
  Eigen::VectorXd current_q_;
  double current_error_ = 0.0, temperature_ = 0.0, temperature0_ = 1.0;
  // Restarts after infeasible end points: those end points (the last kRemembered), a candidate.
  Eigen::MatrixXd infeasible_;
  int infeasible_count_ = 0;
  bool isolated_ = false, after_infeasible_ = false;
  Eigen::VectorXd candidate_;
  Eigen::VectorXd unit_;   ///< diverse_start: 1 / (the joint's sampling interval, at most one turn); 0: ignored
  Eigen::VectorXd wraps_;  ///< diverse_start: 1 for a revolute coordinate (its differences wrap)
};

}  // namespace directik::detail
