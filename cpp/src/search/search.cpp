// Solver: checks its options, owns the workspace and the search's parts, and runs one solve:
// the start strategy (start_strategy.cpp) over local searches (exact_search.cpp,
// pattern_search.cpp), then the objective refinement (objective_refinement.cpp).
#include "directik/search.hpp"

#include <cmath>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "search/coupled_search.hpp"
#include "search/exploration.hpp"
#include "search/objective_refinement.hpp"
#include "search/search_run.hpp"
#include "search/search_workspace.hpp"
#include "robot/checks.hpp"
#include "search/start_strategy.hpp"
#include "search/value_goals.hpp"
#include "robot/kinematics_kernels.hpp"
#include "directik/error.hpp"

/// Throws InvalidArgument(message) unless ok; the message is built only then (formatting the
/// numbers of every check eagerly was most of a Solver's construction: Solver(robot, options) from
/// Python 10.9 -> 4.7 us on the UR5).
#define DIRECTIK_REQUIRE(ok, message)              \
  do {                                             \
    if (!(ok)) throw ::directik::InvalidArgument(message); \
  } while (false)

namespace directik {

namespace {


std::string number(double v) { return detail::format_number(v); }
std::string count(long v) { return std::to_string(v); }

/// The robot, checked before anything dereferences it (the workspace is sized from it).
const Robot& checked_robot(const std::shared_ptr<const Robot>& robot) {
  if (!robot) throw InvalidArgument("Solver: expected a robot, got null");
  return *robot;
}

void check_tolerance_and_steps(const SolverOptions& o) {
  DIRECTIK_REQUIRE(std::isfinite(o.tolerance) && o.tolerance > 0, "tolerance: expected a finite value > 0, got " + number(o.tolerance));
  DIRECTIK_REQUIRE(std::isfinite(o.orientation_scale), "orientation_scale: expected a finite value, got " + number(o.orientation_scale));
  DIRECTIK_REQUIRE(std::isfinite(o.initial_step) && o.initial_step > 0,
          "initial_step: expected a finite value > 0, got " + number(o.initial_step));
  DIRECTIK_REQUIRE(o.contraction > 0 && o.contraction < 1, "contraction: expected a value in (0, 1), got " + number(o.contraction));
  DIRECTIK_REQUIRE(std::isfinite(o.expansion) && o.expansion >= 1, "expansion: expected a finite value >= 1, got " + number(o.expansion));
  DIRECTIK_REQUIRE(std::isfinite(o.resolution) && o.resolution > 0, "resolution: expected a finite value > 0, got " + number(o.resolution));
  DIRECTIK_REQUIRE(o.resolution < o.initial_step, "resolution: expected a value below initial_step, got " + number(o.resolution));
  DIRECTIK_REQUIRE(o.max_scale_adaptations >= 0, "max_scale_adaptations: expected >= 0, got " + count(o.max_scale_adaptations));
}

void check_progress_and_budget(const SolverOptions& o) {
  DIRECTIK_REQUIRE(o.stall_iterations >= 1, "stall_iterations: expected >= 1, got " + count(o.stall_iterations));
  DIRECTIK_REQUIRE(o.stall_iterations <= max_stall_iterations,
          "stall_iterations: expected <= " + count(max_stall_iterations) + ", got " + count(o.stall_iterations));
  DIRECTIK_REQUIRE(o.stall_factor > 0 && o.stall_factor <= 1, "stall_factor: expected a value in (0, 1], got " + number(o.stall_factor));
  DIRECTIK_REQUIRE(o.max_evaluations >= 1, "max_evaluations: expected >= 1, got " + count(o.max_evaluations));
  DIRECTIK_REQUIRE(o.max_iterations >= 1, "max_iterations: expected >= 1, got " + count(o.max_iterations));
  DIRECTIK_REQUIRE(!std::isnan(o.max_time) && o.max_time > 0, "max_time: expected a value > 0 (s), got " + number(o.max_time));
  DIRECTIK_REQUIRE(o.search_switch >= 0 && o.search_switch <= 1,
          "search_switch: expected a value in [0, 1], got " + number(o.search_switch));
}

void check_starts_and_objective(const SolverOptions& o, int n) {
  if (o.objective_weights.size() != 0) {
    DIRECTIK_REQUIRE(o.objective_weights.size() == n, "objective_weights: expected " + count(n) + " values (or none), got " +
                                                  count(o.objective_weights.size()));
    DIRECTIK_REQUIRE(o.objective_weights.allFinite() && (o.objective_weights.array() >= 0).all(),
            "objective_weights: expected finite values >= 0");
  }
  DIRECTIK_REQUIRE(std::isfinite(o.annealing_step) && o.annealing_step > 0 && o.annealing_step <= 1,
          "annealing_step: expected a value in (0, 1], got " + number(o.annealing_step));
  DIRECTIK_REQUIRE(o.annealing_cooling > 0 && o.annealing_cooling < 1,
          "annealing_cooling: expected a value in (0, 1), got " + number(o.annealing_cooling));
  DIRECTIK_REQUIRE(o.max_restarts >= 0, "max_restarts: expected >= 0, got " + count(o.max_restarts));
  DIRECTIK_REQUIRE(o.objective != Objective::Function || static_cast<bool>(o.objective_function),
          "objective Function: expected an objective_function, got none");
  DIRECTIK_REQUIRE(o.objective_starts >= -1 && o.objective_starts <= 100000,
          "objective_starts: expected a value in [0, 100000] or -1 (the default per objective), got " +
              count(o.objective_starts));
}

void check_value_goals(const SolverOptions& o, const Robot& robot) {
  DIRECTIK_REQUIRE(std::isfinite(o.clearance) && o.clearance >= 0,
          "clearance: expected a finite distance >= 0 (m), got " + number(o.clearance));
  const bool collisions = o.self_collision || (o.scene && !o.scene->empty());
  if (robot.coupled() && (collisions || !o.constraints.empty() || o.objective == Objective::Function)) {
    throw InvalidArgument("scene / self_collision / constraints / objective function: expected a robot without coupled "
                          "(mimic) joints, got a coupled one; value-only goals are not supported on coupled robots yet");
  }
  if (collisions && !robot.collision_problem().empty()) {
    throw MissingData("scene / self_collision: the robot's collision geometry is incomplete: " + robot.collision_problem());
  }
  for (std::size_t k = 0; k < o.constraints.size(); ++k) {
    DIRECTIK_REQUIRE(static_cast<bool>(o.constraints[k]), "constraints[" + count(static_cast<long>(k)) + "]: expected a function, got none");
  }
}

void check_pattern(const SolverOptions& o, int n) {
  if (o.pattern == Pattern::Factorial) {
    DIRECTIK_REQUIRE(n <= max_factorial_dof, "pattern Factorial: 2^n trials per exploration; expected n <= " +
                                        count(max_factorial_dof) + ", got n = " + count(n));
  }
  if (o.pattern == Pattern::Exhaustive) {
    DIRECTIK_REQUIRE(n <= max_exhaustive_dof, "pattern Exhaustive: 3^n - 1 trials per exploration; expected n <= " +
                                         count(max_exhaustive_dof) + ", got n = " + count(n));
  }
  if (o.pattern == Pattern::ExactCoordinate) {
    DIRECTIK_REQUIRE(o.error_function == ErrorFunction::Squared,
            "pattern ExactCoordinate: expected error_function Squared (its closed-form minimiser is that of the squared "
            "error), got a sum form");
  }
}

/// Sum of the link offsets and the tool offset (m); 1 for a robot without any.
double characteristic_length(const Robot& robot) {
  double length = robot.tool().p.norm();
  for (const Link& l : robot.links()) length += l.fixed.p.norm();
  return length > 1e-6 ? length : 1.0;
}

/// The robot the search runs on (see Solver::search_robot_): robot itself when uncoupled or when
/// a coordinate drives several links (coupled_search), else the chain in link coordinates.
std::shared_ptr<const Robot> search_robot(const std::shared_ptr<const Robot>& robot) {
  if (!robot->coupled()) return robot;
  const std::vector<Coupling> k = robot->couplings();
  const std::size_t L = robot->links().size();
  if (static_cast<std::size_t>(robot->dof()) != L) return robot;
  Eigen::VectorXd lower(static_cast<Eigen::Index>(L)), upper(static_cast<Eigen::Index>(L));
  for (std::size_t i = 0; i < L; ++i) {
    const auto e = static_cast<Eigen::Index>(i);
    const double a = k[i].multiplier * robot->lower()[k[i].coordinate] + k[i].offset;
    const double b = k[i].multiplier * robot->upper()[k[i].coordinate] + k[i].offset;
    lower[e] = std::min(a, b);
    upper[e] = std::max(a, b);
  }
  return std::make_shared<const Robot>(robot->links(), lower, upper, robot->base(), robot->tool(), robot->gravity(),
                                       detail::RobotAccess::given_inertias(*robot), robot->name());
}

/// q from the link values theta of a robot whose coordinates each drive one link (search_robot),
/// clamped into the limits against the round-off of (theta - b) / m; steps likewise, in q units.
void coordinates_from_links(const Robot& robot, const Eigen::VectorXd& theta, const Eigen::VectorXd& theta_step,
                            Eigen::Ref<Eigen::VectorXd> q, Eigen::Ref<Eigen::VectorXd> step) {
  const std::vector<Coupling>& k = detail::RobotAccess::link_couplings(robot);
  for (std::size_t i = 0; i < k.size(); ++i) {
    const auto e = static_cast<Eigen::Index>(i);
    const int c = k[i].coordinate;
    const double v = (theta[e] - k[i].offset) / k[i].multiplier;
    q[c] = std::min(std::max(v, robot.lower()[c]), robot.upper()[c]);
    step[c] = theta_step[e] / std::abs(k[i].multiplier);
  }
}

}  // namespace

/// The workspace and the parts of the search, allocated once by the Solver's constructor.
struct Solver::Impl {
  Impl(const Robot& robot, const SolverOptions& o)
      : ws(robot),
        q(robot.dof()),
        best_q(robot.dof()),
        best_step(robot.dof()),
        mid(robot.mid_configuration()),
        history(static_cast<std::size_t>(o.stall_iterations), 0.0),
        length(characteristic_length(robot)),
        seeded(o.rng_seed),
        starts(o, robot),
        refinement(robot, o),
        goals(robot, o),
        seed_links(robot.dof()) {}

  detail::SearchWorkspace ws;
  Eigen::VectorXd q, best_q, best_step, mid;
  std::vector<double> history;  ///< the exact-coordinate progress window
  double length;                ///< characteristic length (m)
  std::mt19937_64 rng;
  /// The generator as seeded by rng_seed, copied into rng at each solve: a copy of its state
  /// costs about a tenth of reseeding (71 against 599 ns; a median solve is about 9 us).
  std::mt19937_64 seeded;
  detail::StartStrategy starts;
  detail::ObjectiveRefinement refinement;
  detail::ValueGoals goals;
  Eigen::VectorXd seed_links;  ///< the seed in the search robot's coordinates (coupled robots)
};

Solver::Solver(std::shared_ptr<const Robot> robot, const SolverOptions& options)
    : robot_(std::move(robot)), options_(options) {
  const int n = checked_robot(robot_).dof();
  search_robot_ = search_robot(robot_);
  if (robot_->coupled() && search_robot_ == robot_ && options_.objective != Objective::First) {
    throw InvalidArgument("objective: expected First for a robot with a coordinate that drives several links (its "
                          "value-only search has no objective refinement), got another objective");
  }
  check_tolerance_and_steps(options_);
  check_progress_and_budget(options_);
  check_starts_and_objective(options_, n);
  check_value_goals(options_, *robot_);
  check_pattern(options_, n);
  impl_ = std::make_unique<Impl>(*search_robot_, options_);
  c_ = options_.orientation_scale > 0 ? options_.orientation_scale : auto_c_factor * impl_->length;
}

Solver::Solver(const Robot& robot, const SolverOptions& options)
    : Solver(std::make_shared<const Robot>(robot), options) {}

Solver::Solver(const Solver& other)
    : robot_(other.robot_),
      search_robot_(other.search_robot_),
      options_(other.options_),
      c_(other.c_),
      impl_(std::make_unique<Impl>(*other.impl_)) {}
Solver::Solver(Solver&& other) noexcept = default;
Solver& Solver::operator=(const Solver& other) {
  if (this != &other) *this = Solver(other);
  return *this;
}
Solver& Solver::operator=(Solver&& other) noexcept = default;
Solver::~Solver() = default;

double Solver::error_at(const Transform& target, const Eigen::Ref<const Eigen::VectorXd>& q) const {
  return error_at(Task::pose(target), q);
}

double Solver::error_at(const Task& task, const Eigen::Ref<const Eigen::VectorXd>& q) const {
  robot_->check_configuration(q);
  const detail::ErrorTarget error_target = detail::error_target(task, options_.error_function, c_);
  return detail::point_error(error_target, robot_->fk(q)).error;
}

SolveResult Solver::solve(const Transform& target) { return solve(Task::pose(target), impl_->mid); }
SolveResult Solver::solve(const Task& task) { return solve(task, impl_->mid); }

SolveResult Solver::solve(const Transform& target, const Eigen::Ref<const Eigen::VectorXd>& seed,
                          const SolveControl& control) {
  return solve(Task::pose(target), seed, control);
}

SolveResult Solver::solve(const Task& task, const Eigen::Ref<const Eigen::VectorXd>& seed, const SolveControl& control) {
  SolveResult result;
  result.q.resize(robot_->dof());
  result.step.resize(robot_->dof());
  solve(task, seed, result, control);
  return result;
}

void Solver::solve(const Transform& target, const Eigen::Ref<const Eigen::VectorXd>& seed, SolveResult& result,
                   const SolveControl& control) {
  solve(Task::pose(target), seed, result, control);  // Task::pose checks the target
}

namespace {
void check_solve_arguments(const Robot& robot, const SolverOptions& options, double c, const Task& task,
                           const Eigen::Ref<const Eigen::VectorXd>& seed, const SolveResult& result) {
  const int n = robot.dof();
  detail::check_seed(robot, seed, "seed");
  if (options.error_function == ErrorFunction::SumXYZAngles &&
      detail::error_target(task, options.error_function, c).goal != detail::Goal::Pose) {
    throw InvalidArgument("error SumXYZAngles: expected a full-pose task (its XYZ angles need the whole rotation), got a "
                          "position, pointing or free-axis task; use the squared error");
  }
  if (result.q.size() != n || result.step.size() != n) {  // no message built on the allocation-free path
    throw InvalidArgument("result: expected q and step of size " + std::to_string(n) + ", got " +
                          std::to_string(result.q.size()) + " and " + std::to_string(result.step.size()));
  }
}

/// True when no configuration can meet the task's position: every flange position lies within
/// reach_radius of reach_center (Robot::reach_radius), and meeting the task needs each position
/// component within tolerance + slack, so a distance of at most sqrt(3) (tolerance + slack).
bool out_of_reach(const Robot& robot, const Task& task, double tolerance) {
  const double distance = (task.target().p - robot.reach_center()).norm();
  return distance - robot.reach_radius() > std::sqrt(3.0) * (tolerance + task.position_slack());
}
}  // namespace

void Solver::report_out_of_reach(const detail::SearchRun& run, const Task& task, SolveResult& result) const {
  const Impl& im = *impl_;
  const PoseError pe = task.errors(search_robot_->fk(im.q));
  result.q = im.q;  // the seed, continuous joints wrapped: no search ran
  if (search_robot_ != robot_) coordinates_from_links(*robot_, im.q, im.q, result.q, result.step);
  result.step.setZero();
  result.status = Status::OutOfReach;
  result.success = false;
  result.position_error = pe.position;
  result.orientation_error = pe.orientation;
  result.error = detail::point_error(run.error_target, search_robot_->fk(im.q)).error;
  result.iterations = 0;
  result.evaluations = 0;
  result.link_products = 0;
  result.restarts = 0;
  result.model_steps = 0;
  result.objective_value = std::numeric_limits<double>::quiet_NaN();
  result.clearance = result.constraint_value = std::numeric_limits<double>::quiet_NaN();
  result.elapsed = run.elapsed();
}

void Solver::solve(const Task& task, const Eigen::Ref<const Eigen::VectorXd>& seed, SolveResult& result,
                   const SolveControl& control) {
  if (busy_.value.exchange(true, std::memory_order_acquire)) {
    throw InvalidArgument("Solver: expected one thread at a time, got a second concurrent solve; give each thread its own Solver");
  }
  struct Release {
    std::atomic<bool>& flag;
    ~Release() { flag.store(false, std::memory_order_release); }
  } release{busy_.value};
  Impl& im = *impl_;
  check_solve_arguments(*robot_, options_, c_, task, seed, result);
  const Robot& robot = *search_robot_;  // robot_ itself unless it is coupled
  const bool coupled = search_robot_ != robot_;  // searched in link coordinates
  const bool value_only = robot_->coupled() && !coupled;  // a coordinate drives several links
  if (coupled) robot_->link_values(seed, im.seed_links);
  const Eigen::Ref<const Eigen::VectorXd> search_seed = coupled ? Eigen::Ref<const Eigen::VectorXd>(im.seed_links) : seed;

  detail::SearchRun run(robot, options_, c_, im.length, control, task, im.ws, im.q, im.history);
  im.ws.reset_counters();
  im.rng = im.seeded;
  for (int i = 0; i < robot.dof(); ++i) im.q[i] = detail::trial_coordinate(robot, im.ws, i, search_seed[i]);
  if (out_of_reach(robot, task, options_.tolerance)) {
    report_out_of_reach(run, task, result);
    return;
  }
  const detail::StartsOutcome starts = value_only ? detail::coupled_search(run, im.rng, im.best_q, im.best_step)
                                                  : im.starts.run(run, im.goals, im.rng, im.best_q, im.best_step);

  result.objective_value = std::numeric_limits<double>::quiet_NaN();
  im.refinement.reset();
  if (starts.best_status == Status::Converged && options_.objective != Objective::First) {
    result.objective_value = im.refinement.value(im.refinement.refine(run, im.goals, search_seed, im.best_q, im.rng));
  }
  report_value_goals(im.best_q, result);
  // Converged was decided by the same per-component test (SearchRun::converged), on this q. With
  // collisions checked, the clearance query has just placed the link frames at this q: its last
  // frame is fk(q), so the inactive scene's cost is the query alone.
  Transform pose;
  if (!im.goals.placed_pose(im.best_q, pose)) pose = robot.fk(im.best_q);
  const PoseError pe = task.errors(pose);
  if (coupled) {
    coordinates_from_links(*robot_, im.best_q, im.best_step, result.q, result.step);
  } else {
    result.q = im.best_q;
    result.step = im.best_step;
  }
  result.status = starts.status;
  result.success = result.status == Status::Converged;
  result.position_error = pe.position;
  result.orientation_error = pe.orientation;
  result.error = starts.best.error;
  result.iterations = run.iterations;
  result.evaluations = im.ws.evaluations;
  result.link_products = im.ws.link_products;
  result.restarts = starts.restarts + im.refinement.extra_starts_run();
  result.model_steps = run.model_steps;
  result.elapsed = run.elapsed();
}

void Solver::report_value_goals(const Eigen::VectorXd& q, SolveResult& result) {
  constexpr double nan = std::numeric_limits<double>::quiet_NaN();
  detail::ValueGoals& goals = impl_->goals;
  result.clearance = goals.collisions() ? goals.clearance_at(q) : nan;
  result.constraint_value = goals.has_constraints() ? goals.constraint_at(q) : nan;
}

}  // namespace directik
