#include "directik/search.hpp"
#include "directik/detail/exploration.hpp"

#include <chrono>
#include <cmath>
#include <limits>
#include <string>

#include "directik/detail/error_model.hpp"
#include "directik/detail/seed_check.hpp"
#include "directik/error.hpp"
#include "directik/kinematics.hpp"

namespace directik {

namespace {

using Clock = std::chrono::steady_clock;

void require(bool ok, const std::string& message) {
  if (!ok) throw InvalidArgument(message);
}

std::string number(double v) { return detail::format_number(v); }

/// Uniform double in [0, 1) from the top 53 bits: the same on every platform (unlike
/// std::uniform_real_distribution, whose algorithm is implementation-defined).
inline double uniform01(std::mt19937_64& rng) { return static_cast<double>(rng() >> 11) * 0x1.0p-53; }

}  // namespace

/// One solve's state: its budget and task, and the current start (the first, a restart, an annealing
/// move or a refinement trial), which begin_start resets.
struct Solver::Start {
  Clock::time_point began;  ///< when the solve began
  mutable Clock::time_point next_poll;  ///< when budget_status calls the poll hook next
  double max_time = 0;
  detail::ErrorTarget error_target;
  detail::PointError e;  ///< error at q_
  long iterations = 0;   ///< over all starts
  double tolerance = 0;
  double pos_sq_tol = 0, rot_sq_tol = 0;
  double pos_sq_out = 0, rot_sq_out = 0;  ///< at or above these the task is surely not met
  const Task* task = nullptr;
  double goal = 0;        ///< squared error below which the tolerance is surely met
  double damping = 1e-3;  ///< Levenberg-Marquardt parameter of the model step (relative to the curvatures)
  double damping_growth = 2.0;
  bool secant_ready = false;
  bool model_phase = false;  ///< the SEARCH step runs once a sweep no longer cuts the error fast
  long model_steps = 0;
  long start_first_iteration = 0;  ///< iterations when this start began
  long start_evaluations = 0;      ///< ws_.evaluations when this start began
  long start_iteration_cap = std::numeric_limits<long>::max();  ///< iterations per start (objective refinement)

  /// Iterations of the current start (every pattern counts them in iterations).
  long start_iterations() const { return iterations - start_first_iteration; }
  /// Starts a new start (a restart, an annealing move or a refinement trial): its counters and
  /// the SEARCH step's state back to their initial values.
  void begin_start(long evaluations, long cap = std::numeric_limits<long>::max()) {
    start_first_iteration = iterations;
    start_evaluations = evaluations;
    start_iteration_cap = cap;
    secant_ready = false;
    model_phase = false;
    damping = 1e-3;
    damping_growth = 2.0;
  }
};

namespace {
/// The robot, checked before anything dereferences it (the workspace is sized from it).
const Robot& checked_robot(const std::shared_ptr<const Robot>& robot) {
  if (!robot) throw InvalidArgument("Solver: expected a robot, got null");
  return *robot;
}
}  // namespace

Solver::Solver(std::shared_ptr<const Robot> robot, const SolverOptions& options)
    : robot_(std::move(robot)), options_(options), ws_(checked_robot(robot_)) {
  const int n = robot_->dof();
  const SolverOptions& o = options_;
  require(std::isfinite(o.tolerance) && o.tolerance > 0, "tolerance: expected a finite value > 0, got " + number(o.tolerance));
  require(std::isfinite(o.orientation_scale), "orientation_scale: expected a finite value, got " + number(o.orientation_scale));
  require(std::isfinite(o.initial_step) && o.initial_step > 0,
          "initial_step: expected a finite value > 0, got " + number(o.initial_step));
  require(o.contraction > 0 && o.contraction < 1, "contraction: expected a value in (0, 1), got " + number(o.contraction));
  require(std::isfinite(o.expansion) && o.expansion >= 1, "expansion: expected a finite value >= 1, got " + number(o.expansion));
  require(std::isfinite(o.resolution) && o.resolution > 0, "resolution: expected a finite value > 0, got " + number(o.resolution));
  require(o.resolution < o.initial_step, "resolution: expected a value below initial_step, got " + number(o.resolution));
  require(o.max_scale_adaptations >= 0, "max_scale_adaptations: expected >= 0, got " + std::to_string(o.max_scale_adaptations));
  require(o.stall_iterations >= 1, "stall_iterations: expected >= 1, got " + std::to_string(o.stall_iterations));
  require(o.stall_iterations <= max_stall_iterations, "stall_iterations: expected <= " +
                                                          std::to_string(max_stall_iterations) + ", got " +
                                                          std::to_string(o.stall_iterations));
  require(o.stall_factor > 0 && o.stall_factor <= 1, "stall_factor: expected a value in (0, 1], got " + number(o.stall_factor));
  require(o.max_evaluations >= 1, "max_evaluations: expected >= 1, got " + std::to_string(o.max_evaluations));
  require(o.max_iterations >= 1, "max_iterations: expected >= 1, got " + std::to_string(o.max_iterations));
  require(!std::isnan(o.max_time) && o.max_time > 0, "max_time: expected a value > 0 (s), got " + number(o.max_time));
  require(o.search_switch >= 0 && o.search_switch <= 1,
          "search_switch: expected a value in [0, 1], got " + number(o.search_switch));
  if (o.objective_weights.size() != 0) {
    require(o.objective_weights.size() == n, "objective_weights: expected " + std::to_string(n) +
                                                  " values (or none), got " + std::to_string(o.objective_weights.size()));
    require(o.objective_weights.allFinite() && (o.objective_weights.array() >= 0).all(),
            "objective_weights: expected finite values >= 0");
  }
  require(std::isfinite(o.annealing_step) && o.annealing_step > 0 && o.annealing_step <= 1,
          "annealing_step: expected a value in (0, 1], got " + number(o.annealing_step));
  require(o.annealing_cooling > 0 && o.annealing_cooling < 1,
          "annealing_cooling: expected a value in (0, 1), got " + number(o.annealing_cooling));
  require(o.max_restarts >= 0, "max_restarts: expected >= 0, got " + std::to_string(o.max_restarts));
  if (o.pattern == Pattern::Factorial) {
    require(n <= max_factorial_dof, "pattern Factorial: 2^n trials per exploration; expected n <= " +
                                        std::to_string(max_factorial_dof) + ", got n = " + std::to_string(n));
  }
  if (o.pattern == Pattern::Exhaustive) {
    require(n <= max_exhaustive_dof, "pattern Exhaustive: 3^n - 1 trials per exploration; expected n <= " +
                                         std::to_string(max_exhaustive_dof) + ", got n = " + std::to_string(n));
  }
  if (o.pattern == Pattern::ExactCoordinate) {
    require(o.error_function == ErrorFunction::Squared,
            "pattern ExactCoordinate: expected error_function Squared (its closed-form minimiser is that of the squared "
            "error), got a sum form");
  }
  length_ = robot_->tool().p.norm();
  for (const Link& l : robot_->links()) length_ += l.fixed.p.norm();
  if (!(length_ > 1e-6)) length_ = 1.0;
  c_ = o.orientation_scale > 0 ? o.orientation_scale : auto_c_factor * length_;
  q_.resize(n);
  best_q_.resize(n);
  best_step_.resize(n);
  mid_ = robot_->mid_configuration();
  weights_ = o.objective_weights.size() == n ? o.objective_weights : Eigen::VectorXd::Ones(n);
  jacobian_.resize(6, n);
  current_q_.resize(n);
  history_.assign(static_cast<std::size_t>(o.stall_iterations), 0.0);
}

double Solver::error_at(const Transform& target, const Eigen::Ref<const Eigen::VectorXd>& q) const {
  return error_at(Task::pose(target), q);
}

double Solver::error_at(const Task& task, const Eigen::Ref<const Eigen::VectorXd>& q) const {
  robot_->check_configuration(q);
  const detail::ErrorTarget error_target = task.error_target(options_.error_function, c_);
  return detail::point_error(error_target, robot_->fk(q)).error;
}

SolveResult Solver::solve(const Transform& target) { return solve(Task::pose(target), mid_); }
SolveResult Solver::solve(const Task& task) { return solve(task, mid_); }

SolveResult Solver::solve(const Transform& target, const Eigen::Ref<const Eigen::VectorXd>& seed) {
  return solve(Task::pose(target), seed);
}

SolveResult Solver::solve(const Task& task, const Eigen::Ref<const Eigen::VectorXd>& seed) {
  SolveResult result;
  result.q.resize(robot_->dof());
  result.step.resize(robot_->dof());
  solve(task, seed, result);
  return result;
}

void Solver::solve(const Transform& target, const Eigen::Ref<const Eigen::VectorXd>& seed, SolveResult& result) {
  solve(Task::pose(target), seed, result);  // Task::pose checks the target
}

Status Solver::budget_status(const Start& st) const {
  const Clock::time_point now = Clock::now();
  if (poll_ != nullptr && now >= st.next_poll) {
    st.next_poll = now + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(poll_interval_));
    poll_(poll_context_);
  }
  if (stop_ != nullptr && stop_->load(std::memory_order_relaxed)) return Status::Interrupted;
  if (ws_.evaluations >= options_.max_evaluations) return Status::MaxEvaluations;
  if (st.iterations >= options_.max_iterations || st.start_iterations() >= st.start_iteration_cap) return Status::MaxIterations;
  if (std::chrono::duration<double>(now - st.began).count() >= st.max_time) return Status::TimeLimit;
  return Status::Converged;  // "no budget spent"
}

void Solver::compute_scale(const Eigen::VectorXd& q) {
  const int n = robot_->dof();
  if (options_.scaling == JointScaling::Uniform) {
    ws_.scale.setOnes();
    return;
  }
  detail::prefix_pass(*robot_, q, ws_);
  const Transform flange = robot_->fk(q);
  ws_.link_products += n + 2;
  double sum = 0;
  int count = 0;
  for (int i = 0; i < n; ++i) {
    const Transform& A = ws_.before[static_cast<std::size_t>(i)];
    const double lever = A.R.col(2).cross(flange.p - A.p).norm();
    ws_.scale[i] = lever;
    if (robot_->links()[static_cast<std::size_t>(i)].type == JointType::Revolute) {
      sum += lever;
      ++count;
    }
  }
  const double mean = count > 0 && sum > 1e-9 ? sum / count : length_;
  for (int i = 0; i < n; ++i) {
    if (robot_->links()[static_cast<std::size_t>(i)].type == JointType::Prismatic) {
      ws_.scale[i] = mean;
    } else {
      ws_.scale[i] = std::min(10.0, mean / std::max(ws_.scale[i], 0.1 * mean));
    }
  }
}

void Solver::solve(const Task& task, const Eigen::Ref<const Eigen::VectorXd>& seed, SolveResult& result) {
  if (busy_.value.exchange(true, std::memory_order_acquire)) {
    throw InvalidArgument("Solver: expected one thread at a time, got a second concurrent solve; give each thread its own Solver");
  }
  struct Release {
    std::atomic<bool>& flag;
    ~Release() { flag.store(false, std::memory_order_release); }
  } release{busy_.value};
  const Robot& robot = *robot_;
  const int n = robot.dof();
  detail::check_seed(robot, seed, "seed");
  if (options_.error_function == ErrorFunction::SumXYZAngles && task.error_target(options_.error_function, c_).goal != detail::Goal::Pose) {
    throw InvalidArgument("error SumXYZAngles: expected a full-pose task (its XYZ angles need the whole rotation), got a "
                          "position, pointing or free-axis task; use the squared error");
  }
  if (result.q.size() != n || result.step.size() != n) {  // no message built on the allocation-free path
    throw InvalidArgument("result: expected q and step of size " + std::to_string(n) + ", got " +
                          std::to_string(result.q.size()) + " and " + std::to_string(result.step.size()));
  }

  Start st;
  st.began = Clock::now();
  st.next_poll = st.began + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(poll_interval_));
  st.max_time = options_.max_time;
  st.task = &task;
  st.error_target = task.error_target(options_.error_function, c_);
  const double tol = options_.tolerance;
  st.tolerance = tol;
  st.pos_sq_tol = tol * tol;
  const double s = std::sin(0.5 * std::min(tol, M_PI));
  st.rot_sq_tol = 8.0 * s * s;  // |R - R_D|_F^2 = 2 |R a - d|^2 = 8 sin^2(phi / 2)
  // Bounds only add slack: the exclusion test of converged() widens by them.
  const double pos_out = std::sqrt(3.0) * (tol + task.position_slack());
  const double rot_out = std::min(M_PI, std::sqrt(3.0) * (tol + task.rotation_slack()));
  st.pos_sq_out = pos_out * pos_out;
  st.rot_sq_out = 8.0 * std::sin(0.5 * rot_out) * std::sin(0.5 * rot_out);
  const double w = st.error_target.weight();
  st.goal = w > 0 ? std::min(st.pos_sq_tol, w * st.rot_sq_tol) : st.pos_sq_tol;
  ws_.reset_counters();
  rng_.seed(options_.rng_seed);

  for (int i = 0; i < n; ++i) q_[i] = detail::trial_coordinate(robot, ws_, i, seed[i]);
  bool have_best = false;
  detail::PointError best;
  Status best_status = Status::LocalMinimum, status = Status::LocalMinimum;
  int restarts = 0;
  double current_error = 0.0, temperature = 0.0, temperature0 = 1.0;  // annealing state
  for (;;) {
    st.e = detail::evaluate(robot, st.error_target, q_, ws_);
    ws_.step.setZero();
    st.begin_start(ws_.evaluations);
    status = run_start(st);
    if (!have_best || (best_status != Status::Converged && (st.e.error < best.error || status == Status::Converged))) {
      have_best = true;
      best = st.e;
      best_q_ = q_;
      best_step_ = ws_.step;
      best_status = status;
    }
    if (status != Status::LocalMinimum && status != Status::Stalled) break;
    if (restarts >= options_.max_restarts) break;
    if (budget_status(st) != Status::Converged) {
      status = budget_status(st);
      break;
    }
    ++restarts;
    if (options_.strategy == Strategy::Annealing) {
      // Simulated annealing over the starts' end points (the source's chapter 4; as basin
      // hopping): the end point just reached replaces the current one if lower, or if worse with
      // probability exp(-(E - E_current) / temperature); the temperature starts at the first end
      // point's error and cools geometrically; the next start is the current point moved by a
      // random step whose size shrinks with the temperature.
      if (restarts == 1 || st.e.error < current_error ||
          uniform01(rng_) < std::exp(-(st.e.error - current_error) / std::max(temperature, 1e-300))) {
        current_q_ = q_;
        current_error = st.e.error;
      }
      if (restarts == 1) temperature = temperature0 = std::max(st.e.error, 1e-300);
      const double size = options_.annealing_step * std::max(0.1, std::sqrt(temperature / temperature0));
      temperature *= options_.annealing_cooling;
      for (int i = 0; i < n; ++i) {
        const auto [lo, hi] = robot.sample_interval(i);
        // (0.5 hi - 0.5 lo) * 2: hi - lo overflows for limits beyond +-9e307.
        q_[i] = detail::trial_coordinate(robot, ws_, i,
                                         current_q_[i] + size * (0.5 * hi - 0.5 * lo) * (4.0 * uniform01(rng_) - 2.0));
      }
    } else {
      for (int i = 0; i < n; ++i) {
        const auto [lo, hi] = robot.sample_interval(i);
        const double u = uniform01(rng_);
        q_[i] = std::min(hi, (1.0 - u) * lo + u * hi);  // lo + (hi - lo) u without overflowing hi - lo
      }
    }
  }
  result.objective_value = std::numeric_limits<double>::quiet_NaN();
  if (best_status == Status::Converged && options_.objective != Objective::First) {
    refine(st, seed);
    const double cost = objective_cost(best_q_, seed);
    result.objective_value = options_.objective == Objective::Distance         ? std::sqrt(cost)
                             : options_.objective == Objective::Manipulability ? -cost
                                                                               : cost;
  }
  const Transform T = robot.fk(best_q_);
  const PoseError pe = task.errors(T);
  result.q = best_q_;
  result.step = best_step_;
  // Converged was decided by the same per-component test (converged()), on this q.
  result.status = best_status == Status::Converged ? Status::Converged : status;
  if (result.status != Status::Converged && (best_status == Status::LocalMinimum || best_status == Status::Stalled) &&
      (status == Status::LocalMinimum || status == Status::Stalled)) {
    result.status = best_status;
  }
  result.success = result.status == Status::Converged;
  result.position_error = pe.position;
  result.orientation_error = pe.orientation;
  result.error = best.error;
  result.iterations = st.iterations;
  result.evaluations = ws_.evaluations;
  result.link_products = ws_.link_products;
  result.restarts = restarts;
  result.model_steps = st.model_steps;
  result.elapsed = std::chrono::duration<double>(Clock::now() - st.began).count();
}

double Solver::objective_cost(const Eigen::VectorXd& q, const Eigen::Ref<const Eigen::VectorXd>& seed) {
  const Robot& robot = *robot_;
  const int n = robot.dof();
  double cost = 0.0;
  switch (options_.objective) {
    case Objective::First:
      return 0.0;
    case Objective::Distance:
      for (int i = 0; i < n; ++i) {
        double d = q[i] - seed[i];
        if (ws_.continuous[static_cast<std::size_t>(i)]) d = detail::wrap_angle(d);
        cost += weights_[i] * d * d;
      }
      return cost;
    case Objective::Manipulability: {
      robot.jacobian(q, jacobian_);
      using Small = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, 6, 6>;  // no heap
      if (n >= 6) {
        const Eigen::Matrix<double, 6, 6> JJt = jacobian_ * jacobian_.transpose();
        return -std::sqrt(std::max(0.0, JJt.determinant()));
      }
      const Small JtJ = jacobian_.transpose() * jacobian_;
      return -std::sqrt(std::max(0.0, JtJ.determinant()));
    }
    case Objective::JointCentering: {
      int count = 0;
      for (int i = 0; i < n; ++i) {
        if (robot.is_continuous(i) || !std::isfinite(robot.lower()[i]) || !std::isfinite(robot.upper()[i])) continue;
        const double half = 0.5 * (robot.upper()[i] - robot.lower()[i]);
        if (!(half > 0)) continue;
        const double u = (q[i] - 0.5 * (robot.upper()[i] + robot.lower()[i])) / half;
        cost += u * u;
        ++count;
      }
      return count > 0 ? cost / count : 0.0;
    }
  }
  return cost;
}

void Solver::refine(Start& st, const Eigen::Ref<const Eigen::VectorXd>& seed) {
  // Coordinate moves of length h on the task-satisfying set: from best_q_ moved along joint i
  // (or, for Distance, half-way to the seed), a short solve projects back onto the task; the
  // configuration is kept only if it meets the task and the objective improved.
  const Robot& robot = *robot_;
  const int n = robot.dof();
  double best = objective_cost(best_q_, seed);
  // Distance also tries, first, points on the way to the seed (t = 1/2, 1/4, 1/8 of it) and a
  // start from the seed moved by up to h per joint (seeded: another branch of the self-motion).
  const int extra = options_.objective == Objective::Distance ? 4 : 0;
  for (double h = 0.25; h >= 1e-3;) {
    bool improved = false;
    for (int t = 0; t < 2 * n + extra && !improved; ++t) {
      st.begin_start(ws_.evaluations);  // uncapped while the budget is checked
      if (budget_status(st) != Status::Converged) return;
      if (t < 3 && extra > 0) {
        const double f = 0.5 / static_cast<double>(1 << t);
        for (int i = 0; i < n; ++i) {
          double d = seed[i] - best_q_[i];
          if (ws_.continuous[static_cast<std::size_t>(i)]) d = detail::wrap_angle(d);
          q_[i] = detail::trial_coordinate(robot, ws_, i, best_q_[i] + f * d);
        }
      } else if (t == 3 && extra > 0) {
        for (int i = 0; i < n; ++i) q_[i] = detail::trial_coordinate(robot, ws_, i, seed[i] + h * (2.0 * uniform01(rng_) - 1.0));
      } else {
        q_ = best_q_;
        const int i = (t - extra) / 2;
        q_[i] = detail::trial_coordinate(robot, ws_, i, best_q_[i] + ((t - extra) % 2 == 0 ? h : -h));
      }
      st.e = detail::evaluate(robot, st.error_target, q_, ws_);
      st.begin_start(ws_.evaluations, 20);  // a short projection back onto the task
      const Status status = run_start(st);
      if (status != Status::Converged) continue;
      const double cost = objective_cost(q_, seed);
      if (cost < best - 1e-12 * (1.0 + std::abs(best))) {
        best = cost;
        best_q_ = q_;
        improved = true;
      }
    }
    if (!improved) h *= 0.5;
  }
}

Status Solver::run_start(Start& st) {
  return options_.pattern == Pattern::ExactCoordinate ? search_exact(st) : search_pattern(st);
}

bool Solver::converged(const detail::PointError& e, const Eigen::VectorXd& q, const Start& st) const {
  // Every component below the tolerance (within_tolerance). Norms below it imply that; norms
  // above sqrt(3) times it exclude it; in between the pose decides.
  if (e.position_sq >= st.pos_sq_out || e.rotation_sq >= st.rot_sq_out) return false;
  if (e.position_sq < st.pos_sq_tol && e.rotation_sq < st.rot_sq_tol) return true;
  return st.task->satisfied(robot_->fk(q), st.tolerance);
}

bool Solver::model_step(Start& st) {
  const Robot& robot = *robot_;
  const int n = robot.dof();
  Eigen::VectorXd& g = ws_.gradient;
  Eigen::MatrixXd& H = ws_.hessian;
  if (options_.search_step == SearchStep::Curvature) {
    detail::error_hessian(robot, st.error_target, q_, ws_, g, H);
  } else {
    detail::error_slopes(robot, st.error_target, q_, ws_, g, ws_.model_diag);
    const double floor = 1e-12 * std::max(1.0, ws_.model_diag.cwiseAbs().maxCoeff());
    if (!st.secant_ready) {
      H.setZero();
      for (int i = 0; i < n; ++i) H(i, i) = std::max(ws_.model_diag[i], floor);
      st.secant_ready = true;
    } else {
      // BFGS update of the model Hessian from the step just taken and the change of the slopes.
      Eigen::VectorXd& s = ws_.direction;
      Eigen::VectorXd& y = ws_.gradient_change;
      for (int i = 0; i < n; ++i) {
        double d = q_[i] - ws_.secant_point[i];
        if (ws_.continuous[static_cast<std::size_t>(i)]) d = detail::wrap_angle(d);
        s[i] = d;
      }
      y = g - ws_.previous_gradient;
      const double ys = y.dot(s);
      ws_.slopes_plus.noalias() = H * s;
      const double sHs = s.dot(ws_.slopes_plus);
      if (ys > 1e-12 * y.norm() * s.norm() && sHs > 0) {
        H.noalias() -= (ws_.slopes_plus / sHs) * ws_.slopes_plus.transpose();
        H.noalias() += (y / ys) * y.transpose();
      }
    }
    ws_.previous_gradient = g;
    ws_.secant_point = q_;
  }
  // Joints held at a limit by their slope stay there; the step is solved for the others.
  Eigen::VectorXd& held = ws_.held;
  for (int i = 0; i < n; ++i) {
    const bool at_limit = !ws_.continuous[static_cast<std::size_t>(i)] &&
                          ((q_[i] >= robot.upper()[i] && g[i] < 0) || (q_[i] <= robot.lower()[i] && g[i] > 0));
    held[i] = at_limit ? 1.0 : 0.0;
  }
  const double scale = std::max(1e-300, H.diagonal().cwiseAbs().maxCoeff());
  for (int retry = 0; retry < 4; ++retry) {
    ws_.damped = H;
    for (int i = 0; i < n; ++i) ws_.damped(i, i) += st.damping * std::max(std::abs(H(i, i)), 1e-9 * scale);
    for (int i = 0; i < n; ++i) {
      if (held[i] == 0.0) continue;
      ws_.damped.row(i).setZero();
      ws_.damped.col(i).setZero();
      ws_.damped(i, i) = 1.0;
    }
    ws_.cholesky.compute(ws_.damped);
    if (ws_.cholesky.info() != Eigen::Success) {
      st.damping = std::max(st.damping * 10.0, 1e-9);
      continue;
    }
    for (int i = 0; i < n; ++i) ws_.model_step[i] = held[i] != 0.0 ? 0.0 : g[i];
    ws_.cholesky.solveInPlace(ws_.model_step);
    ws_.model_step = -ws_.model_step;
    ws_.slopes_plus.noalias() = H * ws_.model_step;
    const double predicted = -(g.dot(ws_.model_step) + 0.5 * ws_.model_step.dot(ws_.slopes_plus));
    for (int i = 0; i < n; ++i) ws_.line[i] = detail::trial_coordinate(robot, ws_, i, q_[i] + ws_.model_step[i]);
    const detail::PointError e1 = detail::evaluate(robot, st.error_target, ws_.line, ws_);
    if (e1.error < st.e.error) {
      // Nielsen's update (Madsen, Nielsen & Tingleff 2004): shrink the damping smoothly with
      // the agreement rho of model and error; grow it geometrically on repeated failures.
      const double rho = predicted > 0 ? (st.e.error - e1.error) / predicted : 0.0;
      const double t = 2.0 * rho - 1.0;
      st.damping *= std::max(0.1, 1.0 - t * t * t);
      if (st.damping < 1e-15) st.damping = 0.0;
      st.damping_growth = 2.0;
      q_ = ws_.line;
      st.e = e1;
      ++st.model_steps;
      return true;
    }
    st.damping = std::max(st.damping * st.damping_growth, 1e-9);
    st.damping_growth *= 2.0;
  }
  return false;
}

Status Solver::search_exact(Start& st) {
  const Robot& robot = *robot_;
  const int n = robot.dof();
  const auto W = static_cast<long>(history_.size());
  const bool search = options_.search_step != SearchStep::Off;
  bool need_suffix = true;
  ws_.base = q_;
  detail::PointError anchor = st.e;
  for (long k = 0;; ++k) {
    if (converged(st.e, q_, st)) return Status::Converged;
    const Status budget = budget_status(st);
    if (budget != Status::Converged) return budget;
    ws_.previous = q_;
    const detail::PointError previous = st.e;
    ++st.iterations;
    // SEARCH: the model's proposal; POLL (the sweeps) only when it brings no decrease.
    if (search && st.model_phase && model_step(st)) {
      need_suffix = true;
    } else if (options_.decision == Decision::SteepestDescent) {
      const detail::Exploration r = detail::exact_best_joint(robot, st.error_target, q_, st.e, ws_);
      if (!r.improved) return Status::LocalMinimum;
      st.e = r.best;
    } else {
      if (need_suffix) detail::suffix_pass(robot, q_, ws_);
      need_suffix = false;
      st.e = detail::sweep_forward(robot, st.error_target, q_, ws_);
      if (converged(st.e, q_, st)) return Status::Converged;
      st.e = detail::sweep_backward(robot, st.error_target, q_, ws_);
      if (converged(st.e, q_, st)) return Status::Converged;
      if (options_.decision == Decision::PatternMove) {
        // Pattern move, PARTAN style (parallel tangents, Shah et al. 1964): along d from the
        // anchor (the start of the previous iteration) through the point after this sweep; its
        // length from the parabola through the error values at -1 (anchor), 0 (after the sweep)
        // and +1. On a quadratic this makes the sweeps conjugate-direction-like; measured on the
        // peer protocol it cut the median iterations 48 -> 21 and the 90th percentile 430 -> 36
        // against repeating only the last sweep's displacement (Hooke-Jeeves).
        for (int i = 0; i < n; ++i) {
          double d = q_[i] - ws_.base[i];
          if (ws_.continuous[static_cast<std::size_t>(i)]) d = detail::wrap_angle(d);
          ws_.direction[i] = d;
        }
        for (int i = 0; i < n; ++i) ws_.line[i] = detail::trial_coordinate(robot, ws_, i, q_[i] + ws_.direction[i]);
        const detail::PointError e1 = detail::evaluate(robot, st.error_target, ws_.line, ws_);
        const double em1 = anchor.error, e0 = st.e.error;
        const double kappa = em1 - 2.0 * e0 + e1.error;
        double alpha = kappa > 0 ? 0.5 * (em1 - e1.error) / kappa : 0.0;
        if (e1.error < e0) {
          ws_.best = ws_.line;
          detail::PointError eb = e1;
          if (alpha > 1.5) {
            alpha = std::min(alpha, 64.0);
            for (int i = 0; i < n; ++i)
              ws_.line[i] = detail::trial_coordinate(robot, ws_, i, q_[i] + alpha * ws_.direction[i]);
            const detail::PointError ea = detail::evaluate(robot, st.error_target, ws_.line, ws_);
            if (ea.error < eb.error) {
              ws_.best = ws_.line;
              eb = ea;
            }
          }
          q_ = ws_.best;
          st.e = eb;
          need_suffix = true;
        } else if (alpha > 0.05 && alpha < 0.95) {
          for (int i = 0; i < n; ++i)
            ws_.line[i] = detail::trial_coordinate(robot, ws_, i, q_[i] + alpha * ws_.direction[i]);
          const detail::PointError ea = detail::evaluate(robot, st.error_target, ws_.line, ws_);
          if (ea.error < e0) {
            q_ = ws_.line;
            st.e = ea;
            need_suffix = true;
          }
        }
      }
    }
    ws_.base = ws_.previous;
    anchor = previous;
    if (converged(st.e, q_, st)) return Status::Converged;
    if (!st.model_phase && st.e.error > options_.search_switch * previous.error) st.model_phase = true;
    if ((q_ - ws_.previous).cwiseAbs().maxCoeff() < options_.resolution) return Status::LocalMinimum;
    // Progress test over the window: too little decrease, or at the observed rate the tolerance
    // is out of reach of the remaining budget. A start converging in time is kept.
    const auto slot = static_cast<std::size_t>(k % W);
    if (k >= W) {
      const double ratio = st.e.error / history_[slot];
      if (!(ratio < options_.stall_factor)) return Status::Stalled;
      if (st.e.error > st.goal) {
        // Work still needed at the observed rate, in evaluations, against what is left of the
        // evaluation budget and of max_time converted at a nominal rate: counts, not clocks, so
        // that the decision, and so the result, is the same on any machine.
        const double needed = static_cast<double>(W) * std::log(st.goal / st.e.error) / std::log(ratio);
        const double per_iteration = static_cast<double>(ws_.evaluations - st.start_evaluations) /
                                     static_cast<double>(st.start_iterations());
        const double left = std::min(static_cast<double>(options_.max_evaluations - ws_.evaluations),
                                     options_.max_time * nominal_evaluation_rate - static_cast<double>(ws_.evaluations));
        const double left_iterations = static_cast<double>(options_.max_iterations - st.iterations);
        if (needed > left_iterations || needed * per_iteration > left) return Status::Stalled;
      }
    }
    history_[slot] = st.e.error;
  }
}

Status Solver::search_pattern(Start& st) {
  const Robot& robot = *robot_;
  const int n = robot.dof();
  const SolverOptions& o = options_;
  const detail::ExplorationMode mode =
      o.decision == Decision::SteepestDescent ? detail::ExplorationMode::Best
      : o.decision == Decision::Opportunistic ? detail::ExplorationMode::FirstImprovement
      : (o.pattern == Pattern::Simple ? detail::ExplorationMode::Sequential : detail::ExplorationMode::Best);
  double h = o.initial_step;
  int adaptations = 0;
  compute_scale(q_);
  for (;;) {
    if (converged(st.e, q_, st)) return Status::Converged;
    const Status budget = budget_status(st);
    if (budget != Status::Converged) return budget;
    ws_.step = h * ws_.scale;
    ++st.iterations;
    const detail::Exploration r = detail::explore(o.pattern, mode, robot, st.error_target, q_, st.e, ws_.step, ws_.best, ws_);
    if (r.improved) {
      detail::PointError e1 = r.best;
      if (o.decision == Decision::PatternMove) {
        // Hooke & Jeeves: from base q_ to ws_.best; try the pattern point 2 best - base and
        // explore about it; keep going while that beats the current best.
        for (;;) {
          if (converged(e1, ws_.best, st) || budget_status(st) != Status::Converged) break;
          for (int i = 0; i < n; ++i) {
            double d = ws_.best[i] - q_[i];
            if (ws_.continuous[static_cast<std::size_t>(i)]) d = detail::wrap_angle(d);
            ws_.line[i] = detail::trial_coordinate(robot, ws_, i, ws_.best[i] + d);
          }
          const detail::PointError ep = detail::evaluate(robot, st.error_target, ws_.line, ws_);
          ++st.iterations;
          const detail::Exploration r2 =
              detail::explore(o.pattern, mode, robot, st.error_target, ws_.line, ep, ws_.step, ws_.direction, ws_);
          const detail::PointError& ec = r2.improved ? r2.best : ep;
          if (!(ec.error < e1.error)) break;
          q_ = ws_.best;
          ws_.best = r2.improved ? ws_.direction : ws_.line;
          e1 = ec;
        }
      }
      q_ = ws_.best;
      st.e = e1;
      if (o.expansion > 1) h = std::min(h * o.expansion, o.initial_step);
    } else if (h * o.contraction < o.resolution) {
      if (adaptations >= o.max_scale_adaptations) return Status::LocalMinimum;
      ++adaptations;  // an impasse: re-derive the scale factors here and search again, a bounded number of times
      compute_scale(q_);
      h = o.initial_step;
    } else {
      h *= o.contraction;
    }
  }
}

}  // namespace directik
