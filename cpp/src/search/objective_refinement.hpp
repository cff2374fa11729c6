#pragma once
/// @file search/objective_refinement.hpp
/// Internal: the objective refinement (Objective other than First): from a configuration that
/// meets the task, coordinate moves on the task-satisfying set, each projected back onto the task
/// by a short local search, kept when the objective improves. Not part of the API.

#include <Eigen/Core>
#include <random>

#include "search/search_run.hpp"
#include "search/value_goals.hpp"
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

  /// Moves best_q (meeting the task, and the value-only goals when goals.active()) to a
  /// task-satisfying, feasible configuration of lower cost, until the move length falls below 1e-3
  /// or the budget is spent; for Function, then from objective_starts further starts as well.
  /// Returns the cost at best_q.
  double refine(SearchRun& run, ValueGoals& goals, const Eigen::Ref<const Eigen::VectorXd>& seed,
                Eigen::VectorXd& best_q, std::mt19937_64& rng);
  /// Further starts run by the last refine() calls (Function's objective_starts), summed.
  int extra_starts_run() const { return extra_starts_run_; }
  void reset() { extra_starts_run_ = 0; }

 private:
  /// The coordinate moves from one configuration (see refine in the .cpp); returns the cost.
  double refine_one(SearchRun& run, ValueGoals& goals, const Eigen::Ref<const Eigen::VectorXd>& seed,
                    Eigen::VectorXd& best_q, std::mt19937_64& rng);
  /// Trial t of a round with move length h into run.q (see refine in the .cpp).
  void trial_point(SearchRun& run, int t, double h, const Eigen::Ref<const Eigen::VectorXd>& seed,
                   const Eigen::VectorXd& best_q, std::mt19937_64& rng) const;

  Objective objective_;
  Eigen::VectorXd weights_;
  ValueFunction function_;  ///< Function: a copy of the options' objective_function
  int extra_starts_ = 0;           ///< Function: objective_starts
  int extra_starts_run_ = 0;
  Matrix6Xd jacobian_;  ///< Manipulability scoring only
  Eigen::VectorXd start_q_;  ///< a further start's configuration
};

}  // namespace directik::detail
