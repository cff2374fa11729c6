#pragma once
/// @file dynamics/dynamics_kernels.hpp
/// Internal: the RNEA and CRBA cores without validation, shared by the dynamics and the
/// minimum-torque rate solution. Not part of the API.

#include <Eigen/Core>

#include "directik/dynamics.hpp"

namespace directik {

namespace detail {
/// Throws MissingData unless the robot has inertias, InvalidArgument unless ws fits the robot.
void check_dynamics(const Robot& robot, const DynamicsWorkspace& ws);
/// RNEA core without validation. qd / qdd may be null (= zero); gravity on or off.
void rnea(const Robot& robot, DynamicsWorkspace& ws, const Eigen::Ref<const Eigen::VectorXd>& q, const double* qd,
          const double* qdd, bool with_gravity, Eigen::Ref<Eigen::VectorXd> tau);
/// CRBA core without validation (writes the full symmetric M).
void crba(const Robot& robot, DynamicsWorkspace& ws, const Eigen::Ref<const Eigen::VectorXd>& q,
          Eigen::Ref<Eigen::MatrixXd> M);
}  // namespace detail

}  // namespace directik
