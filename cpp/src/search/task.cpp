#include "directik/task.hpp"

#include <cmath>
#include <cstdio>
#include <limits>
#include <string>

#include "search/error_target.hpp"
#include "directik/error.hpp"

namespace directik {

namespace {

std::string g(double v) { return detail::format_number(v); }

Vector3 unit(const Vector3& v, const char* what) {
  detail::check_finite(what, v.data(), 3);
  const double n = v.norm();
  if (!(n > 1e-12)) throw InvalidArgument(std::string(what) + ": expected a non-zero vector, got length " + g(n));
  return std::abs(n - 1.0) <= 4e-16 ? v : Vector3(v / n);  // unit to rounding: kept as given (idempotent)
}

/// Rotation vector of a rotation matrix (angle times unit axis), robust near 0.
Vector3 rotation_vector(const Matrix3& R) {
  const Vector3 w(R(2, 1) - R(1, 2), R(0, 2) - R(2, 0), R(1, 0) - R(0, 1));
  const double s = 0.5 * w.norm(), c = 0.5 * (R.trace() - 1.0);
  const double angle = std::atan2(s, c);
  return s > 1e-12 ? Vector3(w * (0.5 * angle / s)) : Vector3(0.5 * w);
}

/// Tilt of unit axis e_k carried to y (both in the same frame): the rotation vector of the
/// shortest rotation taking e_k to y (its k component is 0).
Vector3 tilt(int k, const Vector3& y) {
  const Vector3 e = Vector3::Unit(k);
  const Vector3 cr = e.cross(y);
  const double s = cr.norm(), angle = std::atan2(s, e.dot(y));
  return s > 1e-300 ? Vector3(cr * (angle / s)) : Vector3::Zero();
}

}  // namespace

Task Task::pose(const Transform& target, const Vector6& bounds) {
  detail::check_finite("target", target.R.data(), 9);
  detail::check_finite("target", target.p.data(), 3);
  Task t;
  t.kind_ = Kind::Pose;
  t.target_ = target;
  int free_rot = 0;
  for (int k = 0; k < 6; ++k) {
    const double b = bounds[k];
    if (std::isnan(b) || b < 0) {
      throw InvalidArgument("bounds: expected values >= 0 (inf = free), got " + g(b) + " at component " +
                            std::to_string(k));
    }
    if (std::isinf(b)) {
      if (k < 3) {
        throw InvalidArgument("bounds: free position components are not supported (component " + std::to_string(k) +
                              " is inf); give a finite slack, or use Task.position / Task.pointing");
      }
      ++free_rot;
      t.free_axis_ = k - 3;
    } else if (k < 3) {
      t.position_slack_ = std::max(t.position_slack_, b);
    } else {
      t.rotation_slack_ = std::max(t.rotation_slack_, b);
    }
  }
  if (free_rot == 2) {
    throw InvalidArgument("bounds: expected 0, 1 or 3 free rotation components, got 2 (one constrained rotation "
                          "component alone is not supported)");
  }
  t.orientation_free_ = free_rot == 3;
  if (free_rot != 1) t.free_axis_ = -1;
  if (t.free_axis_ >= 0) {
    t.axis_ = Vector3::Unit(t.free_axis_);
    t.direction_ = target.R.col(t.free_axis_);
  }
  t.bounds_ = bounds;
  t.bounded_ = bounds.cwiseAbs().maxCoeff() > 0;
  return t;
}

Task Task::position(const Vector3& p) {
  detail::check_finite("position", p.data(), 3);
  Task t;
  t.kind_ = Kind::Position;
  t.target_.p = p;
  return t;
}

Task Task::pointing(const Vector3& p, const Vector3& direction, const Vector3& axis) {
  detail::check_finite("position", p.data(), 3);
  Task t;
  t.kind_ = Kind::Pointing;
  t.target_.p = p;
  t.direction_ = unit(direction, "direction");
  t.axis_ = unit(axis, "axis");
  return t;
}

detail::ErrorTarget detail::error_target(const Task& task, ErrorFunction function, double c) {
  detail::ErrorTarget o{task.target(), function, c};
  if (task.kind() == Task::Kind::Position || task.orientation_free()) {
    o.goal = detail::Goal::Position;
  } else if (task.kind() == Task::Kind::Pointing || task.free_axis() >= 0) {
    o.goal = detail::Goal::Pointing;
    o.axis = task.axis();
    o.direction = task.direction();
  }
  return o;
}

bool Task::satisfied(const Transform& T, double tolerance) const {
  const Vector3 dp = T.p - target_.p;
  switch (kind_) {
    case Kind::Position:
      return dp.cwiseAbs().maxCoeff() < tolerance;
    case Kind::Pointing: {
      const Vector3 x = T.R * axis_;
      return dp.cwiseAbs().maxCoeff() < tolerance && std::atan2(x.cross(direction_).norm(), x.dot(direction_)) < tolerance;
    }
    case Kind::Pose:
      break;
  }
  if (!bounded_) return within_tolerance(T, target_, tolerance);
  const Vector3 e_p = target_.R.transpose() * dp;
  for (int k = 0; k < 3; ++k) {
    if (!(std::abs(e_p[k]) < tolerance + bounds_[k])) return false;
  }
  if (orientation_free_) return true;
  const Matrix3 Rr = target_.R.transpose() * T.R;
  const Vector3 e_r = free_axis_ >= 0 ? tilt(free_axis_, Rr.col(free_axis_)) : rotation_vector(Rr);
  for (int k = 0; k < 3; ++k) {
    if (k == free_axis_) continue;
    if (!(std::abs(e_r[k]) < tolerance + bounds_[3 + k])) return false;
  }
  return true;
}

PoseError Task::errors(const Transform& T) const {
  PoseError e;
  e.position = (T.p - target_.p).norm();
  if (kind_ == Kind::Position || orientation_free_) return e;
  if (kind_ == Kind::Pointing || free_axis_ >= 0) {
    const Vector3 x = T.R * axis_;
    e.orientation = std::atan2(x.cross(direction_).norm(), x.dot(direction_));
    return e;
  }
  e.orientation = pose_error(T, target_).orientation;
  return e;
}

std::vector<Task> pose_tasks(const std::vector<Transform>& poses) {
  std::vector<Task> tasks;
  tasks.reserve(poses.size());
  for (const Transform& T : poses) tasks.push_back(Task::pose(T));
  return tasks;
}

}  // namespace directik
