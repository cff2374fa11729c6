#pragma once
/// @file search/exploration.hpp
/// Internal: the explorations of the direct search (the patterns of patterns.hpp, the exact
/// joint minimiser, the sweeps) and the chain passes they share. Not part of the API.

#include <Eigen/Core>

#include "search/error_target.hpp"
#include "search/search_workspace.hpp"
#include "directik/patterns.hpp"
#include "directik/robot.hpp"

namespace directik {
namespace detail {

/// How an exploration decides among its trials.
enum class ExplorationMode {
  Best,              ///< evaluate every trial, keep the lowest (steepest descent)
  FirstImprovement,  ///< stop at the first trial below the base error (opportunistic)
  Sequential,        ///< Hooke-Jeeves exploratory move: joint by joint, keep each improvement
};

/// Outcome of one exploration.
struct Exploration {
  bool improved = false;
  PointError best;  ///< error at the returned point (the base's when not improved)
  long trials = 0;  ///< trial points evaluated
};

/// A trial coordinate: clamped to the limits, or wrapped for a continuous joint.
inline double trial_coordinate(const Robot& robot, const SearchWorkspace& ws, int i, double value) {
  if (ws.continuous[static_cast<std::size_t>(i)]) return wrap_angle(value);
  const double lo = robot.lower()[i], hi = robot.upper()[i];
  return value < lo ? lo : (value > hi ? hi : value);
}

/// Error at q by a full forward pass (n + 1 link products); optionally returns the pose.
PointError evaluate(const Robot& robot, const ErrorTarget& error_target, const Eigen::VectorXd& q, SearchWorkspace& ws,
                    Transform* pose = nullptr);

/// Error value of a pose.
PointError point_error(const ErrorTarget& error_target, const Transform& T);

/// Fills ws.after[i] for every joint at q (one backward pass).
void suffix_pass(const Robot& robot, const Eigen::VectorXd& q, SearchWorkspace& ws);
/// Fills ws.before[i] for every joint at q (one forward pass).
void prefix_pass(const Robot& robot, const Eigen::VectorXd& q, SearchWorkspace& ws);

/// One exploration of `pattern` (Simple, Factorial or Exhaustive) about base (error base_error)
/// with per-joint steps `step`. On improvement `out` holds the chosen point, else base.
Exploration explore(Pattern pattern, ExplorationMode mode, const Robot& robot, const ErrorTarget& error_target,
                    const Eigen::VectorXd& base, const PointError& base_error, const Eigen::VectorXd& step,
                    Eigen::VectorXd& out, SearchWorkspace& ws);

/// Exact-coordinate half sweep from the base towards the flange: joint 0, 1, ..., n-1 each moved
/// to its exact best value given the others (Gauss-Seidel). Needs ws.after valid at q; leaves
/// ws.before valid at the new q. Returns the error at the new q (squared error only).
PointError sweep_forward(const Robot& robot, const ErrorTarget& error_target, Eigen::VectorXd& q, SearchWorkspace& ws);
/// The same from the flange back to the base; needs ws.before valid, leaves ws.after valid.
PointError sweep_backward(const Robot& robot, const ErrorTarget& error_target, Eigen::VectorXd& q, SearchWorkspace& ws);
/// Exact-coordinate steepest descent (Gauss-Southwell): moves only the joint whose exact
/// best value lowers the error most. Returns the new error; improved = false at a fixed point.
Exploration exact_best_joint(const Robot& robot, const ErrorTarget& error_target, Eigen::VectorXd& q,
                             const PointError& base_error, SearchWorkspace& ws);

}  // namespace detail
}  // namespace directik
