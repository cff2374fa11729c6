// BatchControl: solve_batch / solve_path stop on request (stop flag or poll), count progress,
// join every thread before throwing Interrupted, and change nothing when not stopped.

#include <doctest/doctest.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <limits>
#include <memory>
#include <thread>

#include "directik/batch.hpp"
#include "directik/dh.hpp"
#include "test_models.hpp"
#include "directik/error.hpp"
#include "directik/kinematics.hpp"
#include "directik/path.hpp"

using namespace directik;

namespace {

using test::puma;

/// Unreachable targets inside the reach bound: every solve runs to its time budget.
std::vector<Transform> unreachable(long N) {
  return std::vector<Transform>(static_cast<std::size_t>(N), test::unreachable_within_bound(*puma()));
}

SolverOptions slow_options() {
  SolverOptions o;
  o.max_time = 0.01;
  return o;
}

}  // namespace

TEST_CASE("a poll returning false stops solve_batch on 1 and 3 threads with Interrupted") {
  const auto robot = puma();
  const long N = 400;  // 4 s of solving on one thread if nothing stopped it
  for (int threads : {1, 3}) {
    BatchControl control;
    int polls = 0;
    control.poll_interval = 0.0;
    control.poll = [&] { return ++polls < 3; };
    CHECK_THROWS_AS(solve_batch(robot, slow_options(), unreachable(N), RowMatrixXd(), threads, &control), Interrupted);
    CHECK(control.stop.load());
    CHECK(polls == 3);
    CHECK(control.done.load() < N);  // at most one solve per thread after the stop
  }
}

TEST_CASE("the calling thread's poll runs during one long solve, in solve_batch (1 and 2 threads) and solve_path") {
  // One target per thread whose solve alone would take 10^8 iterations (minutes): before, the
  // poll ran only between solves, so nothing stopped it until its budget was spent.
  const auto robot = puma();
  SolverOptions o;
  o.max_time = std::numeric_limits<double>::infinity();
  o.max_restarts = 1000000000;
  o.max_iterations = 100000000;
  for (int threads : {1, 2}) {
    BatchControl control;
    int polls = 0;
    control.poll_interval = 0.0;
    control.poll = [&] { return ++polls < 3; };
    CHECK_THROWS_WITH_AS(solve_batch(robot, o, unreachable(threads), RowMatrixXd(), threads, &control),
                         doctest::Contains("stopped after 0 of"), Interrupted);
    CHECK(polls == 3);
  }
  BatchControl control;
  int polls = 0;
  control.poll_interval = 0.0;
  control.poll = [&] { return ++polls < 3; };
  CHECK_THROWS_WITH_AS(solve_path(robot, o, unreachable(1), robot->mid_configuration(), 0.5, &control),
                       doctest::Contains("stopped after 0 of 1"), Interrupted);
  CHECK(polls == 3);
}

TEST_CASE("the stop flag set from another thread stops solve_batch and solve_path") {
  const auto robot = puma();
  const long N = 400;
  {
    BatchControl control;
    std::thread stopper([&] {
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
      control.stop.store(true);
    });
    CHECK_THROWS_WITH_AS(solve_batch(robot, slow_options(), unreachable(N), RowMatrixXd(), 2, &control),
                         doctest::Contains("solve_batch: stopped after"), Interrupted);
    stopper.join();
    CHECK(control.done.load() < N);
  }
  {
    BatchControl control;
    std::thread stopper([&] {
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
      control.stop.store(true);
    });
    CHECK_THROWS_WITH_AS(solve_path(robot, slow_options(), unreachable(N), robot->mid_configuration(), 0.5, &control),
                         doctest::Contains("solve_path: stopped after"), Interrupted);
    stopper.join();
    CHECK(control.done.load() < N);
  }
}

TEST_CASE("a control that never stops changes no result and counts every target") {
  const auto robot = puma();
  std::vector<Transform> targets;
  for (int k = 0; k < 24; ++k) {
    Eigen::VectorXd q = Eigen::VectorXd::Constant(6, 0.1 * k - 1.0);
    targets.push_back(robot->fk(q));
  }
  SolverOptions o;
  o.max_time = 2.0;  // no solve ends on the clock: deterministic
  const BatchResult plain = solve_batch(robot, o, targets, RowMatrixXd(), 2);
  BatchControl control;
  int polls = 0;
  control.poll_interval = 0.0;
  control.poll = [&] { return ++polls > 0; };
  const BatchResult watched = solve_batch(robot, o, targets, RowMatrixXd(), 2, &control);
  CHECK(control.done.load() == 24);
  CHECK(watched.q == plain.q);
  CHECK(watched.evaluations == plain.evaluations);
  // On one thread the calling thread solves everything: with poll_interval 0, one poll per target.
  BatchControl single;
  single.poll_interval = 0.0;
  single.poll = [&] { return ++polls > 0; };
  polls = 0;
  CHECK(solve_batch(robot, o, targets, RowMatrixXd(), 1, &single).q == plain.q);
  CHECK(polls >= 24);  // after every target, and during the longer solves

  // Negative control of the Interrupted rule: a stop that comes only after the last target was
  // solved loses nothing, so the full result is returned.
  BatchControl late;
  late.poll_interval = 0.0;
  late.poll = [&late] { return late.done.load() < 1; };  // false only once the one target is solved
  const std::vector<Transform> one(targets.begin(), targets.begin() + 1);
  BatchResult r;
  CHECK_NOTHROW(r = solve_batch(robot, o, one, RowMatrixXd(), 1, &late));
  CHECK(late.stop.load());
  CHECK(r.q.row(0) == plain.q.row(0));
}
