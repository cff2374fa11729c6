"""Direct-search solver benchmarks (pytest-benchmark; never pass/fail on timing).

    PYTHONPATH=build/solve/site python3 -m pytest benchmarks/test_bench_solver.py --benchmark-only
    DIRECTIK_BENCH_FULL=1 ...   (1000 protocol targets instead of 100)

Groups:
- exploration-<pattern>: one exploration (steepest descent, every trial) on planar and spatial
  chains of n = 2..8 joints; extra_info holds trials, evaluations and link products per trial
  (the source's relative-cost claim n : 2^n : 3^n, §3.2.5).
- protocol-<robot>: the peer protocol (benchmarks/protocol.py) per pattern x decision; extra_info
  holds solve rate, mean and median µs.
- solve-overhead-<robot>: `directik.solve(robot, T, seed, **options)` against a reused
  `Solver(robot, **options).solve(T, seed)` on the same targets and seeds (the protocol's
  tolerance 1e-5 and 5 ms); one round solves every target once. The ratio of the two medians
  is the overhead of the function form (option conversion and Solver construction, or the
  lookup of its cached Solver).
"""

from __future__ import annotations

import time

import numpy as np
import pytest

import directik

from protocol import COUNT, ROBOTS, TIME_LIMIT_S, make_targets, run_protocol

PATTERNS = ["simple", "factorial", "exhaustive", "exact_coordinate"]
DECISIONS = ["steepest_descent", "opportunistic", "pattern_move"]


def chain(n: int, spatial: bool) -> directik.Robot:
    """n revolute joints, 0.3 m links; spatial chains alternate the twist by 90 degrees."""
    rows = [(0.0 if i == 0 else 0.3, (np.pi / 2 if spatial and i % 2 else 0.0), 0.05 if spatial else 0.0, 0.0)
            for i in range(n)]
    return directik.Robot.from_modified_dh(rows, lower=[-np.pi] * n, upper=[np.pi] * n, name=f"chain{n}")


@pytest.mark.parametrize("pattern", ["simple", "factorial", "exhaustive"])
@pytest.mark.parametrize("n", range(2, 9))
@pytest.mark.parametrize("kind", ["planar", "spatial"])
def test_exploration_cost(benchmark, pattern, n, kind):
    robot = chain(n, kind == "spatial")
    rng = np.random.default_rng(n)
    q0, q1 = rng.uniform(-1, 1, size=(2, n))
    T = robot.fk(q1)
    solver = directik.Solver(robot, pattern=pattern, decision="steepest_descent", max_iterations=1, max_restarts=0)
    benchmark.group = f"exploration-{pattern}"
    res = benchmark(solver.solve, T, q0)
    trials = res.evaluations - 1
    benchmark.extra_info.update(
        {"n": n, "kind": kind, "trials": trials, "link_products_per_trial": res.link_products / trials}
    )


@pytest.mark.parametrize("decision", DECISIONS)
@pytest.mark.parametrize("pattern", PATTERNS)
@pytest.mark.parametrize("robot_name", ROBOTS)
def test_protocol(benchmark, robot_name, pattern, decision):
    robot = directik.robots.load(robot_name)
    count = COUNT if pattern in ("simple", "exact_coordinate") else min(COUNT, 30)
    _, targets = make_targets(robot, count)
    seeds = [robot.mid_configuration()] * count
    solver = directik.Solver(robot, pattern=pattern, decision=decision, tolerance=1e-5, max_time=TIME_LIMIT_S)

    def solve(T, seed):
        t0 = time.perf_counter()
        r = solver.solve(T, seed)
        return r.q, time.perf_counter() - t0

    benchmark.group = f"protocol-{robot_name}"
    result = benchmark.pedantic(run_protocol, args=(f"{pattern}/{decision}", robot, solve, targets, seeds),
                                rounds=1, iterations=1)
    benchmark.extra_info.update(
        {"targets": count, "rate": result.rate, "mean_us": result.mean_us, "median_us": result.median_us}
    )


@pytest.mark.parametrize("max_time", [1e-3, 5e-3])
def test_time_budget_overshoot(benchmark, max_time):
    """How far past max_time an unreachable solve returns (group time-budget; extra_info holds
    the elapsed time the solver reports and its overshoot in µs). The tests only check the
    TimeLimit status; the overshoot is a figure, machine-dependent."""
    robot = directik.robots.load("puma560")
    T = robot.fk(robot.mid_configuration())
    # Unreachable but inside the reach bound (beyond it a solve ends at once, OutOfReach): every
    # solve runs for its whole budget.
    T[:3, 3] = robot.reach_center + [0.995 * robot.reach_radius, 0, 0]
    solver = directik.Solver(robot, max_time=max_time, max_restarts=10**6)
    benchmark.group = "time-budget"
    res = benchmark.pedantic(solver.solve, args=(T,), rounds=3, iterations=1)
    assert res.status == directik.Status.TimeLimit
    benchmark.extra_info.update({"max_time_s": max_time, "elapsed_s": res.elapsed,
                                 "overshoot_us": (res.elapsed - max_time) * 1e6})


OVERHEAD_TARGETS = 40


@pytest.mark.parametrize("form", ["Solver.solve", "directik.solve"])
@pytest.mark.parametrize("robot_name", ["puma560", "panda"])
def test_solve_overhead(benchmark, robot_name, form):
    robot = directik.robots.load(robot_name)
    _, targets = make_targets(robot, OVERHEAD_TARGETS)
    seed = robot.mid_configuration()
    options = dict(tolerance=1e-5, max_time=TIME_LIMIT_S)
    solver = directik.Solver(robot, **options)
    if form == "Solver.solve":
        def run():
            return [solver.solve(T, seed) for T in targets]
    else:
        def run():
            return [directik.solve(robot, T, seed, **options) for T in targets]
    benchmark.group = f"solve-overhead-{robot_name}"
    results = benchmark(run)
    benchmark.extra_info.update(targets=len(targets), solved=sum(r.success for r in results))
    # The same solves: where both converge (not cut by the clock), the same q.
    reference = [solver.solve(T, seed) for T in targets]
    for a, b in zip(results, reference):
        if a.success and b.success:
            np.testing.assert_array_equal(a.q, b.q)
