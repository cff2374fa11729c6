"""Deterministic work counts of the default solver: success, evaluations and restarts summed
over uniform random targets per robot, with no clock in the loop (max_time = inf), so that two
builds can be compared exactly on a noisy machine.

    PYTHONPATH=build/<dir>/site python3 benchmarks/search_counts.py [--count 300] [--eps 1e-5,1e-12]
    PYTHONPATH=build/<dir>/site python3 benchmarks/search_counts.py --search-steps   # iterations per SEARCH step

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
    p.add_argument("--search-steps", action="store_true",
                   help="instead: median iterations and evaluations per SEARCH step (curvature, secant, off)")
    args = p.parse_args()
    if args.search_steps:
        search_steps(args)
        return
    print("| robot | eps | success | evaluations | restarts |\n|---|---|---|---|---|")
    for name in args.robots.split(","):
        robot = directik.robots.load(name)
        targets = seeded_targets(robot, args.count)
        for eps in (float(e) for e in args.eps.split(",")):
            b = directik.solve_batch(robot, targets, threads=1, tolerance=eps, max_time=float("inf"),
                                     max_evaluations=2_000_000)
            print(f"| {name} | {eps:g} | {100 * b.success.mean():.1f}% | {int(b.evaluations.sum())} | "
                  f"{int(b.restarts.sum())} |")


def seeded_targets(robot, count: int) -> np.ndarray:
    """(count, 4, 4) poses of joint vectors uniform within the limits (unlimited: [-pi, pi]), seed 5."""
    rng = np.random.default_rng(5)
    lo = np.where(np.isfinite(robot.lower), robot.lower, -np.pi)
    hi = np.where(np.isfinite(robot.upper), robot.upper, np.pi)
    return robot.fk(rng.uniform(lo, hi, size=(count, robot.dof)))


def search_steps(args: argparse.Namespace) -> None:
    """What the SEARCH step buys: median iterations and evaluations per step kind, same targets."""
    print("| robot | eps | search_step | success | median iterations | median evaluations |\n|---|---|---|---|---|---|")
    for name in args.robots.split(","):
        robot = directik.robots.load(name)
        targets = seeded_targets(robot, args.count)
        for eps in (float(e) for e in args.eps.split(",")):
            for step in ("gauss_newton", "curvature", "secant", "off"):
                solver = directik.Solver(robot, tolerance=eps, max_time=float("inf"), max_evaluations=2_000_000,
                                         search_step=step)
                res = [solver.solve(T) for T in targets]
                print(f"| {name} | {eps:g} | {step} | {100 * np.mean([r.success for r in res]):.1f}% | "
                      f"{np.median([r.iterations for r in res]):g} | {np.median([r.evaluations for r in res]):g} |")


if __name__ == "__main__":
    main()
