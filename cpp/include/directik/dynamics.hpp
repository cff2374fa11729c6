#pragma once
/// @file dynamics.hpp
/// Rigid-body dynamics of the serial chain from the robot's link inertias and gravity:
/// recursive Newton–Euler inverse dynamics (RNEA), the joint-space inertia matrix by the
/// composite-rigid-body algorithm (CRBA), the bias C(q, q̇)q̇, the gravity torque g(q) and
/// forward dynamics through a kept Cholesky (LLT) factorisation of M(q).
///
/// Equation of motion (the source's eq. 3.39, I* = M):  τ = M(q) q̈ + C(q, q̇) q̇ + g(q),
/// with g(q) the torque that HOLDS the arm against gravity.
///
/// All quantities are per link in its own frame i (the frame after joint i's motion, the one
/// Robot::inertias() is expressed in); frame 0 is the base frame, so gravity enters as the
/// base acceleration −base.Rᵀ·gravity. The tool transform carries no mass.
///
/// Every method takes (DynamicsWorkspace&, inputs…, outputs…): robot.inverse_dynamics(ws, q, qd, qdd, tau). Inputs are
/// validated once at entry (size, finiteness); after that nothing allocates: every buffer
/// lives in the workspace. A robot is shareable across threads; a workspace is not — give
/// each thread its own.

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <vector>

#include "directik/robot.hpp"

namespace directik {

/// Every buffer the dynamics algorithms need, allocated once for a given number of joints.
struct DynamicsWorkspace {
  /// Empty workspace; call resize() (or the constructor taking a Robot) before use.
  DynamicsWorkspace() = default;
  /// Workspace sized for robot: dof() coordinates and links().size() links.
  explicit DynamicsWorkspace(const Robot& robot) { resize(robot); }
  /// Sizes every buffer for robot (its coordinates, links and couplings); a no-op when already so.
  void resize(const Robot& robot);
  /// Sizes every buffer for n coordinates of an uncoupled robot (links < 0), or of a coupled one
  /// with `links` links; a no-op when already sized so.
  void resize(int n, int links = -1);
  /// Number of joints this workspace is sized for.
  int dof() const { return n; }

  int n = 0;                    ///< coordinates (Robot::dof()); the per-link buffers below hold links().size()
  std::vector<Transform> X;     ///< X[i]: frame i in frame i−1 (fixed · Motion(theta_i))
  Eigen::Matrix3Xd omega;       ///< angular velocity of link i, frame i (rad/s)
  Eigen::Matrix3Xd omega_dot;   ///< angular acceleration of link i, frame i (rad/s²)
  Eigen::Matrix3Xd acc;         ///< classical linear acceleration of origin i, frame i (m/s²)
  Eigen::Matrix3Xd force;       ///< RNEA: net force on link i / CRBA: composite first moment m·c
  Eigen::Matrix3Xd moment;      ///< RNEA: net moment on link i about its COM
  std::vector<double> mass;     ///< CRBA: composite mass of the subtree rooted at link i
  std::vector<Matrix3> inertia_o;  ///< CRBA: composite rotational inertia about origin i, frame i
  Eigen::VectorXd tau;          ///< scratch torque vector (n)
  Eigen::VectorXd rhs;          ///< scratch right-hand side (n)
  Eigen::MatrixXd M;            ///< joint-space inertia matrix of the last mass_matrix/forward_dynamics (n x n)
  Eigen::LLT<Eigen::MatrixXd> llt;  ///< Cholesky factor of M, kept for repeated solves
  // Coupled robots only (mimic joints; empty otherwise): the link-space quantities the
  // coordinate-space results are folded from.
  Eigen::VectorXd theta, theta_d, theta_dd;  ///< link values and rates (links)
  Eigen::VectorXd tau_links;                 ///< link torques / forces (links)
  Eigen::MatrixXd M_links;                   ///< link-space inertia matrix (links x links)
};

}  // namespace directik
