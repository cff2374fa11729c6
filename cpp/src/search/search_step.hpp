#pragma once
/// @file search/search_step.hpp
/// Internal: the SEARCH step of the exact-coordinate search (SearchStep::Curvature and
/// SearchStep::Secant): a damped Newton step on a quadratic model of the squared error, its
/// gradient and Hessian from the per-joint closed forms (search/error_model.hpp), solved as an
/// n x n system by Cholesky and accepted only if the error falls. Not part of the API.

#include <Eigen/Core>

#include "search/error_target.hpp"
#include "search/search_workspace.hpp"
#include "directik/robot.hpp"
#include "directik/solver_options.hpp"

namespace directik::detail {

/// What the SEARCH step carries from one step to the next within a start.
struct ModelStepState {
  double damping = 1e-3;  ///< Levenberg-Marquardt parameter (relative to the curvatures)
  double damping_growth = 2.0;
  bool secant_ready = false;  ///< Secant: the model Hessian holds a previous step's update
};

/// One SEARCH step from q (error e): on a decrease q and e move to the accepted point and true
/// is returned; otherwise (four damping increases without a decrease) q and e stay and false
/// is returned. kind is Curvature or Secant.
bool search_step(SearchStep kind, const Robot& robot, const ErrorTarget& error_target, Eigen::VectorXd& q,
                 PointError& e, ModelStepState& state, SearchWorkspace& ws);

}  // namespace directik::detail
