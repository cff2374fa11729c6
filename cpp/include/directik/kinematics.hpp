#pragma once
/// @file kinematics.hpp
/// Forward kinematics, geometric Jacobian and J̇·q̇ are methods of directik::Robot (robot.hpp:
/// fk, link_frames, jacobian, jdot_qd; allocation-free, outputs in caller-owned storage). This
/// header adds the orientation distance.

#include <Eigen/Core>

#include "directik/robot.hpp"

namespace directik {

// Free-function spellings of the Robot methods, kept for one release.

/// Deprecated: use robot.fk(q).
[[deprecated("use robot.fk(q)")]] inline Transform forward_kinematics(const Robot& robot,
                                                                      const Eigen::Ref<const Eigen::VectorXd>& q) {
  return robot.fk(q);
}
/// Deprecated: use robot.link_frames(q, frames).
[[deprecated("use robot.link_frames(q, frames)")]] inline void link_frames(
    const Robot& robot, const Eigen::Ref<const Eigen::VectorXd>& q, Transform* frames) {
  robot.link_frames(q, frames);
}
/// Deprecated: use robot.jacobian(q, J).
[[deprecated("use robot.jacobian(q, J)")]] inline void jacobian(const Robot& robot,
                                                               const Eigen::Ref<const Eigen::VectorXd>& q,
                                                               Eigen::Ref<Matrix6Xd> J) {
  robot.jacobian(q, J);
}
/// Deprecated: use robot.jdot_qd(q, qd).
[[deprecated("use robot.jdot_qd(q, qd)")]] inline Vector6 jdot_qd(const Robot& robot,
                                                                 const Eigen::Ref<const Eigen::VectorXd>& q,
                                                                 const Eigen::Ref<const Eigen::VectorXd>& qd) {
  return robot.jdot_qd(q, qd);
}

/// Orientation error (rad): angle of the rotation R_a^T R_b, robust near 0 and pi.
double rotation_angle_between(const Matrix3& Ra, const Matrix3& Rb);

}  // namespace directik
