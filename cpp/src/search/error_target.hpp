#pragma once
/// @file search/error_target.hpp
/// Internal: what the search minimises (ErrorTarget: target, goal, error function and scale)
/// and the closed form of the error along one joint (JointErrorTerms). Not part of the API.

#include <Eigen/Core>

#include "directik/error_function.hpp"
#include "directik/robot.hpp"
#include "directik/task.hpp"

namespace directik {

namespace detail {

/// What the orientation part of the error measures (the task, task.hpp).
enum class Goal {
  Pose,      ///< the whole rotation: sum_ij (r_ij - r_ijD)^2
  Position,  ///< nothing: the flange origin only
  Pointing,  ///< one axis: 2 |R a - d|^2 (flange axis a, base-frame direction d)
};

/// What the search minimises: the target, the goal, the error function with its scale c.
/// For Pointing the orientation term 2 |R a - d|^2 = 4 (1 - cos phi) ~ 2 phi^2, the same
/// small-angle weight as the whole rotation's 8 sin^2(phi / 2), so c keeps its meaning.
struct ErrorTarget {
  Transform target;
  ErrorFunction function = ErrorFunction::Squared;
  double c = 0.2;  ///< orientation scale (m per rad)
  Goal goal = Goal::Pose;
  Vector3 axis = Vector3::UnitZ();       ///< Pointing: the flange-frame axis a
  Vector3 direction = Vector3::UnitZ();  ///< Pointing: the base-frame direction d (unit)

  /// Squared-form weight of the orientation term (0 for a position-only goal).
  double weight() const { return goal == Goal::Position ? 0.0 : 0.5 * c * c; }
};

/// The error of the whole pose as a function of one joint value, with every other joint fixed.
///
/// With A the pose just before joint i's motion and S the chain after it (tool included),
/// the flange pose is A * Motion(theta) * S. For a revolute joint
///   p(theta) - p_D = w + cos(theta) P + sin(theta) Q,
///   R(theta) - R_D = ([cos a0 + sin a1, -sin a0 + cos a1, a2] - D) S.R,  D = R_D S.R^T,
/// so both squared terms are k0 + kc cos(theta) + ks sin(theta) (docs/search.md). For a prismatic
/// joint p(d) - p_D = w + d a2 and the rotation does not depend on d. Values are computed
/// from the residual vectors themselves, without the cancellation of k0 - (...) forms.
struct JointErrorTerms {
  JointType type = JointType::Revolute;
  Vector3 w, P, Q;     ///< position residual terms (m)
  Vector3 a0, a1;      ///< first two columns of A.R
  Vector3 d0, d1;      ///< first two columns of D
  double rot_rest = 0; ///< |a2 - d2|^2 (revolute) or the whole rotation term (prismatic)
  /// Squared-position coefficients: |dp|^2 = pc cos + ps sin + const (revolute),
  /// or |dp|^2 = |w|^2 + pc d + d^2 (prismatic, ps unused).
  double pc = 0, ps = 0;
  /// Squared-rotation-element coefficients (revolute only): rc cos + rs sin + const.
  double rc = 0, rs = 0;

  Goal goal = Goal::Pose;
  /// Fills every term from A, S and the error target's pose and goal (about one and a half
  /// link products). Pointing stores the axis residual 2|x(theta) - d|^2 with
  /// x(theta) - d = d0 + cos(theta) a0 + sin(theta) a1 (the same sinusoid as the position).
  void compute(const Transform& A, JointType joint_type, const Transform& S, const ErrorTarget& error_target);
  /// |p(theta) - p_D|^2 (m^2).
  double position_sq(double theta) const;
  /// sum_ij (r_ij(theta) - r_ijD)^2.
  double rotation_sq(double theta) const;
  /// dE/dtheta and d^2E/dtheta^2 of E = position_sq + weight * rotation_sq at theta, from the
  /// residual vectors and their derivatives (no cancellation of large terms near a solution).
  void slope_curvature(double theta, double weight, double& slope, double& curvature) const;
  /// The joint value in [lower, upper] (wrapped to (-pi, pi] for a continuous joint) that
  /// minimises the squared error E_p^2 + weight * rotation_sq exactly (weight = c^2 / 2).
  double best_value(double weight, double current, double lower, double upper, bool continuous) const;
};

/// The scalar-error goal the search minimises for task, with the error function and its scale c.
ErrorTarget error_target(const Task& task, ErrorFunction function, double c);

/// Wraps an angle to (-pi, pi].
double wrap_angle(double a);

}  // namespace detail

}  // namespace directik
