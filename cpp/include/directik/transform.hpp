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
using Matrix6Xd = Eigen::Matrix<double, 6, Eigen::Dynamic>;
using RowMatrixXd = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

/// Largest orthonormality defect max|R^T R - I| of a pose's rotation block that is accepted (and
/// projected onto SO(3)) wherever a pose enters the library: float32 round-off of a rotation
/// gives defects of a few 1e-7. Larger defects are refused; orthonormalize() repairs them.
inline constexpr double kRotationTolerance = 1e-6;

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
  /// From a 4x4 homogeneous matrix. A rotation block within tol of orthonormal (max|R^T R - I|)
  /// is replaced by the nearest rotation (nearest_rotation; blocks orthonormal to round-off,
  /// defect <= 1e-14, are kept as given), so float32 poses are accepted.
  /// @throws InvalidArgument if T is not finite, its last row is not [0 0 0 1] (within tol), its
  ///         rotation block's defect exceeds tol (the message names orthonormalize), or det R < 0.
  static Transform from_matrix(const Matrix4& T, const char* what = "transform", double tol = kRotationTolerance);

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

/// The rotation nearest to M in the Frobenius norm: U V^T from the SVD M = U S V^T (the
/// orthogonal factor of the polar decomposition).
/// @throws InvalidArgument if M is not finite or det M <= 0 (a reflection, or singular: no
///         rotation is near it).
Matrix3 nearest_rotation(const Matrix3& M, const char* what = "rotation");

/// The rigid transform nearest to a 4x4 matrix whose rotation block has drifted (accumulated
/// products, float32 storage): that block replaced by nearest_rotation, the translation kept.
/// @throws InvalidArgument if T is not finite, its last row is not [0 0 0 1] (within 1e-6),
///         or det of its rotation block <= 0.
Transform orthonormalize(const Matrix4& T, const char* what = "transform");

}  // namespace directik
