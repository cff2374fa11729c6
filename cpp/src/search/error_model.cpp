#include "search/error_model.hpp"
#include "search/exploration.hpp"
#include "robot/kinematics_kernels.hpp"

#include <cmath>

#include "directik/kinematics.hpp"
#include "directik/patterns.hpp"

namespace directik::detail {

namespace {

/// Shift of joint j for the mixed curvatures. Any value is exact (see the header); a quarter
/// turn keeps the divisor 2 sin h large, so rounding in the slopes is not amplified.
constexpr double revolute_shift = M_PI / 4;
constexpr double prismatic_shift = 0.1;  // m

/// dE/dq_i of the pose A * Motion(q_i) * S (cos q_i = c, sin q_i = s): the slope of the
/// one-joint closed form (JointErrorTerms) without its other coefficients. Position:
/// 2 r . dr with r = A.p + A.R Rz(q) u - p_D; rotation: 2 weight (D_1 . x0 - D_0 . x1) with
/// x0, x1 the rotated first two columns of A.R and D = R_D S.R^T.
inline double joint_slope(const Transform& A, JointType type, const Transform& S, const ErrorTarget& error_target, double q,
                          double c, double s, double weight) {
  const Transform& target = error_target.target;
  const Vector3& u = S.p;
  if (type == JointType::Prismatic) {
    const Vector3 r = A.p + A.R * u + q * A.R.col(2) - target.p;
    return 2.0 * r.dot(A.R.col(2));
  }
  const Vector3 x0 = c * A.R.col(0) + s * A.R.col(1), x1 = c * A.R.col(1) - s * A.R.col(0);
  const Vector3 r = A.p + x0 * u.x() + x1 * u.y() + A.R.col(2) * u.z() - target.p;
  const Vector3 dr = x1 * u.x() - x0 * u.y();
  double slope = 2.0 * r.dot(dr);
  if (error_target.goal == Goal::Pose) {
    Vector3 D0, D1;
    D0.noalias() = target.R * S.R.row(0).transpose();
    D1.noalias() = target.R * S.R.row(1).transpose();
    slope += 2.0 * weight * (D1.dot(x0) - D0.dot(x1));
  } else if (error_target.goal == Goal::Pointing) {
    const Vector3 v = S.R * error_target.axis;  // 2 |x - d|^2 with x = A.R Rz(q) v
    const Vector3 x = x0 * v.x() + x1 * v.y() + A.R.col(2) * v.z() - error_target.direction;
    const Vector3 dx = x1 * v.x() - x0 * v.y();
    slope += 4.0 * weight * x.dot(dx);
  }
  return slope;
}

/// Slopes g_i (i > j) at q with q_j replaced by theta_j, reusing the pass at q: the poses before
/// joints 0..j and after joints i > j do not depend on q_j. (The slopes g_i, i < j, would give
/// the same mixed curvatures H_ij = H_ji a second time.)
void shifted_slopes(const Robot& robot, const ErrorTarget& error_target, const Eigen::VectorXd& q, int j, double theta_j,
                    SearchWorkspace& ws, Eigen::VectorXd& g) {
  const auto& links = robot.links();
  const int n = ws.n;
  const double weight = error_target.weight();
  const auto uj = static_cast<std::size_t>(j);
  const double cj = std::cos(theta_j), sj = std::sin(theta_j);
  const Eigen::VectorXd& cq = ws.cos_q;
  const Eigen::VectorXd& sq = ws.sin_q;
  if (j + 1 < n) {
    Transform A = ws.before[uj];
    apply_joint_motion_cs(A, links[uj].type, theta_j, cj, sj);
    for (int i = j + 1; i < n; ++i) {
      const auto ui = static_cast<std::size_t>(i);
      A = A * links[ui].fixed;
      g[i] = joint_slope(A, links[ui].type, ws.after[ui], error_target, q[i], cq[i], sq[i], weight);
      apply_joint_motion_cs(A, links[ui].type, q[i], cq[i], sq[i]);
    }
    ws.link_products += 2L * (n - 1 - j);
    ws.evaluations += n - 1 - j;
  }
}

}  // namespace

double error_slopes(const Robot& robot, const ErrorTarget& error_target, const Eigen::VectorXd& q, SearchWorkspace& ws,
                    Eigen::VectorXd& g, Eigen::VectorXd& diag) {
  const auto& links = robot.links();
  const double weight = error_target.weight();
  prefix_pass(robot, q, ws);
  suffix_pass(robot, q, ws);
  for (int i = 0; i < ws.n; ++i) {
    const auto ui = static_cast<std::size_t>(i);
    JointErrorTerms& t = ws.terms[ui];
    t.compute(ws.before[ui], links[ui].type, ws.after[ui], error_target);
    t.slope_curvature(q[i], weight, g[i], diag[i]);
  }
  ws.link_products += ws.n;
  ws.evaluations += ws.n;
  const JointErrorTerms& last = ws.terms[static_cast<std::size_t>(ws.n - 1)];
  return last.position_sq(q[ws.n - 1]) + weight * last.rotation_sq(q[ws.n - 1]);
}

double error_hessian(const Robot& robot, const ErrorTarget& error_target, const Eigen::VectorXd& q, SearchWorkspace& ws,
                     Eigen::VectorXd& g, Eigen::MatrixXd& H) {
  const int n = ws.n;
  const double value = error_slopes(robot, error_target, q, ws, g, ws.model_diag);
  for (int i = 0; i < n; ++i) {
    ws.cos_q[i] = std::cos(q[i]);
    ws.sin_q[i] = std::sin(q[i]);
  }
  for (int j = 0; j < n; ++j) {
    const bool revolute = robot.links()[static_cast<std::size_t>(j)].type == JointType::Revolute;
    const double h = revolute ? revolute_shift : prismatic_shift;
    shifted_slopes(robot, error_target, q, j, q[j] + h, ws, ws.slopes_plus);
    shifted_slopes(robot, error_target, q, j, q[j] - h, ws, ws.slopes_minus);
    const double divisor = revolute ? 2.0 * std::sin(h) : 2.0 * h;
    H(j, j) = ws.model_diag[j];
    for (int i = j + 1; i < n; ++i) {
      const double v = (ws.slopes_plus[i] - ws.slopes_minus[i]) / divisor;
      H(i, j) = v;
      H(j, i) = v;
    }
  }
  return value;
}

}  // namespace directik::detail
