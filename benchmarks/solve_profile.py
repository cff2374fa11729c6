"""One solve, measured from inside: median / p99 of `SolveResult.elapsed` (no binding overhead),
evaluations, link products, iterations, SEARCH steps and restarts per solve, on the peer
protocol's targets (mid-point seed, tolerance 1e-5, 5 ms). With --batch it only runs
`solve_batch` (one thread) over the targets `--repeat` times: a loop to profile, e.g.

    PYTHONPATH=build/dev/site python3 benchmarks/solve_profile.py --robots panda,kuka_iiwa14
    PYTHONPATH=build/dev/site perf record --call-graph dwarf -F 2000 python3 benchmarks/solve_profile.py \\
        --robots panda --batch --repeat 150 && perf report --children --sort symbol

(docs/benchmarks.md, "One solve: where the time goes").
"""

from __future__ import annotations

import argparse

import numpy as np

import directik
from protocol import ROBOTS, TIME_LIMIT_S, TOLERANCE, make_targets


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--robots", default=",".join(ROBOTS))
    p.add_argument("--count", type=int, default=300)
    p.add_argument("--batch", action="store_true", help="only run solve_batch --repeat times (for a profiler)")
    p.add_argument("--repeat", type=int, default=3)
    args = p.parse_args()
    if not args.batch:
        print("| robot | solved | median µs | p90 µs | p99 µs | median evaluations | median link products | "
              "median iterations | median SEARCH steps | mean restarts |\n|---|---|---|---|---|---|---|---|---|---|")
    for name in args.robots.split(","):
        robot = directik.robots.load(name)
        _, targets = make_targets(robot, args.count)
        if args.batch:
            for _ in range(args.repeat):
                directik.solve_batch(robot, targets, threads=1, tolerance=TOLERANCE, max_time=TIME_LIMIT_S)
            continue
        solver = directik.Solver(robot, tolerance=TOLERANCE, max_time=TIME_LIMIT_S)
        for _ in range(args.repeat):  # the last repetition is reported (warm caches)
            results = [solver.solve(T) for T in targets]
        us = 1e6 * np.array([r.elapsed for r in results])
        col = {k: np.array([getattr(r, k) for r in results], dtype=float)
               for k in ("evaluations", "link_products", "iterations", "model_steps", "restarts")}
        print(f"| {name} | {100 * np.mean([r.success for r in results]):.1f}% | {np.median(us):.1f} | "
              f"{np.percentile(us, 90):.0f} | {np.percentile(us, 99):.0f} | {np.median(col['evaluations']):.0f} | "
              f"{np.median(col['link_products']):.0f} | {np.median(col['iterations']):.0f} | "
              f"{np.median(col['model_steps']):.0f} | {col['restarts'].mean():.2f} |", flush=True)


if __name__ == "__main__":
    main()
