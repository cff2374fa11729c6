#pragma once
/// @file kinematics.hpp
/// Forward kinematics, geometric Jacobian and J̇·q̇ are methods of directik::Robot (robot.hpp:
/// fk, link_frames, jacobian, jdot_qd; allocation-free, outputs in caller-owned storage). This
/// header adds the orientation distance.

#include <Eigen/Core>

#include "directik/robot.hpp"

namespace directik {


/// Orientation error (rad): angle of the rotation R_a^T R_b, robust near 0 and pi.
double rotation_angle_between(const Matrix3& Ra, const Matrix3& Rb);

}  // namespace directik
