// The exact-coordinate local search (Pattern::ExactCoordinate): sweeps of exact one-joint
// minimisers, the PARTAN line search, the SEARCH step and the progress test.
#include <algorithm>
#include <cmath>
#include <optional>

#include "search/exploration.hpp"
#include "search/local_search.hpp"
#include "search/search_step.hpp"
#include "directik/search.hpp"

namespace directik::detail {

namespace {

/// ws.line = q + alpha * ws.direction, clamped or wrapped per joint.
void line_point(const Robot& robot, const Eigen::VectorXd& q, double alpha, SearchWorkspace& ws) {
  for (int i = 0; i < ws.n; ++i) ws.line[i] = trial_coordinate(robot, ws, i, q[i] + alpha * ws.direction[i]);
}

class ExactSearch {
 public:
  explicit ExactSearch(SearchRun& run) : run_(run), ws_(run.ws), anchor_(run.e) { ws_.base = run.q; }

  Status search() {
    for (long k = 0;; ++k) {
      if (run_.converged(run_.e, run_.q)) return Status::Converged;
      if (const std::optional<Status> spent = run_.budget_spent()) return *spent;
      if (const std::optional<Status> end = iterate(k)) return *end;
    }
  }

 private:
  /// One iteration k: the SEARCH step, else the POLL (sweeps and the decision's move); then the
  /// end tests. Returns how the start ends, or none to go on.
  std::optional<Status> iterate(long k) {
    ws_.previous = run_.q;
    const PointError previous = run_.e;
    ++run_.iterations;
    // SEARCH: the model's proposal; POLL (the sweeps) only when it brings no decrease.
    if (run_.options.search_step != SearchStep::Off && run_.model_phase &&
        search_step(run_.options.search_step, run_.robot, run_.error_target, run_.q, run_.e, run_.model, ws_)) {
      ++run_.model_steps;
      need_suffix_ = true;
    } else if (const std::optional<Status> end = poll()) {
      return end;
    }
    ws_.base = ws_.previous;
    anchor_ = previous;
    if (run_.converged(run_.e, run_.q)) return Status::Converged;
    if (!run_.model_phase && run_.e.error > run_.options.search_switch * previous.error) run_.model_phase = true;
    if ((run_.q - ws_.previous).cwiseAbs().maxCoeff() < run_.options.resolution) return Status::LocalMinimum;
    return progress_test(k);
  }

  /// The POLL step: the best single joint (SteepestDescent), or a forward and a backward sweep
  /// followed (PatternMove) by the PARTAN move.
  std::optional<Status> poll() {
    const Robot& robot = run_.robot;
    if (run_.options.decision == Decision::SteepestDescent) {
      const Exploration r = exact_best_joint(robot, run_.error_target, run_.q, run_.e, ws_);
      if (!r.improved) return Status::LocalMinimum;
      run_.e = r.best;
      return std::nullopt;
    }
    if (need_suffix_) suffix_pass(robot, run_.q, ws_);
    need_suffix_ = false;
    run_.e = sweep_forward(robot, run_.error_target, run_.q, ws_);
    if (run_.converged(run_.e, run_.q)) return Status::Converged;
    run_.e = sweep_backward(robot, run_.error_target, run_.q, ws_);
    if (run_.converged(run_.e, run_.q)) return Status::Converged;
    if (run_.options.decision == Decision::PatternMove &&
        partan_move(robot, run_.error_target, anchor_, run_.q, run_.e, ws_)) {
      need_suffix_ = true;
    }
    return std::nullopt;
  }

  /// Progress test over the window: too little decrease, or at the observed rate the tolerance
  /// is out of reach of the remaining budget (Stalled). A start converging in time is kept.
  std::optional<Status> progress_test(long k) {
    const SolverOptions& o = run_.options;
    const auto W = static_cast<long>(run_.history.size());
    const auto slot = static_cast<std::size_t>(k % W);
    if (k >= W) {
      const double ratio = run_.e.error / run_.history[slot];
      if (!(ratio < o.stall_factor)) return Status::Stalled;
      if (run_.e.error > run_.goal) {
        // Work still needed at the observed rate, in evaluations, against what is left of the
        // evaluation budget and of max_time converted at a nominal rate: counts, not clocks, so
        // that the decision, and so the result, is the same on any machine.
        const double needed = static_cast<double>(W) * std::log(run_.goal / run_.e.error) / std::log(ratio);
        const double per_iteration = static_cast<double>(ws_.evaluations - run_.start_evaluations) /
                                     static_cast<double>(run_.start_iterations());
        const double left = std::min(static_cast<double>(o.max_evaluations - ws_.evaluations),
                                     o.max_time * Solver::nominal_evaluation_rate - static_cast<double>(ws_.evaluations));
        const double left_iterations = static_cast<double>(o.max_iterations - run_.iterations);
        if (needed > left_iterations || needed * per_iteration > left) return Status::Stalled;
      }
    }
    run_.history[slot] = run_.e.error;
    return std::nullopt;
  }

  SearchRun& run_;
  SearchWorkspace& ws_;
  bool need_suffix_ = true;  ///< ws.after is stale (q moved other than by a sweep)
  PointError anchor_;        ///< error at ws.base, the start of the previous iteration
};

}  // namespace

bool partan_move(const Robot& robot, const ErrorTarget& error_target, const PointError& anchor, Eigen::VectorXd& q,
                 PointError& e, SearchWorkspace& ws) {
  // Along d from the anchor (the start of the previous iteration) through the point after this
  // sweep; its length from the parabola through the error values at -1 (anchor), 0 (after the
  // sweep) and +1. On a quadratic this makes the sweeps conjugate-direction-like; measured on the
  // peer protocol it cut the median iterations 48 -> 21 and the 90th percentile 430 -> 36
  // against repeating only the last sweep's displacement (Hooke-Jeeves).
  for (int i = 0; i < ws.n; ++i) {
    double d = q[i] - ws.base[i];
    if (ws.continuous[static_cast<std::size_t>(i)]) d = wrap_angle(d);
    ws.direction[i] = d;
  }
  line_point(robot, q, 1.0, ws);
  const PointError e1 = evaluate(robot, error_target, ws.line, ws);
  const double em1 = anchor.error, e0 = e.error;
  const double kappa = em1 - 2.0 * e0 + e1.error;
  double alpha = kappa > 0 ? 0.5 * (em1 - e1.error) / kappa : 0.0;
  if (e1.error < e0) {
    // +1 pays: take it, or the parabola's minimum beyond it if that is lower still.
    ws.best = ws.line;
    PointError eb = e1;
    if (alpha > 1.5) {
      line_point(robot, q, std::min(alpha, 64.0), ws);
      const PointError ea = evaluate(robot, error_target, ws.line, ws);
      if (ea.error < eb.error) {
        ws.best = ws.line;
        eb = ea;
      }
    }
    q = ws.best;
    e = eb;
    return true;
  }
  if (!(alpha > 0.05 && alpha < 0.95)) return false;
  // +1 overshoots: the parabola's minimum inside (0, 1), if it lowers the error.
  line_point(robot, q, alpha, ws);
  const PointError ea = evaluate(robot, error_target, ws.line, ws);
  if (!(ea.error < e0)) return false;
  q = ws.line;
  e = ea;
  return true;
}

Status exact_coordinate_search(SearchRun& run) { return ExactSearch(run).search(); }

}  // namespace directik::detail
