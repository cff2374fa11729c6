#include "search/search_step.hpp"

#include <algorithm>
#include <cmath>

#include "search/error_model.hpp"
#include "search/exploration.hpp"

namespace directik::detail {

namespace {

/// BFGS update of the model Hessian H from the step q - ws.secant_point just taken and the change
/// of the slopes g - ws.previous_gradient (skipped when the curvature condition fails).
void bfgs_update(const Eigen::VectorXd& q, const Eigen::VectorXd& g, Eigen::MatrixXd& H, SearchWorkspace& ws) {
  Eigen::VectorXd& s = ws.direction;
  Eigen::VectorXd& y = ws.gradient_change;
  for (int i = 0; i < ws.n; ++i) {
    double d = q[i] - ws.secant_point[i];
    if (ws.continuous[static_cast<std::size_t>(i)]) d = wrap_angle(d);
    s[i] = d;
  }
  y = g - ws.previous_gradient;
  const double ys = y.dot(s);
  ws.slopes_plus.noalias() = H * s;
  const double sHs = s.dot(ws.slopes_plus);
  if (ys > 1e-12 * y.norm() * s.norm() && sHs > 0) {
    H.noalias() -= (ws.slopes_plus / sHs) * ws.slopes_plus.transpose();
    H.noalias() += (y / ys) * y.transpose();
  }
}

/// The secant model at q: slopes into g, the Hessian from the exact curvatures on a start's first
/// step, BFGS-updated on the later ones.
void secant_model(const Robot& robot, const ErrorTarget& error_target, const Eigen::VectorXd& q,
                  ModelStepState& state, SearchWorkspace& ws) {
  Eigen::VectorXd& g = ws.gradient;
  Eigen::MatrixXd& H = ws.hessian;
  error_slopes(robot, error_target, q, ws, g, ws.model_diag);
  if (!state.secant_ready) {
    const double floor = 1e-12 * std::max(1.0, ws.model_diag.cwiseAbs().maxCoeff());
    H.setZero();
    for (int i = 0; i < ws.n; ++i) H(i, i) = std::max(ws.model_diag[i], floor);
    state.secant_ready = true;
  } else {
    bfgs_update(q, g, H, ws);
  }
  ws.previous_gradient = g;
  ws.secant_point = q;
}

/// ws.held[i] = 1 for a joint at a limit whose slope pushes it further out: the step leaves it there.
void mark_held(const Robot& robot, const Eigen::VectorXd& q, const Eigen::VectorXd& g, SearchWorkspace& ws) {
  for (int i = 0; i < ws.n; ++i) {
    const bool at_limit = !ws.continuous[static_cast<std::size_t>(i)] &&
                          ((q[i] >= robot.upper()[i] && g[i] < 0) || (q[i] <= robot.lower()[i] && g[i] > 0));
    ws.held[i] = at_limit ? 1.0 : 0.0;
  }
}

/// L L^T = A in place (the lower triangle of A becomes L; the strict upper one is not read):
/// the plain column Cholesky, a few hundred flops at these sizes, where Eigen's LLT spends more
/// on its block expressions than on the arithmetic (measured: 11% of a median solve on the Panda
/// before). False when a pivot is not positive (or NaN): A is not positive definite.
bool cholesky_in_place(Eigen::MatrixXd& A) {
  const Eigen::Index n = A.rows();
  for (Eigen::Index j = 0; j < n; ++j) {
    double d = A(j, j);
    for (Eigen::Index k = 0; k < j; ++k) d -= A(j, k) * A(j, k);
    if (!(d > 0.0)) return false;
    d = std::sqrt(d);
    A(j, j) = d;
    const double inverse = 1.0 / d;
    for (Eigen::Index i = j + 1; i < n; ++i) {
      double s = A(i, j);
      for (Eigen::Index k = 0; k < j; ++k) s -= A(i, k) * A(j, k);
      A(i, j) = s * inverse;
    }
  }
  return true;
}

/// x <- (L L^T)^-1 x with L the lower triangle of a cholesky_in_place factor.
void cholesky_solve_in_place(const Eigen::MatrixXd& L, Eigen::VectorXd& x) {
  const Eigen::Index n = L.rows();
  for (Eigen::Index i = 0; i < n; ++i) {
    double s = x[i];
    for (Eigen::Index k = 0; k < i; ++k) s -= L(i, k) * x[k];
    x[i] = s / L(i, i);
  }
  for (Eigen::Index i = n - 1; i >= 0; --i) {
    double s = x[i];
    for (Eigen::Index k = i + 1; k < n; ++k) s -= L(k, i) * x[k];
    x[i] = s / L(i, i);
  }
}

/// Factorises H + damping * diag|H| with the held joints' rows and columns removed, into
/// ws.damped; false when it is not positive definite.
bool factorise_damped(double damping, double scale, SearchWorkspace& ws) {
  const Eigen::MatrixXd& H = ws.hessian;
  ws.damped = H;
  for (int i = 0; i < ws.n; ++i) ws.damped(i, i) += damping * std::max(std::abs(H(i, i)), 1e-9 * scale);
  for (int i = 0; i < ws.n; ++i) {
    if (ws.held[i] == 0.0) continue;
    ws.damped.row(i).setZero();
    ws.damped.col(i).setZero();
    ws.damped(i, i) = 1.0;
  }
  return cholesky_in_place(ws.damped);
}

/// Solves the factorised system for the step into ws.model_step; returns the model's predicted decrease.
double model_step_from_factor(SearchWorkspace& ws) {
  const Eigen::VectorXd& g = ws.gradient;
  for (int i = 0; i < ws.n; ++i) ws.model_step[i] = ws.held[i] != 0.0 ? 0.0 : g[i];
  cholesky_solve_in_place(ws.damped, ws.model_step);
  ws.model_step = -ws.model_step;
  ws.slopes_plus.noalias() = ws.hessian * ws.model_step;
  return -(g.dot(ws.model_step) + 0.5 * ws.model_step.dot(ws.slopes_plus));
}

/// Nielsen's update (Madsen, Nielsen & Tingleff 2004) after an accepted step: shrink the damping
/// smoothly with the agreement rho of model and error.
void shrink_damping(double rho, ModelStepState& state) {
  const double t = 2.0 * rho - 1.0;
  state.damping *= std::max(0.1, 1.0 - t * t * t);
  if (state.damping < 1e-15) state.damping = 0.0;
  state.damping_growth = 2.0;
}

}  // namespace

bool search_step(SearchStep kind, const Robot& robot, const ErrorTarget& error_target, Eigen::VectorXd& q,
                 PointError& e, ModelStepState& state, SearchWorkspace& ws) {
  if (kind == SearchStep::GaussNewton) {
    error_gauss_newton(robot, error_target, q, ws, ws.gradient, ws.hessian);
  } else if (kind == SearchStep::Curvature) {
    error_hessian(robot, error_target, q, ws, ws.gradient, ws.hessian);
  } else {
    secant_model(robot, error_target, q, state, ws);
  }
  mark_held(robot, q, ws.gradient, ws);
  const double scale = std::max(1e-300, ws.hessian.diagonal().cwiseAbs().maxCoeff());
  for (int retry = 0; retry < 4; ++retry) {
    if (!factorise_damped(state.damping, scale, ws)) {
      state.damping = std::max(state.damping * 10.0, 1e-9);
      continue;
    }
    const double predicted = model_step_from_factor(ws);
    for (int i = 0; i < ws.n; ++i) ws.line[i] = trial_coordinate(robot, ws, i, q[i] + ws.model_step[i]);
    const PointError e1 = evaluate(robot, error_target, ws.line, ws);
    if (e1.error < e.error) {
      shrink_damping(predicted > 0 ? (e.error - e1.error) / predicted : 0.0, state);
      q = ws.line;
      e = e1;
      return true;
    }
    // A rejected step: grow the damping geometrically on repeated failures.
    state.damping = std::max(state.damping * state.damping_growth, 1e-9);
    state.damping_growth *= 2.0;
  }
  return false;
}

}  // namespace directik::detail
