#pragma once
/// @file batch.hpp
/// Many independent IK solves on a pool of threads, one Solver (and so one workspace) per
/// thread. Results are identical to solving the targets one after another with the same
/// options: every solve reseeds its restart generator from options.rng_seed, and results are
/// stored by target index, whatever thread ran them. (A solve that hits options.max_time
/// depends on the machine's speed, in a batch as anywhere.)

#include <Eigen/Core>
#include <atomic>
#include <functional>
#include <memory>
#include <vector>

#include "directik/kinematics.hpp"
#include "directik/search.hpp"

namespace directik {

/// Per-target outcomes of solve_batch, as arrays.
struct BatchResult {
  RowMatrixXd q;                       ///< (N, n) best joint vectors
  std::vector<unsigned char> success;  ///< (N) 1 = converged
  std::vector<Status> status;          ///< (N)
  Eigen::VectorXd position_error;      ///< (N) m
  Eigen::VectorXd orientation_error;   ///< (N) rad
  Eigen::VectorXd elapsed;             ///< (N) s, per solve
  std::vector<long> evaluations;       ///< (N)
  std::vector<int> restarts;           ///< (N)

  /// Sizes every array for N targets of n joints.
  void resize(long N, int n);
  /// Stores the outcome of target k.
  void store(long k, const SolveResult& r);
};

/// Cooperative control of a long solve_batch / solve_path, shared with the caller: stop it from
/// any thread, watch its progress, or have the calling thread run a check every poll_interval
/// (the Python bindings check for Ctrl-C there). Every solve watches `stop` (SolveControl), so
/// solves in progress end at their next iteration (Interrupted).
struct BatchControl {
  /// Set from any thread to stop: no further target is started, the threads are joined and the
  /// call throws Interrupted (unless every target had already been solved).
  std::atomic<bool> stop{false};
  /// Targets solved so far (read from any thread while the call runs).
  std::atomic<long> done{0};
  /// Called on the calling thread about every poll_interval seconds while the call runs (during
  /// and after its own solves, and while it waits for the pool); returning false stops the call
  /// as stop does.
  std::function<bool()> poll;
  double poll_interval = 0.01;  ///< s
};

/// Solves N targets. seeds: (N, n) or empty (then every solve starts at the mid-point of the
/// limits). threads <= 0 means std::thread::hardware_concurrency(); at most 4 per core and one per
/// target are started. control (optional) stops it early and reports progress (see BatchControl).
/// @throws InvalidArgument on a null robot, invalid options, a wrong-shaped seed matrix or a seed
///         that is non-finite or outside the limits by more than Solver's 1e-12 (all checked
///         before any thread starts).
/// @throws Interrupted when control stopped it before every target was solved.
BatchResult solve_batch(const std::shared_ptr<const Robot>& robot, const SolverOptions& options,
                        const std::vector<Transform>& targets, const Eigen::Ref<const RowMatrixXd>& seeds,
                        int threads = 0, BatchControl* control = nullptr);
/// The same for any tasks (task.hpp); a pose target T is Task::pose(T).
BatchResult solve_batch(const std::shared_ptr<const Robot>& robot, const SolverOptions& options,
                        const std::vector<Task>& tasks, const Eigen::Ref<const RowMatrixXd>& seeds,
                        int threads = 0, BatchControl* control = nullptr);

/// Number of threads solve_batch uses for a request (threads <= 0 -> all cores; at most 4 per core
/// and at most one per job).
int batch_thread_count(int threads, long jobs);

}  // namespace directik
