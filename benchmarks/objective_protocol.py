"""The built-in objectives within a 5 ms budget: distance on 7-9 joints, manipulability on 7.

    PYTHONPATH=build/dev/site python3 benchmarks/objective_protocol.py [--count 100] [--manip-count 20]
        [--budget 0.005] [--starts S] [--draw 3,1,17]

distance: per arm (kuka_iiwa14, panda, the test suite's nine-joint arm), targets T = fk(q) for q
uniform within the limits, seed = q + N(0, 0.3) per joint clipped to the limits; a result counts
when it meets the task (pose error components below 1e-6, by FK) and |q_result - seed| <=
|q - seed| + 1e-9 (no farther from the seed than the configuration that generated the target).
manipulability: on kuka_iiwa14, from the mid-point seed; a result counts when it meets the task
and its manipulability sqrt(det(J J^T)) is at least 95% of the largest over the solutions
solve_all returns for T (max_starts 400, patience 400: a dense sample of the self-motion).
--starts sets objective_starts (default: the option's default); --draw the random draws (the
distance targets' offset from the protocol's TARGET_SEED, the seed noise's seed, the
manipulability targets' seed). Prints the rate and the median time per solve.
"""

from __future__ import annotations

import argparse
import pathlib
import sys
import time

import numpy as np

import directik
from directik.protocol import pose_error

HERE = pathlib.Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))
sys.path.insert(0, str(HERE.parent / "tests" / "python"))
from protocol import TARGET_SEED, make_targets  # noqa: E402
from test_solver import nine_joint_arm  # noqa: E402


def manipulability(robot, q):
    J = robot.jacobian(q)
    return float(np.sqrt(max(0.0, np.linalg.det(J @ J.T))))


def meets(robot, T, q):
    return bool(np.all(np.abs(pose_error(T, robot.fk(q))) < 1e-6))


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--count", type=int, default=100)
    ap.add_argument("--manip-count", type=int, default=20)
    ap.add_argument("--budget", type=float, default=0.005)
    ap.add_argument("--starts", type=int, default=None)
    ap.add_argument("--draw", default="3,1,17")
    args = ap.parse_args(argv)
    target_offset, noise_seed, manip_seed = (int(v) for v in args.draw.split(","))
    extra = {} if args.starts is None else {"objective_starts": args.starts}
    print("| objective | arm | rate | median ms |")
    print("|---|---|---|---|")
    arms = {"kuka_iiwa14 (7)": directik.robots.load("kuka_iiwa14"), "panda (7)": directik.robots.load("panda"),
            "9 joints": nine_joint_arm()}
    for name, robot in arms.items():
        qs = make_targets(robot, args.count, TARGET_SEED + target_offset)[0]
        seeds = np.clip(qs + np.random.default_rng(noise_seed).normal(0, 0.3, qs.shape), robot.lower, robot.upper)
        solver = directik.Solver(robot, objective="distance", tolerance=1e-6, max_time=args.budget, **extra)
        ok, times = 0, []
        for q, s in zip(qs, seeds):
            T = robot.fk(q)
            t0 = time.perf_counter()
            r = solver.solve(T, s)
            times.append(time.perf_counter() - t0)
            ok += meets(robot, T, r.q) and np.linalg.norm(r.q - s) <= np.linalg.norm(q - s) + 1e-9
        print(f"| distance | {name} | {100.0 * ok / args.count:.1f}% | {1e3 * np.median(times):.2f} |", flush=True)

    robot = arms["kuka_iiwa14 (7)"]
    qs = np.random.default_rng(manip_seed).uniform(robot.lower, robot.upper, size=(args.manip_count, robot.dof))
    solver = directik.Solver(robot, objective="manipulability", tolerance=1e-6, max_time=args.budget, **extra)
    ok, times = 0, []
    for q in qs:
        T = robot.fk(q)
        best = max(manipulability(robot, s)
                   for s in directik.solve_all(robot, T, max_time=30.0, max_starts=400, patience=400))
        t0 = time.perf_counter()
        r = solver.solve(T)
        times.append(time.perf_counter() - t0)
        ok += meets(robot, T, r.q) and manipulability(robot, r.q) >= 0.95 * best
    print(f"| manipulability | kuka_iiwa14 (7) | {ok}/{args.manip_count} ({100.0 * ok / args.manip_count:.0f}%) | "
          f"{1e3 * np.median(times):.2f} |")
    return 0


if __name__ == "__main__":
    sys.exit(main())
