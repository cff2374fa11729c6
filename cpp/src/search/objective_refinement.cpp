// The objective refinement: what the freedom the task leaves is used for (Objective).
#include "search/objective_refinement.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "search/error_target.hpp"
#include "search/exploration.hpp"
#include "search/local_search.hpp"
#include "search/start_strategy.hpp"
#include "search/value_goals.hpp"

namespace directik::detail {

namespace {

double distance_cost(const Eigen::VectorXd& q, const Eigen::Ref<const Eigen::VectorXd>& seed,
                     const Eigen::VectorXd& weights, const Robot& robot) {
  double cost = 0.0;
  for (int i = 0; i < robot.dof(); ++i) {
    double d = q[i] - seed[i];
    if (robot.is_continuous(i)) d = wrap_angle(d);
    cost += weights[i] * d * d;
  }
  return cost;
}

double centering_cost(const Eigen::VectorXd& q, const Robot& robot) {
  double cost = 0.0;
  int count = 0;
  for (int i = 0; i < robot.dof(); ++i) {
    const double lo = robot.lower()[i], hi = robot.upper()[i];
    if (robot.is_continuous(i) || !std::isfinite(lo) || !std::isfinite(hi)) continue;
    const double half = 0.5 * (hi - lo);
    if (!(half > 0)) continue;
    const double u = (q[i] - 0.5 * (hi + lo)) / half;
    cost += u * u;
    ++count;
  }
  return count > 0 ? cost / count : 0.0;
}

// The screen's size: objective_starts when set (>= 0); by default (-1) 16 for Distance and
// Manipulability, 0 for JointCentering and Function. Measured with
// benchmarks/objective_protocol.py (5 ms): Manipulability on the iiwa met 95% of solve_all's best
// on 40/60 targets with 0, 58/60 with 4, 59/60 with 8 and 16, 60/60 with 32 (median 2.9 ms at 16).
int screened_starts(Objective objective, int objective_starts) {
  if (objective_starts >= 0) return objective_starts;
  return objective == Objective::Distance || objective == Objective::Manipulability ? 16 : 0;
}

}  // namespace

ObjectiveRefinement::ObjectiveRefinement(const Robot& robot, const SolverOptions& options)
    : objective_(options.objective),
      weights_(options.objective_weights.size() == robot.dof() ? options.objective_weights
                                                                : Eigen::VectorXd::Ones(robot.dof())),
      function_(options.objective_function),
      extra_starts_(screened_starts(options.objective, options.objective_starts)),
      expand_(options.objective == Objective::Function || options.objective == Objective::Distance),
      jacobian_(6, robot.dof()),
      task_rows_t_(robot.dof(), 6),
      null_(robot.dof(), robot.dof()),
      qr_(robot.dof(), 6),
      qr_work_(robot.dof()),
      diff_(robot.dof()),
      step_(robot.dof()),
      top_q_(robot.dof(), kRefined),
      start_q_(robot.dof()),
      image_(robot.dof()),
      screened_q_(robot.dof()) {}

void ObjectiveRefinement::keep_with_images(SearchRun& run, ValueGoals& goals,
                                           const Eigen::Ref<const Eigen::VectorXd>& seed) {
  screened_q_ = run.q;
  keep_screened(screened_q_, cost(run.robot, screened_q_, seed));
  const BranchFlips& flips = goals.flips();
  for (unsigned mask = 1; mask < flips.images(); ++mask) {
    if (run.budget_spent()) break;
    if (!flips.image(run.robot, run.ws.continuous, screened_q_, mask, image_)) continue;
    run.e = evaluate(run.robot, run.error_target, image_, run.ws);  // exact to round-off: checked all the same
    if (!run.converged(run.e, image_) || (goals.active() && goals.violation(image_) > 0.0)) continue;
    keep_screened(image_, cost(run.robot, image_, seed));
  }
  run.q = screened_q_;
}

void ObjectiveRefinement::null_directions(const SearchRun& run, const Eigen::VectorXd& q) {
  // The task's rows: all six for a pose, the position rows for a position, and for a pointing goal
  // the angular rows less their component about the direction (rotation about it is free).
  run.robot.jacobian(q, jacobian_);
  const ErrorTarget& et = run.error_target;
  if (et.goal == Goal::Position) jacobian_.bottomRows(3).setZero();
  if (et.goal == Goal::Pointing) {
    const Vector3 d = et.direction;
    for (int j = 0; j < jacobian_.cols(); ++j) {
      const Vector3 w = jacobian_.col(j).tail<3>();
      jacobian_.col(j).tail<3>() = w - d * d.dot(w);
    }
  }
  task_rows_t_ = jacobian_.transpose();
  qr_.compute(task_rows_t_);
  qr_.householderQ().evalTo(null_, qr_work_);
  null_first_ = static_cast<int>(qr_.rank());  // columns beyond the rank: orthogonal to every task row
  null_count_ = static_cast<int>(null_.cols()) - null_first_;
}

void ObjectiveRefinement::projected_seed_step(const SearchRun& run, const Eigen::Ref<const Eigen::VectorXd>& seed,
                                              const Eigen::VectorXd& q) {
  const int n = run.robot.dof();
  for (int i = 0; i < n; ++i) {
    double d = seed[i] - q[i];
    if (run.ws.continuous[static_cast<std::size_t>(i)]) d = wrap_angle(d);
    diff_[i] = weights_[i] * d;
  }
  step_.setZero();
  for (int c = null_first_; c < n; ++c) step_ += null_.col(c).dot(diff_) * null_.col(c);
}

double ObjectiveRefinement::cost(const Robot& robot, const Eigen::VectorXd& q,
                                 const Eigen::Ref<const Eigen::VectorXd>& seed) {
  switch (objective_) {
    case Objective::First:
      return 0.0;
    case Objective::Distance:
      return distance_cost(q, seed, weights_, robot);
    case Objective::Manipulability: {
      robot.jacobian(q, jacobian_);
      if (robot.dof() >= 6) {
        const Eigen::Matrix<double, 6, 6> JJt = jacobian_ * jacobian_.transpose();
        return -std::sqrt(std::max(0.0, JJt.determinant()));
      }
      using Small = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, 6, 6>;  // no heap
      const Small JtJ = jacobian_.transpose() * jacobian_;
      return -std::sqrt(std::max(0.0, JtJ.determinant()));
    }
    case Objective::JointCentering:
      return centering_cost(q, robot);
    case Objective::Function: {
      const double c = function_(q);
      return std::isnan(c) ? std::numeric_limits<double>::infinity() : c;  // NaN is never an improvement
    }
  }
  return 0.0;
}

double ObjectiveRefinement::value(double cost) const {
  switch (objective_) {
    case Objective::Distance:
      return std::sqrt(cost);
    case Objective::Manipulability:
      return -cost;
    default:
      return cost;
  }
}

// Trials of one round, with extra = 4 for Distance (0 otherwise): t < 3 the point a fraction
// 1/2, 1/4, 1/8 of the way from best_q to the seed; t = 3 the seed moved by up to h per joint
// (seeded: another branch of the self-motion); then best_q moved by +h and -h along each joint.
void ObjectiveRefinement::trial_point(SearchRun& run, int t, double h, const Eigen::Ref<const Eigen::VectorXd>& seed,
                                      const Eigen::VectorXd& best_q, std::mt19937_64& rng) const {
  const Robot& robot = run.robot;
  const int n = robot.dof();
  const int extra = objective_ == Objective::Distance ? 4 : 0;
  if (t < 3 && extra > 0) {
    const double f = 0.5 / static_cast<double>(1 << t);
    for (int i = 0; i < n; ++i) {
      double d = seed[i] - best_q[i];
      if (run.ws.continuous[static_cast<std::size_t>(i)]) d = wrap_angle(d);
      run.q[i] = trial_coordinate(robot, run.ws, i, best_q[i] + f * d);
    }
  } else if (t == 3 && extra > 0) {
    for (int i = 0; i < n; ++i) run.q[i] = trial_coordinate(robot, run.ws, i, seed[i] + h * (2.0 * uniform01(rng) - 1.0));
  } else {
    run.q = best_q;
    const int i = (t - extra) / 2;
    run.q[i] = trial_coordinate(robot, run.ws, i, best_q[i] + ((t - extra) % 2 == 0 ? h : -h));
  }
}

// Trial t of a round of refine_one into run.q: t < 0 (Distance, t = -2, -1) best_q plus all, then
// half, of the seed step projected onto the tangent space; t < 2 null_count_ best_q moved by +-h
// along tangent direction t / 2; then the coordinate trials (trial_point).
void ObjectiveRefinement::tangent_trial(SearchRun& run, int t, double h, const Eigen::Ref<const Eigen::VectorXd>& seed,
                                        const Eigen::VectorXd& best_q, std::mt19937_64& rng) const {
  const int n = run.robot.dof();
  if (t < 0) {
    const double f = t == -2 ? 1.0 : 0.5;
    for (int i = 0; i < n; ++i) run.q[i] = trial_coordinate(run.robot, run.ws, i, best_q[i] + f * step_[i]);
  } else if (t < 2 * null_count_) {
    const double sign = t % 2 == 0 ? h : -h;
    for (int i = 0; i < n; ++i) run.q[i] = trial_coordinate(run.robot, run.ws, i, best_q[i] + sign * null_(i, null_first_ + t / 2));
  } else {
    trial_point(run, t - 2 * null_count_, h, seed, best_q, rng);
  }
}

// Start k of the screen into run.q: for Distance, even k near the seed (within 0.3, 0.6, 0.9 rad
// per joint in turn: another branch close to it), odd k uniform within the limits; otherwise uniform.
void ObjectiveRefinement::screen_start(SearchRun& run, int k, const Eigen::Ref<const Eigen::VectorXd>& seed,
                                       std::mt19937_64& rng) const {
  if (objective_ == Objective::Distance && k % 2 == 0) {
    const double r = 0.3 * static_cast<double>(1 + (k / 2) % 3);
    for (int i = 0; i < run.robot.dof(); ++i) run.q[i] = seed[i] + r * (2.0 * uniform01(rng) - 1.0);
  } else {
    uniform_start(run.robot, run.q, rng);
  }
  for (int i = 0; i < run.robot.dof(); ++i) run.q[i] = trial_coordinate(run.robot, run.ws, i, run.q[i]);
}

double ObjectiveRefinement::refine(SearchRun& run, ValueGoals& goals, const Eigen::Ref<const Eigen::VectorXd>& seed,
                                   Eigen::VectorXd& best_q, std::mt19937_64& rng) {
  // First a screen of extra_starts_ further solutions (objective_starts, or its default per
  // objective; each start solved to the task and made feasible, the cost evaluated once), then the
  // refinement from the lowest. Nothing tells the search which branch of the self-motion the cost
  // is lowest on; a screen is cheap (a solve and one evaluation each), a refinement is not.
  // Function refines the kRefined lowest distinct ones instead (refine_several): a user's cost's
  // screened point says little about its branch's minimum.
  if (objective_ == Objective::Function && extra_starts_ > 0) return refine_several(run, goals, seed, best_q, rng);
  double best = cost(run.robot, best_q, seed);
  for (int k = 0; k < extra_starts_; ++k) {
    if (!screened_solution(run, goals, k, seed, rng)) continue;
    const double c = cost(run.robot, run.q, seed);
    if (c < best) {
      best = c;
      best_q = run.q;
    }
  }
  return refine_one(run, goals, seed, best_q, rng);
}

bool ObjectiveRefinement::screened_solution(SearchRun& run, ValueGoals& goals, int k,
                                            const Eigen::Ref<const Eigen::VectorXd>& seed, std::mt19937_64& rng) {
  run.begin_start();
  if (run.budget_spent()) return false;
  ++extra_starts_run_;
  screen_start(run, k, seed, rng);
  run.e = evaluate(run.robot, run.error_target, run.q, run.ws);
  if (local_search(run) != Status::Converged) return false;
  double violation = 0.0;
  return !(goals.active() && StartStrategy::feasible_end(run, goals, violation) != Status::Converged);
}

double ObjectiveRefinement::refine_several(SearchRun& run, ValueGoals& goals,
                                           const Eigen::Ref<const Eigen::VectorXd>& seed, Eigen::VectorXd& best_q,
                                           std::mt19937_64& rng) {
  // Measured on the iiwa (benchmarks/user_objective_protocol.py, 40 targets, 0.5 s): refining the
  // lowest of 200 screened solutions matched solve_all's best on 82.5%, the 4 lowest on 90%. With
  // each screened solution's flip images (keep_with_images), on 100 targets, 100% at 20 ms (75-79%
  // without them and with the joint moves in every round; docs/search.md).
  screened_ = 0;
  run.q = best_q;
  keep_with_images(run, goals, seed);
  // The screen stops at half the time budget: the refinements need the rest (a screen of 200 took
  // the whole 20 ms on the protocol's iiwa targets, leaving 93% no worse than solve_all's best).
  const double screen_time = 0.5 * run.options.max_time;
  for (int k = 0; k < extra_starts_ && run.elapsed() < screen_time; ++k) {
    if (screened_solution(run, goals, k, seed, rng)) keep_with_images(run, goals, seed);
  }
  int order[kRefined];
  for (int k = 0; k < screened_; ++k) order[k] = k;
  for (int i = 1; i < screened_; ++i) {  // lowest first (insertion sort of at most kRefined)
    for (int j = i; j > 0 && top_cost_[order[j]] < top_cost_[order[j - 1]]; --j) std::swap(order[j], order[j - 1]);
  }
  double best = std::numeric_limits<double>::infinity();
  for (int j = 0; j < screened_; ++j) {
    if (j > 0) {
      run.begin_start();
      if (run.budget_spent()) break;
    }
    start_q_ = top_q_.col(order[j]);
    const double c = refine_one(run, goals, seed, start_q_, rng);
    if (c < best) {
      best = c;
      best_q = start_q_;
    }
  }
  return best;
}

void ObjectiveRefinement::keep_screened(const Eigen::VectorXd& q, double c) {
  // A configuration within 0.1 rad (or m) of a kept one on every joint is the same branch: keep the
  // lower of the two. Otherwise it replaces the highest kept one if lower (or fills a free slot).
  int slot = -1;
  for (int k = 0; k < screened_; ++k) {
    if (((top_q_.col(k) - q).array().abs() <= 0.1).all()) {
      if (!(c < top_cost_[k])) return;
      slot = k;
      break;
    }
  }
  if (slot < 0 && screened_ < kRefined) slot = screened_++;
  if (slot < 0) {
    int worst = 0;
    for (int k = 1; k < screened_; ++k) worst = top_cost_[k] > top_cost_[worst] ? k : worst;
    if (!(c < top_cost_[worst])) return;
    slot = worst;
  }
  top_q_.col(slot) = q;
  top_cost_[slot] = c;
}

double ObjectiveRefinement::refine_one(SearchRun& run, ValueGoals& goals, const Eigen::Ref<const Eigen::VectorXd>& seed,
                                       Eigen::VectorXd& best_q, std::mt19937_64& rng) {
  // Coordinate moves of length h on the task-satisfying set: from best_q moved along joint i
  // (or, for Distance, towards the seed), a short solve projects back onto the task; the
  // configuration is kept only if it meets the task, the objective improved and (with value-only
  // goals) it is feasible: infeasible trials are rejected, not weighed (the extreme barrier).
  // Function and Distance: the move doubles after a success (up to 0.5), a pattern search on the
  // set, ending below 1e-4 (Function) or 1e-2 (Distance); Manipulability and JointCentering keep
  // the fixed schedule (0.25 halved down to 1e-3: on the manipulability protocol the doubling
  // bought nothing and took the whole budget).
  // Distance ends at h < 1e-2 and needs a gain above 1e-7 (1 + cost): the projected seed step,
  // tried whatever h is, does the fine work. On benchmarks/objective_protocol.py's targets this
  // ends at median 2.2-3.7 ms instead of the whole 5 ms, the distances within 1e-6 rad (median)
  // of those of a 1e-4 / 1e-12 end.
  const bool distance = objective_ == Objective::Distance;
  const double smallest = distance ? 1e-2 : expand_ ? 1e-4 : 1e-3;
  const double gain = distance ? 1e-7 : 1e-12;
  double best = cost(run.robot, best_q, seed);
  for (double h = 0.25; h >= smallest;) {
    const int improved = refine_round(run, goals, seed, best_q, rng, h, gain, best);
    if (improved < 0) return best;  // the budget is spent
    if (improved == 0) {
      h *= 0.5;
    } else if (expand_) {
      h = std::min(2.0 * h, 0.5);
    }
  }
  return best;
}

int ObjectiveRefinement::refine_round(SearchRun& run, ValueGoals& goals, const Eigen::Ref<const Eigen::VectorXd>& seed,
                                      Eigen::VectorXd& best_q, std::mt19937_64& rng, double h, double gain,
                                      double& best) {
  // Function and Distance: first (Distance) the step towards the seed projected onto the
  // task-satisfying set's tangent space at best_q, all and half of it, then +-h along each
  // tangent direction; then the coordinate moves. The first improving trial ends the round.
  null_count_ = 0;
  if (expand_) null_directions(run, best_q);
  const int proj = (objective_ == Objective::Distance && null_count_ > 0) ? 2 : 0;
  if (proj > 0) projected_seed_step(run, seed, best_q);
  // Function: the coordinate moves only where the tangent basis is empty. Projected back onto the
  // task they move along the same set as the tangent moves, at 2n projections a round instead of
  // 2 (n - rank): on benchmarks/user_objective_protocol.py (iiwa, 100 targets, 100 starts, 20 ms)
  // 98% no worse than solve_all's best at median 12.7 ms, against 93% with them (the whole 20 ms).
  const bool coordinates = objective_ != Objective::Function || null_count_ == 0;
  const int trials = proj + 2 * null_count_ + (coordinates ? 2 * run.robot.dof() : 0) +
                     (objective_ == Objective::Distance ? 4 : 0);
  for (int t = 0; t < trials; ++t) {
    run.begin_start();  // uncapped while the budget is checked
    if (run.budget_spent()) return -1;
    tangent_trial(run, t - proj, h, seed, best_q, rng);
    run.e = evaluate(run.robot, run.error_target, run.q, run.ws);
    run.begin_start(20);  // a short projection back onto the task
    if (local_search(run) != Status::Converged) continue;
    const double c = cost(run.robot, run.q, seed);
    if (c < best - gain * (1.0 + std::abs(best)) && !(goals.active() && goals.violation(run.q) > 0.0)) {
      best = c;
      best_q = run.q;
      return 1;
    }
  }
  return 0;
}

}  // namespace directik::detail
