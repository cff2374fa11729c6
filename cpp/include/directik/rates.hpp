#pragma once
/// @file rates.hpp
/// The analytic rate-level redundancy resolutions of the source's §3.1 (Lagrange multipliers):
///
///   min q̇ᵀq̇   s.t. J q̇ = ẋ                      q̇ = Jᵀ(JJᵀ)⁻¹ ẋ                          (eq. 3.18)
///   min q̇ᵀMq̇  s.t. J q̇ = ẋ                      q̇ = M⁻¹Jᵀ(JM⁻¹Jᵀ)⁻¹ ẋ                    (eq. 3.27)
///   min q̈ᵀq̈   s.t. J q̈ + J̇q̇ = ẍ                 q̈ = Jᵀ(JJᵀ)⁻¹ (ẍ − J̇q̇)                   (eq. 3.37)
///   min τᵀτ   s.t. J M⁻¹(τ − c − g) + J̇q̇ = ẍ     τ = M⁻¹Jᵀ(JM⁻²Jᵀ)⁻¹ (ẍ − J̇q̇ + JM⁻¹(c + g))  (eq. 3.46, corrected)
///
/// Minimum torque, derived (c = C(q, q̇)q̇, g = g(q), M symmetric positive definite):
/// with A = J M⁻¹ the constraint (eq. 3.41) reads A τ = ẍ − J̇q̇ + A (c + g) =: b, linear in τ.
/// The Hamiltonian ½τᵀτ + λᵀ(b − Aτ) is stationary at τ = Aᵀλ (eq. 3.45); substituting in
/// Aτ = b gives λ = (AAᵀ)⁻¹ b, so τ = Aᵀ(AAᵀ)⁻¹ b = M⁻¹Jᵀ(J M⁻² Jᵀ)⁻¹ (ẍ − J̇q̇ + J M⁻¹(c + g)).
/// The printed eq. 3.46 has −J M⁻¹(c + g) inside the last bracket: moving the known term
/// −A(c + g) of the constraint to the right-hand side flips its sign, so the printed form
/// misses ẍ by 2 J M⁻¹(c + g) (tests/python/test_rates.py shows both).
///
/// Every solution is a minimum-norm solution y = A⁺ b of a weighted problem: A = J (3.18, 3.37),
/// A = J L⁻ᵀ with M = LLᵀ and q̇ = L⁻ᵀ y (3.27), A = J M⁻¹ (3.46). A is decomposed by an SVD
/// A = U Σ Vᵀ, which gives both the rank and the solution y = V Σ⁻¹ Uᵀ b (accurate to cond(A)·ε,
/// where forming (AAᵀ)⁻¹ would lose cond(A)²·ε). Undamped calls of eqs. 3.18, 3.27 and 3.37
/// (not 3.46, whose A = J M⁻¹ is rarely that well conditioned) first try a cheaper route with
/// the same accuracy where it is safe: a Householder QR Aᵀ = QR gives y = Q R⁻ᵀ b (also
/// cond(A)·ε), and the eigenvalues of RᵀR = AAᵀ give σ_max, σ_min; when σ_min/σ_max < 1e-3
/// (kFastPathMinRatio, far above the rank tolerance) the call uses the SVD instead, so every
/// rank-deficient or ill-conditioned task, and every singular report, comes from the SVD.
///
/// Rank: the number of singular values above kRankTolerance · σ_max (σ_max the largest). A task
/// with rank < task dimension is singular: with damping λ = 0 the call returns
/// RateStatus::SingularJacobian, fills its outputs with NaN and reports the rank and the smallest
/// singular value. With λ > 0 it returns the damped least-squares solution
/// y = Aᵀ(AAᵀ + λ²I)⁻¹ b = V diag(σ/(σ² + λ²)) Uᵀ b, finite at any configuration.
///
/// Task: ẋ (or ẍ) with 6 entries is the full flange twist [v; ω] (rows of the geometric
/// Jacobian, world frame); 3 entries is position only (its first three rows).
///
/// Inputs are validated once at entry; afterwards nothing allocates (all buffers in RateWorkspace).

#include <Eigen/Core>
#include <Eigen/Eigenvalues>
#include <Eigen/QR>
#include <Eigen/SVD>

#include "directik/dynamics.hpp"
#include "directik/kinematics.hpp"

namespace directik {

/// Relative singular-value threshold for the rank decision: σ_i counts when σ_i > 1e-10 · σ_max.
/// Below it cond(A) > 1e10 and an undamped solution would amplify rounding beyond ~1e-6 relative.
inline constexpr double kRankTolerance = 1e-10;
/// Smallest σ_min/σ_max for which an undamped solve uses the QR route instead of the SVD.
inline constexpr double kFastPathMinRatio = 1e-3;

/// Outcome of a rate-level solve.
enum class RateStatus {
  Ok,                ///< full-rank task (or damped): outputs are the solution
  SingularJacobian,  ///< undamped and rank-deficient task Jacobian: outputs are NaN (Python raises
                     ///< SingularJacobianError)
};

/// Status plus the decomposition facts of the (weighted) task Jacobian A.
struct RateInfo {
  RateStatus status = RateStatus::Ok;
  int rank = 0;            ///< number of singular values of A above kRankTolerance · σ_max
  int task_dim = 0;        ///< rows of the task: 3 (position) or 6 (position and orientation)
  double sigma_min = 0.0;  ///< smallest singular value of A (0 when A has fewer columns than rows)
  double sigma_max = 0.0;  ///< largest singular value of A
};

/// Buffers for the rate solutions: a dynamics workspace, the Jacobian, the weighted task
/// matrix and its SVD, per task dimension (3 and 6) so switching task sizes does not allocate.
struct RateWorkspace {
  RateWorkspace() = default;
  /// Workspace sized for robot.dof() joints.
  explicit RateWorkspace(const Robot& robot) { resize(robot); }
  /// Sizes every buffer for robot (dyn for its links and couplings too); a no-op when already so.
  void resize(const Robot& robot);
  /// Sizes every buffer for n joints of an uncoupled robot; a no-op when already sized for n.
  void resize(int n);
  int dof() const { return dyn.n; }

  /// m x m matrices of the undamped fast path (m <= 6, no heap).
  using SmallMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::ColMajor, 6, 6>;

  /// Per task dimension m: A (m x n), its SVD and m-vectors.
  struct Task {
    Eigen::MatrixXd A;                        ///< weighted task Jacobian, m x n
    Eigen::MatrixXd At;                       ///< scratch n x m (Aᵀ before the weighting solve)
    Eigen::JacobiSVD<Eigen::MatrixXd> svd;    ///< thin SVD of A
    Eigen::VectorXd b;                        ///< right-hand side (m)
    Eigen::VectorXd coeff;                    ///< Uᵀb scaled by the (damped) inverse singular values
    // Undamped, well-conditioned fast path: Aᵀ = QR, eigenvalues of RᵀR = AAᵀ for the
    // singular values and the conditioning test, y = Q R⁻ᵀ b.
    Eigen::HouseholderQR<Eigen::MatrixXd> qr;            ///< QR of Aᵀ (n x m)
    SmallMatrix R, RtR;                                  ///< R (m x m) and RᵀR
    Eigen::SelfAdjointEigenSolver<SmallMatrix> eig;      ///< eigenvalues of RᵀR
    Eigen::VectorXd z;                                   ///< scratch solution (n)
  };
  DynamicsWorkspace dyn;
  Matrix6Xd J;              ///< geometric Jacobian, world frame, 6 x n
  Eigen::VectorXd h;        ///< c + g (n)
  Eigen::VectorXd y;        ///< scratch solution (n)
  Task task3, task6;
};

/// Minimum joint speeds: q̇ = Jᵀ(JJᵀ)⁻¹ẋ (eq. 3.18); damped: Jᵀ(JJᵀ + λ²I)⁻¹ẋ.
/// @param q        joint positions, n entries
/// @param xd       task velocity, 6 ([v; ω], m/s, rad/s, world frame) or 3 (v only)
/// @param damping  λ ≥ 0; 0 = exact (fails at singularities)
/// @param qd       output joint velocities, n entries
/// @throws InvalidArgument on wrong sizes, non-finite values, negative or non-finite damping
RateInfo min_joint_speed(const Robot& robot, RateWorkspace& ws, const Eigen::Ref<const Eigen::VectorXd>& q,
                         const Eigen::Ref<const Eigen::VectorXd>& xd, double damping, Eigen::Ref<Eigen::VectorXd> qd);

/// Minimum kinetic energy ½q̇ᵀM(q)q̇: q̇ = M⁻¹Jᵀ(JM⁻¹Jᵀ)⁻¹ẋ (eq. 3.27); damped: (JM⁻¹Jᵀ + λ²I).
/// Parameters as min_joint_speed.
/// @throws InvalidArgument as min_joint_speed, or when M(q) is not positive definite
/// @throws MissingData when the robot has no inertias
RateInfo min_kinetic_energy(const Robot& robot, RateWorkspace& ws, const Eigen::Ref<const Eigen::VectorXd>& q,
                            const Eigen::Ref<const Eigen::VectorXd>& xd, double damping,
                            Eigen::Ref<Eigen::VectorXd> qd);

/// Minimum joint accelerations: q̈ = Jᵀ(JJᵀ)⁻¹(ẍ − J̇q̇) (eq. 3.37); damped: (JJᵀ + λ²I).
/// @param qd   joint velocities, n entries
/// @param xdd  task acceleration, 6 ([a; α], classical, world frame) or 3 (a only)
/// @param qdd  output joint accelerations, n entries
/// @throws InvalidArgument as min_joint_speed
RateInfo min_joint_acceleration(const Robot& robot, RateWorkspace& ws, const Eigen::Ref<const Eigen::VectorXd>& q,
                                const Eigen::Ref<const Eigen::VectorXd>& qd,
                                const Eigen::Ref<const Eigen::VectorXd>& xdd, double damping,
                                Eigen::Ref<Eigen::VectorXd> qdd);

/// Minimum joint torques ½τᵀτ: τ = M⁻¹Jᵀ(JM⁻²Jᵀ)⁻¹(ẍ − J̇q̇ + JM⁻¹(c + g)) — eq. 3.46 with the
/// sign of the (c + g) term corrected (derivation in the file comment); damped: (JM⁻²Jᵀ + λ²I).
/// @param tau  output joint torques, n entries
/// @param qdd  output resulting joint accelerations M⁻¹(τ − c − g), n entries
/// @throws InvalidArgument as min_kinetic_energy;  @throws MissingData without inertias
RateInfo min_joint_torque(const Robot& robot, RateWorkspace& ws, const Eigen::Ref<const Eigen::VectorXd>& q,
                          const Eigen::Ref<const Eigen::VectorXd>& qd, const Eigen::Ref<const Eigen::VectorXd>& xdd,
                          double damping, Eigen::Ref<Eigen::VectorXd> tau, Eigen::Ref<Eigen::VectorXd> qdd);

}  // namespace directik
