#pragma once
/// @file search/search_run.hpp
/// Internal: the state one solve shares among the parts of the search (the start strategy, the
/// local searches, the objective refinement): the task and its tolerance tests, the budget, the
/// current point and the counters. Not part of the API.

#include <Eigen/Core>
#include <atomic>
#include <chrono>
#include <limits>
#include <optional>
#include <vector>

#include "search/error_target.hpp"
#include "search/search_step.hpp"
#include "search/search_workspace.hpp"
#include "directik/robot.hpp"
#include "directik/search.hpp"
#include "directik/solver_options.hpp"
#include "directik/task.hpp"

namespace directik::detail {

using Clock = std::chrono::steady_clock;

/// One solve's state: its task, budget and counters, and the current start (the first, a
/// restart, an annealing move or a refinement trial), which begin_start resets. Holds
/// references to buffers allocated by the Solver: building one allocates nothing.
class SearchRun {
 public:
  /// `q` is the current point (size n), `history` the progress window (size stall_iterations).
  SearchRun(const Robot& robot, const SolverOptions& options, double c, double characteristic_length,
            const SolveControl& control, const Task& task, SearchWorkspace& ws, Eigen::VectorXd& q,
            std::vector<double>& history);

  const Robot& robot;
  const SolverOptions& options;
  SearchWorkspace& ws;
  Eigen::VectorXd& q;            ///< the current point
  std::vector<double>& history;  ///< exact-coordinate progress window, one slot per iteration
  const Task& task;
  ErrorTarget error_target;
  double characteristic_length;  ///< sum of the link offsets and the tool offset (m)
  PointError e;                  ///< error at q
  long iterations = 0;           ///< over all starts
  long model_steps = 0;          ///< accepted SEARCH steps, over all starts
  double goal = 0;               ///< squared error below which the tolerance is surely met

  // The current start.
  ModelStepState model;       ///< the SEARCH step's damping and secant model
  bool model_phase = false;   ///< the SEARCH step runs once a sweep no longer cuts the error fast
  long start_first_iteration = 0;  ///< iterations when this start began
  long start_evaluations = 0;      ///< ws.evaluations when this start began
  long start_iteration_cap = std::numeric_limits<long>::max();  ///< iterations per start (objective refinement)

  /// Iterations of the current start (every pattern counts them in iterations).
  long start_iterations() const { return iterations - start_first_iteration; }
  /// Begins a new start (a restart, an annealing move or a refinement trial): its counters and
  /// the SEARCH step's state back to their initial values; cap bounds its iterations.
  void begin_start(long cap = std::numeric_limits<long>::max());
  /// The budget that is spent (evaluations, iterations, time, or the stop flag), or none while
  /// the search may go on. Calls the poll hook when its interval has passed.
  std::optional<Status> budget_spent() const;
  /// Whether q (with error e) meets the task at the tolerance.
  bool converged(const PointError& e, const Eigen::VectorXd& q) const;
  /// Seconds since the solve began.
  double elapsed() const;

 private:
  SolveControl control_;
  Clock::time_point began_;
  mutable Clock::time_point next_poll_;
  double tolerance_ = 0;
  double pos_sq_tol_ = 0, rot_sq_tol_ = 0;
  double pos_sq_out_ = 0, rot_sq_out_ = 0;  ///< at or above these the task is surely not met
};

/// Uniform double in [0, 1) from the top 53 bits: the same on every platform (unlike
/// std::uniform_real_distribution, whose algorithm is implementation-defined).
template <class Rng>
double uniform01(Rng& rng) {
  return static_cast<double>(rng() >> 11) * 0x1.0p-53;
}

}  // namespace directik::detail
