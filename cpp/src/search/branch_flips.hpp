#pragma once
/// @file search/branch_flips.hpp
/// Internal: the exact triple flips of a chain. On three consecutive revolute axes through one
/// point (a spherical shoulder, elbow or wrist) (q_j + pi, -q_{j+1}, q_{j+2} + pi) leaves the
/// forward kinematics unchanged, so every solution has images on the other branches that need no
/// search (solve_all.py, "Branch structure", finds the general sign-and-shift maps). Found once per
/// Solver by ValueGoals, used by its constraints and by the user objective's screen. Not part of the API.

#include <Eigen/Core>
#include <vector>

#include "directik/robot.hpp"

namespace directik::detail {

class BranchFlips {
 public:
  BranchFlips() = default;
  /// The flips of robot, each candidate tested on three fixed configurations (revolute joints
  /// uniform in [-pi, pi]) to 1e-9 in R and p: 6 forward kinematics per candidate. None unless
  /// `find` (the callers that use no image skip the cost).
  BranchFlips(const Robot& robot, bool find);

  /// Masks 1 .. images() - 1 select the non-empty combinations of the flips.
  unsigned images() const { return 1u << count_; }
  /// The image of q under the flips of the bits of mask into out, each joint back within its
  /// limits (wrapped when continuous, else the twin q + 2 pi k nearest above the lower limit);
  /// false when a joint has no twin within them.
  bool image(const Robot& robot, const std::vector<char>& continuous, const Eigen::VectorXd& q, unsigned mask,
             Eigen::VectorXd& out) const;

 private:
  static constexpr int kMaxFlips = 4;
  int first_[kMaxFlips] = {};  ///< the first joint j of each flip
  int count_ = 0;
};

}  // namespace directik::detail
