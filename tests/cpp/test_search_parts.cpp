// The parts of the solver one at a time: the run's budget, the SEARCH step, the PARTAN move, the
// start strategy and the objective refinement's costs (the whole solver: test_search.cpp).
#include <doctest/doctest.h>

#include <atomic>
#include <cmath>
#include <random>
#include <vector>

#include "search/exploration.hpp"
#include "search/local_search.hpp"
#include "search/objective_refinement.hpp"
#include "search/search_run.hpp"
#include "search/search_step.hpp"
#include "search/start_strategy.hpp"
#include "directik/search.hpp"
#include "test_models.hpp"

using namespace directik;
using test::puma;

namespace {
/// Squared error of the default search written from fk: |dp|^2 + (c^2 / 2) |R - R_D|_F^2.
double squared_error(const Robot& robot, const Transform& target, double c, const Eigen::VectorXd& q) {
  const Transform T = robot.fk(q);
  return (T.p - target.p).squaredNorm() + 0.5 * c * c * (T.R - target.R).squaredNorm();
}
}  // namespace

TEST_CASE("combined_status: converged wins; two impasses report the best start's; otherwise the last one") {
  CHECK(detail::combined_status(Status::Converged, Status::TimeLimit) == Status::Converged);
  CHECK(detail::combined_status(Status::Stalled, Status::LocalMinimum) == Status::Stalled);
  CHECK(detail::combined_status(Status::LocalMinimum, Status::Stalled) == Status::LocalMinimum);
  CHECK(detail::combined_status(Status::LocalMinimum, Status::MaxEvaluations) == Status::MaxEvaluations);
  CHECK(detail::combined_status(Status::Stalled, Status::Interrupted) == Status::Interrupted);
}

TEST_CASE("budget_spent: none on a fresh run; the evaluation budget, the stop flag, the per-start cap") {
  auto robot = puma();
  SolverOptions o;
  o.max_evaluations = 10;
  o.max_time = 1e9;
  detail::SearchWorkspace ws(*robot);
  Eigen::VectorXd q = robot->mid_configuration();
  std::vector<double> history(8, 0.0);
  std::atomic<bool> stop{false};
  SolveControl hooks;
  hooks.stop = &stop;
  const Task task = Task::pose(robot->fk(q));
  detail::SearchRun run(*robot, o, 0.2, 1.0, hooks, task, ws, q, history);
  CHECK_FALSE(run.budget_spent().has_value());
  ws.evaluations = 10;
  CHECK(run.budget_spent() == Status::MaxEvaluations);
  ws.evaluations = 0;
  stop = true;
  CHECK(run.budget_spent() == Status::Interrupted);
  stop = false;
  run.begin_start(2);
  run.iterations += 2;
  CHECK(run.budget_spent() == Status::MaxIterations);
  run.begin_start();
  CHECK_FALSE(run.budget_spent().has_value());
}

TEST_CASE("SEARCH step: lowers the error of fk near a solution, and changes nothing at one") {
  auto robot = puma();
  const int n = robot->dof();
  Eigen::VectorXd qt(n), q(n);
  qt << 0.5, -0.6, 0.4, 0.3, 0.7, -0.2;
  const Transform target = robot->fk(qt);
  const double c = 0.3;
  const detail::ErrorTarget et{target, ErrorFunction::Squared, c};
  detail::SearchWorkspace ws(*robot);
  for (const SearchStep kind : {SearchStep::GaussNewton, SearchStep::Curvature, SearchStep::Secant}) {
    q = qt + Eigen::VectorXd::Constant(n, 0.02);
    detail::PointError e = detail::evaluate(*robot, et, q, ws);
    const double before = squared_error(*robot, target, c, q);
    detail::ModelStepState state;
    const Eigen::VectorXd q0 = q;
    const bool accepted = detail::search_step(kind, *robot, et, q, e, state, ws);
    if (kind != SearchStep::Secant) {
      REQUIRE(accepted);  // the Newton and Gauss-Newton steps remove most of the error near a solution
      CHECK(squared_error(*robot, target, c, q) < 0.1 * before);
    }
    if (accepted) {
      CHECK(squared_error(*robot, target, c, q) < before);
      CHECK(e.error == doctest::Approx(squared_error(*robot, target, c, q)).epsilon(1e-9));
    } else {
      CHECK(q == q0);  // a rejected step leaves the point (the secant's first, diagonal model may fail)
    }
    // At the solution nothing lowers the error: false, q and e unchanged.
    q = qt;
    e = detail::evaluate(*robot, et, q, ws);
    detail::ModelStepState fresh;
    const double e0 = e.error;
    CHECK_FALSE(detail::search_step(kind, *robot, et, q, e, fresh, ws));
    CHECK(q == qt);
    CHECK(e.error == e0);
  }
}

TEST_CASE("PARTAN move: only ever lowers the error, and moves along the anchor's direction") {
  auto robot = puma();
  const int n = robot->dof();
  Eigen::VectorXd qt(n);
  qt << 0.5, -0.6, 0.4, 0.3, 0.7, -0.2;
  const detail::ErrorTarget et{robot->fk(qt), ErrorFunction::Squared, 0.3};
  detail::SearchWorkspace ws(*robot);
  std::mt19937_64 rng(4);
  int moved = 0;
  for (int k = 0; k < 50; ++k) {
    Eigen::VectorXd anchor(n), q(n);
    for (int i = 0; i < n; ++i) anchor[i] = qt[i] + 0.3 * (2.0 * detail::uniform01(rng) - 1.0);
    q = anchor + 0.5 * (qt - anchor) + 0.01 * Eigen::VectorXd::Constant(n, detail::uniform01(rng));
    ws.base = anchor;
    const detail::PointError ea = detail::evaluate(*robot, et, anchor, ws);
    detail::PointError e = detail::evaluate(*robot, et, q, ws);
    if (!(e.error < ea.error)) continue;
    const Eigen::VectorXd q0 = q, d = q - anchor;
    const double e0 = e.error;
    if (detail::partan_move(*robot, et, ea, q, e, ws)) {
      ++moved;
      CHECK(e.error < e0);
      CHECK(e.error == doctest::Approx(detail::evaluate(*robot, et, q, ws).error).epsilon(1e-12));
      const Eigen::VectorXd moved_by = q - q0;  // parallel to d (no joint clamped here)
      CHECK(std::abs(moved_by.dot(d)) == doctest::Approx(moved_by.norm() * d.norm()).epsilon(1e-9));
    } else {
      CHECK(q == q0);
      CHECK(e.error == e0);
    }
  }
  CHECK(moved > 25);  // half-way to the target along a line, the line search pays most of the time
}

TEST_CASE("start strategy: restarts draw within the limits; annealing stays near the first end point") {
  auto robot = puma();
  const int n = robot->dof();
  detail::SearchWorkspace ws(*robot);
  std::mt19937_64 rng(1);
  SolverOptions o;
  detail::StartStrategy restarts(o, *robot);
  Eigen::VectorXd q = robot->mid_configuration();
  for (int k = 1; k <= 20; ++k) {
    restarts.next_start(*robot, ws, k, 1.0, q, rng);
    CHECK(((q.array() >= robot->lower().array()) && (q.array() <= robot->upper().array())).all());
  }
  o.strategy = Strategy::Annealing;
  o.annealing_step = 0.05;
  detail::StartStrategy anneal(o, *robot);
  const Eigen::VectorXd end = robot->mid_configuration();
  q = end;
  anneal.next_start(*robot, ws, 1, 1.0, q, rng);
  for (int i = 0; i < n; ++i) {
    const auto [lo, hi] = robot->sample_interval(i);
    CHECK(std::abs(q[i] - end[i]) <= 0.05 * (hi - lo) + 1e-15);
  }
  CHECK(q != end);
}

TEST_CASE("objective costs equal their definitions") {
  auto robot = puma();
  const int n = robot->dof();
  SolverOptions o;
  o.objective = Objective::Distance;
  o.objective_weights = Eigen::VectorXd::LinSpaced(n, 1.0, 2.0);
  detail::ObjectiveRefinement distance(*robot, o);
  Eigen::VectorXd q(n), seed(n);
  q << 0.1, 0.2, 0.3, -0.4, 0.5, -0.6;
  seed << -0.2, 0.1, 0.0, 0.4, 0.5, 0.3;
  double expected = 0;
  for (int i = 0; i < n; ++i) expected += o.objective_weights[i] * (q[i] - seed[i]) * (q[i] - seed[i]);
  CHECK(distance.cost(*robot, q, seed) == doctest::Approx(expected).epsilon(1e-14));
  CHECK(distance.value(expected) == doctest::Approx(std::sqrt(expected)));
  o.objective = Objective::Manipulability;
  detail::ObjectiveRefinement manipulability(*robot, o);
  Matrix6Xd J(6, n);
  robot->jacobian(q, J);
  const Eigen::MatrixXd JJt = J * J.transpose();
  CHECK(manipulability.cost(*robot, q, seed) == doctest::Approx(-std::sqrt(JJt.determinant())).epsilon(1e-12));
  o.objective = Objective::JointCentering;
  detail::ObjectiveRefinement centering(*robot, o);
  double mean = 0;
  for (int i = 0; i < n; ++i) {
    const double mid = 0.5 * (robot->lower()[i] + robot->upper()[i]), half = 0.5 * (robot->upper()[i] - robot->lower()[i]);
    mean += std::pow((q[i] - mid) / half, 2) / n;
  }
  CHECK(centering.cost(*robot, q, seed) == doctest::Approx(mean).epsilon(1e-12));
}

TEST_CASE("start strategy: after an infeasible end point, the farthest of kCandidates uniform candidates") {
  // The rule recomputed here: each candidate drawn as uniform_start draws it from a copy of the
  // generator, its distance to the remembered end point in units of each joint's sampling
  // interval (at most one turn), revolute joints wrapped; the farthest taken. The control: the
  // farthest is often not the first candidate, and the starts lie farther from the end point on
  // average than plain uniform starts from the same generator.
  auto robot = puma();
  const int n = robot->dof();
  detail::SearchWorkspace ws(*robot);
  SolverOptions o;
  const Eigen::VectorXd end = (Eigen::VectorXd(n) << 0.4, -0.7, 0.9, 0.5, 1.1, -0.6).finished();
  auto distance = [&](const Eigen::VectorXd& a) {
    double d2 = 0.0;
    for (int i = 0; i < n; ++i) {
      const auto [lo, hi] = robot->sample_interval(i);
      const double d = std::remainder(a[i] - end[i], 2 * M_PI) / std::min(hi - lo, 2 * M_PI);
      d2 += d * d;
    }
    return std::sqrt(d2);
  };
  std::mt19937_64 rng(7);
  int not_first = 0;
  double diverse = 0.0, uniform = 0.0;
  constexpr int kTrials = 200;
  for (int t = 0; t < kTrials; ++t) {
    detail::StartStrategy s(o, *robot);
    s.after_infeasible(end);
    std::mt19937_64 copy = rng;
    Eigen::VectorXd q = end;
    s.next_start(*robot, ws, 1, 0.0, q, rng);
    Eigen::VectorXd best(n), c(n);
    double farthest = -1.0;
    int best_k = 0;
    for (int k = 0; k < detail::StartStrategy::kCandidates; ++k) {
      detail::uniform_start(*robot, c, copy);
      if (k == 0) uniform += distance(c);
      if (distance(c) > farthest) {
        farthest = distance(c);
        best = c;
        best_k = k;
      }
    }
    not_first += best_k > 0 ? 1 : 0;  // per trial: the farthest is not the first candidate
    CHECK(q == best);
    diverse += distance(q);
  }
  CHECK(not_first > kTrials / 2);
  CHECK(diverse > 1.1 * uniform);  // 1.2x with this seed
}
