#pragma once
/// @file path.hpp
/// Following a sequence of poses: each solve is warm-started from the previous solution —
/// the source's base point is the robot's current configuration — and any step between
/// consecutive solutions larger than a bound is flagged.

#include <Eigen/Core>
#include <memory>
#include <vector>

#include "directik/batch.hpp"

namespace directik {

/// Per-point outcomes of solve_path.
struct PathResult {
  BatchResult points;              ///< per-point q, success, status, errors, time, evaluations
  /// (N) 1 = the path breaks at point k: it failed (no solution), or its solution is more than
  /// max_joint_step from the previous solution (the last point that converged, or the seed)
  std::vector<unsigned char> jump;
  /// (N) max_i |q_k,i - q_prev,i| from that previous solution (continuous joints: wrapped
  /// difference); NaN at a failed point
  Eigen::VectorXd joint_step;
  double total_time = 0.0;         ///< s, whole path
};

/// Solves targets in order from seed; point k starts from the solution of the last point that
/// converged (or from seed). max_joint_step (rad / m) > 0. A failed point has success 0, its
/// failure status, jump 1 and joint_step NaN; its q is the best configuration the search found.
/// @throws InvalidArgument on a null robot, invalid options, max_joint_step, or a seed of the
///         wrong size, non-finite or outside the limits (by more than Solver's 1e-12).
/// @throws Interrupted when control (optional; see BatchControl) stopped it before the last point.
PathResult solve_path(const std::shared_ptr<const Robot>& robot, const SolverOptions& options,
                      const std::vector<Transform>& targets, const Eigen::Ref<const Eigen::VectorXd>& seed,
                      double max_joint_step, BatchControl* control = nullptr);
/// The same along any tasks (task.hpp).
PathResult solve_path(const std::shared_ptr<const Robot>& robot, const SolverOptions& options,
                      const std::vector<Task>& tasks, const Eigen::Ref<const Eigen::VectorXd>& seed,
                      double max_joint_step, BatchControl* control = nullptr);

}  // namespace directik
