#pragma once
/// @file search/error_model.hpp
/// Quadratic models of the squared error E(q) = |p - p_D|^2 + (c^2 / 2) |R - R_D|_F^2: its
/// slopes g with the exact Hessian or its Gauss-Newton part (docs/search.md, "SEARCH: the model
/// step").
///
/// error_slopes: along one joint E is k0 + kc cos(theta) + ks sin(theta) (JointErrorTerms), so
/// one prefix/suffix pass gives every joint's value, slope g_i = dE/dq_i and curvature H_ii
/// (the secant model's start).
///
/// error_hessian: one forward pass gives each joint's world axis z_i and origin o_i and the flange
/// pose (p, R). The flange moves along joint i by dp_i = z_i x (p - o_i) (z_i for a prismatic
/// joint) and dR_i = [z_i]x R; for i <= j (i nearer the base) its second derivatives are
/// z_i x dp_j and [z_i]x [z_j]x R (zero when joint i is prismatic). With r = p - p_D and
/// M = R R_D^T these give, in closed form,
///     g_i  = 2 r . dp_i - c^2 z_i . v                       (v the axial vector of M - M^T)
///     H_ij = 2 (dp_i . dp_j + (r x z_i) . dp_j) + c^2 ((z_i . z_j) tr M - z_i . M z_j)
/// (pointing goals: the same with the axis residual R a - d), O(n^2) dot products of 3-vectors.
///
/// error_gauss_newton: the same pass and slopes, and the Gauss-Newton model of E's Hessian,
/// 2 sum_k (dr_k/dq_i)(dr_k/dq_j) over the residuals r_k (position, and the rotation elements
/// weighted by c^2 / 2): H_ij = 2 dp_i . dp_j + c^2 z_i . z_j. It drops the residual-curvature
/// terms, so it equals the exact Hessian at a solution and is positive semi-definite everywhere.
///
/// These are derivatives of the scalar error, evaluated explicitly. The n vectors z_i and dp_i
/// are the columns of the geometric Jacobian, held as 3-vectors; no 6 x n matrix is formed or
/// factorised. error_hessian's H is the exact Hessian of E, residual-curvature terms included;
/// error_gauss_newton's drops them.

#include <Eigen/Core>

#include "search/search_workspace.hpp"
#include "directik/robot.hpp"

namespace directik::detail {

/// Value of E at q and its slopes g (n) and curvatures diag (n) along every joint, from one
/// prefix and one suffix pass (leaves ws.before and ws.after valid at q).
double error_slopes(const Robot& robot, const ErrorTarget& error_target, const Eigen::VectorXd& q, SearchWorkspace& ws,
                    Eigen::VectorXd& g, Eigen::VectorXd& diag);

/// Value, slopes g and the exact Hessian H (n x n, symmetric) of E at q, from one forward pass
/// (counted as n evaluations and n + 1 link products) and O(n^2) products of 3-vectors.
double error_hessian(const Robot& robot, const ErrorTarget& error_target, const Eigen::VectorXd& q, SearchWorkspace& ws,
                     Eigen::VectorXd& g, Eigen::MatrixXd& H);

/// Value, slopes g and the Gauss-Newton model H of E at q, from the same one forward pass.
double error_gauss_newton(const Robot& robot, const ErrorTarget& error_target, const Eigen::VectorXd& q,
                          SearchWorkspace& ws, Eigen::VectorXd& g, Eigen::MatrixXd& H);

}  // namespace directik::detail
