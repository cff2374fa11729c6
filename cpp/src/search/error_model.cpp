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

/// One forward pass at q: each joint's world axis z_i into ws.axis and its origin o_i into
/// ws.motion (the frame after its motion: a rotation about z_i or a translation along it moves
/// neither z_i nor, for a rotation, o_i); returns the flange pose.
Transform joint_frames(const Robot& robot, const Eigen::VectorXd& q, SearchWorkspace& ws) {
  const auto& links = robot.links();
  const auto& forms = link_forms(robot);
  Transform T = robot.base();
  for (int i = 0; i < ws.n; ++i) {
    const auto ui = static_cast<std::size_t>(i);
    apply_link(T, links[ui], forms[ui], q[i]);
    ws.axis[ui] = T.R.col(2);
    ws.motion[ui] = T.p;
  }
  ws.link_products += ws.n + 1;
  ws.evaluations += ws.n;
  return T * robot.tool();
}

/// The residuals at the flange pose T: r = p - p_D and the orientation's. Pose: M = R R_D^T,
/// with |R - R_D|_F^2 = 6 - 2 tr M, whose slope along joint i is -2 z_i . v (v the axial vector
/// of M - M^T). Pointing: e = x - d with x = R a moving by z_i x x.
struct Residuals {
  Residuals(const ErrorTarget& target, const Transform& T) : r(T.p - target.target.p) {
    value = r.squaredNorm();
    if (target.goal == Goal::Pose) {
      M.noalias() = T.R * target.target.R.transpose();
      v = Vector3(M(1, 2) - M(2, 1), M(2, 0) - M(0, 2), M(0, 1) - M(1, 0));
      trace = M.trace();
      value += target.weight() * (T.R - target.target.R).squaredNorm();
    } else if (target.goal == Goal::Pointing) {
      x = T.R * target.axis;
      e = x - target.direction;
      value += target.weight() * 2.0 * e.squaredNorm();
    }
  }
  Vector3 r;
  Matrix3 M = Matrix3::Zero();
  Vector3 v = Vector3::Zero(), x = Vector3::Zero(), e = Vector3::Zero();
  double trace = 0.0, value = 0.0;
};

/// g from the pass: the flange's motion dp_i = z_i x (p - o_i) (z_i for a prismatic joint) into
/// ws.motion and dx_i = z_i x x (Pointing) into ws.turned; for the exact Hessian also r x z_i
/// into ws.lever and M z_i (Pose) into ws.turned (the Gauss-Newton model reads neither).
template <bool GaussNewton>
void model_slopes(const Robot& robot, const ErrorTarget& target, const Transform& T, const Residuals& res,
                  SearchWorkspace& ws, Eigen::VectorXd& g) {
  const double weight = target.weight();
  for (int i = 0; i < ws.n; ++i) {
    const auto ui = static_cast<std::size_t>(i);
    const Vector3& z = ws.axis[ui];
    const bool revolute = robot.links()[ui].type == JointType::Revolute;
    ws.motion[ui] = revolute ? Vector3(z.cross(T.p - ws.motion[ui])) : z;
    if (!GaussNewton) ws.lever[ui] = res.r.cross(z);  // r . (z_i x u) = (r x z_i) . u
    g[i] = 2.0 * res.r.dot(ws.motion[ui]);
    if (!revolute) continue;
    if (target.goal == Goal::Pose) {
      g[i] -= 2.0 * weight * z.dot(res.v);
      if (!GaussNewton) ws.turned[ui].noalias() = res.M * z;
    } else if (target.goal == Goal::Pointing) {
      ws.turned[ui] = z.cross(res.x);
      g[i] += 4.0 * weight * res.e.dot(ws.turned[ui]);
    }
  }
}

/// H_ij, i <= j (joint i nearer the base), from the slopes' vectors: the second derivatives of
/// the flange along joints i and j are z_i x dp_j and [z_i]x [z_j]x R (zero when i is prismatic);
/// the Gauss-Newton model keeps the products of first derivatives only.
template <bool GaussNewton>
double model_entry(bool revolute_i, bool revolute_j, std::size_t ui, std::size_t uj, const ErrorTarget& target,
                   const Residuals& res, const SearchWorkspace& ws) {
  double h = ws.motion[ui].dot(ws.motion[uj]);
  if (!GaussNewton && revolute_i) h += ws.lever[ui].dot(ws.motion[uj]);
  h *= 2.0;
  if (!(revolute_i && revolute_j)) return h;
  const double weight = target.weight();
  const Vector3& zi = ws.axis[ui];
  const Vector3& zj = ws.axis[uj];
  if (target.goal == Goal::Pose) {
    // Exact: 2 w (<dR_i, dR_j> + <R - R_D, [z_i]x [z_j]x R>) with <dR_i, dR_j> = 2 z_i . z_j.
    h += GaussNewton ? 4.0 * weight * zi.dot(zj) : 2.0 * weight * (zi.dot(zj) * res.trace - zi.dot(ws.turned[uj]));
  } else if (target.goal == Goal::Pointing) {
    double rotation = ws.turned[ui].dot(ws.turned[uj]);
    if (!GaussNewton) rotation += res.e.cross(zi).dot(ws.turned[uj]);
    h += 4.0 * weight * rotation;
  }
  return h;
}

/// The model at q, exact (Newton) or Gauss-Newton: value, g and H of E from one forward pass.
template <bool GaussNewton>
double model_at(const Robot& robot, const ErrorTarget& error_target, const Eigen::VectorXd& q, SearchWorkspace& ws,
                Eigen::VectorXd& g, Eigen::MatrixXd& H) {
  const Transform T = joint_frames(robot, q, ws);
  const Residuals res(error_target, T);
  model_slopes<GaussNewton>(robot, error_target, T, res, ws, g);
  const auto& links = robot.links();
  for (int j = 0; j < ws.n; ++j) {
    const auto uj = static_cast<std::size_t>(j);
    const bool revolute_j = links[uj].type == JointType::Revolute;
    for (int i = 0; i <= j; ++i) {
      const auto ui = static_cast<std::size_t>(i);
      const double h = model_entry<GaussNewton>(links[ui].type == JointType::Revolute, revolute_j, ui, uj, error_target,
                                                res, ws);
      H(i, j) = h;
      H(j, i) = h;
    }
  }
  return res.value;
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
