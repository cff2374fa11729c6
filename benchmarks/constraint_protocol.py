"""A smooth user constraint on redundant arms: the elbow kept high.

    PYTHONPATH=build/dev/site python3 benchmarks/constraint_protocol.py [--count 100] [--robots panda,kuka_iiwa14]
        [--budget 0.02]

Targets: per arm, configurations q_gen uniform within the limits (fixed seed) give T = fk(q_gen);
the free solve (mid-point seed, 5 ms) returns q_free. A target is kept when q_gen's elbow (the
origin of link frame 4) is more than 10 cm higher than q_free's; its constraint is
g(q) = z_elbow(q) - z_mid >= 0, z_mid halfway between the two heights, so the free solution
breaks it and the generating one meets it. A Python callable (the GIL held), evaluated from
values only. Per target a fresh Solver (`constraints=[g]`, tolerance 1e-5, `budget`) solves T
once. Prints per arm: solved (pose within 1e-5 by FK and g(q) >= 0, checked here), the median
and p90 of SolveResult.elapsed, and the mean restarts.
"""

from __future__ import annotations

import argparse
import sys

import numpy as np

import directik

TOL = 1e-5


def cases(robot, count, rng):
    out = []
    elbow = lambda q: robot.link_frames(q)[4][2, 3]
    while len(out) < count:
        q = rng.uniform(robot.lower, robot.upper)
        T = robot.fk(q)
        r = directik.solve(robot, T, tolerance=TOL, max_time=0.005)
        if r.success and elbow(q) > elbow(r.q) + 0.1:
            out.append((T, 0.5 * (elbow(q) + elbow(r.q))))
    return out, elbow


def main(argv: list[str]) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--count", type=int, default=100)
    parser.add_argument("--robots", default="panda,kuka_iiwa14")
    parser.add_argument("--budget", type=float, default=0.02)
    args = parser.parse_args(argv)
    print("| robot | targets | solved | median µs | p90 µs | restarts (mean) |")
    print("|---|---|---|---|---|---|")
    for name in args.robots.split(","):
        robot = directik.robots.load(name)
        targets, elbow = cases(robot, args.count, np.random.default_rng(99))
        ok, times, restarts = 0, [], []
        for T, z in targets:
            g = lambda q, z=z: elbow(q) - z
            r = directik.Solver(robot, tolerance=TOL, max_time=args.budget, constraints=[g]).solve(T)
            pose = np.all(np.abs(directik.protocol.pose_error(T, robot.fk(r.q))) < TOL)
            ok += bool(pose and g(r.q) >= 0 and robot.within_limits(r.q))
            times.append(1e6 * r.elapsed)
            restarts.append(r.restarts)
        print(f"| {name} | {len(targets)} | {100.0 * ok / len(targets):.0f}% | {np.median(times):.0f} | "
              f"{np.percentile(times, 90):.0f} | {np.mean(restarts):.2f} |")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
