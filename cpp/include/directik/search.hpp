#pragma once
/// @file search.hpp
/// The direct-search IK solver (source §3.2): an exploration pattern (patterns.hpp), a
/// decision rule, step control, termination and seeded random restarts. Decides only from
/// error values of trial points: no Jacobian, no finite differences, no matrix inversion.

#include <Eigen/Core>
#include <atomic>
#include <cstdint>
#include <memory>
#include <optional>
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
/// lower; when it fails the POLL step (the coordinate sweeps of the pattern) runs. The models
/// are built from the per-joint closed forms (values, slopes, curvatures along single joints;
/// detail/error_model.hpp), never from a Jacobian.
enum class SearchStep {
  Off,        ///< poll only: exact coordinate sweeps and the decision's move
  Curvature,  ///< damped Newton step on the model whose Hessian is exact from the closed forms (2n + 1 passes)
  Secant,     ///< quasi-Newton step: model Hessian from the exact curvatures, BFGS-updated from the slopes (1 pass)
};

/// What the freedom the task leaves (redundant arms, partial tasks, several solutions) is used for.
/// With an objective other than First the search goes on from the first configuration within
/// tolerance: coordinate moves on the set of task-satisfying configurations (each move projected
/// back onto the task by a short solve from it), kept when the objective improves, the move
/// halved when none does, until the move falls below 1e-3 or max_time ends.
enum class Objective {
  First,           ///< the first configuration within tolerance (default)
  Distance,        ///< closest to the seed: sqrt(sum_i w_i (q_i - seed_i)^2), continuous joints wrapped
  Manipulability,  ///< largest sqrt(det(J J^T)) (J computed from the model to score, never to step)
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
  LeverArm,  ///< revolute step ~ 1 / (distance from the joint axis to the flange), so every
             ///< trial moves the flange about equally; prismatic steps in metres per radian of the mean lever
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

// The deprecated members below warn where user code names them, not where the struct's implicit
// copy and move are generated.
#if defined(__GNUC__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wdeprecated-declarations"
#elif defined(_MSC_VER)
#pragma warning(push)
#pragma warning(disable : 4996)
#endif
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

  // Old names, kept for one release: when set, the Solver takes them over (and clears them).
  /// Deprecated: use error_function (SolveResult::error is the error value, a number).
  [[deprecated("use SolverOptions::error_function")]] std::optional<ErrorFunction> error;
  /// Deprecated: use max_restarts (SolveResult::restarts is the count used).
  [[deprecated("use SolverOptions::max_restarts")]] std::optional<int> restarts;
};
#if defined(__GNUC__)
#pragma GCC diagnostic pop
#elif defined(_MSC_VER)
#pragma warning(pop)
#endif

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

/// Direct-search IK solver for one model. Owns its workspace (allocated in the constructor);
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
  const Robot& robot() const { return *model_; }
  /// Deprecated: use robot() (kept for one release).
  [[deprecated("use Solver::robot()")]] const Robot& model() const { return robot(); }
  /// The orientation scale c in use (m per rad), the automatic one resolved.
  double orientation_scale() const { return c_; }
  /// Value of the error function at q for target (the quantity the search minimises).
  double error_at(const Transform& target, const Eigen::Ref<const Eigen::VectorXd>& q) const;
  double error_at(const Task& task, const Eigen::Ref<const Eigen::VectorXd>& q) const;

  /// Automatic c: this factor times the model's characteristic length (chosen on the peer protocol).
  static constexpr double auto_c_factor = 0.2;
  /// Evaluations per second assumed when the progress test converts max_time into work left
  /// (the order of this library's rate on one core of a 2020s x86-64 machine).
  static constexpr double nominal_evaluation_rate = 1e7;

 private:
  struct Attempt;
  Status run_start(Attempt& a);  ///< attempt_exact or attempt_pattern, by the pattern
  Status attempt_pattern(Attempt& a);
  Status attempt_exact(Attempt& a);
  bool model_step(Attempt& a);
  void refine(Attempt& a, const Eigen::Ref<const Eigen::VectorXd>& seed);
  double objective_cost(const Eigen::VectorXd& q, const Eigen::Ref<const Eigen::VectorXd>& seed);
  bool converged(const detail::PointError& e, const Eigen::VectorXd& q, const Attempt& a) const;
  void compute_scale(const Eigen::VectorXd& q);
  Status budget_status(const Attempt& a) const;

  std::shared_ptr<const Robot> model_;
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
