#pragma once
/// @file search/objective_refinement.hpp
/// Internal: the objective refinement (Objective other than First): from a configuration that
/// meets the task, coordinate moves on the task-satisfying set, each projected back onto the task
/// by a short local search, kept when the objective improves. Not part of the API.

#include <Eigen/Core>
#include <random>

#include "search/search_run.hpp"
#include "directik/robot.hpp"
#include "directik/solver_options.hpp"

namespace directik::detail {

class ObjectiveRefinement {
 public:
  /// Buffers for robot, allocated here (options.objective_weights already checked).
  ObjectiveRefinement(const Robot& robot, const SolverOptions& options);

  /// The cost minimised at q (lower is better): Distance the weighted squared distance to seed,
  /// Manipulability -sqrt(det(J J^T)) (J^T J below 6 joints), JointCentering the mean squared
  /// normalised offset from the mid-limits; 0 for First.
  double cost(const Robot& robot, const Eigen::VectorXd& q, const Eigen::Ref<const Eigen::VectorXd>& seed);
  /// The objective reported for a cost (SolveResult::objective_value): the distance, the
  /// manipulability or the centering measure.
  double value(double cost) const;

  /// Moves best_q (meeting the task) to a task-satisfying configuration of lower cost, until the
  /// move length falls below 1e-3 or the budget is spent.
  void refine(SearchRun& run, const Eigen::Ref<const Eigen::VectorXd>& seed, Eigen::VectorXd& best_q,
              std::mt19937_64& rng);

 private:
  /// Trial t of a round with move length h into run.q (see refine in the .cpp).
  void trial_point(SearchRun& run, int t, double h, const Eigen::Ref<const Eigen::VectorXd>& seed,
                   const Eigen::VectorXd& best_q, std::mt19937_64& rng) const;

  Objective objective_;
  Eigen::VectorXd weights_;
  Matrix6Xd jacobian_;  ///< Manipulability scoring only
};

}  // namespace directik::detail
