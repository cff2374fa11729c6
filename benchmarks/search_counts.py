"""Deterministic work counts of the default solver: success, evaluations and restarts summed
over uniform random targets per robot, with no clock in the loop (max_time = inf), so that two
builds can be compared exactly on a noisy machine.

    PYTHONPATH=build/<dir>/site python3 benchmarks/search_counts.py [--count 300] [--eps 1e-5,1e-12]

Same targets for every build (seeded); differences in the counts are differences in the search.
"""

from __future__ import annotations

import argparse

import numpy as np

import directik
from protocol import ROBOTS


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--count", type=int, default=300)
    p.add_argument("--eps", default="1e-5,1e-12")
    p.add_argument("--robots", default=",".join(ROBOTS))
    args = p.parse_args()
    print("| robot | eps | success | evaluations | restarts |\n|---|---|---|---|---|")
    for name in args.robots.split(","):
        robot = directik.robots.load(name)
        rng = np.random.default_rng(5)
        lo = np.where(np.isfinite(robot.lower), robot.lower, -np.pi)
        hi = np.where(np.isfinite(robot.upper), robot.upper, np.pi)
        targets = robot.fk(rng.uniform(lo, hi, size=(args.count, robot.dof)))
        for eps in (float(e) for e in args.eps.split(",")):
            b = directik.solve_batch(robot, targets, threads=1, tolerance=eps, max_time=float("inf"),
                                     max_evaluations=2_000_000)
            print(f"| {name} | {eps:g} | {100 * b.success.mean():.1f}% | {int(b.evaluations.sum())} | "
                  f"{int(b.restarts.sum())} |")


if __name__ == "__main__":
    main()
