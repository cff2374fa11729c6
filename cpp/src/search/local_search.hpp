#pragma once
/// @file search/local_search.hpp
/// Internal: the local searches one start runs (Not part of the API).
/// - exact_coordinate_search (Pattern::ExactCoordinate, exact_search.cpp): symmetric sweeps of
///   exact one-joint minimisers, the PARTAN line search, the SEARCH step (search_step.hpp) and
///   the progress test that ends a stalled start.
/// - pattern_search (the source's tree patterns Simple, Factorial, Exhaustive with their
///   decisions, pattern_search.cpp): explorations at step h, Hooke & Jeeves pattern moves, step
///   contraction and expansion, and scale-factor adaptation at an impasse.

#include <Eigen/Core>

#include "search/error_target.hpp"
#include "search/search_run.hpp"
#include "search/search_workspace.hpp"
#include "directik/robot.hpp"
#include "directik/solver_options.hpp"

namespace directik::detail {

/// The exact-coordinate search from run.q (error run.e) until the task is met (Converged), an
/// impasse (LocalMinimum), too little progress (Stalled) or a spent budget (its status).
Status exact_coordinate_search(SearchRun& run);

/// The tree-pattern search (run.options.pattern Simple, Factorial or Exhaustive) from run.q;
/// leaves the last exploration's per-joint step in run.ws.step.
Status pattern_search(SearchRun& run);

/// The local search of run.options.pattern.
inline Status local_search(SearchRun& run) {
  return run.options.pattern == Pattern::ExactCoordinate ? exact_coordinate_search(run) : pattern_search(run);
}

/// PARTAN line search (parallel tangents, Shah et al. 1964) along d = q - ws.base, from the
/// anchor ws.base (error anchor) through q (error e): the parabola through the errors at -1, 0
/// and +1 gives the step. Moves q and e to a lower point when one is found (returns true), else
/// leaves them. Uses ws.direction, ws.line and ws.best.
bool partan_move(const Robot& robot, const ErrorTarget& error_target, const PointError& anchor, Eigen::VectorXd& q,
                 PointError& e, SearchWorkspace& ws);

/// Per-joint scale factors of the tree patterns' step into ws.scale: all 1 (Uniform), or
/// (LeverArm) revolute 1 / lever arm relative to the mean lever, within [., 10], prismatic the
/// mean lever (m per rad); `length` stands in for the mean when no joint has a lever.
void joint_scale(const Robot& robot, const Eigen::VectorXd& q, JointScaling scaling, double length,
                 SearchWorkspace& ws);

}  // namespace directik::detail
