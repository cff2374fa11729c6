#pragma once
/// @file search/objective_refinement.hpp
/// Internal: the objective refinement (Objective other than First): from a configuration that
/// meets the task, coordinate moves on the task-satisfying set, each projected back onto the task
/// by a short local search, kept when the objective improves. Not part of the API.

#include <Eigen/Core>
#include <Eigen/QR>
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
  /// (1e-4 for Function, 1e-2 for Distance) or the budget is spent; from the lowest of the screened
  /// further solutions (SolverOptions::objective_starts, by default 16 for Distance and
  /// Manipulability, 0 otherwise).
  /// Returns the cost at best_q.
  double refine(SearchRun& run, ValueGoals& goals, const Eigen::Ref<const Eigen::VectorXd>& seed,
                Eigen::VectorXd& best_q, std::mt19937_64& rng);
  /// Further starts run by the last refine() calls (the screen), summed.
  int extra_starts_run() const { return extra_starts_run_; }
  void reset() { extra_starts_run_ = 0; }

 private:
  /// The coordinate moves from one configuration (see refine in the .cpp); returns the cost.
  double refine_one(SearchRun& run, ValueGoals& goals, const Eigen::Ref<const Eigen::VectorXd>& seed,
                    Eigen::VectorXd& best_q, std::mt19937_64& rng);
  /// One round of trials with move length h (see the .cpp): 1 when one improved best (best_q and
  /// best updated), 0 when none did, -1 when the budget is spent.
  int refine_round(SearchRun& run, ValueGoals& goals, const Eigen::Ref<const Eigen::VectorXd>& seed,
                   Eigen::VectorXd& best_q, std::mt19937_64& rng, double h, double gain, double& best);
  /// Trial t of a round of refine_one, tangent moves first (see the .cpp).
  void tangent_trial(SearchRun& run, int t, double h, const Eigen::Ref<const Eigen::VectorXd>& seed,
                     const Eigen::VectorXd& best_q, std::mt19937_64& rng) const;
  /// Screen start k (screen_start) solved to the task and made feasible into run.q; false when it
  /// is not (or the budget is spent).
  bool screened_solution(SearchRun& run, ValueGoals& goals, int k, const Eigen::Ref<const Eigen::VectorXd>& seed,
                         std::mt19937_64& rng);
  /// Function: the screen (each solution with its flip images; it stops at half of max_time), then
  /// refine_one from each of the kRefined lowest distinct solutions.
  double refine_several(SearchRun& run, ValueGoals& goals, const Eigen::Ref<const Eigen::VectorXd>& seed,
                        Eigen::VectorXd& best_q, std::mt19937_64& rng);
  /// Keeps q (cost c) among the kRefined lowest distinct screened configurations.
  void keep_screened(const Eigen::VectorXd& q, double c);
  /// Function: keeps run.q and its images under the exact branch flips (goals.flips()), each that lies
  /// within the limits, meets the task and (with value-only goals) is feasible. Leaves run.q as it was.
  void keep_with_images(SearchRun& run, ValueGoals& goals, const Eigen::Ref<const Eigen::VectorXd>& seed);
  /// Start k of the screen into run.q, within the limits (see the .cpp).
  void screen_start(SearchRun& run, int k, const Eigen::Ref<const Eigen::VectorXd>& seed, std::mt19937_64& rng) const;
  /// Trial t of a round with move length h into run.q (see refine in the .cpp).
  void trial_point(SearchRun& run, int t, double h, const Eigen::Ref<const Eigen::VectorXd>& seed,
                   const Eigen::VectorXd& best_q, std::mt19937_64& rng) const;

  Objective objective_;
  Eigen::VectorXd weights_;
  ValueFunction function_;  ///< Function: a copy of the options' objective_function
  int extra_starts_ = 0;           ///< the screen's size (objective_starts, or its default per objective)
  int extra_starts_run_ = 0;
  bool expand_ = false;            ///< Function and Distance: tangent moves, h doubled after a success
  Matrix6Xd jacobian_;  ///< Manipulability scoring; Function: the task rows of the null-space moves
  // Function: directions along the task-satisfying set at the current point, the null space of the
  // task's rows of the pose Jacobian (a pose derivative, as the lever arms are; never of f).
  Eigen::MatrixXd task_rows_t_, null_;  ///< (n x 6) transposed task rows, (n x n) Q of their QR
  Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr_;
  Eigen::VectorXd qr_work_;
  Eigen::VectorXd diff_, step_;  ///< Distance: weighted (seed - q), and its part along the tangent space
  // Function: the kept screened configurations (columns), their costs, the one being refined.
  static constexpr int kRefined = 4;
  Eigen::MatrixXd top_q_;  ///< the kept screened configurations (columns)
  double top_cost_[kRefined] = {};
  int screened_ = 0;
  Eigen::VectorXd start_q_;  ///< the configuration being refined
  Eigen::VectorXd image_, screened_q_;  ///< a flipped image; the screened solution being imaged
  /// Distance: step_ = the projection of W (seed - q) onto the tangent space at q (null_ filled there).
  void projected_seed_step(const SearchRun& run, const Eigen::Ref<const Eigen::VectorXd>& seed, const Eigen::VectorXd& q);
  int null_count_ = 0;  ///< usable columns of null_ (from null_first_)
  int null_first_ = 0;
  /// Fills null_ with a basis of the directions that keep the task to first order at q.
  void null_directions(const SearchRun& run, const Eigen::VectorXd& q);
};

}  // namespace directik::detail
