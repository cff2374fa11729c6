#pragma once
/// @file search/value_goals.hpp
/// Internal: the goals the search knows only by their values at q (docs/search.md, "Goals known
/// by their values"): the collision clearance (Robot::distance against SolverOptions::scene and,
/// with self_collision, among the robot's own links) and the user's constraints g(q) >= 0. They
/// act on configurations that already meet the task (the pose part has closed forms; these have
/// none): a feasible one ends the start; an infeasible one is replaced by a feasible exact branch
/// image (constraints only) or ends the start as an impasse, so that the next start runs. Not part
/// of the API.

#include <Eigen/Core>
#include <memory>
#include <random>

#include "search/branch_flips.hpp"
#include "search/search_run.hpp"
#include "directik/collision.hpp"
#include "directik/robot.hpp"
#include "directik/solver_options.hpp"

namespace directik::detail {

/// The value-only goals of one Solver: evaluates them at q and says how far q is from feasible.
class ValueGoals {
 public:
  /// Allocates the collision workspace when collisions are checked (scene or self_collision).
  ValueGoals(const Robot& robot, const SolverOptions& options);
  ValueGoals(const ValueGoals& other);
  ValueGoals& operator=(const ValueGoals&) = delete;
  ~ValueGoals();

  /// True when any goal is set (collisions or constraints): otherwise nothing here runs.
  bool active() const { return collisions_ || has_constraints_; }
  bool collisions() const { return collisions_; }
  bool has_constraints() const { return has_constraints_; }

  /// How violation() measures the distance.
  enum class Distance {
    Capped,  ///< exact only below the clearance (Robot::distance's cap): a clear configuration
             ///< costs the bounding-sphere tests of the pairs
    Full,    ///< exact everywhere and kept for clearance_at(q): for a start's end point, which is
             ///< usually the result (one query there instead of a capped and a full one: 358
             ///< instructions fewer a solve with a far scene, 623 with an active one; Panda,
             ///< benchmarks/far_scene_counts.py far|scene)
  };
  /// The violation at q: max(0, clearance - distance(q)) + sum_k max(0, -g_k(q)), in the goals'
  /// own units (m for the clearance); 0 exactly when q is feasible. Records which kind was
  /// violated (infeasible_status).
  double violation(const Eigen::Ref<const Eigen::VectorXd>& q, Distance distance = Distance::Capped);
  /// InCollision when the last violation() found the clearance violated, else ConstraintViolated.
  Status infeasible_status() const { return last_collides_ ? Status::InCollision : Status::ConstraintViolated; }

  /// Robot::distance(q) in full (no cap); +inf when collisions are not checked. At the q of the
  /// last query (the search's last check, usually the result) nothing is recomputed after a
  /// Distance::Full query, and only the distance phase runs again after a capped one: no checks,
  /// no forward kinematics.
  double clearance_at(const Eigen::Ref<const Eigen::VectorXd>& q);
  /// The flange pose at q (the robot's fk(q), tool included) from the frames of the last
  /// distance query, when that query ran at q: after clearance_at(q) it always did. False (pose
  /// unchanged) otherwise, and always without collisions.
  bool placed_pose(const Eigen::Ref<const Eigen::VectorXd>& q, Transform& pose) const;
  /// The smallest g_k(q); +inf without constraints.
  double constraint_at(const Eigen::Ref<const Eigen::VectorXd>& q) const;

  /// With constraints: replaces the task-satisfying, infeasible run.q (and run.e) by its first
  /// image under the robot's exact branch flips (BranchFlips) that is within the limits, meets the
  /// task (checked by FK) and is feasible; false when none is (run.q unchanged), and at once
  /// without constraints (the images keep the outer links where they are). No search: one forward pass and
  /// one evaluation of the goals per image, at most 2^flips - 1 images (7 on a 7-joint arm with a
  /// spherical shoulder, elbow and wrist).
  bool feasible_image(SearchRun& run);
  /// The robot's exact branch flips, found once when constraints or a user objective are set
  /// (none otherwise); the objective's screen images its solutions with them too.
  const BranchFlips& flips() const { return flips_; }

 private:
  /// Robot::distance(q) with `cap`, recorded as the placed query (its frames stay in collision_ws_).
  double placed_query(const Eigen::Ref<const Eigen::VectorXd>& q, double cap);

  const Robot& robot_;
  std::shared_ptr<const Scene> scene_;
  bool self_collision_ = false, collisions_ = false, has_constraints_ = false;
  double clearance_ = 0.0;
  std::vector<ValueFunction> constraints_;  ///< a copy of the options' (a Solver may move)
  std::unique_ptr<CollisionWorkspace> collision_ws_;
  bool last_collides_ = false;
  /// The configuration of the last distance query (its frames are still in collision_ws_), and
  /// whether there was one: clearance_at() there reuses them.
  Eigen::VectorXd placed_q_;
  bool placed_ = false;
  bool placed_full_ = false;  ///< the last query was Distance::Full: placed_distance_ is exact
  double placed_distance_ = 0.0;
  BranchFlips flips_;      ///< the exact branch flips (flips())
  Eigen::VectorXd image_;  ///< feasible_image(): the image being tried
};

}  // namespace directik::detail
