// The goals known only by their values: collision clearance and user constraints (value_goals.hpp).
#include "search/value_goals.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "search/exploration.hpp"
#include "search/local_search.hpp"
#include "robot/collision_access.hpp"

namespace directik::detail {

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();
/// restore(): the move length at which it gives up (rad or m), and the projections it may spend
/// per joint. Feasibility needs no precision, and a restart costs about as much as a few
/// projections: on the scene protocol (benchmarks/collision_protocol.py, 150 targets on the iiwa
/// and the Panda) 12 per joint gave 3.5x the free solve's median, 2 per joint 1.9-2.0x, 1 per joint
/// 1.8x (all 100% solved), none at all 1.4-1.9x with 98.3% solved on the Panda.
constexpr double kSmallestMove = 1e-2;
constexpr int kProjectionsPerJoint = 1;
}  // namespace


int task_dimension(const Task& task) {
  switch (task.kind()) {
    case Task::Kind::Position:
      return 3;
    case Task::Kind::Pointing:
      return 5;
    case Task::Kind::Pose:
      break;
  }
  int constrained = 0;
  for (int k = 0; k < 6; ++k) constrained += task.bounds()[k] == 0.0 ? 1 : 0;
  return constrained;
}

ValueGoals::ValueGoals(const Robot& robot, const SolverOptions& options)
    : robot_(robot),
      scene_(options.scene),
      self_collision_(options.self_collision),
      collisions_(options.self_collision || (options.scene && !options.scene->empty())),
      has_constraints_(!options.constraints.empty()),
      clearance_(options.clearance),
      constraints_(options.constraints),
      best_q_(robot.dof()),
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
      best_q_(other.best_q_.size()),
      placed_q_(other.placed_q_.size()),  // placed_ false: the new workspace holds no frames
      flips_(other.flips_),
      image_(other.image_.size()) {
  if (collisions_) collision_ws_ = std::make_unique<CollisionWorkspace>(robot_);
}

ValueGoals::~ValueGoals() = default;

double ValueGoals::clearance_at(const Eigen::Ref<const Eigen::VectorXd>& q) {
  if (!collisions_) return kInf;
  if (placed_ && q == placed_q_) return CollisionAccess::placed_distance(robot_, scene_.get(), self_collision_, *collision_ws_);
  placed_ = false;
  const double d = robot_.distance(q, scene_.get(), self_collision_, *collision_ws_);
  placed_ = true;
  placed_q_ = q;
  return d;
}

double ValueGoals::constraint_at(const Eigen::Ref<const Eigen::VectorXd>& q) const {
  double smallest = kInf;
  for (const ValueFunction& g : constraints_) smallest = std::min(smallest, g(q));
  return smallest;
}

double ValueGoals::violation(const Eigen::Ref<const Eigen::VectorXd>& q) {
  double v = 0.0;
  last_collides_ = false;
  if (collisions_) {
    // Exact below the clearance only: above it the value is not needed, and the pairs whose
    // bounding spheres are farther apart than the clearance are never measured.
    placed_ = false;  // set again once the query returns (it may throw)
    const double d = robot_.distance(q, scene_.get(), self_collision_, *collision_ws_, clearance_);
    placed_ = true;
    placed_q_ = q;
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

double ValueGoals::restore(SearchRun& run, double violation) {
  const int n = run.robot.dof();
  if (n <= task_dimension(run.task)) return violation;  // isolated solutions: nothing to move along
  best_q_ = run.q;
  double best = violation;
  int projections = 0;
  for (double h = 0.25; h >= kSmallestMove && best > 0.0 && projections < kProjectionsPerJoint * n;) {
    bool improved = false;
    for (int t = 0; t < 2 * n && !improved; ++t, ++projections) {
      run.begin_start();  // uncapped while the budget is checked
      if (run.budget_spent()) {
        run.q = best_q_;
        return best;
      }
      run.q = best_q_;
      const int i = t / 2;
      run.q[i] = trial_coordinate(run.robot, run.ws, i, best_q_[i] + (t % 2 == 0 ? h : -h));
      run.e = evaluate(run.robot, run.error_target, run.q, run.ws);
      run.begin_start(20);  // a short projection back onto the task
      if (local_search(run) != Status::Converged) continue;
      const double v = this->violation(run.q);
      if (v < best) {
        best = v;
        best_q_ = run.q;
        improved = true;  // the same joint and sign are tried again first (t restarts at 0)
      }
    }
    h = improved ? std::min(2.0 * h, 0.5) : 0.5 * h;
  }
  run.q = best_q_;
  run.e = evaluate(run.robot, run.error_target, run.q, run.ws);
  if (best > 0.0) this->violation(run.q);  // infeasible_status() of the configuration kept
  return best;
}

}  // namespace directik::detail
