// The goals known only by their values: collision clearance and user constraints (value_goals.hpp).
#include "search/value_goals.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "search/exploration.hpp"
#include "robot/collision_access.hpp"

namespace directik::detail {

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();
}  // namespace

ValueGoals::ValueGoals(const Robot& robot, const SolverOptions& options)
    : robot_(robot),
      scene_(options.scene),
      self_collision_(options.self_collision),
      collisions_(options.self_collision || (options.scene && !options.scene->empty())),
      has_constraints_(!options.constraints.empty()),
      clearance_(options.clearance),
      constraints_(options.constraints),
      placed_q_(robot.dof()),
      flips_(robot, has_constraints_ || options.objective == Objective::Function),
      image_(robot.dof()) {
  if (collisions_) collision_ws_ = std::make_unique<CollisionWorkspace>(robot);
}

ValueGoals::ValueGoals(const ValueGoals& other)
    : robot_(other.robot_),
      scene_(other.scene_),
      self_collision_(other.self_collision_),
      collisions_(other.collisions_),
      has_constraints_(other.has_constraints_),
      clearance_(other.clearance_),
      constraints_(other.constraints_),
      placed_q_(other.placed_q_.size()),  // placed_ false: the new workspace holds no frames
      flips_(other.flips_),
      image_(other.image_.size()) {
  if (collisions_) collision_ws_ = std::make_unique<CollisionWorkspace>(robot_);
}

ValueGoals::~ValueGoals() = default;

double ValueGoals::clearance_at(const Eigen::Ref<const Eigen::VectorXd>& q) {
  if (!collisions_) return kInf;
  if (placed_ && q == placed_q_) {
    return placed_full_ ? placed_distance_
                        : CollisionAccess::placed_distance(robot_, scene_.get(), self_collision_, *collision_ws_);
  }
  return placed_query(q, kInf);
}

double ValueGoals::placed_query(const Eigen::Ref<const Eigen::VectorXd>& q, double cap) {
  placed_ = false;  // set again once the query returns (it may throw)
  const double d = robot_.distance(q, scene_.get(), self_collision_, *collision_ws_, cap);
  placed_ = true;
  placed_full_ = cap == kInf;
  placed_distance_ = d;
  placed_q_ = q;
  return d;
}

bool ValueGoals::placed_pose(const Eigen::Ref<const Eigen::VectorXd>& q, Transform& pose) const {
  if (!collisions_ || !placed_ || q != placed_q_) return false;
  pose = collision_ws_->frames.back();  // link_frames: the last entry is the flange with the tool
  return true;
}

double ValueGoals::constraint_at(const Eigen::Ref<const Eigen::VectorXd>& q) const {
  double smallest = kInf;
  for (const ValueFunction& g : constraints_) smallest = std::min(smallest, g(q));
  return smallest;
}

double ValueGoals::violation(const Eigen::Ref<const Eigen::VectorXd>& q, Distance distance) {
  double v = 0.0;
  last_collides_ = false;
  if (collisions_) {
    // Capped: exact below the clearance only, where the value is needed; the pairs whose bounding
    // spheres are farther apart than the clearance are never measured.
    const double d = placed_query(q, distance == Distance::Full ? kInf : clearance_);
    if (d < clearance_) {
      v += clearance_ - d;
      last_collides_ = true;
    }
  }
  if (has_constraints_) {
    for (const ValueFunction& g : constraints_) {
      const double value = g(q);
      // NaN counts as violated (a constraint that cannot say yes is not met).
      if (!(value >= 0.0)) v += std::isnan(value) ? kInf : -value;
    }
  }
  return v;
}

bool ValueGoals::feasible_image(SearchRun& run) {
  // Constraints only: an exact flip keeps every link frame beyond the spherical joint it turns
  // (frames j + 2 on), and a link's shapes about its own axis, so on such arms a collision is
  // mostly the same at every image (measured: the collision protocol's iiwa, 3.8x -> 4.1x the free
  // solve with the images tried for collisions too).
  if (!has_constraints_) return false;
  const bool collides = last_collides_;
  for (unsigned mask = 1; mask < flips_.images(); ++mask) {
    if (!flips_.image(run.robot, run.ws.continuous, run.q, mask, image_)) continue;
    const PointError e = evaluate(run.robot, run.error_target, image_, run.ws);  // exact to round-off: checked
    if (!run.converged(e, image_) || violation(image_) > 0.0) continue;
    run.q = image_;
    run.e = e;
    return true;
  }
  last_collides_ = collides;  // what the start's own end point violated
  return false;
}

}  // namespace directik::detail
