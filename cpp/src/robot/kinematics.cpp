#include "directik/kinematics.hpp"
#include "robot/kinematics_kernels.hpp"

#include <algorithm>
#include <cmath>

namespace directik {

// Every chain walk goes through detail::apply_link, which uses the robot's cached DH form of
// each fixed transform (detail::link_forms) where there is one.

Transform Robot::fk(const Eigen::Ref<const Eigen::VectorXd>& q) const {
  if (coupled()) return fk_coupled(q);
  const Robot& robot = *this;
  const auto& links = robot.links();
  const auto& forms = detail::link_forms(robot);
  Transform T;
  std::size_t i = 0;
  if (detail::RobotAccess::base_is_identity(robot)) {
    detail::link_transform(T, links[0], forms[0], q[0]);
    i = 1;
  } else {
    T = robot.base();
  }
  for (; i < links.size(); ++i) detail::apply_link(T, links[i], forms[i], q[static_cast<Eigen::Index>(i)]);
  if (detail::RobotAccess::tool_is_identity(robot)) return T;
  return T * robot.tool();
}

void Robot::link_frames(const Eigen::Ref<const Eigen::VectorXd>& q, Transform* frames) const {
  const Robot& robot = *this;
  const auto& links = robot.links();
  const auto& forms = detail::link_forms(robot);
  frames[0] = robot.base();
  for (std::size_t i = 0; i < links.size(); ++i) {
    frames[i + 1] = frames[i];
    detail::apply_link(frames[i + 1], links[i], forms[i], link_value(q, i));
  }
  frames[links.size() + 1] = frames[links.size()] * robot.tool();
}

void Robot::jacobian(const Eigen::Ref<const Eigen::VectorXd>& q, Eigen::Ref<Matrix6Xd> J) const {
  if (coupled()) {
    jacobian_coupled(q, J);
    return;
  }
  const Robot& robot = *this;
  const auto& links = robot.links();
  // First pass stores joint origins in the top rows and axes in the bottom rows; once the
  // flange origin is known the top rows become z x (p_e - p_i). No scratch storage needed.
  const auto& forms = detail::link_forms(robot);
  Transform T = robot.base();
  for (std::size_t i = 0; i < links.size(); ++i) {
    detail::apply_link(T, links[i], forms[i], q[static_cast<Eigen::Index>(i)]);
    J.block<3, 1>(0, static_cast<Eigen::Index>(i)) = T.p;
    J.block<3, 1>(3, static_cast<Eigen::Index>(i)) = T.R.col(2);
  }
  const Vector3 p_e = T.R * robot.tool().p + T.p;
  for (std::size_t i = 0; i < links.size(); ++i) {
    const auto c = static_cast<Eigen::Index>(i);
    const Vector3 z = J.block<3, 1>(3, c);
    if (links[i].type == JointType::Revolute) {
      const Vector3 r = p_e - J.block<3, 1>(0, c);
      J.block<3, 1>(0, c) = z.cross(r);
    } else {
      J.block<3, 1>(0, c) = z;
      J.block<3, 1>(3, c).setZero();
    }
  }
}

Vector6 Robot::jdot_qd(const Eigen::Ref<const Eigen::VectorXd>& q,
                const Eigen::Ref<const Eigen::VectorXd>& qd) const {
  const Robot& robot = *this;
  // Velocity/acceleration recursion along the chain at qdd = 0: omega, alpha are the
  // angular velocity/acceleration of the current body, v, a the classical linear velocity
  // and acceleration of the current frame origin, all in the world frame.
  const auto& links = robot.links();
  Transform T = robot.base();
  Vector3 omega = Vector3::Zero(), alpha = Vector3::Zero(), v = Vector3::Zero(), a = Vector3::Zero();
  auto move_origin = [&](const Vector3& r) {
    const Vector3 wr = omega.cross(r);
    a += alpha.cross(r) + omega.cross(wr);
    v += wr;
  };
  for (std::size_t i = 0; i < links.size(); ++i) {
    const Vector3 r = T.R * links[i].fixed.p;
    move_origin(r);
    T = T * links[i].fixed;
    // Coupled links: theta_i = m q_c + b, theta_dot_i = m qd_c (and theta_ddot_i = 0 at qdd = 0).
    const double qi = link_value(q, i);
    const double qdi = coupled() ? couplings_[i].multiplier * qd[couplings_[i].coordinate] : qd[static_cast<Eigen::Index>(i)];
    detail::apply_joint_motion(T, links[i].type, qi);
    const Vector3 z = T.R.col(2);
    if (links[i].type == JointType::Revolute) {
      alpha += omega.cross(z) * qdi;
      omega += z * qdi;
    } else {
      move_origin(z * qi);  // the child origin sits q_i along z from the parent point tracked so far
      a += 2.0 * omega.cross(z) * qdi;
      v += z * qdi;
    }
  }
  move_origin(T.R * robot.tool().p);
  Vector6 out;
  out << a, alpha;
  return out;
}

// Coupled robots (mimic joints): the link walk at theta = A q + b. Kept apart from the uncoupled
// paths above, which stay as they were.
Transform Robot::fk_coupled(const Eigen::Ref<const Eigen::VectorXd>& q) const {
  const auto& forms = detail::link_forms(*this);
  Transform T = base_;
  for (std::size_t i = 0; i < links_.size(); ++i) detail::apply_link(T, links_[i], forms[i], link_value(q, i));
  return T * tool_;
}

// Column c = sum over the links i of coordinate c of m_i * (link i's geometric column): two walks
// (the flange origin first), no scratch storage.
void Robot::jacobian_coupled(const Eigen::Ref<const Eigen::VectorXd>& q, Eigen::Ref<Matrix6Xd> J) const {
  const auto& forms = detail::link_forms(*this);
  const Vector3 p_e = fk_coupled(q).p;
  J.setZero();
  Transform T = base_;
  for (std::size_t i = 0; i < links_.size(); ++i) {
    detail::apply_link(T, links_[i], forms[i], link_value(q, i));
    const Coupling& k = couplings_[i];
    const Vector3 z = T.R.col(2);
    if (links_[i].type == JointType::Revolute) {
      J.block<3, 1>(0, k.coordinate) += k.multiplier * z.cross(p_e - T.p);
      J.block<3, 1>(3, k.coordinate) += k.multiplier * z;
    } else {
      J.block<3, 1>(0, k.coordinate) += k.multiplier * z;
    }
  }
}

double rotation_angle_between(const Matrix3& Ra, const Matrix3& Rb) {
  // angle = atan2(|axis part|, cos part) of R = Ra^T Rb: accurate near 0 and near pi.
  const Matrix3 R = Ra.transpose() * Rb;
  const Vector3 w(R(2, 1) - R(1, 2), R(0, 2) - R(2, 0), R(1, 0) - R(0, 1));
  const double s = 0.5 * w.norm();
  const double c = 0.5 * (R.trace() - 1.0);
  return std::atan2(s, c);
}

}  // namespace directik
