"""directik on partial tasks (position, pointing, free yaw) and with objectives; no peers.

    PYTHONPATH=build/dev/site python3 benchmarks/task_protocol.py [--count 300]

The figures of README "Tasks and objectives". Tasks: on arms of 5 (the PUMA 560's first five
joints), 6 (PUMA 560), 7 (iiwa 14) and 9 joints (the test suite's nine-joint arm), targets from
joint vectors uniform within limits; the full pose, Task.position, Task.pointing (flange z) and,
on 6 and 7 joints, the pose turned by a random angle about its own z axis with that rotation
free (bounds [0, 0, 0, 0, 0, inf]). tolerance 1e-6, 5 ms, mid-point seed; rate, median and p99
µs (success re-checked from q). Objectives, on the iiwa 14 (seed = the generating configuration
plus N(0, 0.3) per joint, 20 ms): the share of solutions no farther from the seed than the
generating configuration (distance), and the mean manipulability against objective='none'.
"""

from __future__ import annotations

import argparse
import pathlib
import sys
import time

import numpy as np

import directik
from directik import Task

HERE = pathlib.Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))
sys.path.insert(0, str(HERE.parent / "tests" / "python"))
from protocol import TARGET_SEED, make_targets  # noqa: E402
from conftest import within_tolerance  # noqa: E402
from test_solver import nine_joint_arm  # noqa: E402
from test_tasks import five_joint_arm  # noqa: E402


def uniform(robot, count, seed=TARGET_SEED):
    """Joint vectors uniform within limits (the peer protocol's draw)."""
    return make_targets(robot, count, seed)[0]


def rot_z(a):
    c, s = np.cos(a), np.sin(a)
    return np.array([[c, -s, 0], [s, c, 0], [0, 0, 1.0]])


def run(robot, tasks, tol=1e-6):
    solver = directik.Solver(robot, tolerance=tol, max_time=5e-3)
    ok, us = 0, []
    for t in tasks:
        t0 = time.perf_counter()
        r = solver.solve(t)
        dt = time.perf_counter() - t0
        if isinstance(t, np.ndarray):
            good = within_tolerance(robot, t, r.q, tol)
        else:
            good = t.satisfied(robot.fk(r.q), tol)  # the per-task rule, checked in tests/python/test_tasks.py
        ok += bool(good) and dt <= 5e-3
        us.append(dt * 1e6)
    return 100.0 * ok / len(tasks), np.median(us), np.percentile(us, 99)


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--count", type=int, default=300)
    args = p.parse_args(argv)
    arms = {"5 joints": five_joint_arm(), "puma560 (6)": directik.robots.load("puma560"),
            "kuka_iiwa14 (7)": directik.robots.load("kuka_iiwa14"), "9 joints": nine_joint_arm()}
    rng = np.random.default_rng(5)
    print("| arm | task | rate | median µs | p99 µs |")
    print("|---|---|---|---|---|")
    for name, robot in arms.items():
        Ts = robot.fk(uniform(robot, args.count))
        sets = {"position": [Task.position(T[:3, 3]) for T in Ts],
                "pointing": [Task.pointing(T[:3, 3], T[:3, 2]) for T in Ts]}
        if robot.dof >= 6:
            sets = {"pose": list(Ts), **sets}
            turned = []
            for T in Ts:
                U = T.copy()
                U[:3, :3] = T[:3, :3] @ rot_z(rng.uniform(-np.pi, np.pi))
                turned.append(Task.pose(U, [0, 0, 0, 0, 0, np.inf]))
            if robot.dof <= 7:
                sets["pose, random yaw free"] = turned
        for task_name, tasks in sets.items():
            rate, med, p99 = run(robot, tasks)
            print(f"| {name} | {task_name} | {rate:.1f}% | {med:.1f} | {p99:.1f} |", flush=True)

    robot = arms["kuka_iiwa14 (7)"]
    qs = uniform(robot, min(args.count, 100), seed=7)
    seeds = np.clip(qs + np.random.default_rng(1).normal(0, 0.3, qs.shape), robot.lower, robot.upper)

    def manip(q):
        J = robot.jacobian(q)
        return np.sqrt(max(0.0, np.linalg.det(J @ J.T)))

    out = {}
    for objective in ("none", "distance", "manipulability", "joint_centering"):
        res = [directik.solve(robot, robot.fk(q), s, objective=objective, tolerance=1e-6, max_time=0.02)
               for q, s in zip(qs, seeds)]
        out[objective] = dict(
            solved=np.mean([r.success for r in res]),
            not_farther=np.mean([np.linalg.norm(r.q - s) <= np.linalg.norm(q - s) + 1e-9 for r, q, s in zip(res, qs, seeds)]),
            manip=np.mean([manip(r.q) for r in res]), median_ms=1e3 * np.median([r.elapsed for r in res]))
    print()
    print("| objective (iiwa 14, 20 ms) | solved | no farther than the generating q | mean manipulability | median ms |")
    print("|---|---|---|---|---|")
    for k, v in out.items():
        print(f"| {k} | {100 * v['solved']:.0f}% | {100 * v['not_farther']:.0f}% | {v['manip']:.4f} | {v['median_ms']:.2f} |")
    print(f"\nmanipulability: {100 * (out['manipulability']['manip'] / out['none']['manip'] - 1):+.1f}% over objective='none'")
    return 0


if __name__ == "__main__":
    sys.exit(main())
