"""A user's objective (a Python callable) against the best of solve_all's solutions.

    PYTHONPATH=build/dev/site python3 benchmarks/user_objective_protocol.py [--count 100] [--robot kuka_iiwa14]
        [--budgets 0.02,0.05] [--starts 200]

Per target (T = fk(q) for q uniform within the limits): f(q) = sum_i w_i sin^2(q_i - c_i) with
fixed random w, c (a smooth cost without a closed form in the solver). solve(objective=f,
objective_starts=S, max_time=B) from the mid-point seed, against the lowest f over the solutions
solve_all returns for T (max_starts 400, patience 400: a dense sample of the self-motion). A
result counts when it meets the task (pose error components below 1e-6, checked by FK) and
f(q) <= min f(solve_all) + 1e-6. Prints the rate, the median time, and the calls of f per solve.
"""

from __future__ import annotations

import argparse
import sys
import time

import numpy as np

import directik
from directik.protocol import pose_error

W = np.array([1.0, 0.7, 1.3, 0.5, 0.9, 1.1, 0.8, 0.6, 1.2])
C = np.array([0.3, -0.5, 0.2, -1.2, 0.4, 0.9, -0.3, 0.1, 0.5])


def cost(q):
    n = len(q)
    return float(np.sum(W[:n] * np.sin(q - C[:n]) ** 2))


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--count", type=int, default=100)
    ap.add_argument("--robot", default="kuka_iiwa14")
    ap.add_argument("--budgets", default="0.02,0.05")
    ap.add_argument("--starts", type=int, default=200)
    args = ap.parse_args(argv)
    robot = directik.robots.load(args.robot)
    rng = np.random.default_rng(17)
    qs = rng.uniform(robot.lower, robot.upper, size=(args.count, robot.dof))
    Ts = robot.fk(qs)
    best = [min(cost(s) for s in directik.solve_all(robot, T, max_time=30.0, max_starts=400, patience=400)) for T in Ts]
    calls = [0]

    def counted(q):
        calls[0] += 1
        return cost(q)

    print(f"| robot | budget s | objective_starts | no worse than solve_all's best | median ms | calls of f per solve |")
    print("|---|---|---|---|---|---|")
    for budget in (float(b) for b in args.budgets.split(",")):
        ok, times, per = 0, [], []
        for T, b in zip(Ts, best):
            calls[0] = 0
            t0 = time.perf_counter()
            r = directik.solve(robot, T, objective=counted, objective_starts=args.starts, tolerance=1e-6, max_time=budget)
            times.append(time.perf_counter() - t0)
            per.append(calls[0])
            met = bool(np.all(np.abs(pose_error(T, robot.fk(r.q))) < 1e-6))
            ok += met and cost(r.q) <= b + 1e-6
        print(f"| {args.robot} | {budget:g} | {args.starts} | {100.0 * ok / args.count:.1f}% | "
              f"{1e3 * np.median(times):.1f} | {np.median(per):.0f} |")
    return 0


if __name__ == "__main__":
    sys.exit(main())
