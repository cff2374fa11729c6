#include "directik/patterns.hpp"
#include "search/exploration.hpp"
#include "robot/kinematics_kernels.hpp"

#include <cmath>

#include "directik/kinematics.hpp"

namespace directik {

long trials_per_exploration(Pattern pattern, int n) {
  long p = 1;
  switch (pattern) {
    case Pattern::Simple:
      return 2L * n;
    case Pattern::Factorial:
      for (int i = 0; i < n; ++i) p *= 2;
      return p;
    case Pattern::Exhaustive:
      for (int i = 0; i < n; ++i) p *= 3;
      return p - 1;
    case Pattern::ExactCoordinate:
      return n;
  }
  return 0;
}

namespace detail {

namespace {

/// Error of the pose A * Motion(theta) * S, with the closed-form terms of that joint when the
/// error allows (squared parts), else by composing the pose (XYZ angles).
inline PointError joint_trial(const ErrorTarget& error_target, const JointErrorTerms& terms, const Transform& A,
                              JointType type, const Transform& S, double theta, SearchWorkspace& ws) {
  PointError e;
  ++ws.evaluations;
  if (error_target.function == ErrorFunction::SumXYZAngles) {
    Transform T = A;
    detail::apply_joint_motion(T, type, theta);
    T = T * S;
    ++ws.link_products;
    return point_error(error_target, T);
  }
  e.position_sq = terms.position_sq(theta);
  e.rotation_sq = terms.rotation_sq(theta);
  e.error = error_value(error_target.function, error_target.c, e.position_sq, e.rotation_sq);
  return e;
}

struct TreeSearch {
  const Robot& robot;
  const ErrorTarget& error_target;
  const Eigen::VectorXd& base;
  const Eigen::VectorXd& step;
  Eigen::VectorXd& out;
  SearchWorkspace& ws;
  bool exhaustive;
  bool first_improvement;
  PointError best;
  bool improved = false;
  long trials = 0;

  // Offsets of one joint, in the order tried: 0 first so the cheapest-looking moves come first.
  int offset(int k) const { return exhaustive ? (k == 0 ? 0 : (k == 1 ? 1 : -1)) : (k == 0 ? 1 : -1); }
  int choices() const { return exhaustive ? 3 : 2; }

  // Returns true to stop the whole exploration (opportunistic success).
  bool descend(int i, int moved) {
    const auto& links = robot.links();
    const int n = ws.n;
    const auto ui = static_cast<std::size_t>(i);
    if (i == n - 1) {
      JointErrorTerms& terms = ws.terms[ui];
      const Transform& A = ws.stack[ui];
      const bool closed_form = error_target.function != ErrorFunction::SumXYZAngles;
      if (closed_form) {
        terms.compute(A, links[ui].type, robot.tool(), error_target);
        ++ws.link_products;
      }
      for (int k = 0; k < choices(); ++k) {
        const int o = offset(k);
        if (o == 0 && moved == 0) continue;  // the base point itself
        const double theta = o == 0 ? base[i] : trial_coordinate(robot, ws, i, base[i] + o * step[i]);
        const PointError e = joint_trial(error_target, terms, A, links[ui].type, robot.tool(), theta, ws);
        ++trials;
        if (e.error < best.error) {
          best = e;
          improved = true;
          ws.trial[i] = theta;
          out = ws.trial;
          if (first_improvement) return true;
        }
      }
      return false;
    }
    for (int k = 0; k < choices(); ++k) {
      const int o = offset(k);
      const double theta = o == 0 ? base[i] : trial_coordinate(robot, ws, i, base[i] + o * step[i]);
      ws.trial[i] = theta;
      Transform T = ws.stack[ui];
      detail::apply_joint_motion(T, links[ui].type, theta);
      ws.stack[ui + 1] = T * links[ui + 1].fixed;
      ++ws.link_products;
      if (descend(i + 1, moved + (o != 0))) return true;
    }
    return false;
  }
};

}  // namespace

PointError point_error(const ErrorTarget& error_target, const Transform& T) {
  PointError e;
  e.position_sq = (T.p - error_target.target.p).squaredNorm();
  switch (error_target.goal) {
    case Goal::Pose: e.rotation_sq = (T.R - error_target.target.R).squaredNorm(); break;
    case Goal::Position: e.rotation_sq = 0.0; break;
    case Goal::Pointing: e.rotation_sq = 2.0 * (T.R * error_target.axis - error_target.direction).squaredNorm(); break;
  }
  const double xyz =
      error_target.function == ErrorFunction::SumXYZAngles ? xyz_orientation_error(T.R, error_target.target.R) : 0.0;
  e.error = error_value(error_target.function, error_target.c, e.position_sq, e.rotation_sq, xyz);
  return e;
}

PointError evaluate(const Robot& robot, const ErrorTarget& error_target, const Eigen::VectorXd& q, SearchWorkspace& ws,
                    Transform* pose) {
  const Transform T = robot.fk(q);
  ws.link_products += ws.n + 2;
  ++ws.evaluations;
  if (pose) *pose = T;
  return point_error(error_target, T);
}

void suffix_pass(const Robot& robot, const Eigen::VectorXd& q, SearchWorkspace& ws) {
  const auto& links = robot.links();
  Transform S = robot.tool();
  for (int i = ws.n - 1; i >= 0; --i) {
    const auto ui = static_cast<std::size_t>(i);
    ws.after[ui] = S;
    if (i == 0) break;
    premultiply_joint_motion(links[ui].type, q[i], S);
    premultiply(links[ui].fixed, S);
    ++ws.link_products;
  }
}

void prefix_pass(const Robot& robot, const Eigen::VectorXd& q, SearchWorkspace& ws) {
  const auto& links = robot.links();
  Transform A = robot.base();
  for (int i = 0; i < ws.n; ++i) {
    const auto ui = static_cast<std::size_t>(i);
    A = A * links[ui].fixed;
    ++ws.link_products;
    ws.before[ui] = A;
    detail::apply_joint_motion(A, links[ui].type, q[i]);
  }
}

Exploration explore(Pattern pattern, ExplorationMode mode, const Robot& robot, const ErrorTarget& error_target,
                    const Eigen::VectorXd& base, const PointError& base_error, const Eigen::VectorXd& step,
                    Eigen::VectorXd& out, SearchWorkspace& ws) {
  const auto& links = robot.links();
  const int n = ws.n;
  Exploration result;
  result.best = base_error;
  out = base;
  if (pattern == Pattern::Simple) {
    if (mode == ExplorationMode::Sequential) {
      // Hooke-Jeeves: each joint tried from the point improved by the joints before it.
      suffix_pass(robot, base, ws);
      Transform A = robot.base();
      for (int i = 0; i < n; ++i) {
        const auto ui = static_cast<std::size_t>(i);
        A = A * links[ui].fixed;
        ++ws.link_products;
        JointErrorTerms& terms = ws.terms[ui];
        if (error_target.function != ErrorFunction::SumXYZAngles) {
          terms.compute(A, links[ui].type, ws.after[ui], error_target);
          ++ws.link_products;
        }
        for (int o = 1; o >= -1; o -= 2) {
          const double theta = trial_coordinate(robot, ws, i, base[i] + o * step[i]);
          const PointError e = joint_trial(error_target, terms, A, links[ui].type, ws.after[ui], theta, ws);
          ++result.trials;
          if (e.error < result.best.error) {
            result.best = e;
            result.improved = true;
            out[i] = theta;
            break;
          }
        }
        detail::apply_joint_motion(A, links[ui].type, out[i]);
      }
      return result;
    }
    prefix_pass(robot, base, ws);
    suffix_pass(robot, base, ws);
    for (int i = 0; i < n; ++i) {
      const auto ui = static_cast<std::size_t>(i);
      JointErrorTerms& terms = ws.terms[ui];
      if (error_target.function != ErrorFunction::SumXYZAngles) {
        terms.compute(ws.before[ui], links[ui].type, ws.after[ui], error_target);
        ++ws.link_products;
      }
      for (int o = 1; o >= -1; o -= 2) {
        const double theta = trial_coordinate(robot, ws, i, base[i] + o * step[i]);
        const PointError e = joint_trial(error_target, terms, ws.before[ui], links[ui].type, ws.after[ui], theta, ws);
        ++result.trials;
        if (e.error < result.best.error) {
          result.best = e;
          result.improved = true;
          out = base;
          out[i] = theta;
          if (mode == ExplorationMode::FirstImprovement) return result;
        }
      }
    }
    return result;
  }
  // Factorial / exhaustive: a depth-first walk of the trial tree; the pose before joint i is
  // shared by every trial below that node, so a trial costs about one link product or less.
  ws.trial = base;
  ws.stack[0] = robot.base() * links[0].fixed;
  ++ws.link_products;
  TreeSearch tree{robot, error_target, base, step, out, ws, pattern == Pattern::Exhaustive,
                  mode == ExplorationMode::FirstImprovement, base_error};
  tree.descend(0, 0);
  result.improved = tree.improved;
  result.best = tree.best;
  result.trials = tree.trials;
  return result;
}

PointError sweep_forward(const Robot& robot, const ErrorTarget& error_target, Eigen::VectorXd& q, SearchWorkspace& ws) {
  const auto& links = robot.links();
  const double weight = error_target.weight();
  Transform A = robot.base();
  for (int i = 0; i < ws.n; ++i) {
    const auto ui = static_cast<std::size_t>(i);
    A = A * links[ui].fixed;
    ws.before[ui] = A;
    JointErrorTerms& terms = ws.terms[ui];
    terms.compute(A, links[ui].type, ws.after[ui], error_target);
    ws.link_products += 2;
    ++ws.evaluations;
    q[i] = terms.best_value(weight, q[i], robot.lower()[i], robot.upper()[i], ws.continuous[ui] != 0);
    detail::apply_joint_motion(A, links[ui].type, q[i]);
  }
  const JointErrorTerms& last = ws.terms[static_cast<std::size_t>(ws.n - 1)];
  PointError e;
  e.position_sq = last.position_sq(q[ws.n - 1]);
  e.rotation_sq = last.rotation_sq(q[ws.n - 1]);
  e.error = error_value(error_target.function, error_target.c, e.position_sq, e.rotation_sq);
  return e;
}

PointError sweep_backward(const Robot& robot, const ErrorTarget& error_target, Eigen::VectorXd& q, SearchWorkspace& ws) {
  const auto& links = robot.links();
  const double weight = error_target.weight();
  Transform S = robot.tool();
  for (int i = ws.n - 1; i >= 0; --i) {
    const auto ui = static_cast<std::size_t>(i);
    ws.after[ui] = S;
    JointErrorTerms& terms = ws.terms[ui];
    terms.compute(ws.before[ui], links[ui].type, S, error_target);
    ++ws.link_products;
    ++ws.evaluations;
    q[i] = terms.best_value(weight, q[i], robot.lower()[i], robot.upper()[i], ws.continuous[ui] != 0);
    if (i > 0) {
      premultiply_joint_motion(links[ui].type, q[i], S);
      premultiply(links[ui].fixed, S);
      ++ws.link_products;
    }
  }
  const JointErrorTerms& first = ws.terms[0];
  PointError e;
  e.position_sq = first.position_sq(q[0]);
  e.rotation_sq = first.rotation_sq(q[0]);
  e.error = error_value(error_target.function, error_target.c, e.position_sq, e.rotation_sq);
  return e;
}

Exploration exact_best_joint(const Robot& robot, const ErrorTarget& error_target, Eigen::VectorXd& q,
                             const PointError& base_error, SearchWorkspace& ws) {
  const auto& links = robot.links();
  const double weight = error_target.weight();
  prefix_pass(robot, q, ws);
  suffix_pass(robot, q, ws);
  Exploration result;
  result.best = base_error;
  int best_joint = -1;
  double best_value = 0.0;
  for (int i = 0; i < ws.n; ++i) {
    const auto ui = static_cast<std::size_t>(i);
    JointErrorTerms& terms = ws.terms[ui];
    terms.compute(ws.before[ui], links[ui].type, ws.after[ui], error_target);
    ++ws.link_products;
    const double v = terms.best_value(weight, q[i], robot.lower()[i], robot.upper()[i], ws.continuous[ui] != 0);
    PointError e;
    e.position_sq = terms.position_sq(v);
    e.rotation_sq = terms.rotation_sq(v);
    e.error = error_value(error_target.function, error_target.c, e.position_sq, e.rotation_sq);
    ++ws.evaluations;
    ++result.trials;
    if (e.error < result.best.error) {
      result.best = e;
      result.improved = true;
      best_joint = i;
      best_value = v;
    }
  }
  if (best_joint >= 0) q[best_joint] = best_value;
  return result;
}

}  // namespace detail
}  // namespace directik
