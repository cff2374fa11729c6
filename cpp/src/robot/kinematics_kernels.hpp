#pragma once
/// @file robot/kinematics_kernels.hpp
/// Internal: the per-link kernels every chain walk uses (forward kinematics, the patterns' joint
/// closed forms, the curvature model, dynamics), and their access to a Robot's cached link forms.
/// Not part of the API.

#include <Eigen/Core>
#include <cmath>
#include <vector>

#include "robot/link_form.hpp"
#include "directik/robot.hpp"

namespace directik {
namespace detail {

struct RobotAccess {
  static const std::vector<LinkForm>& link_forms(const Robot& robot) { return robot.forms_; }
  /// One coupling per link of a coupled robot; empty for an uncoupled one (no copy, unlike couplings()).
  static const std::vector<Coupling>& link_couplings(const Robot& robot) { return robot.couplings_; }
  /// True when the base / tool transform is exactly the identity (FK skips the product).
  static bool base_is_identity(const Robot& robot) { return robot.base_identity_; }
  static bool tool_is_identity(const Robot& robot) { return robot.tool_identity_; }
  /// The link inertias the robot was built with: the usable ones, or the unusable ones it set
  /// aside (inertia_problem() says why); nullopt when none were given. Rebuilding the robot
  /// from them gives the same has_inertias() and inertia_problem().
  static const std::optional<std::vector<Inertia>>& given_inertias(const Robot& robot) {
    return robot.inertias_ ? robot.inertias_ : robot.rejected_inertias_;
  }
};

/// The cached DH form of each link's fixed transform (see LinkForm).
inline const std::vector<LinkForm>& link_forms(const Robot& robot) { return RobotAccess::link_forms(robot); }

/// sin and cos of x with absolute error <= 2.3e-16 for |x| <= 1e5 (checked against glibc on
/// 3.5e7 points; typically within 2 ulp, but the relative error grows near the zeros of sin
/// and cos at large |x|), inlinable and about twice as fast as libm's sincos: Cody-Waite
/// reduction by pi/2 in three parts (each product exact for |x| <= 1e5), then the Cephes
/// minimax polynomials on [-pi/4, pi/4]. Beyond 1e5 (or NaN) it calls std::sin/std::cos, and
/// always under -ffast-math, which may fold the rounding trick below away.
inline void fast_sincos(double x, double& s, double& c) {
#if defined(__FAST_MATH__)
  s = std::sin(x);
  c = std::cos(x);
  return;
#endif
  if (!(std::abs(x) <= 1e5)) {
    s = std::sin(x);
    c = std::cos(x);
    return;
  }
  constexpr double two_over_pi = 0.63661977236758134308;
  constexpr double shifter = 6755399441055744.0;  // 1.5 * 2^52: adding it rounds to an integer
  const double k = (x * two_over_pi + shifter) - shifter;
  const int quadrant = static_cast<int>(k) & 3;
  constexpr double p1 = 2 * 7.85398125648498535156E-1, p2 = 2 * 3.77489470793079817668E-8,
                   p3 = 2 * 2.69515142907905952645E-15;  // pi/2 = p1 + p2 + p3, p1 and p2 short
  const double r = ((x - k * p1) - k * p2) - k * p3;
  const double z = r * r;
  const double ps = ((((1.58962301576546568060E-10 * z - 2.50507477628578072866E-8) * z + 2.75573136213857245213E-6) * z -
                      1.98412698295895385996E-4) * z + 8.33333333332211858878E-3) * z - 1.66666666666666307295E-1;
  const double pc = ((((-1.13585365213876817300E-11 * z + 2.08757008419747316778E-9) * z - 2.75573141792967388112E-7) * z +
                      2.48015872888517045348E-5) * z - 1.38888888888730564116E-3) * z + 4.16666666666665929218E-2;
  const double sr = r + r * z * ps;
  const double cr = 1.0 - 0.5 * z + z * z * pc;
  switch (quadrant) {
    case 0: s = sr; c = cr; break;
    case 1: s = cr; c = -sr; break;
    case 2: s = -sr; c = -cr; break;
    default: s = -cr; c = sr; break;
  }
}

/// T <- T * Motion(q) with c = cos q and s = sin q already known (revolute; prismatic uses q).
inline void apply_joint_motion_cs(Transform& T, JointType type, double q, double c, double s) {
  if (type == JointType::Revolute) {
    const Vector3 x = T.R.col(0);
    T.R.col(0) = c * x + s * T.R.col(1);
    T.R.col(1) = c * T.R.col(1) - s * x;
  } else {
    T.p += q * T.R.col(2);
  }
}

/// Motion of one joint: rotation about / translation along local z by q.
/// Applies T <- T * Motion(q) in place (only two rotation columns or p change).
inline void apply_joint_motion(Transform& T, JointType type, double q) {
  if (type == JointType::Revolute) {
    double s, c;
    fast_sincos(q, s, c);
    detail::apply_joint_motion_cs(T, type, q, c, s);
  } else {
    T.p += q * T.R.col(2);
  }
}

/// S <- Motion(q) * S (the joint motion applied on the left), c = cos q and s = sin q known.
inline void premultiply_joint_motion_cs(JointType type, double q, double c, double s, Transform& S) {
  if (type == JointType::Revolute) {
    for (int k = 0; k < 3; ++k) {
      const double x = S.R(0, k), y = S.R(1, k);
      S.R(0, k) = c * x - s * y;
      S.R(1, k) = s * x + c * y;
    }
    const double x = S.p.x(), y = S.p.y();
    S.p.x() = c * x - s * y;
    S.p.y() = s * x + c * y;
  } else {
    S.p.z() += q;
  }
}

/// S <- Motion(q) * S (the joint motion applied on the left).
inline void premultiply_joint_motion(JointType type, double q, Transform& S) {
  if (type == JointType::Revolute) {
    double s, c;
    fast_sincos(q, s, c);
    premultiply_joint_motion_cs(type, q, c, s, S);
  } else {
    S.p.z() += q;
  }
}

/// S <- F * S.
inline void premultiply(const Transform& F, Transform& S) {
  Transform out;
  out.R.noalias() = F.R * S.R;
  out.p.noalias() = F.R * S.p;
  out.p += F.p;
  S = out;
}

/// cos and sin of a joint angle of link f: RotZ(theta0) RotZ(q) as one rotation (c, s).
inline void dh_angle(const LinkForm& f, double q, double& c, double& s) {
  double cq, sq;
  fast_sincos(q, sq, cq);
  c = f.cos_theta0 * cq - f.sin_theta0 * sq;
  s = f.sin_theta0 * cq + f.cos_theta0 * sq;
}

/// T <- T * link.fixed * Motion(q), through the robot's cached DH form f when it has one
/// (same result to rounding). With R' = R RotX(alpha) the new frame is
/// R' RotZ(theta0 + q) (revolute) and the origin moves by a R'e_x + d R'e_z.
inline void apply_link(Transform& T, const Link& link, const LinkForm& f, double q) {
  if (!f.dh) {
    T = T * link.fixed;
    apply_joint_motion(T, link.type, q);
    return;
  }
  const Vector3 r0 = T.R.col(0);
  const Vector3 r1 = f.cos_alpha * T.R.col(1) + f.sin_alpha * T.R.col(2);
  const Vector3 r2 = f.cos_alpha * T.R.col(2) - f.sin_alpha * T.R.col(1);
  double c = f.cos_theta0, s = f.sin_theta0, d = f.d;
  if (link.type == JointType::Revolute) {
    dh_angle(f, q, c, s);
  } else {
    d += q;
  }
  T.p += f.a * r0 + d * r2;
  T.R.col(0) = c * r0 + s * r1;
  T.R.col(1) = c * r1 - s * r0;
  T.R.col(2) = r2;
}

/// X = link.fixed * Motion(q) (frame i in frame i-1), through the cached DH form when it has one.
inline void link_transform(Transform& X, const Link& link, const LinkForm& f, double q) {
  if (!f.dh) {
    X = link.fixed;
    apply_joint_motion(X, link.type, q);
    return;
  }
  double c = f.cos_theta0, s = f.sin_theta0, d = f.d;
  if (link.type == JointType::Revolute) {
    dh_angle(f, q, c, s);
  } else {
    d += q;
  }
  const double ca = f.cos_alpha, sa = f.sin_alpha;
  X.R << c, -s, 0.0, ca * s, ca * c, -sa, sa * s, sa * c, ca;
  X.p = Vector3(f.a, -sa * d, ca * d);
}

}  // namespace detail
}  // namespace directik
