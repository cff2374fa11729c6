#pragma once
/// @file search.hpp
/// The IK solver (source §3.2): an exploration pattern (patterns.hpp), a decision rule, step
/// control, termination and seeded random restarts, plus, with the exact-coordinate pattern, a
/// SEARCH step (SearchStep).
///
/// What each mode evaluates (docs/search.md, "What each mode evaluates"):
/// - the tree patterns (Simple, Factorial, Exhaustive) with any decision compare error values of
///   trial points and nothing else; with JointScaling::LeverArm (their default) the step sizes
///   also come from each joint's lever arm to the flange, a pose derivative's norm, never from
///   the error;
/// - the exact-coordinate sweeps and the PARTAN move (SearchStep::Off) use error values and the
///   exact minimiser of the error along one joint, from its closed form; no derivative;
/// - SearchStep::Curvature (the default) and SearchStep::Secant evaluate derivatives of the
///   scalar error (slopes, curvatures), one joint at a time from the closed forms, and solve an
///   n x n system by Cholesky. That is outside the source's definition of direct search (a
///   method that does not explicitly evaluate derivatives).
/// No mode forms or inverts the 6 x n Jacobian; Objective::Manipulability computes it to score
/// candidates, never to step.

#include <Eigen/Core>
#include <atomic>
#include <cstdint>
#include <memory>
#include <random>

#include "directik/detail/search_workspace.hpp"
#include "directik/kinematics.hpp"
#include "directik/error_function.hpp"
#include "directik/robot.hpp"
#include "directik/patterns.hpp"
#include "directik/task.hpp"

namespace directik {

/// Decision rule choosing the next base point from the trials (source §3.2.3).
enum class Decision {
  SteepestDescent,  ///< evaluate every trial, move to the best
  Opportunistic,    ///< move to the first trial that lowers the error
  PatternMove,      ///< Hooke & Jeeves (1961): repeat a successful move while it pays
};

/// The SEARCH step of the exact-coordinate search (Torczon's search/poll framework): a trial
/// point proposed by a quadratic model of the squared error, accepted only if its error is
/// lower; when it fails the POLL step (the coordinate sweeps of the pattern) runs. Curvature and
/// Secant evaluate the error's derivatives: its slopes dE/dq_i (the residual dotted with the
/// derivative of the flange pose along joint i, i.e. with Jacobian column i, computed one joint
/// at a time and never assembled into a matrix) and curvatures, from the per-joint closed forms
/// (detail/error_model.hpp); the step solves (H + lambda diag|H|) s = -g, n x n, by Cholesky.
enum class SearchStep {
  Off,        ///< poll only: exact coordinate sweeps and the decision's move; no derivative evaluated
  Curvature,  ///< damped Newton step: gradient and exact Hessian of E from the closed forms (2n + 1 passes)
  Secant,     ///< quasi-Newton step: gradient and exact curvatures H_ii each step, BFGS-updated (1 pass)
};

/// What the freedom the task leaves (redundant arms, partial tasks, several solutions) is used for.
/// With an objective other than First the search goes on from the first configuration within
/// tolerance: coordinate moves on the set of task-satisfying configurations (each move projected
/// back onto the task by a short solve from it), kept when the objective improves, the move
/// halved when none does, until the move falls below 1e-3 or max_time ends.
enum class Objective {
  First,           ///< the first configuration within tolerance (default)
  Distance,        ///< closest to the seed: sqrt(sum_i w_i (q_i - seed_i)^2), continuous joints wrapped
  Manipulability,  ///< largest sqrt(det(J J^T)) (J computed from the robot to score, never to step)
  JointCentering,  ///< farthest from the limits: smallest mean ((q_i - mid_i) / half range_i)^2
};

/// What happens when a start ends at a local minimum or stalls.
enum class Strategy {
  Restarts,   ///< a new start drawn uniformly within the limits (default)
  Annealing,  ///< simulated annealing over the starts' end points: Metropolis acceptance of worse
              ///< end points at a cooling temperature, next start a shrinking random step away
};

/// Per-joint scale factors of the step (pattern search).
enum class JointScaling {
  Uniform,   ///< the same step on every joint
  LeverArm,  ///< revolute step ~ 1 / |z_i x (p_flange - o_i)| (the lever arm: the norm of the position
             ///< part of Jacobian column i, computed per joint at the start and at each scale adaptation),
             ///< so every trial moves the flange about equally; prismatic steps in metres per radian of
             ///< the mean lever
};

/// How a solve ended.
enum class Status {
  Converged,      ///< position and orientation error within the tolerance
  LocalMinimum,   ///< impasse: no trial better at the step resolution, on every start tried
  Stalled,        ///< on every start tried, the error fell too slowly to reach the tolerance within the budget
  MaxEvaluations, ///< evaluation budget spent
  MaxIterations,  ///< iteration budget spent
  TimeLimit,      ///< wall-clock budget spent
  Interrupted,    ///< stopped through the stop flag (set_stop_flag), e.g. on Ctrl-C
};

/// Largest SolverOptions::stall_iterations: the Solver keeps that many past errors, so the bound
/// is a bound on what one option value can allocate (800 kB).
constexpr int max_stall_iterations = 100000;

/// Solver options. Defaults were chosen on the peer protocol (see README / benchmarks).
struct SolverOptions {
  Pattern pattern = Pattern::ExactCoordinate;   ///< exploration pattern
  Decision decision = Decision::PatternMove;    ///< decision rule
  ErrorFunction error_function = ErrorFunction::Squared; ///< error function (ExactCoordinate needs Squared)
  /// SEARCH step of the exact-coordinate search (the tree patterns are the source's pure polls).
  SearchStep search_step = SearchStep::Curvature;
  /// Each start begins with sweeps alone (cheap while they cut the error fast); the SEARCH step
  /// joins from the first iteration that lowers the error by less than this factor
  /// (0: from the second iteration on; 1: only once an iteration makes no progress at all).
  double search_switch = 0.3;
  /// c of eq. 3.47 (m per rad); <= 0 picks the automatic value auto_c_factor * characteristic
  /// length (sum of link offsets and the tool offset).
  double orientation_scale = 0.0;
  /// Success: every component of p - p_target (m, base frame) and of the rotation vector of
  /// R_target^T R (rad) strictly below tolerance (within_tolerance in error_function.hpp).
  double tolerance = 1e-6;
  double initial_step = 0.25;      ///< first step h (rad; multiplied by the joint scale factor)
  double contraction = 0.5;        ///< h <- contraction * h after an exploration without improvement (0 < . < 1)
  double expansion = 1.0;          ///< h <- min(expansion * h, initial_step) after an improvement (>= 1; 1 = off)
  JointScaling scaling = JointScaling::LeverArm;  ///< per-joint scale factors of the step
  int max_scale_adaptations = 2;   ///< times the scale factors are recomputed at an impasse before giving up
  double resolution = 1e-10;       ///< stop (LocalMinimum) when h falls below it (rad / m)
  /// Exact-coordinate progress test, over the last stall_iterations iterations: restart (Stalled)
  /// when the error fell by less than stall_factor, or when at the rate observed reaching the
  /// tolerance would take more evaluations than are left (of max_evaluations, and of max_time at
  /// Solver::nominal_evaluation_rate) or more iterations than are left. A start converging, even
  /// slowly, within the budget is never restarted. Counts, not clocks: the same on any machine.
  int stall_iterations = 8;         ///< 1 to max_stall_iterations (the Solver keeps a window of this many errors)
  double stall_factor = 0.999;
  long max_evaluations = 100000000;  ///< evaluation budget over all starts
  long max_iterations = 100000000;   ///< iteration budget over all starts
  double max_time = 0.02;          ///< wall-clock budget (s)
  int max_restarts = 1000;         ///< new starts allowed after the first (random restarts or annealing moves)
  Strategy strategy = Strategy::Restarts;  ///< how a new start is chosen
  double annealing_step = 0.3;     ///< Annealing: largest move, as a fraction of each joint's range
  double annealing_cooling = 0.8;  ///< Annealing: temperature factor per new start
  Objective objective = Objective::First;  ///< what the remaining freedom is used for
  Eigen::VectorXd objective_weights;       ///< Distance: per-joint weights w_i >= 0 (empty: all 1)
  std::uint64_t rng_seed = 0;      ///< seed of the restart generator (same seed -> same result)
};

/// Outcome of one solve.
struct SolveResult {
  Eigen::VectorXd q;           ///< best joint vector found (within limits; continuous joints in (-pi, pi])
  bool success = false;        ///< status == Converged
  Status status = Status::LocalMinimum;
  double position_error = 0;   ///< |p - p_target| (m)
  double orientation_error = 0;///< angle of R_target^T R (rad)
  double error = 0;            ///< value of the error function that drove the search
  long iterations = 0;         ///< base-point moves attempted (explorations or sweeps), all starts
  long evaluations = 0;        ///< error values computed, all starts
  long link_products = 0;      ///< rigid-transform compositions and closed-form term evaluations
  int restarts = 0;            ///< random restarts used
  long model_steps = 0;        ///< accepted SEARCH steps (curvature or secant model), all starts
  /// The objective at q: distance (rad/m), manipulability, or the centering measure; NaN for First.
  double objective_value = 0;
  double elapsed = 0;          ///< wall-clock seconds
  Eigen::VectorXd step;        ///< per-joint step of the last exploration of the returned start (pattern search)
};

/// Direct-search IK solver for one robot. Owns its workspace (allocated in the constructor);
/// solve() allocates nothing except in the by-value overload's result. Not thread-safe: use
/// one Solver per thread (the Robot may be shared); a solve that overlaps another on the same
/// Solver throws InvalidArgument instead of racing on the workspace.
class Solver {
 public:
  /// @throws InvalidArgument on invalid options (non-positive tolerance, contraction outside (0, 1),
  ///         expansion < 1, a tree pattern above its joint count limit, ExactCoordinate without the
  ///         squared error, negative budgets, ...).
  Solver(std::shared_ptr<const Robot> robot, const SolverOptions& options = SolverOptions());

  /// Solves for the flange pose target (world frame) from seed (size n, within limits).
  /// @throws InvalidArgument on a wrong-size, non-finite or out-of-limits seed.
  SolveResult solve(const Transform& target, const Eigen::Ref<const Eigen::VectorXd>& seed);
  /// As above, from the mid-point of the limits.
  SolveResult solve(const Transform& target);
  /// Fills a preallocated result (result.q and result.step of size n): no allocation at all.
  void solve(const Transform& target, const Eigen::Ref<const Eigen::VectorXd>& seed, SolveResult& result);
  /// The same for any task (a pose target T is Task::pose(T)); success = task.satisfied(),
  /// position_error / orientation_error = task.errors() of the returned q.
  SolveResult solve(const Task& task, const Eigen::Ref<const Eigen::VectorXd>& seed);
  SolveResult solve(const Task& task);
  void solve(const Task& task, const Eigen::Ref<const Eigen::VectorXd>& seed, SolveResult& result);

  /// A flag another thread may set to end the solve in progress (and later ones) at the next
  /// iteration with Status::Interrupted; nullptr (the default) for none. Not owned.
  void set_stop_flag(const std::atomic<bool>* flag) { stop_ = flag; }
  /// A function the solving thread itself calls every `interval` seconds of a solve (at an
  /// iteration boundary, before the stop flag is read), e.g. to check for Ctrl-C and set the stop
  /// flag; a solve shorter than `interval` never calls it. nullptr (the default) for none.
  void set_poll(void (*poll)(void* context), void* context, double interval = 0.01) {
    poll_ = poll;
    poll_context_ = context;
    poll_interval_ = interval;
  }

  const SolverOptions& options() const { return options_; }
  const Robot& robot() const { return *robot_; }
  /// The orientation scale c in use (m per rad), the automatic one resolved.
  double orientation_scale() const { return c_; }
  /// Value of the error function at q for target (the quantity the search minimises).
  double error_at(const Transform& target, const Eigen::Ref<const Eigen::VectorXd>& q) const;
  double error_at(const Task& task, const Eigen::Ref<const Eigen::VectorXd>& q) const;

  /// Automatic c: this factor times the robot's characteristic length (chosen on the peer protocol).
  static constexpr double auto_c_factor = 0.2;
  /// Evaluations per second assumed when the progress test converts max_time into work left
  /// (the order of this library's rate on one core of a 2020s x86-64 machine).
  static constexpr double nominal_evaluation_rate = 1e7;

 private:
  struct Start;
  Status run_start(Start& st);  ///< search_exact or search_pattern, by the pattern
  Status search_pattern(Start& st);
  Status search_exact(Start& st);
  bool model_step(Start& st);
  void refine(Start& st, const Eigen::Ref<const Eigen::VectorXd>& seed);
  double objective_cost(const Eigen::VectorXd& q, const Eigen::Ref<const Eigen::VectorXd>& seed);
  bool converged(const detail::PointError& e, const Eigen::VectorXd& q, const Start& st) const;
  void compute_scale(const Eigen::VectorXd& q);
  Status budget_status(const Start& st) const;

  std::shared_ptr<const Robot> robot_;
  SolverOptions options_;
  double c_ = 0.2;
  double length_ = 1.0;
  detail::SearchWorkspace ws_;
  Eigen::VectorXd q_, best_q_, best_step_, mid_, weights_, current_q_;
  Matrix6Xd jacobian_;  ///< Manipulability scoring only
  std::vector<double> history_;
  std::mt19937_64 rng_;
  const std::atomic<bool>* stop_ = nullptr;
  void (*poll_)(void*) = nullptr;
  void* poll_context_ = nullptr;
  double poll_interval_ = 0.01;
  /// Set while a solve runs: a second thread gets an error, not a data race. Copies and moves
  /// of a Solver start idle, so Solver stays copyable and movable (std::vector<Solver>).
  struct BusyFlag {
    std::atomic<bool> value{false};
    BusyFlag() = default;
    BusyFlag(const BusyFlag&) noexcept {}
    BusyFlag& operator=(const BusyFlag&) noexcept { return *this; }
  } busy_;
};

}  // namespace directik
