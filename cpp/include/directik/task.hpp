#pragma once
/// @file task.hpp
/// What the flange must achieve: a full pose (optionally with per-component slack, TRAC-IK's
/// bounds), a position only, or a position and one pointing axis. Every solver entry point that
/// takes a target pose also takes a Task; a pose T means Task::pose(T).

#include "directik/error_function.hpp"
#include "directik/transform.hpp"

#include <vector>

namespace directik {

class Task {
 public:
  enum class Kind {
    Pose,      ///< the flange pose (with optional bounds)
    Position,  ///< the flange origin at a point; orientation free
    Pointing,  ///< the flange origin at a point and a flange axis along a direction; rotation about it free
  };

  /// The full pose. bounds = allowed slack per error component in the target frame
  /// [x, y, z, rx, ry, rz] (m, rad; >= 0). A rotation bound may be +inf: one free rotation
  /// axis (e.g. [0, 0, 0, 0, 0, inf] leaves the rotation about the target's z axis free), or
  /// all three (the orientation is free). Free position components are not supported.
  /// @throws InvalidArgument on non-finite targets, negative/NaN bounds, +inf position bounds
  ///         or exactly two free rotation axes.
  static Task pose(const Transform& target, const Vector6& bounds = Vector6::Zero());
  /// The flange origin at p (base frame); orientation free.
  static Task position(const Vector3& p);
  /// The flange origin at p and the flange's axis (flange frame) parallel to direction (base
  /// frame), both normalised; free rotation about it (5-D).
  /// @throws InvalidArgument on non-finite input or a zero-length axis or direction.
  static Task pointing(const Vector3& p, const Vector3& direction, const Vector3& axis = Vector3::UnitZ());

  Kind kind() const { return kind_; }
  /// Pose: the target pose; Position/Pointing: the point in target().p (target().R = identity).
  const Transform& target() const { return target_; }
  const Vector6& bounds() const { return bounds_; }
  const Vector3& axis() const { return axis_; }
  const Vector3& direction() const { return direction_; }

  /// Pose with exactly one free rotation axis: its index in the target frame (0 x, 1 y, 2 z);
  /// -1 otherwise.
  int free_axis() const { return free_axis_; }
  /// Pose whose three rotation bounds are +inf: the orientation is free.
  bool orientation_free() const { return orientation_free_; }
  /// Every constrained component of the error of flange pose T strictly below tolerance plus
  /// its bound. Pose without bounds: p - p_target (base frame) and the rotation vector of
  /// R_target^T R (within_tolerance); with bounds: both in the target frame, and with a free
  /// rotation axis the tilt of that axis in place of the rotation vector; Position: p - p_target;
  /// Pointing: p - p_target and the angle between R axis and direction.
  bool satisfied(const Transform& T, double tolerance) const;
  /// Achieved errors of the constrained components: position (m, distance) and orientation
  /// (rad: the rotation angle; the tilt of the free axis; the pointing angle; 0 for Position).
  PoseError errors(const Transform& T) const;
  /// Largest bound on a position / on a rotation component that is not free (0 without bounds).
  double position_slack() const { return position_slack_; }
  double rotation_slack() const { return rotation_slack_; }

 private:
  Kind kind_ = Kind::Pose;
  Transform target_ = Transform::identity();
  Vector6 bounds_ = Vector6::Zero();
  Vector3 axis_ = Vector3::UnitZ(), direction_ = Vector3::UnitZ();
  int free_axis_ = -1;  ///< Pose with one free rotation axis: its index (0, 1, 2)
  bool bounded_ = false;
  bool orientation_free_ = false;
  double position_slack_ = 0.0, rotation_slack_ = 0.0;
};

/// Task::pose(T) for every pose (what the pose-array entry points solve).
std::vector<Task> pose_tasks(const std::vector<Transform>& poses);

}  // namespace directik
