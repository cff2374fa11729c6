// Direct search in C++: trial counts per exploration, the one-joint closed form against
// full FK, shared-prefix cost, a round trip and determinism.

#include <doctest/doctest.h>

#include <atomic>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <memory>
#include <random>
#include <thread>

#include "directik/dh.hpp"
#include "search/exploration.hpp"
#include "test_models.hpp"
#include "directik/error.hpp"
#include "directik/kinematics.hpp"
#include "directik/search.hpp"

using namespace directik;

namespace {

using test::puma;

std::shared_ptr<const Robot> with_prismatic() {
  const double h = M_PI / 2;
  std::vector<DHRow> rows = {{0, 0, 0.412, 0, JointType::Revolute}, {0, -h, 0.154, 0, JointType::Revolute},
                             {0, h, 0, -h, JointType::Prismatic},   {0.0203, 0, 0, 0, JointType::Revolute},
                             {0, -h, 0, 0, JointType::Revolute},    {0, h, 0, 0, JointType::Revolute}};
  return std::make_shared<const Robot>(Robot::from_modified_dh(rows, Eigen::VectorXd::Constant(6, -3),
                                                     Eigen::VectorXd::Constant(6, 3)));
}

}  // namespace

TEST_CASE("one-joint closed form matches full forward kinematics, for every goal") {
  for (const auto& robot : {puma(), with_prismatic()}) {
    Eigen::VectorXd q(6), q_target(6);
    q << 0.3, -0.2, 0.5, 0.1, 0.7, -0.4;
    q_target << -0.2, 0.4, 0.3, -0.5, 0.2, 0.9;
    const Transform target = robot->fk(q_target);
    detail::SearchWorkspace ws(*robot);
    detail::prefix_pass(*robot, q, ws);
    detail::suffix_pass(*robot, q, ws);
    for (const detail::Goal goal : {detail::Goal::Pose, detail::Goal::Position, detail::Goal::Pointing}) {
      detail::ErrorTarget o{target, ErrorFunction::Squared, 0.3};
      o.goal = goal;
      o.axis = Vector3(0.3, -0.2, 0.9).normalized();
      o.direction = target.R * o.axis;
      for (int i = 0; i < 6; ++i) {
        detail::JointErrorTerms terms;
        terms.compute(ws.before[static_cast<std::size_t>(i)], robot->links()[static_cast<std::size_t>(i)].type,
                      ws.after[static_cast<std::size_t>(i)], o);
        for (double v : {-1.0, 0.2, 1.3}) {
          Eigen::VectorXd qi = q;
          qi[i] = v;
          const Transform T = robot->fk(qi);
          const double rot = goal == detail::Goal::Pose       ? (T.R - target.R).squaredNorm()
                             : goal == detail::Goal::Position ? 0.0
                                                              : 2.0 * (T.R * o.axis - o.direction).squaredNorm();
          CHECK(terms.position_sq(v) == doctest::Approx((T.p - target.p).squaredNorm()).epsilon(1e-12));
          CHECK(terms.rotation_sq(v) == doctest::Approx(rot).epsilon(1e-12));
        }
        // The exact minimiser is no worse than a fine scan along the joint.
        const double w = o.weight();
        const double best = terms.best_value(w, q[i], -3, 3, false);
        const double e_best = terms.position_sq(best) + w * terms.rotation_sq(best);
        for (double v = -3; v <= 3; v += 0.01) CHECK(e_best <= terms.position_sq(v) + w * terms.rotation_sq(v) + 1e-14);
      }
    }
  }
}

TEST_CASE("trials per exploration: 2n, 2^n, 3^n - 1, and shared-prefix cost") {
  auto robot = puma();
  const int n = 6;
  Eigen::VectorXd q = Eigen::VectorXd::Constant(n, 0.1), out(n), step = Eigen::VectorXd::Constant(n, 0.05);
  detail::SearchWorkspace ws(*robot);
  Eigen::VectorXd qt(n);
  qt << 0.5, 0.2, -0.3, 0.4, 0.6, 0.1;
  detail::ErrorTarget error_target{robot->fk(qt), ErrorFunction::Squared, 0.3};
  const detail::PointError base = detail::evaluate(*robot, error_target, q, ws);
  const std::pair<Pattern, long> cases[] = {{Pattern::Simple, 2 * n}, {Pattern::Factorial, 64}, {Pattern::Exhaustive, 728}};
  for (const auto& [pattern, expected] : cases) {
    CHECK(trials_per_exploration(pattern, n) == expected);
    ws.reset_counters();
    const detail::Exploration r =
        detail::explore(pattern, detail::ExplorationMode::Best, *robot, error_target, q, base, step, out, ws);
    CHECK(r.trials == expected);
    CHECK(ws.evaluations == expected);
    CHECK(static_cast<double>(ws.link_products) / static_cast<double>(expected) <= 2.0);
    // The chosen point's error is what full FK says.
    REQUIRE(r.improved);  // from q = 0.1 toward qt every pattern finds a better trial
    CHECK(r.best.error == doctest::Approx(detail::evaluate(*robot, error_target, out, ws).error).epsilon(1e-10));
  }
}

TEST_CASE("default solver: round trip, limits and determinism") {
  auto robot = puma();
  Solver solver(robot);
  Solver again(robot);
  Eigen::VectorXd qt(6);
  qt << 0.5, 0.2, -0.3, 0.4, 0.6, 0.1;
  const Transform target = robot->fk(qt);
  const SolveResult r = solver.solve(target);
  CHECK(r.success);
  CHECK(r.status == Status::Converged);
  CHECK(r.position_error <= 1e-6);
  CHECK(r.orientation_error <= 1e-6);
  CHECK(robot->within_limits(r.q));
  const SolveResult r2 = again.solve(target);
  CHECK(r.q == r2.q);
  CHECK(r.evaluations == r2.evaluations);
}

TEST_CASE("invalid options and seeds throw InvalidArgument") {
  auto robot = puma();
  SolverOptions o;
  o.tolerance = -1;
  CHECK_THROWS_AS(Solver(robot, o), InvalidArgument);
  o = SolverOptions();
  o.error_function = ErrorFunction::SumXYZAngles;
  CHECK_THROWS_AS(Solver(robot, o), InvalidArgument);
  Solver solver(robot);
  CHECK_THROWS_AS(solver.solve(Transform::identity(), Eigen::VectorXd::Constant(6, 5.0)), InvalidArgument);
  CHECK_THROWS_AS(solver.solve(Transform::identity(), Eigen::VectorXd::Zero(5)), InvalidArgument);
  o = SolverOptions();
  o.stall_iterations = max_stall_iterations + 1;  // the window it sizes would be unbounded
  CHECK_THROWS_AS(Solver(robot, o), InvalidArgument);
  o.stall_iterations = max_stall_iterations;
  CHECK_NOTHROW(Solver(robot, o));
}

TEST_CASE("limits near the largest double: finite default seed and restart samples") {
  // lower + upper and upper - lower overflow to inf here; the mid-point and samples must not.
  std::vector<Link> links{Link{Transform::identity(), JointType::Prismatic, "x"}};
  Eigen::VectorXd lo(1), hi(1);
  lo << 0.5e308;
  hi << 1.5e308;
  const Robot shifted(links, lo, hi);
  CHECK(shifted.mid_configuration()[0] == doctest::Approx(1e308));
  lo << -1e308;
  hi << 1e308;
  auto robot = std::make_shared<const Robot>(links, lo, hi);
  SolverOptions o;
  o.max_restarts = 50;
  Solver solver(robot, o);
  Eigen::VectorXd q(1);
  q << 0.25;
  const SolveResult r = solver.solve(robot->fk(q));  // the default seed: 0, the mid-point
  CHECK(r.success);
  CHECK(std::abs(r.q[0] - 0.25) < 1e-6);
  Transform far = Transform::identity();
  far.p = Vector3(1.0, 0.0, 0.0);  // unreachable along x: every restart samples the limits
  const SolveResult f = solver.solve(far);
  CHECK(std::isfinite(f.q[0]));
  CHECK(f.restarts > 0);
}

TEST_CASE("Solvers live in a std::vector, one per thread, and moved ones still solve") {
  static_assert(std::is_move_constructible_v<Solver>);
  static_assert(std::is_copy_constructible_v<Solver>);
  auto m = puma();
  std::vector<Solver> solvers;
  for (int t = 0; t < 3; ++t) solvers.emplace_back(m);  // reallocation moves the first ones
  Eigen::VectorXd q(6);
  q << 0.3, -0.5, 0.4, 0.2, -0.6, 0.1;
  const Transform target = m->fk(q);
  const SolveResult first = solvers.front().solve(target);
  CHECK(first.success);
  for (Solver& s : solvers) CHECK(s.solve(target).q == first.q);
}

TEST_CASE("success means every pose-error component below the tolerance") {
  auto robot = puma();
  Eigen::VectorXd qt(6);
  qt << 0.5, 0.2, -0.3, 0.4, 0.6, 0.1;
  const Transform target = robot->fk(qt);
  for (long iterations = 1; iterations <= 12; ++iterations) {
    SolverOptions o;
    o.tolerance = 1e-7;
    o.max_iterations = iterations;
    Solver solver(robot, o);
    const SolveResult r = solver.solve(target);
    const Transform T = robot->fk(r.q);
    CHECK(r.success == within_tolerance(T, target, 1e-7));
    CHECK(r.success == (pose_error_components(T, target).cwiseAbs().maxCoeff() < 1e-7));
  }
}

TEST_CASE("a set stop flag ends a solve with Interrupted; a clear one changes nothing") {
  auto robot = puma();
  const Transform far = test::unreachable_within_bound(*robot);  // without the flag the solve runs to its budget
  SolverOptions o;
  o.max_iterations = 200;
  o.max_time = std::numeric_limits<double>::infinity();  // counts, not the clock (sanitised builds are slow)
  Solver solver(robot, o);
  const Eigen::VectorXd mid = robot->mid_configuration();
  std::atomic<bool> stop{false};
  SolveControl control;
  control.stop = &stop;
  const SolveResult kept = solver.solve(far, mid, control);
  CHECK(kept.status == Status::MaxIterations);  // negative control: the clear flag never fires
  stop.store(true);
  const SolveResult r = solver.solve(far, mid, control);
  CHECK(r.status == Status::Interrupted);
  CHECK(!r.success);
  CHECK(r.iterations == 0);
  // The control belongs to the call: the next call without one is not stopped.
  CHECK(solver.solve(far).status == Status::MaxIterations);
}

TEST_CASE("a concurrent solve refused as busy leaves the running solve's control alone") {
  // The control is an argument of the call, never state of the Solver: the refused call (with no
  // control of its own) cannot clear the running one's stop flag or poll.
  auto robot = puma();
  const Transform far = test::unreachable_within_bound(*robot);
  SolverOptions o;
  o.max_time = std::numeric_limits<double>::infinity();
  o.max_restarts = 1000000000;
  o.max_iterations = 100000000;  // minutes, unless stopped
  Solver solver(robot, o);
  struct Hook {
    std::atomic<bool> stop{false};
    std::atomic<int> calls{0};
    static void poll(void* context) { ++static_cast<Hook*>(context)->calls; }
  } hook;
  SolveControl control;
  control.stop = &hook.stop;
  control.poll = &Hook::poll;
  control.poll_context = &hook;
  control.poll_interval = 0.0;
  SolveResult r;
  std::thread running([&] { r = solver.solve(far, robot->mid_configuration(), control); });
  while (hook.calls.load() == 0) std::this_thread::yield();  // the solve runs
  CHECK_THROWS_WITH_AS(solver.solve(far), doctest::Contains("one thread at a time"), InvalidArgument);
  const int before = hook.calls.load();
  while (hook.calls.load() < before + 3) std::this_thread::yield();  // its poll still runs
  hook.stop.store(true);  // and its stop flag still stops it
  running.join();
  CHECK(r.status == Status::Interrupted);
}

TEST_CASE("the poll hook runs on the solving thread during a solve and may stop it") {
  auto robot = puma();
  const Transform far = test::unreachable_within_bound(*robot);
  SolverOptions o;
  o.max_iterations = 200;
  o.max_time = std::numeric_limits<double>::infinity();
  Solver solver(robot, o);
  struct Hook {
    std::atomic<bool> stop{false};
    int calls = 0;
    int stop_after = -1;  // never
    static void poll(void* context) {
      auto* hook = static_cast<Hook*>(context);
      if (++hook->calls == hook->stop_after) hook->stop.store(true);
    }
  } hook;
  const Eigen::VectorXd mid = robot->mid_configuration();
  SolveControl control;
  control.stop = &hook.stop;
  control.poll = &Hook::poll;
  control.poll_context = &hook;
  control.poll_interval = 0.0;  // every iteration
  // Negative control: a hook that sets nothing changes nothing, yet it was called.
  CHECK(solver.solve(far, mid, control).status == Status::MaxIterations);
  CHECK(hook.calls > 100);
  hook.calls = 0;
  hook.stop_after = 3;
  const SolveResult r = solver.solve(far, mid, control);
  CHECK(r.status == Status::Interrupted);
  CHECK(hook.calls == 3);
  CHECK(r.iterations == 2);
  // A solve shorter than the interval never calls it.
  hook.calls = 0;
  hook.stop.store(false);
  control.poll_interval = 3600.0;
  CHECK(solver.solve(far, mid, control).status == Status::MaxIterations);
  CHECK(hook.calls == 0);
}

TEST_CASE("messages print numbers with one formatter: 1e-12 reads 1e-12") {
  CHECK(detail::format_number(1e-12) == "1e-12");
  CHECK(detail::format_number(0.25) == "0.25");
  SolverOptions o;
  o.tolerance = -1e-12;
  try {
    Solver s(puma(), o);
    FAIL("expected InvalidArgument");
  } catch (const InvalidArgument& e) {
    CHECK(std::string(e.what()).find("got -1e-12") != std::string::npos);
  }
  const double bad[2] = {1.0, std::numeric_limits<double>::infinity()};
  try {
    detail::check_finite("v", bad, 2);
    FAIL("expected InvalidArgument");
  } catch (const InvalidArgument& e) {
    CHECK(std::string(e.what()).find("got inf at index 1") != std::string::npos);
  }
}

TEST_CASE("NumberFormat::Exact prints the shortest decimal that reads back as the same double") {
  using detail::NumberFormat;
  CHECK(detail::format_number(3.2, NumberFormat::Exact) == "3.2");  // not %.17g's 3.2000000000000002
  CHECK(detail::format_number(0.1 + 0.2, NumberFormat::Exact) == "0.30000000000000004");
  CHECK(detail::format_number(M_PI, NumberFormat::Exact) == "3.141592653589793");
  CHECK(detail::format_number(M_PI) == "3.14159");
  CHECK(detail::format_number(1e-12, NumberFormat::Exact) == "1e-12");
  CHECK(detail::format_number(-std::numeric_limits<double>::infinity(), NumberFormat::Exact) == "-inf");
  CHECK(detail::format_number(std::nan(""), NumberFormat::Exact) == "nan");
  for (double v : {M_PI, 1.0 / 3.0, 3.0 + 1e-11, -2.5e-300, 1.7976931348623157e308, 5e-324}) {
    CHECK(std::strtod(detail::format_number(v, NumberFormat::Exact).c_str(), nullptr) == v);
  }
}

TEST_CASE("a seed just past its limit is reported with the digits that put it there") {
  // Limits [-3, 3], slack 1e-12: 3 + 1e-11 is rejected, and Short's six digits would print "got 3".
  Solver solver(puma());
  Eigen::VectorXd seed = Eigen::VectorXd::Zero(6);
  seed[1] = 3.0 + 1e-11;
  try {
    solver.solve(Transform::identity(), seed);
    FAIL("expected InvalidArgument");
  } catch (const InvalidArgument& e) {
    CHECK(std::string(e.what()) == "seed: expected joint 2 within [-3, 3], got 3.00000000001");
  }
  seed[1] = 3.2;  // and no more digits than that: not %.17g's 3.2000000000000002
  try {
    solver.solve(Transform::identity(), seed);
    FAIL("expected InvalidArgument");
  } catch (const InvalidArgument& e) {
    CHECK(std::string(e.what()) == "seed: expected joint 2 within [-3, 3], got 3.2");
  }
}

TEST_CASE("Solver(robot, options) takes a Robot by value as well as a shared_ptr") {
  const Robot robot = *puma();  // an ordinary object, as in the README
  SolverOptions o;
  o.tolerance = 1e-8;
  Solver by_value(robot, o);
  Solver shared(puma(), o);
  Eigen::VectorXd q(6);
  q << 0.3, -0.5, 0.4, 0.2, -0.6, 0.1;
  const Transform target = robot.fk(q);
  const SolveResult a = by_value.solve(target);
  CHECK(a.success);
  CHECK(a.q == shared.solve(target).q);
  CHECK(&by_value.robot() != &robot);  // its own copy: the Robot may go out of scope
}

TEST_CASE("reach bound: no sampled flange position exceeds it; a target beyond it is OutOfReach at once") {
  // Independent reference: FK of random configurations (and of the corners of the limit box).
  // On the PUMA 560 the bound is within 1.5 % of the farthest point; on a collinear chain of two
  // prismatic joints with a link offset between them and a tool offset it is attained exactly at
  // the upper corner, so leaving out any term (a later link, a travel, the tool) fails here.
  std::vector<Link> links{Link{Transform::identity(), JointType::Prismatic, "z1"},
                          Link{Transform::identity(), JointType::Prismatic, "z2"}};
  links[1].fixed.p = Vector3(0, 0, 0.3);
  Transform tool = Transform::identity();
  tool.p = Vector3(0, 0, 0.1);
  Transform base = Transform::identity();
  base.p = Vector3(1, 2, 3);
  const Robot collinear(links, Eigen::Vector2d(-0.1, 0.0), Eigen::Vector2d(0.2, 0.2), base, tool);
  CHECK(collinear.reach_radius() == doctest::Approx(0.8));
  CHECK(collinear.reach_center() == base.p);
  for (const Robot& robot : {*puma(), collinear}) {
    std::mt19937_64 rng(7);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    double farthest = 0;
    Eigen::VectorXd q(robot.dof());
    for (int k = 0; k < 100000; ++k) {
      for (int i = 0; i < robot.dof(); ++i) {
        const double t = k % 4 == 0 ? (u(rng) < 0.5 ? 0.0 : 1.0) : u(rng);
        q[i] = robot.lower()[i] + t * (robot.upper()[i] - robot.lower()[i]);
      }
      farthest = std::max(farthest, (robot.fk(q).p - robot.reach_center()).norm());
    }
    CHECK(farthest <= robot.reach_radius() + 1e-12);  // exact arithmetic: <=; 1e-12 for rounding
    CHECK(farthest >= 0.985 * robot.reach_radius());  // 0.877 of 0.889 m; 0.8 of 0.8 m
  }
  auto robot = puma();
  Solver solver(robot);
  Transform far = Transform::identity();
  far.p = robot->reach_center() + Vector3(0, 1.01 * robot->reach_radius(), 0);
  const SolveResult r = solver.solve(far);
  CHECK(r.status == Status::OutOfReach);
  CHECK(!r.success);
  CHECK(r.evaluations == 0);
  CHECK(r.q == robot->mid_configuration());
  CHECK(r.position_error == doctest::Approx((robot->fk(r.q).p - far.p).norm()));
  CHECK(solver.solve(Task::position(far.p)).status == Status::OutOfReach);
  CHECK(solver.solve(Task::pointing(far.p, Vector3(0, 0, 1))).status == Status::OutOfReach);
  // Negative controls: just inside the bound the search runs (and ends on its budget); a bound
  // on the position that covers the gap makes the target reachable in principle, so it is searched.
  SolverOptions o;
  o.max_iterations = 50;
  o.max_time = std::numeric_limits<double>::infinity();
  Solver counted(robot, o);
  const SolveResult inside = counted.solve(test::unreachable_within_bound(*robot));
  CHECK(inside.status == Status::MaxIterations);
  CHECK(inside.evaluations > 0);
  Vector6 bounds;
  bounds << 0.02 * robot->reach_radius(), 0.02 * robot->reach_radius(), 0.02 * robot->reach_radius(), 0, 0, 0;
  CHECK(counted.solve(Task::pose(far, bounds)).status != Status::OutOfReach);
}
