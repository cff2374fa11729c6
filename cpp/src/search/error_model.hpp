#pragma once
/// @file search/error_model.hpp
/// A quadratic model of the squared error E(q) = |p - p_D|^2 + (c^2 / 2) |R - R_D|_F^2 built
/// from the per-joint closed forms alone (docs/search.md, "The curvature model").
///
/// Along one joint, E is k0 + kc cos(theta) + ks sin(theta) (JointErrorTerms), so one
/// prefix/suffix pass gives every joint's value, slope g_i = dE/dq_i and curvature H_ii. The
/// mixed curvatures come from the same closed forms at shifted points: with every other joint
/// fixed, E(q_i, q_j) is bilinear in (1, cos q_i, sin q_i) x (1, cos q_j, sin q_j) (the flange
/// position's squared norm and the trace term are), so the slope g_i is an exact sinusoid
/// b0 + b1 cos q_j + b2 sin q_j of q_j, and
///     H_ij = (g_i(q + h e_j) - g_i(q - h e_j)) / (2 sin h)      (revolute j)
///     H_ij = (g_i(q + h e_j) - g_i(q - h e_j)) / (2 h)          (prismatic j: g_i is affine in d_j)
/// holds exactly for any h, without the truncation error of a finite difference.
///
/// These are derivatives of the scalar error, evaluated explicitly: each slope is the residual
/// dotted with the derivative of the flange pose along one joint (dr = c Q - s P, i.e.
/// z_i x (p - o_i), and the derivatives of the rotated frame columns: Jacobian column i in
/// another form), computed one joint at a time. No 6 x n Jacobian is assembled, and the n x n H
/// is the exact Hessian of E, residual-curvature terms included (Gauss-Newton drops them).

#include <Eigen/Core>

#include "search/search_workspace.hpp"
#include "directik/robot.hpp"

namespace directik::detail {

/// Value of E at q and its slopes g (n) and curvatures diag (n) along every joint, from one
/// prefix and one suffix pass (leaves ws.before and ws.after valid at q).
double error_slopes(const Robot& robot, const ErrorTarget& error_target, const Eigen::VectorXd& q, SearchWorkspace& ws,
                    Eigen::VectorXd& g, Eigen::VectorXd& diag);

/// Value, slopes g and the full model Hessian H (n x n, symmetric) of E at q: one pass at q plus,
/// per joint j, the slopes of the joints after it at q +- h e_j (from the shared prefix and suffix):
/// n (n - 1) single-joint slopes in all.
double error_hessian(const Robot& robot, const ErrorTarget& error_target, const Eigen::VectorXd& q, SearchWorkspace& ws,
                     Eigen::VectorXd& g, Eigen::MatrixXd& H);

}  // namespace directik::detail
