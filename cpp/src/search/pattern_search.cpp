// The source's tree-pattern local search (Pattern::Simple, Factorial, Exhaustive with the
// decisions of source §3.2.3): explorations at step h, Hooke & Jeeves pattern moves, step control.
#include <algorithm>
#include <optional>

#include "search/exploration.hpp"
#include "search/local_search.hpp"

namespace directik::detail {

namespace {

ExplorationMode exploration_mode(const SolverOptions& o) {
  if (o.decision == Decision::SteepestDescent) return ExplorationMode::Best;
  if (o.decision == Decision::Opportunistic) return ExplorationMode::FirstImprovement;
  return o.pattern == Pattern::Simple ? ExplorationMode::Sequential : ExplorationMode::Best;
}

/// Hooke & Jeeves pattern moves after an exploration from base run.q improved to ws.best (error
/// e1): try the pattern point 2 best - base and explore about it; keep going while that beats the
/// current best. Returns the error at the final ws.best (run.q is the base before it).
PointError pattern_moves(SearchRun& run, ExplorationMode mode, PointError e1) {
  const Robot& robot = run.robot;
  SearchWorkspace& ws = run.ws;
  while (!run.converged(e1, ws.best) && !run.budget_spent()) {
    for (int i = 0; i < ws.n; ++i) {
      double d = ws.best[i] - run.q[i];
      if (ws.continuous[static_cast<std::size_t>(i)]) d = wrap_angle(d);
      ws.line[i] = trial_coordinate(robot, ws, i, ws.best[i] + d);
    }
    const PointError ep = evaluate(robot, run.error_target, ws.line, ws);
    ++run.iterations;
    const Exploration r2 =
        explore(run.options.pattern, mode, robot, run.error_target, ws.line, ep, ws.step, ws.direction, ws);
    const PointError& ec = r2.improved ? r2.best : ep;
    if (!(ec.error < e1.error)) break;
    run.q = ws.best;
    ws.best = r2.improved ? ws.direction : ws.line;
    e1 = ec;
  }
  return e1;
}

}  // namespace

void joint_scale(const Robot& robot, const Eigen::VectorXd& q, JointScaling scaling, double length,
                 SearchWorkspace& ws) {
  const int n = robot.dof();
  if (scaling == JointScaling::Uniform) {
    ws.scale.setOnes();
    return;
  }
  prefix_pass(robot, q, ws);
  const Transform flange = robot.fk(q);
  ws.link_products += n + 2;
  double sum = 0;
  int count = 0;
  for (int i = 0; i < n; ++i) {
    const Transform& A = ws.before[static_cast<std::size_t>(i)];
    const double lever = A.R.col(2).cross(flange.p - A.p).norm();
    ws.scale[i] = lever;
    if (robot.links()[static_cast<std::size_t>(i)].type == JointType::Revolute) {
      sum += lever;
      ++count;
    }
  }
  const double mean = count > 0 && sum > 1e-9 ? sum / count : length;
  for (int i = 0; i < n; ++i) {
    if (robot.links()[static_cast<std::size_t>(i)].type == JointType::Prismatic) {
      ws.scale[i] = mean;
    } else {
      ws.scale[i] = std::min(10.0, mean / std::max(ws.scale[i], 0.1 * mean));
    }
  }
}

Status pattern_search(SearchRun& run) {
  const Robot& robot = run.robot;
  const SolverOptions& o = run.options;
  SearchWorkspace& ws = run.ws;
  const ExplorationMode mode = exploration_mode(o);
  double h = o.initial_step;
  int adaptations = 0;
  joint_scale(robot, run.q, o.scaling, run.characteristic_length, ws);
  for (;;) {
    if (run.converged(run.e, run.q)) return Status::Converged;
    if (const std::optional<Status> spent = run.budget_spent()) return *spent;
    ws.step = h * ws.scale;
    ++run.iterations;
    const Exploration r = explore(o.pattern, mode, robot, run.error_target, run.q, run.e, ws.step, ws.best, ws);
    if (r.improved) {
      const PointError e1 = o.decision == Decision::PatternMove ? pattern_moves(run, mode, r.best) : r.best;
      run.q = ws.best;
      run.e = e1;
      if (o.expansion > 1) h = std::min(h * o.expansion, o.initial_step);
    } else if (h * o.contraction >= o.resolution) {
      h *= o.contraction;
    } else if (adaptations < o.max_scale_adaptations) {
      ++adaptations;  // an impasse: re-derive the scale factors here and search again, a bounded number of times
      joint_scale(robot, run.q, o.scaling, run.characteristic_length, ws);
      h = o.initial_step;
    } else {
      return Status::LocalMinimum;
    }
  }
}

}  // namespace directik::detail
