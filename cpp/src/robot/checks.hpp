#pragma once
/// @file robot/checks.hpp
/// Checks of a Robot's inputs that the layers above share (internal). The seed check of
/// solve_batch and solve_path: the rule Solver::solve applies to its seed (finite, of size n,
/// every joint within its limits to kSeedLimitSlack), checked before any solve so that a bad
/// seed is reported with its index and nothing has been solved yet; the error for dynamics on a
/// robot without link inertias.

#include <Eigen/Core>
#include <string>

#include "directik/error.hpp"
#include "directik/robot.hpp"

namespace directik::detail {

/// How far outside its limits a seed joint may lie (round-off in limits read from a file): the
/// slack of Solver::solve's seed check.
inline constexpr double kSeedLimitSlack = 1e-12;

/// Throws MissingData naming the robot and why its inertias are unusable (robot.cpp).
[[noreturn]] void throw_missing_inertias(const Robot& robot);

/// Throws InvalidArgument("<what>: expected joint i within [lo, hi], got v") for the first joint
/// (1-based, as Solver::solve reports it) outside its limits by more than kSeedLimitSlack, and for
/// a wrong size or a non-finite value. The limits print as NumberFormat::Short, v as
/// NumberFormat::Exact: v may lie past a limit by less than Short's six digits show.
inline void check_seed(const Robot& robot, const Eigen::Ref<const Eigen::VectorXd>& seed, const std::string& what) {
  robot.check_configuration(seed, what.c_str());
  for (int i = 0; i < robot.dof(); ++i) {
    const double lo = robot.lower()[i], hi = robot.upper()[i];
    if (seed[i] < lo - kSeedLimitSlack || seed[i] > hi + kSeedLimitSlack) {
      throw InvalidArgument(what + ": expected joint " + std::to_string(i + 1) + " within [" + format_number(lo) +
                            ", " + format_number(hi) + "], got " + format_number(seed[i], NumberFormat::Exact));
    }
  }
}

}  // namespace directik::detail
