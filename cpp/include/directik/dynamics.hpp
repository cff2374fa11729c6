#pragma once
/// @file dynamics.hpp
/// Rigid-body dynamics of the serial chain from the model's link inertias and gravity:
/// recursive Newton–Euler inverse dynamics (RNEA), the joint-space inertia matrix by the
/// composite-rigid-body algorithm (CRBA), the bias C(q, q̇)q̇, the gravity torque g(q) and
/// forward dynamics through a kept Cholesky (LLT) factorisation of M(q).
///
/// Equation of motion (the source's eq. 3.39, I* = M):  τ = M(q) q̈ + C(q, q̇) q̇ + g(q),
/// with g(q) the torque that HOLDS the arm against gravity.
///
/// All quantities are per link in its own frame i (the frame after joint i's motion, the one
/// Model::inertias() is expressed in); frame 0 is the base frame, so gravity enters as the
/// base acceleration −base.Rᵀ·gravity. The tool transform carries no mass.
///
/// Every function takes (const Model&, DynamicsWorkspace&, inputs…, outputs…). Inputs are
/// validated once at entry (size, finiteness); after that nothing allocates: every buffer
/// lives in the workspace. A model is shareable across threads; a workspace is not — give
/// each thread its own.

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <vector>

#include "directik/model.hpp"

namespace directik {

/// Every buffer the dynamics algorithms need, allocated once for a given number of joints.
struct DynamicsWorkspace {
  /// Empty workspace; call resize() (or use the Model constructor) before use.
  DynamicsWorkspace() = default;
  /// Workspace sized for model.dof() joints.
  explicit DynamicsWorkspace(const Model& model) { resize(model.dof()); }
  /// Sizes every buffer for n joints; a no-op when already sized for n.
  void resize(int n);
  /// Number of joints this workspace is sized for.
  int dof() const { return n; }

  int n = 0;
  std::vector<Transform> X;     ///< X[i]: frame i in frame i−1 (fixed · Motion(q_i))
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
};

/// Inverse dynamics by recursive Newton–Euler: τ = M(q) q̈ + C(q, q̇) q̇ + g(q) (eq. 3.39).
/// @param q, qd, qdd  joint positions (rad | m), velocities, accelerations; n entries each
/// @param tau         output joint torques / forces (N·m | N), n entries
/// @throws InvalidArgument on a wrong size or non-finite input, or a workspace of the wrong size
/// @throws MissingData when the model has no link inertias
void inverse_dynamics(const Model& model, DynamicsWorkspace& ws, const Eigen::Ref<const Eigen::VectorXd>& q,
                      const Eigen::Ref<const Eigen::VectorXd>& qd, const Eigen::Ref<const Eigen::VectorXd>& qdd,
                      Eigen::Ref<Eigen::VectorXd> tau);

/// Bias torque C(q, q̇) q̇ (Coriolis and centripetal terms; no gravity): RNEA at q̈ = 0, g = 0.
/// @param q, qd  n entries each;  @param c  output, n entries
/// @throws InvalidArgument, MissingData as inverse_dynamics
void bias(const Model& model, DynamicsWorkspace& ws, const Eigen::Ref<const Eigen::VectorXd>& q,
          const Eigen::Ref<const Eigen::VectorXd>& qd, Eigen::Ref<Eigen::VectorXd> c);

/// Gravity torque g(q): the torque that holds the arm still against the model's gravity.
/// @param q  n entries;  @param g  output, n entries
/// @throws InvalidArgument, MissingData as inverse_dynamics
void gravity_torque(const Model& model, DynamicsWorkspace& ws, const Eigen::Ref<const Eigen::VectorXd>& q,
                    Eigen::Ref<Eigen::VectorXd> g);

/// Nonlinear effects C(q, q̇) q̇ + g(q) in one RNEA pass (q̈ = 0, with gravity).
/// @throws InvalidArgument, MissingData as inverse_dynamics
void nonlinear_effects(const Model& model, DynamicsWorkspace& ws, const Eigen::Ref<const Eigen::VectorXd>& q,
                       const Eigen::Ref<const Eigen::VectorXd>& qd, Eigen::Ref<Eigen::VectorXd> h);

/// Joint-space inertia matrix M(q) (the source's I*) by the composite-rigid-body algorithm,
/// O(n²), symmetric.
/// @param M  output, n x n
/// @throws InvalidArgument, MissingData as inverse_dynamics
void mass_matrix(const Model& model, DynamicsWorkspace& ws, const Eigen::Ref<const Eigen::VectorXd>& q,
                 Eigen::Ref<Eigen::MatrixXd> M);

/// Computes M(q) into ws.M and its Cholesky factor into ws.llt.
/// @return false when M is not numerically positive definite (a joint that moves no inertia)
/// @throws InvalidArgument, MissingData as inverse_dynamics
bool factorize_mass_matrix(const Model& model, DynamicsWorkspace& ws, const Eigen::Ref<const Eigen::VectorXd>& q);

/// Forward dynamics q̈ = M(q)⁻¹ (τ − C(q, q̇) q̇ − g(q)) (eq. 3.40) through the Cholesky factor
/// of M, which stays in ws.llt (and M in ws.M) for further solves at the same q.
/// @param q, qd, tau  n entries each;  @param qdd  output, n entries
/// @return false (qdd set to NaN) when M is not positive definite
/// @throws InvalidArgument, MissingData as inverse_dynamics
bool forward_dynamics(const Model& model, DynamicsWorkspace& ws, const Eigen::Ref<const Eigen::VectorXd>& q,
                      const Eigen::Ref<const Eigen::VectorXd>& qd, const Eigen::Ref<const Eigen::VectorXd>& tau,
                      Eigen::Ref<Eigen::VectorXd> qdd);

namespace detail {
/// Throws MissingData unless the model has inertias, InvalidArgument unless ws fits the model.
void check_dynamics(const Model& model, const DynamicsWorkspace& ws);
/// RNEA core without validation. qd / qdd may be null (= zero); gravity on or off.
void rnea(const Model& model, DynamicsWorkspace& ws, const Eigen::Ref<const Eigen::VectorXd>& q, const double* qd,
          const double* qdd, bool with_gravity, Eigen::Ref<Eigen::VectorXd> tau);
/// CRBA core without validation (writes the full symmetric M).
void crba(const Model& model, DynamicsWorkspace& ws, const Eigen::Ref<const Eigen::VectorXd>& q,
          Eigen::Ref<Eigen::MatrixXd> M);
}  // namespace detail

}  // namespace directik
