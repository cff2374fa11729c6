#include "directik/rates.hpp"
#include "dynamics/dynamics_kernels.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "directik/error.hpp"

namespace directik {

void RateWorkspace::resize(const Robot& robot) {
  resize(robot.dof());
  dyn.resize(robot);
}

void RateWorkspace::resize(int n) {
  if (dyn.n == n && J.cols() == n && task6.A.cols() == n) return;
  dyn.resize(n);
  J.setZero(6, n);
  h.setZero(n);
  y.setZero(n);
  for (Task* t : {&task3, &task6}) {
    const int m = t == &task3 ? 3 : 6;
    t->A.setZero(m, n);
    t->At.setZero(n, m);
    t->svd = Eigen::JacobiSVD<Eigen::MatrixXd>(m, n, Eigen::ComputeThinU | Eigen::ComputeThinV);
    t->b.setZero(m);
    t->coeff.setZero(std::min(m, n));
    t->qr = Eigen::HouseholderQR<Eigen::MatrixXd>(n, m);
    t->R.setZero(m, m);
    t->RtR.setZero(m, m);
    t->eig = Eigen::SelfAdjointEigenSolver<SmallMatrix>(m);
    t->z.setZero(n);
  }
}

namespace {

void check_workspace(const Robot& robot, const RateWorkspace& ws) {
  if (ws.dyn.n != robot.dof() || ws.J.cols() != robot.dof()) {
    throw InvalidArgument("rate workspace: expected " + std::to_string(robot.dof()) + " joints, got " +
                          std::to_string(ws.dyn.n));
  }
}

int check_task(const Eigen::Ref<const Eigen::VectorXd>& x, const char* what) {
  if (x.size() != 3 && x.size() != 6) {
    throw InvalidArgument(std::string(what) + ": expected 3 (position) or 6 (position and orientation) entries, got " +
                          std::to_string(x.size()));
  }
  detail::check_finite(what, x.data(), static_cast<long>(x.size()));
  return static_cast<int>(x.size());
}

void check_damping(double damping) {
  if (!(damping >= 0.0) || !std::isfinite(damping)) {
    throw InvalidArgument("damping: expected a finite value >= 0, got " + detail::format_number(damping));
  }
}

RateWorkspace::Task& task_for(RateWorkspace& ws, int m) { return m == 3 ? ws.task3 : ws.task6; }

// Undamped y = A⁺ b through Aᵀ = QR when A is well conditioned (see rates.hpp); false, with
// nothing written, when the SVD must decide.
bool solve_task_qr(RateWorkspace::Task& t, RateInfo& info, Eigen::Ref<Eigen::VectorXd> y) {
  const int m = static_cast<int>(t.A.rows()), n = static_cast<int>(t.A.cols());
  if (n < m) return false;
  t.At = t.A.transpose();
  t.qr.compute(t.At);
  // σ_max ≥ max|R_ii| and σ_min ≤ min|R_ii|: a spread of the diagonal beyond the bound already
  // proves the SVD is needed, before the eigenvalues are paid for.
  const auto diag = t.qr.matrixQR().diagonal().cwiseAbs();
  if (!(diag.minCoeff() >= kFastPathMinRatio * diag.maxCoeff())) return false;
  t.R = t.qr.matrixQR().topRows(m).triangularView<Eigen::Upper>();
  t.RtR.noalias() = t.R.transpose() * t.R;
  t.eig.compute(t.RtR, Eigen::EigenvaluesOnly);
  if (t.eig.info() != Eigen::Success) return false;
  const double lambda_min = t.eig.eigenvalues()[0], lambda_max = t.eig.eigenvalues()[m - 1];
  if (!(lambda_max > 0.0) || !(lambda_min >= kFastPathMinRatio * kFastPathMinRatio * lambda_max)) return false;
  info.sigma_max = std::sqrt(lambda_max);
  info.sigma_min = std::sqrt(lambda_min);
  info.rank = m;
  t.z.setZero();
  t.z.head(m) = t.b;
  t.R.triangularView<Eigen::Upper>().transpose().solveInPlace(t.z.head(m));
  // z <- Q z = H_0 ... H_{m-1} z, H_k = I - h_k v_k v_kᵀ, v_k = [0; 1; essential part in column k]
  // (written out: Eigen's HouseholderSequence applied to a vector allocates a temporary).
  const Eigen::MatrixXd& QR = t.qr.matrixQR();
  const Eigen::VectorXd& h = t.qr.hCoeffs();
  for (int k = m - 1; k >= 0; --k) {
    const int len = n - k - 1;
    const double w = h[k] * (t.z[k] + QR.col(k).tail(len).dot(t.z.tail(len)));
    t.z[k] -= w;
    t.z.tail(len) -= w * QR.col(k).tail(len);
  }
  y = t.z;
  return true;
}

// Whether an undamped solve tries the QR route first. A = J M⁻¹ (minimum torque) carries the
// spread of the inertias squared: cond(A) is 1e3-1e5 on the bundled arms (PUMA 560 median
// 1.8e5), so the attempt would nearly always fall through to the SVD and only add its cost.
enum class Route { QrFirst, SvdOnly };

// y = A⁺ b (undamped, full rank) or Aᵀ(AAᵀ + λ²I)⁻¹ b (damped), from the SVD of t.A, or from
// the QR route when allowed and A is well conditioned.
RateInfo solve_task(RateWorkspace::Task& t, double damping, Eigen::Ref<Eigen::VectorXd> y,
                    Route route = Route::QrFirst) {
  RateInfo info;
  const int m = static_cast<int>(t.A.rows());
  info.task_dim = m;
  if (damping == 0.0 && route == Route::QrFirst && solve_task_qr(t, info, y)) return info;
  t.svd.compute(t.A);
  const auto& s = t.svd.singularValues();
  const int k = static_cast<int>(s.size());
  info.sigma_max = k > 0 ? s[0] : 0.0;
  info.sigma_min = k < m ? 0.0 : s[k - 1];
  const double tol = kRankTolerance * info.sigma_max;
  info.rank = 0;
  for (int i = 0; i < k; ++i) {
    if (s[i] > tol && s[i] > 0.0) ++info.rank;
  }
  if (damping == 0.0 && info.rank < m) {
    info.status = RateStatus::SingularJacobian;
    y.setConstant(std::numeric_limits<double>::quiet_NaN());
    return info;
  }
  t.coeff.noalias() = t.svd.matrixU().transpose() * t.b;
  const double lambda2 = damping * damping;
  for (int i = 0; i < k; ++i) {
    const double sigma = s[i];
    t.coeff[i] *= damping == 0.0 ? 1.0 / sigma : sigma / (sigma * sigma + lambda2);
  }
  y.noalias() = t.svd.matrixV() * t.coeff;
  return info;
}

void fill_nan(Eigen::Ref<Eigen::VectorXd> v) { v.setConstant(std::numeric_limits<double>::quiet_NaN()); }

// Factorises M(q) into ws.dyn.llt; throws when M is not positive definite.
void factorize_or_throw(const Robot& robot, RateWorkspace& ws, const Eigen::Ref<const Eigen::VectorXd>& q) {
  detail::crba(robot, ws.dyn, q, ws.dyn.M);
  ws.dyn.llt.compute(ws.dyn.M);
  if (ws.dyn.llt.info() != Eigen::Success) {
    throw InvalidArgument("mass matrix: expected positive definite M(q), got a non-positive pivot (a joint moves no inertia)");
  }
}

}  // namespace

RateInfo min_joint_speed(const Robot& robot, RateWorkspace& ws, const Eigen::Ref<const Eigen::VectorXd>& q,
                         const Eigen::Ref<const Eigen::VectorXd>& xd, double damping, Eigen::Ref<Eigen::VectorXd> qd) {
  check_workspace(robot, ws);
  robot.check_configuration(q, "q");
  const int m = check_task(xd, "xd");
  check_damping(damping);
  detail::check_size("qd", robot.dof(), static_cast<long>(qd.size()));
  robot.jacobian(q, ws.J);
  RateWorkspace::Task& t = task_for(ws, m);
  t.A = ws.J.topRows(m);
  t.b = xd;
  return solve_task(t, damping, qd);
}

RateInfo min_kinetic_energy(const Robot& robot, RateWorkspace& ws, const Eigen::Ref<const Eigen::VectorXd>& q,
                            const Eigen::Ref<const Eigen::VectorXd>& xd, double damping,
                            Eigen::Ref<Eigen::VectorXd> qd) {
  check_workspace(robot, ws);
  detail::check_dynamics(robot, ws.dyn);
  robot.check_configuration(q, "q");
  const int m = check_task(xd, "xd");
  check_damping(damping);
  detail::check_size("qd", robot.dof(), static_cast<long>(qd.size()));
  robot.jacobian(q, ws.J);
  factorize_or_throw(robot, ws, q);
  // With M = LLᵀ and y = Lᵀq̇ the criterion is yᵀy and the constraint (J L⁻ᵀ) y = ẋ.
  RateWorkspace::Task& t = task_for(ws, m);
  t.At = ws.J.topRows(m).transpose();
  ws.dyn.llt.matrixL().solveInPlace(t.At);
  t.A = t.At.transpose();
  t.b = xd;
  const RateInfo info = solve_task(t, damping, ws.y);
  if (info.status != RateStatus::Ok) {
    fill_nan(qd);
    return info;
  }
  ws.dyn.llt.matrixU().solveInPlace(ws.y);
  qd = ws.y;
  return info;
}

RateInfo min_joint_acceleration(const Robot& robot, RateWorkspace& ws, const Eigen::Ref<const Eigen::VectorXd>& q,
                                const Eigen::Ref<const Eigen::VectorXd>& qd,
                                const Eigen::Ref<const Eigen::VectorXd>& xdd, double damping,
                                Eigen::Ref<Eigen::VectorXd> qdd) {
  check_workspace(robot, ws);
  robot.check_configuration(q, "q");
  robot.check_configuration(qd, "qd");
  const int m = check_task(xdd, "xdd");
  check_damping(damping);
  detail::check_size("qdd", robot.dof(), static_cast<long>(qdd.size()));
  robot.jacobian(q, ws.J);
  const Vector6 jdqd = robot.jdot_qd(q, qd);
  RateWorkspace::Task& t = task_for(ws, m);
  t.A = ws.J.topRows(m);
  t.b = xdd - jdqd.head(m);
  return solve_task(t, damping, qdd);
}

RateInfo min_joint_torque(const Robot& robot, RateWorkspace& ws, const Eigen::Ref<const Eigen::VectorXd>& q,
                          const Eigen::Ref<const Eigen::VectorXd>& qd, const Eigen::Ref<const Eigen::VectorXd>& xdd,
                          double damping, Eigen::Ref<Eigen::VectorXd> tau, Eigen::Ref<Eigen::VectorXd> qdd) {
  check_workspace(robot, ws);
  detail::check_dynamics(robot, ws.dyn);
  robot.check_configuration(q, "q");
  robot.check_configuration(qd, "qd");
  const int m = check_task(xdd, "xdd");
  check_damping(damping);
  detail::check_size("tau", robot.dof(), static_cast<long>(tau.size()));
  detail::check_size("qdd", robot.dof(), static_cast<long>(qdd.size()));
  robot.jacobian(q, ws.J);
  const Vector6 jdqd = robot.jdot_qd(q, qd);
  factorize_or_throw(robot, ws, q);
  detail::rnea(robot, ws.dyn, q, qd.data(), nullptr, true, ws.h);  // h = c + g
  // A = J M⁻¹ (M symmetric, so Aᵀ = M⁻¹Jᵀ); b = ẍ − J̇q̇ + A (c + g): the corrected eq. 3.46.
  RateWorkspace::Task& t = task_for(ws, m);
  t.At = ws.J.topRows(m).transpose();
  ws.dyn.llt.solveInPlace(t.At);
  t.A = t.At.transpose();
  t.b = xdd - jdqd.head(m);
  t.b.noalias() += t.A * ws.h;
  const RateInfo info = solve_task(t, damping, tau, Route::SvdOnly);
  if (info.status != RateStatus::Ok) {
    fill_nan(qdd);
    return info;
  }
  ws.y = tau - ws.h;
  ws.dyn.llt.solveInPlace(ws.y);
  qdd = ws.y;
  return info;
}

}  // namespace directik
