#pragma once
/// @file robot/collision_access.hpp
/// Internal: a distance query on the frames that the last Robot::distance call with the same
/// workspace placed (defined in collision/robot_collision.cpp). Not part of the API.

#include <limits>

#include "directik/robot.hpp"

namespace directik::detail {

struct CollisionAccess {
  /// Robot::distance(q, scene, self_collision, ws, cap) where q is the configuration of the last
  /// distance call made with ws on this robot (its link frames and broad-phase spheres are still
  /// in ws): no checks of q or ws, no forward kinematics, only the distance phase. The caller
  /// guarantees both (the value-only goals: SolveResult::clearance at the point the search
  /// checked last).
  static double placed_distance(const Robot& robot, const Scene* scene, bool self_collision, CollisionWorkspace& ws,
                                double cap = std::numeric_limits<double>::infinity());
};

}  // namespace directik::detail
