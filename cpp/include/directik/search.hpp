#pragma once
/// @file search.hpp
/// The IK solver (source §3.2): an exploration pattern (patterns.hpp), a decision rule, step
/// control, termination and seeded random restarts, plus, with the exact-coordinate pattern, a
/// SEARCH step (SearchStep); configured by SolverOptions (solver_options.hpp).
///
/// What each mode evaluates (docs/search.md, "What each mode evaluates"):
/// - the tree patterns (Simple, Factorial, Exhaustive) with any decision compare error values of
///   trial points and nothing else; with JointScaling::LeverArm (their default) the step sizes
///   also come from each joint's lever arm to the flange, a pose derivative's norm, never from
///   the error;
/// - the exact-coordinate sweeps and the PARTAN move (SearchStep::Off) use error values and the
///   exact minimiser of the error along one joint, from its closed form; no derivative;
/// - SearchStep::GaussNewton (the default), SearchStep::Curvature and SearchStep::Secant
///   evaluate derivatives of the scalar error (slopes and a Hessian model: the Gauss-Newton
///   part, the exact Hessian, or BFGS) and solve an n x n system by Cholesky. That is outside the source's definition of direct search (a
///   method that does not explicitly evaluate derivatives).
/// The pose search forms no 6 x n Jacobian and inverts or factorises none. After a solution is
/// found, Objective::Manipulability computes the Jacobian to score candidates, and
/// Objective::Distance and Objective::Function compute it and factorise its task rows (a
/// column-pivoted QR) for a tangent basis of the task-satisfying set, along which they move.

#include <Eigen/Core>
#include <atomic>
#include <memory>

#include "directik/robot.hpp"
#include "directik/solver_options.hpp"
#include "directik/task.hpp"

namespace directik {

namespace detail {
class SearchRun;
}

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
  /// Robot::distance at q (m, negative when penetrating) when collisions are checked
  /// (SolverOptions::scene or self_collision; +inf when no pair is checked), NaN otherwise.
  double clearance = 0;
  /// The smallest SolverOptions::constraints value g(q) (>= 0: all met), NaN without constraints.
  double constraint_value = 0;
  double elapsed = 0;          ///< wall-clock seconds
  Eigen::VectorXd step;        ///< per-joint step of the last exploration of the returned start (pattern search)
};

/// How the caller can end one solve in progress (the last argument of Solver::solve). It belongs
/// to that call alone: nothing of it stays in the Solver, so a second, rejected call on the same
/// Solver cannot touch it. Everything it points to must outlive the call; nothing is owned.
struct SolveControl {
  /// A flag another thread may set to end the solve at its next iteration with
  /// Status::Interrupted; nullptr for none.
  const std::atomic<bool>* stop = nullptr;
  /// A function the solving thread itself calls with poll_context every poll_interval seconds
  /// of the solve (at an iteration boundary, before `stop` is read), e.g. to check for Ctrl-C and
  /// set the stop flag; a solve shorter than poll_interval never calls it. nullptr for none.
  void (*poll)(void* context) = nullptr;
  void* poll_context = nullptr;
  double poll_interval = 0.01;  ///< s
};

/// Direct-search IK solver for one robot. Owns its workspace (allocated in the constructor);
/// solve() allocates nothing except in the by-value overload's result. Not thread-safe: use
/// one Solver per thread (the Robot may be shared); a solve that overlaps another on the same
/// Solver throws InvalidArgument instead of racing on the workspace.
class Solver {
 public:
  /// @throws InvalidArgument on invalid options (non-positive tolerance, contraction outside (0, 1),
  ///         expansion < 1, a tree pattern above its joint count limit, ExactCoordinate without the
  ///         squared error, negative budgets, ...), and on an objective other than First for a
  ///         coupled robot with a coordinate that drives several links.
  /// Coupled robots (docs/search.md, "Coupled joints"). One whose coordinates each drive one link
  /// (a mimic joint whose master is not on the chain) is searched in link coordinates
  /// theta = m q + b, an affine change of variable per coordinate with the limits mapped: the
  /// same problem, so every mode works unchanged and q is mapped back at the end; the steps and
  /// the resolution are then in link units (|m| times those of q), and Objective::Distance and
  /// Manipulability are measured in link coordinates. One with a coordinate that drives several
  /// links (a mimic joint whose master is on the chain) is searched by a value-only Hooke–Jeeves
  /// search in q over full forward passes, with random restarts (pattern, decision, search_step
  /// and strategy do not apply to it).
  Solver(std::shared_ptr<const Robot> robot, const SolverOptions& options = SolverOptions());
  /// The same for a Robot held by value: the Solver keeps its own copy.
  Solver(const Robot& robot, const SolverOptions& options = SolverOptions());
  /// A copy has its own workspace (allocated here) and starts idle; a moved-from Solver may only
  /// be assigned to or destroyed.
  Solver(const Solver& other);
  Solver(Solver&& other) noexcept;
  Solver& operator=(const Solver& other);
  Solver& operator=(Solver&& other) noexcept;
  ~Solver();

  /// Solves for the flange pose target (world frame) from seed (size n, within limits). control
  /// (optional) lets the caller stop the solve in progress (SolveControl).
  /// @throws InvalidArgument on a wrong-size, non-finite or out-of-limits seed.
  SolveResult solve(const Transform& target, const Eigen::Ref<const Eigen::VectorXd>& seed,
                    const SolveControl& control = SolveControl());
  /// As above, from the mid-point of the limits.
  SolveResult solve(const Transform& target);
  /// Fills a preallocated result (result.q and result.step of size n): no allocation at all.
  void solve(const Transform& target, const Eigen::Ref<const Eigen::VectorXd>& seed, SolveResult& result,
             const SolveControl& control = SolveControl());
  /// The same for any task (a pose target T is Task::pose(T)); success = task.satisfied(),
  /// position_error / orientation_error = task.errors() of the returned q.
  SolveResult solve(const Task& task, const Eigen::Ref<const Eigen::VectorXd>& seed,
                    const SolveControl& control = SolveControl());
  SolveResult solve(const Task& task);
  void solve(const Task& task, const Eigen::Ref<const Eigen::VectorXd>& seed, SolveResult& result,
             const SolveControl& control = SolveControl());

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
  struct Impl;  ///< the workspace and the search's parts (search.cpp), allocated once here
  /// Fills result for a task beyond the robot's reach (Status::OutOfReach) without searching.
  void report_out_of_reach(const detail::SearchRun& run, const Task& task, SolveResult& result) const;
  /// Fills result.clearance and result.constraint_value at q.
  void report_value_goals(const Eigen::VectorXd& q, SolveResult& result);
  std::shared_ptr<const Robot> robot_;
  /// The robot the search runs on: robot_ itself, or for a coupled robot whose coordinates each
  /// drive one link the same chain in link coordinates theta = m q + b, limits mapped (search.cpp).
  std::shared_ptr<const Robot> search_robot_;
  SolverOptions options_;
  double c_ = 0.2;
  std::unique_ptr<Impl> impl_;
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
