"""Where solve_all's starts go, in counts (the same on any machine): per arm, the starts of
`directik._core.solve_all_classes` per target by the number of classes found, and the cost of
one flip start and of one polish with the SEARCH step joining after the sweeps' fast phase
(`search_switch=0.3`, the solver's default) or from the second iteration (`0`, solve_all's).

    PYTHONPATH=build/dev/site python3 benchmarks/solve_all_starts.py [--count 200] [--arms ur5]

Targets: `count` joint vectors uniform within the limits (fixed seed) -> fk, as in
solve_all_completeness.py's EAIK table (its seed too). The loop runs with solve_all's defaults
(mid-point seed, the robot's structure: maps, flips, count bound). Flip starts: for each of
`count` configurations q uniform over one turn, each of the structure's flips applied to q and
solved on the free robot (tolerance 1e-6); each successful result is then polished to 1e-9 (the
polish solve_all runs for a new class at the default tolerance). Prints the median evaluations
of both and the fraction of polishes that stop short of 1e-9; first, the wall time of building
the robot's structure (solution maps, flip calibration: once per robot, outside max_time).
"""

from __future__ import annotations

import argparse
import importlib
import math
import pathlib
import sys
import time

import numpy as np

import directik
from directik import _core

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent))
from peers.eaik import irb140  # noqa: E402

TARGET_SEED = 20261215  # solve_all_completeness.py's
sa = importlib.import_module("directik.solve_all")


def loop_starts(robot, st, count: int) -> dict[int, list[int]]:
    rng = np.random.default_rng(TARGET_SEED)
    targets = robot.fk(rng.uniform(robot.lower, robot.upper, size=(count, robot.dof)))
    options = sa._solver_options(dict(max_restarts=0, max_iterations=500, max_time=math.inf, search_switch=0.0))
    seed = np.asarray(robot.mid_configuration(), dtype=float)
    by_classes: dict[int, list[int]] = {}
    for T in targets:
        found = _core.solve_all_classes(
            robot, st.free, options, np.asarray(T), seed, 1e-3, 64 * robot.dof, 0, True, st.bound or 0, math.inf, 0,
            max(8, 2 * robot.dof), 1e-9, st.map_signs, st.map_shifts, st.flip_signs, st.flip_shifts, st.start_lo,
            st.start_hi, 0)
        by_classes.setdefault(len(found["classes"]), []).append(int(found["starts"]))
    return by_classes


def flip_costs(st, count: int, switch: float) -> tuple[float, float, float]:
    free, n = st.free, st.free.dof
    rev = np.array([t == directik.JointType.Revolute for t in free.joint_types])
    start = _core.Solver(free, sa.make_options(max_restarts=0, max_iterations=500, max_time=math.inf,
                                               tolerance=1e-6, search_switch=switch))
    polish = _core.Solver(free, sa.make_options(max_restarts=0, max_iterations=500, max_time=math.inf,
                                                tolerance=1e-9, search_switch=switch))
    rng = np.random.default_rng(2026)
    Q = st.start_lo + (st.start_hi - st.start_lo) * rng.random((count, n))
    starts, polishes, short = [], [], 0
    for q in Q:
        T = np.asarray(free.fk(q))
        for s, a in zip(st.flip_signs, st.flip_shifts):
            r = start.solve(T, sa._wrap_where(s * q + a, rev))
            starts.append(r.evaluations)
            if r.success:
                p = polish.solve(T, np.asarray(r.q, dtype=float))
                polishes.append(p.evaluations)
                short += not p.success
    return float(np.median(starts)), float(np.median(polishes)), short / max(1, len(polishes))


def main(argv: list[str]) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--count", type=int, default=200)
    parser.add_argument("--arms", default="ur5")
    args = parser.parse_args(argv)
    for name in args.arms.split(","):
        robot = irb140() if name == "irb140" else directik.robots.load(name)
        t0 = time.perf_counter()
        st = sa._structure(robot)  # a fresh robot: built here, once
        built = time.perf_counter() - t0
        print(f"{name}: {len(st.flip_signs)} flips, count bound {st.bound}, structure built in {built:.3f} s")
        for k, starts in sorted(loop_starts(robot, st, args.count).items()):
            print(f"  {k} classes: {len(starts)} targets, starts median {np.median(starts):.0f}, max {max(starts)}")
        for switch in (0.3, 0.0):
            s, p, short = flip_costs(st, args.count, switch)
            print(f"  search_switch={switch}: flip start median {s:.0f} evaluations; polish median {p:.0f}, "
                  f"{100 * short:.0f}% short of 1e-9")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
