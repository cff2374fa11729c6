#pragma once
/// @file kinematics.hpp
/// Forward kinematics, geometric Jacobian and J̇·q̇. Allocation-free: inputs are
/// Eigen::Ref, outputs are written into caller-owned storage.

#include <Eigen/Core>
#include <cmath>

#include "directik/model.hpp"

namespace directik {

/// Row-major (N, n) batch of joint vectors as passed from numpy.
using RowMatrixXd = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
/// 6 x n Jacobian.
using Matrix6Xd = Eigen::Matrix<double, 6, Eigen::Dynamic>;

/// Motion of one joint: rotation about / translation along local z by q.
/// Applies T <- T * Motion(q) in place (only two rotation columns or p change).
inline void apply_joint_motion(Transform& T, JointType type, double q) {
  if (type == JointType::Revolute) {
    const double c = std::cos(q), s = std::sin(q);
    const Vector3 x = T.R.col(0);
    T.R.col(0) = c * x + s * T.R.col(1);
    T.R.col(1) = c * T.R.col(1) - s * x;
  } else {
    T.p += q * T.R.col(2);
  }
}

namespace detail {

/// cos and sin of a joint angle of link f: RotZ(theta0) RotZ(q) as one rotation (c, s).
inline void dh_angle(const LinkForm& f, double q, double& c, double& s) {
  const double cq = std::cos(q), sq = std::sin(q);
  c = f.cos_theta0 * cq - f.sin_theta0 * sq;
  s = f.sin_theta0 * cq + f.cos_theta0 * sq;
}

/// T <- T * link.fixed * Motion(q), through the model's cached DH form f when it has one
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

/// Flange pose T_base_flange(q) (world frame = the frame base is expressed in).
/// Does not validate q (callers at the API edge do); q must have dof() entries.
Transform forward_kinematics(const Model& model, const Eigen::Ref<const Eigen::VectorXd>& q);

/// All frames: frames[0] = base, frames[i] = frame of link i after joint i (i = 1..n),
/// frames[n+1] = flange. frames must hold n + 2 entries.
void link_frames(const Model& model, const Eigen::Ref<const Eigen::VectorXd>& q, Transform* frames);

/// Geometric Jacobian of the flange origin in the world frame, rows [v; omega], 6 x n (eq. of
/// DESIGN.md §1): revolute column [z_i x (p_e - p_i); z_i], prismatic [z_i; 0].
void jacobian(const Model& model, const Eigen::Ref<const Eigen::VectorXd>& q, Eigen::Ref<Matrix6Xd> J);

/// J̇(q, q̇)·q̇: classical linear acceleration of the flange origin and angular acceleration
/// at q̈ = 0, world frame, rows [a; alpha].
Vector6 jdot_qd(const Model& model, const Eigen::Ref<const Eigen::VectorXd>& q,
                const Eigen::Ref<const Eigen::VectorXd>& qd);

/// Orientation error (rad): angle of the rotation R_a^T R_b, robust near 0 and pi.
double rotation_angle_between(const Matrix3& Ra, const Matrix3& Rb);

}  // namespace directik
