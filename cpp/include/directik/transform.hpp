#pragma once
/// @file transform.hpp
/// Rigid transforms stored as rotation + translation (no 4x4 arithmetic on the hot path).

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace directik {

using Matrix4 = Eigen::Matrix4d;
using Matrix3 = Eigen::Matrix3d;
using Vector3 = Eigen::Vector3d;
using Vector6 = Eigen::Matrix<double, 6, 1>;

/// A rigid transform T = [R p; 0 1], R a rotation matrix, p a translation (m).
struct Transform {
  Matrix3 R = Matrix3::Identity();
  Vector3 p = Vector3::Zero();

  /// Identity transform.
  static Transform identity() { return Transform{}; }
  /// Rotation about x by angle (rad).
  static Transform rot_x(double angle);
  /// Rotation about z by angle (rad).
  static Transform rot_z(double angle);
  /// Translation by (x, y, z) (m).
  static Transform translation(double x, double y, double z);
  /// From a 4x4 homogeneous matrix. Throws InvalidArgument if it is not finite, its last
  /// row is not [0 0 0 1], or its rotation block is not orthonormal with det +1 (tolerance tol).
  static Transform from_matrix(const Matrix4& T, const char* what = "transform", double tol = 1e-9);

  /// The 4x4 homogeneous matrix.
  Matrix4 matrix() const;
  /// Composition this * other.
  Transform operator*(const Transform& other) const {
    Transform out;
    out.R.noalias() = R * other.R;
    out.p.noalias() = R * other.p;
    out.p += p;
    return out;
  }
  /// Inverse transform.
  Transform inverse() const {
    Transform out;
    out.R = R.transpose();
    out.p.noalias() = -(out.R * p);
    return out;
  }
};

}  // namespace directik
