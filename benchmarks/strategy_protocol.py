"""directik's random restarts vs simulated annealing (`strategy`) on uniform and near-limit targets.

    PYTHONPATH=build/dev/site python3 benchmarks/strategy_protocol.py [--count 300] [--robots ...] [key=value ...]

Sets per robot: "uniform" (the peer protocol: joint vectors uniform within limits, mid-point
seed) and "hard": every joint within 10% of its range from a limit (side drawn at random), the
seed the mirror image across the mid-point of the limits (every joint far from its target value).
Success as in the protocol: every pose-error component below `--eps` (default 1e-5), within the
limits, within 5 ms; rate, median and p99 µs (failures included). Prints a Markdown table.
"""

from __future__ import annotations

import argparse
import pathlib
import sys
import time

import numpy as np

import directik

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent))
from protocol import (ROBOTS, TARGET_SEED, TIME_LIMIT_S, finite_limits, make_targets, parse_options,  # noqa: E402
                      pose_error)


def hard_set(robot, count, seed=TARGET_SEED + 11):
    rng = np.random.default_rng(seed)
    lo, hi = finite_limits(robot)
    span = hi - lo
    side = rng.integers(0, 2, size=(count, robot.dof))
    u = rng.uniform(0, 0.1, size=(count, robot.dof))
    q = np.where(side == 1, hi - u * span, lo + u * span)
    seeds = lo + hi - q
    return robot.fk(q), seeds


def uniform_set(robot, count):
    """The peer protocol's targets with the mid-point seed."""
    return make_targets(robot, count)[1], np.repeat(robot.mid_configuration()[None], count, axis=0)


def run(robot, targets, seeds, eps, **options):
    solver = directik.Solver(robot, tolerance=eps, max_time=TIME_LIMIT_S, **options)
    ok, us = [], []
    for T, s in zip(targets, seeds):
        t0 = time.perf_counter()
        r = solver.solve(T, s)
        dt = time.perf_counter() - t0
        good = dt <= TIME_LIMIT_S and robot.within_limits(r.q, 1e-12) and np.all(np.abs(pose_error(T, robot.fk(r.q))) < eps)
        ok.append(bool(good))
        us.append(dt * 1e6)
    return 100 * np.mean(ok), np.median(us), np.percentile(us, 99)


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--count", type=int, default=300)
    p.add_argument("--eps", type=float, default=1e-5)
    p.add_argument("--robots", default=",".join(ROBOTS))
    p.add_argument("overrides", nargs="*", help="key=value solver options for both strategies")
    args = p.parse_args(argv)
    overrides = parse_options(args.overrides)
    print("| robot | set | strategy | rate | median µs | p99 µs |")
    print("|---|---|---|---|---|---|")
    for name in args.robots.split(","):
        robot = directik.robots.load(name)
        for set_name, make in (("uniform", uniform_set), ("hard", hard_set)):
            targets, seeds = make(robot, args.count)
            for strategy in ("restarts", "annealing"):
                rate, med, p99 = run(robot, targets, seeds, args.eps, strategy=strategy, **overrides)
                print(f"| {name} | {set_name} | {strategy} | {rate:.1f}% | {med:.1f} | {p99:.1f} |", flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
