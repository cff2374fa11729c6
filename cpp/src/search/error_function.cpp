#include "directik/error_function.hpp"
#include "search/error_target.hpp"

#include <cmath>
#include <optional>

#include "directik/kinematics.hpp"

namespace directik {

namespace detail {
double wrap_angle(double a) {
  constexpr double two_pi = 2.0 * M_PI;
  if (a > -M_PI && a <= M_PI) return a;
  a = std::fmod(a + M_PI, two_pi);
  if (a <= 0.0) a += two_pi;
  return a - M_PI;
}
}  // namespace detail

PoseError pose_error(const Transform& T, const Transform& target) {
  return PoseError{(T.p - target.p).norm(), rotation_angle_between(target.R, T.R)};
}

Vector6 pose_error_components(const Transform& T, const Transform& target) {
  Vector6 out;
  out.head<3>() = T.p - target.p;
  const Matrix3 R = target.R.transpose() * T.R;
  const Vector3 w(R(2, 1) - R(1, 2), R(0, 2) - R(2, 0), R(1, 0) - R(0, 1));
  const double s = 0.5 * w.norm(), c = 0.5 * (R.trace() - 1.0);
  const double angle = std::atan2(s, c);
  out.tail<3>() = s > 1e-12 ? Vector3(w * (0.5 * angle / s)) : Vector3(0.5 * w);
  return out;
}

bool within_tolerance(const Transform& T, const Transform& target, double tolerance) {
  return pose_error_components(T, target).cwiseAbs().maxCoeff() < tolerance;
}

Vector3 xyz_fixed_angles(const Matrix3& R) {
  // Craig, "Introduction to Robotics", XYZ fixed angles (eq. 2.66 there).
  const double cb = std::sqrt(R(0, 0) * R(0, 0) + R(1, 0) * R(1, 0));
  const double beta = std::atan2(-R(2, 0), cb);
  if (cb < 1e-9) {
    const double gamma = beta > 0 ? std::atan2(R(0, 1), R(1, 1)) : -std::atan2(R(0, 1), R(1, 1));
    return Vector3(gamma, beta, 0.0);
  }
  return Vector3(std::atan2(R(2, 1), R(2, 2)), beta, std::atan2(R(1, 0), R(0, 0)));
}

double xyz_orientation_error(const Matrix3& R, const Matrix3& R_target) {
  const Vector3 t = xyz_fixed_angles(R), d = xyz_fixed_angles(R_target);
  const bool degenerate = std::abs(std::abs(t[1]) - M_PI / 2) < 1e-9 || std::abs(std::abs(d[1]) - M_PI / 2) < 1e-9;
  const double ey = detail::wrap_angle(t[1] - d[1]);
  if (degenerate) {
    // eq. 3.53: at the angle-set singularity the X and Z axes are collinear and only one
    // combination of the two angles is defined. With R = RotZ(a) RotY(b) RotX(g) that is
    // g + a at b = -90 deg (the source's "sum") but g - a at b = +90 deg, so the sign of b
    // (the target's when it is the degenerate one) picks the combination.
    const double b = std::abs(std::abs(d[1]) - M_PI / 2) < 1e-9 ? d[1] : t[1];
    const double s = b > 0 ? -1.0 : 1.0;
    const double exz = detail::wrap_angle((t[0] + s * t[2]) - (d[0] + s * d[2]));
    return std::sqrt(exz * exz + ey * ey);
  }
  const double ex = detail::wrap_angle(t[0] - d[0]), ez = detail::wrap_angle(t[2] - d[2]);
  return std::sqrt(ex * ex + ey * ey + ez * ez);
}

double error_value(ErrorFunction f, double c, double position_sq, double rotation_sq, double xyz) {
  switch (f) {
    case ErrorFunction::Squared:
      return position_sq + 0.5 * c * c * rotation_sq;
    case ErrorFunction::SumRotationElements:
      return std::sqrt(position_sq) + c * std::sqrt(rotation_sq);
    case ErrorFunction::SumXYZAngles:
      return std::sqrt(position_sq) + c * xyz;
  }
  return position_sq;
}

double error_value(ErrorFunction f, double c, const Transform& T, const Transform& target) {
  const double position_sq = (T.p - target.p).squaredNorm();
  const double rotation_sq = (T.R - target.R).squaredNorm();
  const double xyz = f == ErrorFunction::SumXYZAngles ? xyz_orientation_error(T.R, target.R) : 0.0;
  return error_value(f, c, position_sq, rotation_sq, xyz);
}

void detail::JointErrorTerms::compute(const Transform& A, JointType joint_type, const Transform& S,
                              const detail::ErrorTarget& error_target) {
  const Transform& target = error_target.target;
  type = joint_type;
  goal = error_target.goal;
  const Vector3& u = S.p;
  const Vector3 c0 = A.R.col(0), c1 = A.R.col(1), a2 = A.R.col(2);
  if (type == JointType::Revolute) {
    P = c0 * u.x() + c1 * u.y();
    Q = c1 * u.x() - c0 * u.y();
    w = A.p + a2 * u.z() - target.p;
    pc = 2.0 * w.dot(P);
    ps = 2.0 * w.dot(Q);
  } else {
    P = a2;
    Q.setZero();
    w = A.p + A.R * u - target.p;
    pc = 2.0 * w.dot(a2);
    ps = 0.0;
  }
  rc = rs = 0.0;
  rot_rest = 0.0;
  if (goal == detail::Goal::Position) {
    a0.setZero();
    a1.setZero();
    d0.setZero();
    d1.setZero();
    return;
  }
  if (goal == detail::Goal::Pointing) {
    // x(theta) = A.R Rz(theta) v with v = S.R a: residual d0 + cos a0 + sin a1.
    const Vector3 v = S.R * error_target.axis;
    if (type == JointType::Revolute) {
      a0 = c0 * v.x() + c1 * v.y();
      a1 = c1 * v.x() - c0 * v.y();
      d0 = a2 * v.z() - error_target.direction;
      rc = 4.0 * d0.dot(a0);
      rs = 4.0 * d0.dot(a1);
    } else {
      a0.setZero();
      a1.setZero();
      d0 = A.R * v - error_target.direction;
      rot_rest = 2.0 * d0.squaredNorm();
    }
    d1.setZero();
    return;
  }
  a0 = c0;
  a1 = c1;
  // D = R_D S.R^T, column k = sum_j R_D.col(j) * S.R(k, j).
  d0.noalias() = target.R * S.R.row(0).transpose();
  d1.noalias() = target.R * S.R.row(1).transpose();
  Vector3 d2;
  d2.noalias() = target.R * S.R.row(2).transpose();
  if (type == JointType::Revolute) {
    rot_rest = (a2 - d2).squaredNorm();
    rc = -2.0 * (a0.dot(d0) + a1.dot(d1));
    rs = 2.0 * (a0.dot(d1) - a1.dot(d0));
  } else {
    rot_rest = (a0 - d0).squaredNorm() + (a1 - d1).squaredNorm() + (a2 - d2).squaredNorm();
  }
}

double detail::JointErrorTerms::position_sq(double theta) const {
  if (type == JointType::Prismatic) return (w + theta * P).squaredNorm();
  const double c = std::cos(theta), s = std::sin(theta);
  return (w + c * P + s * Q).squaredNorm();
}

double detail::JointErrorTerms::rotation_sq(double theta) const {
  if (type == JointType::Prismatic || goal == detail::Goal::Position) return rot_rest;
  const double c = std::cos(theta), s = std::sin(theta);
  if (goal == detail::Goal::Pointing) return 2.0 * (d0 + c * a0 + s * a1).squaredNorm();
  return (c * a0 + s * a1 - d0).squaredNorm() + (c * a1 - s * a0 - d1).squaredNorm() + rot_rest;
}

void detail::JointErrorTerms::slope_curvature(double theta, double weight, double& slope, double& curvature) const {
  if (type == JointType::Prismatic) {
    const Vector3 r = w + theta * P;
    slope = 2.0 * r.dot(P);
    curvature = 2.0 * P.squaredNorm();
    return;
  }
  const double c = std::cos(theta), s = std::sin(theta);
  const Vector3 cs = c * P + s * Q;  // r - w; its derivative is -s P + c Q, its second -(r - w)
  const Vector3 r = w + cs, dr = c * Q - s * P;
  slope = 2.0 * r.dot(dr);
  curvature = 2.0 * (dr.squaredNorm() - r.dot(cs));
  if (goal == detail::Goal::Pointing) {
    const Vector3 xs = c * a0 + s * a1, x = d0 + xs, dx = c * a1 - s * a0;  // 2 |x|^2
    slope += weight * 4.0 * x.dot(dx);
    curvature += weight * 4.0 * (dx.squaredNorm() - x.dot(xs));
  } else if (goal == detail::Goal::Pose) {
    const Vector3 x0 = c * a0 + s * a1, x1 = c * a1 - s * a0;  // rotated columns; derivatives x1, -x0
    const Vector3 u0 = x0 - d0, u1 = x1 - d1;
    slope += weight * 2.0 * (u0.dot(x1) - u1.dot(x0));
    curvature += weight * 2.0 * (x1.squaredNorm() + x0.squaredNorm() - u0.dot(x0) - u1.dot(x1));
  }
}

namespace {

/// Of the representatives best + 2 pi k of an angle inside [lower, upper], the one nearest
/// `current` (a range wider than one turn must not send the joint a turn away); nullopt when no
/// representative lies within the limits.
std::optional<double> representative_within(double best, double current, double lower, double upper) {
  constexpr double two_pi = 2.0 * M_PI;
  const double near = best + two_pi * std::round((current - best) / two_pi);
  const auto inside = [&](double t) { return t >= lower && t <= upper; };
  if (inside(near)) return near;
  const double lo_rep = near - two_pi, hi_rep = near + two_pi;
  if (inside(lo_rep) && inside(hi_rep)) return (current - lo_rep) <= (hi_rep - current) ? lo_rep : hi_rep;
  if (inside(lo_rep)) return lo_rep;
  if (inside(hi_rep)) return hi_rep;
  return std::nullopt;
}

}  // namespace

double detail::JointErrorTerms::best_value(double weight, double current, double lower, double upper, bool continuous) const {
  if (type == JointType::Prismatic) {
    double d = -0.5 * pc;  // minimiser of |w|^2 + pc d + d^2
    return d < lower ? lower : (d > upper ? upper : d);
  }
  const double kc = pc + weight * rc, ks = ps + weight * rs;
  if (kc == 0.0 && ks == 0.0) return current;
  const double best = std::atan2(-ks, -kc);
  if (continuous) return detail::wrap_angle(best);  // atan2(-0.0, x < 0) is -pi, outside (-pi, pi]
  if (const std::optional<double> t = representative_within(best, current, lower, upper)) return *t;
  // The sinusoid has one minimum per turn, so on an arc without it the minimum is an end.
  const double fl = kc * std::cos(lower) + ks * std::sin(lower);
  const double fu = kc * std::cos(upper) + ks * std::sin(upper);
  return fl <= fu ? lower : upper;
}

}  // namespace directik
