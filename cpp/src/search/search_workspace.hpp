#pragma once
/// @file search/search_workspace.hpp
/// Buffers of one solver (one per thread), allocated once; the search loop allocates nothing.

#include <Eigen/Core>
#include <vector>

#include "search/error_target.hpp"
#include "directik/robot.hpp"

namespace directik::detail {

/// One evaluated point: the driving error and its two squared parts.
struct PointError {
  double error = 0.0;
  double position_sq = 0.0;  ///< |p - p_D|^2 (m^2)
  double rotation_sq = 0.0;  ///< sum_ij (r_ij - r_ijD)^2
};

/// Work buffers for the search on one robot.
struct SearchWorkspace {
  explicit SearchWorkspace(const Robot& robot)
      : n(robot.dof()),
        before(static_cast<std::size_t>(n)),
        after(static_cast<std::size_t>(n)),
        stack(static_cast<std::size_t>(n)),
        axis(static_cast<std::size_t>(n)),
        motion(static_cast<std::size_t>(n)),
        lever(static_cast<std::size_t>(n)),
        turned(static_cast<std::size_t>(n)),
        terms(static_cast<std::size_t>(n)),
        continuous(static_cast<std::size_t>(n)),
        trial(n),
        best(n),
        base(n),
        previous(n),
        direction(n),
        step(n),
        scale(n),
        line(n),
        gradient(n),
        model_diag(n),
        slopes_plus(n),
        model_step(n),
        previous_gradient(n),
        secant_point(n),
        gradient_change(n),
        held(n),
        hessian(n, n),
        damped(n, n) {
    for (int i = 0; i < n; ++i) continuous[static_cast<std::size_t>(i)] = robot.is_continuous(i) ? 1 : 0;
    hessian.setZero();
    damped.setZero();
  }

  int n;
  std::vector<Transform> before;         ///< before[i]: world pose just before joint i's motion
  std::vector<Transform> after;          ///< after[i]: chain after joint i's motion, tool included
  std::vector<Transform> stack;          ///< tree explorations: before[i] along the current branch
  /// The SEARCH step's model pass (error_gauss_newton, error_hessian): per joint, the axis z_i and
  /// the flange's motion along it (z_i x (p - o_i), or z_i for a prismatic joint); for the exact
  /// Hessian also r x z_i and M z_i (Pose); for a pointing goal dx_i = z_i x x.
  std::vector<Vector3> axis, motion, lever, turned;
  std::vector<JointErrorTerms> terms;    ///< per-joint closed-form terms
  std::vector<char> continuous;          ///< joint i wraps (no finite limits)
  Eigen::VectorXd trial, best, base, previous, direction, step, scale, line;
  /// Curvature model (search/error_model.hpp): slopes, curvatures, the step and its system.
  Eigen::VectorXd gradient, model_diag, slopes_plus, model_step, previous_gradient, secant_point, gradient_change;
  Eigen::VectorXd held;  ///< SEARCH step: 1 for a joint held at a limit by its slope, else 0
  Eigen::MatrixXd hessian;
  Eigen::MatrixXd damped;  ///< SEARCH step: the damped system, then its Cholesky factor L (lower triangle)
  long evaluations = 0;    ///< error values computed (trial points)
  long link_products = 0;  ///< rigid-transform compositions and closed-form term evaluations

  void reset_counters() {
    evaluations = 0;
    link_products = 0;
  }
};

}  // namespace directik::detail
