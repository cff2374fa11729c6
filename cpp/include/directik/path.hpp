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
  std::vector<unsigned char> jump; ///< (N) 1 = max_i |q_k,i - q_{k-1},i| > max_joint_step (k = 0: vs the seed)
  Eigen::VectorXd joint_step;      ///< (N) max_i |q_k,i - q_{k-1},i| (continuous joints: wrapped difference)
  double total_time = 0.0;         ///< s, whole path
};

/// Solves targets in order from seed; point k starts from the solution of the last point that
/// converged (or from seed). max_joint_step (rad / m) > 0.
/// @throws InvalidArgument on invalid options, seed or max_joint_step.
PathResult solve_path(const std::shared_ptr<const Model>& model, const SolverOptions& options,
                      const std::vector<Transform>& targets, const Eigen::Ref<const Eigen::VectorXd>& seed,
                      double max_joint_step);

}  // namespace directik
