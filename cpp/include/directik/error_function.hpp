#pragma once
/// @file error_function.hpp
/// Cartesian error functions of the direct search (source §3.2.1, eqs. 3.47-3.54), the
/// separately reported position/orientation errors, and the one-joint closed form that
/// makes single-joint trials O(1).

#include "directik/robot.hpp"
#include "directik/transform.hpp"

namespace directik {

/// Which scalar error the search minimises. c is the orientation scale (m per rad).
enum class ErrorFunction {
  /// Smooth squared form E = E_p^2 + (c^2 / 2) * sum_ij (r_ijT - r_ijD)^2. For a small
  /// residual rotation phi the orientation term is c^2 phi^2 (|R - R_D|_F^2 = 8 sin^2(phi/2)),
  /// so c is "how many metres one radian is worth". The default: smooth, so coordinate
  /// moves do not stall on the kinks of the sum forms.
  Squared,
  /// The source's eq. 3.47 with eq. 3.54: E = E_p + c * sqrt(sum_ij (r_ijT - r_ijD)^2).
  SumRotationElements,
  /// The source's eq. 3.47 with eq. 3.49: E = E_p + c * |XYZ fixed angles_T - _D|, and at
  /// beta = +-90 deg (either pose) eq. 3.53: only the sum of the X and Z angles and the Y
  /// angle enter. Angle differences are wrapped to (-pi, pi].
  SumXYZAngles,
};

/// Position error (m, Euclidean distance of the flange origins) and orientation error
/// (rad, angle of the residual rotation R_D^T R), whatever error drove the search.
struct PoseError {
  double position = 0.0;
  double orientation = 0.0;
};

/// Position and orientation error of pose T against the target.
PoseError pose_error(const Transform& T, const Transform& target);

/// The six error components the tolerance applies to: p - p_D (m, base frame) and the rotation
/// vector of R_D^T R (rad, target frame).
Vector6 pose_error_components(const Transform& T, const Transform& target);

/// The tolerance rule: every component of pose_error_components strictly below tolerance.
bool within_tolerance(const Transform& T, const Transform& target, double tolerance);

/// XYZ fixed angles (gamma about X, beta about Y, alpha about Z; R = Rz(alpha) Ry(beta) Rx(gamma),
/// Craig's convention) returned as (gamma, beta, alpha). At beta = +-90 deg alpha is set to 0.
Vector3 xyz_fixed_angles(const Matrix3& R);

/// E_o of eq. 3.49, or of eq. 3.53 when either rotation is within 1e-9 of beta = +-90 deg (rad).
double xyz_orientation_error(const Matrix3& R, const Matrix3& R_target);

/// Value of the error function at pose T. position_sq = |p - p_D|^2 (m^2),
/// rotation_sq = sum_ij (r_ij - r_ijD)^2; xyz is only used by SumXYZAngles.
double error_value(ErrorFunction f, double c, double position_sq, double rotation_sq, double xyz = 0.0);

/// Value of the error function at pose T against the target.
double error_value(ErrorFunction f, double c, const Transform& T, const Transform& target);

}  // namespace directik
