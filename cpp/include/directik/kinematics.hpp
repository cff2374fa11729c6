#pragma once
/// @file kinematics.hpp
/// Forward kinematics, geometric Jacobian and J̇·q̇ are methods of directik::Robot (robot.hpp:
/// fk, link_frames, jacobian, jdot_qd; allocation-free, outputs in caller-owned storage). This
/// header adds the orientation distance and the Jacobian-call counter the tests use.

#include <Eigen/Core>

#include "directik/robot.hpp"

namespace directik {

namespace detail {
/// Calls of Robot::jacobian() and Robot::jdot_qd() so far in this process, all threads (relaxed
/// atomic): the tests read it around a solve to prove that the search computes no Jacobian.
long jacobian_evaluations();
}  // namespace detail

/// Orientation error (rad): angle of the rotation R_a^T R_b, robust near 0 and pi.
double rotation_angle_between(const Matrix3& Ra, const Matrix3& Rb);

}  // namespace directik
