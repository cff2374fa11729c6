#pragma once
/// @file solve_all.hpp
/// The search loop of directik.solve_all (python/directik/solve_all.py, whose docstring states
/// the method): many short solves of one pose target from deterministic starts, each result
/// verified and sorted into classes modulo 2π, the exact solution maps applied to every new
/// class, stopped by the count bound of the arm class or by a Good–Turing estimate. Placing
/// the classes within the limits (their 2π twins) and the final check stay in Python.

#include <Eigen/Core>
#include <cstdint>
#include <memory>
#include <vector>

#include "directik/robot.hpp"
#include "directik/search.hpp"
#include "directik/solver_options.hpp"
#include "directik/transform.hpp"

namespace directik {

/// q -> sign ⊙ q + shift, a map that leaves the robot's FK unchanged (sign_j = ±1, shift_j a
/// multiple of π): it maps every solution of a target to a solution.
struct SolutionMap {
  Eigen::VectorXd sign;
  Eigen::VectorXd shift;
};

/// Settings of solve_all_classes (the Python wrapper validates them and fills the defaults).
struct SolveAllSettings {
  double separation = 1e-3;  ///< classes differ by more than this on some joint, modulo 2π (rad or m)
  long max_starts = 384;     ///< local solves, the seed's included
  long patience = 0;         ///< > 0: stop after this many consecutive starts without a new class
  bool estimate = true;      ///< stop="estimate": the count bound or the Good–Turing rule
  int count_bound = 0;       ///< classes modulo 2π the arm class can have; 0 when unknown
  double max_time = 0.05;    ///< wall clock of the loop (s), checked before each start
  std::uint64_t rng_seed = 0;
  int round_size = 8;        ///< starts per Latin-hypercube round
  double polish_tolerance = 1e-12;
  std::vector<SolutionMap> maps;
  /// Branch flips (not exact): each applied to every new class gives a start, queued ahead of the
  /// Latin-hypercube starts (a start there tends to converge to another branch's solution).
  std::vector<SolutionMap> flips;
  Eigen::VectorXd start_lo, start_hi;  ///< the box the starts are drawn from
  /// Ctrl-C and the like: handed to every solve, and polled between starts every
  /// control->poll_interval s; the loop ends once *control->stop is set.
  const SolveControl* control = nullptr;
};

struct SolveAllClasses {
  Eigen::MatrixXd classes;  ///< (k, n): one row per class, revolute joints in [-π, π)
  std::vector<int> orbit;   ///< orbit index of each class (a class and its map images)
  std::vector<long> hits;   ///< random starts (seed, Latin hypercube) that found each orbit
  long starts = 0;          ///< local solves run, the seed's included
  bool timed_out = false;   ///< ended by max_time
  bool stopped = false;     ///< ended by the control's stop flag
};

/// Every class placed within the limits of `robot` as directik.solve_all returns them: each
/// revolute joint with both limits finite takes every q_j + 2πk within them (ascending k, the
/// first joint varying slowest), the others keep the class's value; rows not within the limits
/// or not within `tolerance` of `target` (as solve_all_classes checks) are dropped; sorted by the
/// distance to `seed` (Euclidean, continuous joints wrapped; ties in class order). Returns false
/// and leaves `rows` empty when that is not the whole answer: a limited revolute joint with one
/// limit only, a range beyond 64 turns, or a class with more than `max_twins` placements (the
/// caller then places them itself, nearest turns first).
bool place_classes(const Robot& robot, const Eigen::Ref<const Eigen::MatrixXd>& classes, const Transform& target,
                   double tolerance, const Eigen::Ref<const Eigen::VectorXd>& seed, long max_twins, Eigen::MatrixXd& rows);

/// The classes of solutions of `target`: the first start is `seed` on `robot` (which validates
/// it and the options), every later one a Latin-hypercube start on `free` (the robot with its
/// revolute limits removed; the same FK). A result counts when every pose-error component
/// (position, m; rotation vector of R_target^T R, rad) is below options.tolerance.
/// @throws InvalidArgument for a seed of the wrong size, outside the limits, or bad options.
SolveAllClasses solve_all_classes(const std::shared_ptr<const Robot>& robot, const std::shared_ptr<const Robot>& free,
                                  const SolverOptions& options,
                                  const Transform& target, const Eigen::Ref<const Eigen::VectorXd>& seed,
                                  const SolveAllSettings& settings);

}  // namespace directik
