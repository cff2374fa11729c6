#include "search/error_model.hpp"
#include "search/exploration.hpp"
#include "robot/kinematics_kernels.hpp"

#include <cmath>

#include "directik/kinematics.hpp"
#include "directik/patterns.hpp"

namespace directik::detail {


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

namespace {

/// The model at q, exact (Newton) or Gauss-Newton: g and H of E from one forward pass.
///
/// Joint i's axis z_i and origin o_i are those of the frame after its motion (a rotation about
/// z_i or a translation along it moves neither z_i nor, for a rotation, o_i). The flange moves
/// along joint i by dp_i = z_i x (p - o_i) (z_i for a prismatic joint) and turns by
/// dR_i = [z_i]x R; for i <= j (joint i nearer the base) its second derivatives are z_i x dp_j
/// and [z_i]x [z_j]x R (zero when joint i is prismatic). The Gauss-Newton model keeps the
/// products of first derivatives only, 2 sum_k dr_k/dq_i dr_k/dq_j over the residuals r_k.
template <bool GaussNewton>
double model_at(const Robot& robot, const ErrorTarget& error_target, const Eigen::VectorXd& q, SearchWorkspace& ws,
                Eigen::VectorXd& g, Eigen::MatrixXd& H) {
  const int n = ws.n;
  const auto& links = robot.links();
  const auto& forms = link_forms(robot);
  const double weight = error_target.weight();
  Transform T = robot.base();
  for (int i = 0; i < n; ++i) {
    const auto ui = static_cast<std::size_t>(i);
    apply_link(T, links[ui], forms[ui], q[i]);
    ws.axis[ui] = T.R.col(2);
    ws.motion[ui] = T.p;
  }
  T = T * robot.tool();
  ws.link_products += n + 1;
  ws.evaluations += n;
  const Vector3 r = T.p - error_target.target.p;
  const bool pose = error_target.goal == Goal::Pose, pointing = error_target.goal == Goal::Pointing;
  // Orientation residual: Pose, M = R R_D^T with |R - R_D|_F^2 = 6 - 2 tr M, whose slope along
  // joint i is -2 z_i . v (v the axial vector of M - M^T); Pointing, e = R a - d, x = R a moving
  // by z_i x x.
  Matrix3 M = Matrix3::Zero();
  Vector3 v = Vector3::Zero(), x = Vector3::Zero(), e = Vector3::Zero();
  double trace = 0.0, value = r.squaredNorm();
  if (pose) {
    M.noalias() = T.R * error_target.target.R.transpose();
    v = Vector3(M(1, 2) - M(2, 1), M(2, 0) - M(0, 2), M(0, 1) - M(1, 0));
    trace = M.trace();
    value += weight * (T.R - error_target.target.R).squaredNorm();
  } else if (pointing) {
    x = T.R * error_target.axis;
    e = x - error_target.direction;
    value += weight * 2.0 * e.squaredNorm();
  }
  for (int i = 0; i < n; ++i) {
    const auto ui = static_cast<std::size_t>(i);
    const Vector3& z = ws.axis[ui];
    const bool revolute = links[ui].type == JointType::Revolute;
    ws.motion[ui] = revolute ? Vector3(z.cross(T.p - ws.motion[ui])) : z;  // dp/dq_i
    ws.lever[ui] = r.cross(z);  // r . (z_i x u) = (r x z_i) . u
    g[i] = 2.0 * r.dot(ws.motion[ui]);
    if (!revolute) continue;
    if (pose) {
      g[i] -= 2.0 * weight * z.dot(v);
      ws.turned[ui].noalias() = M * z;
    } else if (pointing) {
      ws.turned[ui] = z.cross(x);  // dx/dq_i
      g[i] += 4.0 * weight * e.dot(ws.turned[ui]);
    }
  }
  for (int j = 0; j < n; ++j) {
    const auto uj = static_cast<std::size_t>(j);
    const bool revolute_j = links[uj].type == JointType::Revolute;
    for (int i = 0; i <= j; ++i) {
      const auto ui = static_cast<std::size_t>(i);
      const bool revolute_i = links[ui].type == JointType::Revolute;
      double h = ws.motion[ui].dot(ws.motion[uj]);
      if (!GaussNewton && revolute_i) h += ws.lever[ui].dot(ws.motion[uj]);
      h *= 2.0;
      if (revolute_i && revolute_j) {
        const Vector3& zi = ws.axis[ui];
        const Vector3& zj = ws.axis[uj];
        if (pose) {
          // Exact: 2 w (<dR_i, dR_j> + <R - R_D, [z_i]x [z_j]x R>) with <dR_i, dR_j> = 2 z_i . z_j.
          h += GaussNewton ? 4.0 * weight * zi.dot(zj) : 2.0 * weight * (zi.dot(zj) * trace - zi.dot(ws.turned[uj]));
        } else if (pointing) {
          double rotation = ws.turned[ui].dot(ws.turned[uj]);
          if (!GaussNewton) rotation += e.cross(zi).dot(ws.turned[uj]);
          h += 4.0 * weight * rotation;
        }
      }
      H(i, j) = h;
      H(j, i) = h;
    }
  }
  return value;
}

}  // namespace

double error_hessian(const Robot& robot, const ErrorTarget& error_target, const Eigen::VectorXd& q, SearchWorkspace& ws,
                     Eigen::VectorXd& g, Eigen::MatrixXd& H) {
  return model_at<false>(robot, error_target, q, ws, g, H);
}

double error_gauss_newton(const Robot& robot, const ErrorTarget& error_target, const Eigen::VectorXd& q,
                          SearchWorkspace& ws, Eigen::VectorXd& g, Eigen::MatrixXd& H) {
  return model_at<true>(robot, error_target, q, ws, g, H);
}

}  // namespace directik::detail
