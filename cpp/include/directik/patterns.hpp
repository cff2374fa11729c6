#pragma once
/// @file patterns.hpp
/// Exploration patterns about a base point (source §3.2.2): the hypercube of joint-level
/// perturbations — simple (faces, 2n trials), factorial (vertices, 2^n), exhaustive (all,
/// 3^n - 1) — and the exact-coordinate pattern (each joint moved to the exact best value
/// along it, from the closed form of the error along one joint). Trials never leave the joint
/// limits (clamped); continuous joints wrap to (-pi, pi]. The explorations themselves are
/// internal (cpp/src/search/exploration.hpp).

namespace directik {

/// Exploration pattern of the direct search.
enum class Pattern {
  Simple,           ///< one joint at a time, +-step: 2n trials
  Factorial,        ///< every joint perturbed, all sign combinations: 2^n trials
  Exhaustive,       ///< all combinations of -, 0, +: 3^n - 1 trials (finds a local minimum at the step)
  ExactCoordinate,  ///< each joint in turn to its exact best value (closed form): n trials, no step
};

/// Number of trial points of one full exploration (Simple 2n, Factorial 2^n, Exhaustive 3^n - 1,
/// ExactCoordinate n).
long trials_per_exploration(Pattern pattern, int n);

/// Largest joint count accepted for the tree patterns (2^16 and 3^10 - 1 trials per exploration).
constexpr int max_factorial_dof = 16;
constexpr int max_exhaustive_dof = 10;

}  // namespace directik
