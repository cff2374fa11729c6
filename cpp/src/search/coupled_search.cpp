// The value-only search for coupled robots whose coordinates drive several links
// (search/coupled_search.hpp).
#include "search/coupled_search.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "search/exploration.hpp"

namespace directik::detail {

namespace {

/// Tries q_i +- h_i for each coordinate in turn, keeping each trial that lowers the error.
void explore(SearchRun& run, const Eigen::VectorXd& h) {
  SearchWorkspace& ws = run.ws;
  for (int i = 0; i < run.robot.dof(); ++i) {
    for (const double sign : {1.0, -1.0}) {
      ws.trial = run.q;
      ws.trial[i] = trial_coordinate(run.robot, ws, i, run.q[i] + sign * h[i]);
      if (ws.trial[i] == run.q[i]) continue;  // at a limit
      const PointError pe = evaluate(run.robot, run.error_target, ws.trial, ws);
      if (pe.error < run.e.error) {
        run.q[i] = ws.trial[i];
        run.e = pe;
        break;
      }
    }
  }
}

/// The pattern move: repeats the last exploration's move d (doubling it) while the error falls.
void pattern_move(SearchRun& run, const Eigen::VectorXd& from) {
  SearchWorkspace& ws = run.ws;
  ws.direction = run.q - from;
  for (int k = 0; k < 20; ++k) {
    for (int i = 0; i < run.robot.dof(); ++i) ws.trial[i] = trial_coordinate(run.robot, ws, i, run.q[i] + ws.direction[i]);
    const PointError pe = evaluate(run.robot, run.error_target, ws.trial, ws);
    if (!(pe.error < run.e.error)) return;
    run.q = ws.trial;
    run.e = pe;
    ws.direction *= 2.0;
  }
}

/// One start from run.q: Converged, a spent budget, or LocalMinimum once every step is below the
/// resolution with no better trial.
Status one_start(SearchRun& run) {
  SearchWorkspace& ws = run.ws;
  run.begin_start();
  ws.step.setConstant(run.options.initial_step);
  run.e = evaluate(run.robot, run.error_target, run.q, ws);
  for (;;) {
    if (run.converged(run.e, run.q)) return Status::Converged;
    if (const auto spent = run.budget_spent()) return *spent;
    ++run.iterations;
    ws.base = run.q;
    const double before = run.e.error;
    explore(run, ws.step);
    if (run.e.error < before) {
      pattern_move(run, ws.base);
    } else {
      ws.step *= run.options.contraction;
      if (ws.step.maxCoeff() < run.options.resolution) return Status::LocalMinimum;
    }
  }
}

}  // namespace

StartsOutcome coupled_search(SearchRun& run, std::mt19937_64& rng, Eigen::VectorXd& best_q, Eigen::VectorXd& best_step) {
  StartsOutcome out;
  out.best.error = std::numeric_limits<double>::infinity();
  for (;;) {
    const Status status = one_start(run);
    if (run.e.error < out.best.error || status == Status::Converged) {
      out.best = run.e;
      out.best_status = status;
      best_q = run.q;
      best_step = run.ws.step;
    }
    out.status = out.best_status == Status::Converged ? Status::Converged : status;
    if (status != Status::LocalMinimum || out.restarts >= run.options.max_restarts) return out;
    ++out.restarts;
    for (int i = 0; i < run.robot.dof(); ++i) {
      const auto [lo, hi] = run.robot.sample_interval(i);
      run.q[i] = lo + uniform01(rng) * (hi - lo);
    }
  }
}

}  // namespace directik::detail
