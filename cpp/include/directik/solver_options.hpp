#pragma once
/// @file solver_options.hpp
/// The options of the direct-search solver (search.hpp) and the enums they choose among, grouped
/// by the part of the search they configure: the local search, the step control of the tree
/// patterns, termination, the start strategy and the objective refinement.

#include <Eigen/Core>
#include <cstdint>
#include <functional>
#include <memory>
#include <vector>

#include "directik/error_function.hpp"
#include "directik/patterns.hpp"

namespace directik {

class Scene;  // collision.hpp

/// A goal the solver knows only by its values at q (a user's cost, a constraint): it neither
/// assumes nor estimates derivatives of it. Called on the solving thread; q has dof() entries and
/// lies within the limits. An exception it throws ends the solve and propagates to the caller.
using ValueFunction = std::function<double(const Eigen::Ref<const Eigen::VectorXd>& q)>;

/// Decision rule choosing the next base point from the trials (source §3.2.3).
enum class Decision {
  SteepestDescent,  ///< evaluate every trial, move to the best
  Opportunistic,    ///< move to the first trial that lowers the error
  PatternMove,      ///< Hooke & Jeeves (1961): repeat a successful move while it pays
};

/// The SEARCH step of the exact-coordinate search (Torczon's search/poll framework): a trial
/// point proposed by a quadratic model of the squared error, accepted only if its error is
/// lower; when it fails the POLL step (the coordinate sweeps of the pattern) runs. GaussNewton,
/// Curvature and Secant evaluate the error's derivatives: its slopes dE/dq_i (the residual
/// dotted with the derivative of the flange pose along joint i, i.e. with Jacobian column i,
/// held as 3-vectors, never assembled into a 6 x n matrix) and a model of its Hessian
/// (cpp/src/search/error_model.hpp); the step solves (H + lambda diag|H|) s = -g, n x n, by
/// Cholesky. Measured (docs/search.md, "The SEARCH step: designs compared"), GaussNewton is the
/// fastest of the three on the peer and stress protocols.
enum class SearchStep {
  Off,          ///< poll only: exact coordinate sweeps and the decision's move; no derivative evaluated
  Curvature,    ///< damped Newton step: gradient and exact Hessian of E, from one forward pass
  Secant,       ///< quasi-Newton step: gradient and exact curvatures H_ii each step, BFGS-updated (1 pass)
  GaussNewton,  ///< damped Gauss-Newton step (the default): gradient and the Hessian's first-derivative part (1 pass)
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
  Function,        ///< smallest SolverOptions::objective_function(q): a user's cost, used by its values only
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
  LocalMinimum,   ///< not reached: impasse, no trial better at the step resolution, on every start tried
  Stalled,        ///< not reached: on every start tried, the error fell too slowly to reach the tolerance within the budget
  MaxEvaluations, ///< not reached: evaluation budget spent
  MaxIterations,  ///< not reached: iteration budget spent
  TimeLimit,      ///< not reached: wall-clock budget spent
  Interrupted,    ///< not reached: stopped through the stop flag (SolveControl), e.g. on Ctrl-C
  /// Out of reach, decided before any search: the target position is farther from
  /// Robot::reach_center() than Robot::reach_radius() plus what the tolerance allows
  /// (sqrt(3) (tolerance + position bound)), so no configuration can meet it.
  OutOfReach,
  /// Reached, but only in collision: the returned q meets the task and its clearance
  /// (SolveResult::clearance) is below SolverOptions::clearance; no configuration that meets the
  /// task and is clear was found within the budget.
  InCollision,
  /// Reached, but only violating a constraint: the returned q meets the task (and is clear of
  /// collisions when they are checked) but some SolverOptions::constraints g has g(q) < 0; no
  /// feasible configuration was found within the budget.
  ConstraintViolated,
};

/// Largest SolverOptions::stall_iterations: the Solver keeps that many past errors, so the bound
/// is a bound on what one option value can allocate (800 kB).
constexpr int max_stall_iterations = 100000;

/// Solver options. Defaults were chosen on the peer protocol (see README / benchmarks). The
/// fields are flat (the Python keywords and pickles use these names); the sections say which
/// part of the search reads them.
struct SolverOptions {
  // --- What is minimised, and when it counts as solved ---------------------------------------
  ErrorFunction error_function = ErrorFunction::Squared; ///< error function (ExactCoordinate needs Squared)
  /// c of eq. 3.47 (m per rad); <= 0 picks the automatic value auto_c_factor * characteristic
  /// length (sum of link offsets and the tool offset).
  double orientation_scale = 0.0;
  /// Success: every component of p - p_target (m, base frame) and of the rotation vector of
  /// R_target^T R (rad) strictly below tolerance (within_tolerance in error_function.hpp).
  double tolerance = 1e-6;

  // --- Local search: exploration pattern and decision ----------------------------------------
  Pattern pattern = Pattern::ExactCoordinate;   ///< exploration pattern
  Decision decision = Decision::PatternMove;    ///< decision rule
  /// SEARCH step of the exact-coordinate search (the tree patterns are the source's pure polls).
  SearchStep search_step = SearchStep::GaussNewton;
  /// Each start begins with sweeps alone (cheap while they cut the error fast); the SEARCH step
  /// joins from the first iteration that lowers the error by less than this factor
  /// (0: from the second iteration on; 1: only once an iteration makes no progress at all).
  double search_switch = 0.3;

  // --- Local search: step control of the tree patterns (Simple, Factorial, Exhaustive) -------
  double initial_step = 0.25;      ///< first step h (rad; multiplied by the joint scale factor)
  double contraction = 0.5;        ///< h <- contraction * h after an exploration without improvement (0 < . < 1)
  double expansion = 1.0;          ///< h <- min(expansion * h, initial_step) after an improvement (>= 1; 1 = off)
  JointScaling scaling = JointScaling::LeverArm;  ///< per-joint scale factors of the step
  int max_scale_adaptations = 2;   ///< times the scale factors are recomputed at an impasse before giving up
  double resolution = 1e-10;       ///< stop (LocalMinimum) when h falls below it (rad / m)

  // --- Local search: when a start ends ---------------------------------------------------------
  /// Exact-coordinate progress test, over the last stall_iterations iterations: restart (Stalled)
  /// when the error fell by less than stall_factor, or when at the rate observed reaching the
  /// tolerance would take more evaluations than are left (of max_evaluations, and of max_time at
  /// Solver::nominal_evaluation_rate) or more iterations than are left. A start converging, even
  /// slowly, within the budget is never restarted. Counts, not clocks: the same on any machine.
  int stall_iterations = 8;         ///< 1 to max_stall_iterations (the Solver keeps a window of this many errors)
  double stall_factor = 0.999;

  // --- Budget over the whole solve -------------------------------------------------------------
  long max_evaluations = 100000000;  ///< evaluation budget over all starts
  long max_iterations = 100000000;   ///< iteration budget over all starts
  double max_time = 0.02;          ///< wall-clock budget (s)

  // --- Start strategy: what follows a start that ends at a local minimum or stalls -------------
  int max_restarts = 1000;         ///< new starts allowed after the first (random restarts or annealing moves)
  Strategy strategy = Strategy::Restarts;  ///< how a new start is chosen
  double annealing_step = 0.3;     ///< Annealing: largest move, as a fraction of each joint's range
  double annealing_cooling = 0.8;  ///< Annealing: temperature factor per new start
  std::uint64_t rng_seed = 0;      ///< seed of the restart generator (same seed -> same result)

  // --- Objective refinement: what the remaining freedom is used for ----------------------------
  Objective objective = Objective::First;  ///< what the remaining freedom is used for
  Eigen::VectorXd objective_weights;       ///< Distance: per-joint weights w_i >= 0 (empty: all 1)
  ValueFunction objective_function;        ///< Function: the cost minimised (required by it, unused otherwise)
  /// Further starts screened before the refinement: each is solved to the task (and made
  /// feasible), the objective is evaluated once there, and the refinement runs from the lowest
  /// cost found (the first solution included); for Function, from each of the 4 lowest distinct
  /// ones, the best kept. 0 refines the first solution only. -1 (the default): 16 for Distance
  /// (half of them near the seed) and Manipulability, 0 for JointCentering and Function. Nothing
  /// tells the search on which branch of the self-motion an objective is best (docs/search.md,
  /// "Tasks and objectives").
  int objective_starts = -1;
  // --- Value-only goals: collisions and constraints (docs/search.md, "Goals known by their values") ---
  /// Success also needs the returned q to be feasible: clear of collisions (when scene or
  /// self_collision is set: Robot::distance(q) >= clearance) and g(q) >= 0 for every constraint.
  std::shared_ptr<const Scene> scene;      ///< obstacles in the base frame; null: none
  bool self_collision = false;             ///< also check the robot's links against each other
  double clearance = 0.0;                  ///< m: the distance a clear configuration keeps (>= 0)
  std::vector<ValueFunction> constraints;  ///< feasible when g(q) >= 0 for each g
};

}  // namespace directik
