"""How far solve_all's flip starts alone get: on held-out targets, the fraction of each
target's classes that the flip closure reaches (the loop's own rule: a class found queues its
flips, its map images are found with it), started from each class in turn, for the flips that
solve_all chose (the greedy closure rule) and for the previous rule's (the flips that reach
another class most often on their own), both from the same candidates and the same solves.

    PYTHONPATH=build/dev/site python3 benchmarks/flip_closure.py [--count 100] [--arms ur5,puma560,irb140]

Targets: fk(q0) for `count` q0 uniform over one turn of each joint (fixed seed, not the
calibration's); classes from an exhaustive search (40 starts per joint). Prints per arm and
rule: the flips, the mean fraction of classes reached, the closures that reach all, and the
mean evaluations the flip starts spend. Counts, not times: the same on any machine.
"""

from __future__ import annotations

import argparse
import importlib
import pathlib
import sys

import numpy as np

import directik

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent))
from peers.eaik import irb140  # noqa: E402

solve_all_module = importlib.import_module("directik.solve_all")


def describe(sign: np.ndarray, shift: np.ndarray) -> str:
    parts = []
    for j, (s, a) in enumerate(zip(sign, shift)):
        if s == 1 and a == 0:
            continue
        name = f"q{j + 1}"
        parts.append(f"-{name}" if a == 0 else (f"{name} + π" if s == 1 else f"π - {name}"))
    return "(" + ", ".join(parts) + ")"


def main(argv: list[str]) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--count", type=int, default=100)
    parser.add_argument("--arms", default="ur5,puma560,irb140")
    args = parser.parse_args(argv)
    sa = solve_all_module
    print("| arm | rule | flips | classes reached | closures complete | evaluations |")
    print("|---|---|---|---|---|---|")
    for name in args.arms.split(","):
        robot = irb140() if name == "irb140" else directik.robots.load(name)
        st = sa._structure(robot)
        free, n = st.free, robot.dof
        maps = list(zip(st.map_signs, st.map_shifts))
        rev = np.array([t == directik.JointType.Revolute for t in free.joint_types])
        candidates = sa._flip_candidates(list(rev))
        solver = directik._core.Solver(free, sa._CALIBRATION_OPTIONS)
        rng = np.random.default_rng(20261224)
        Q0 = st.start_lo + (st.start_hi - st.start_lo) * rng.random((args.count, n))
        tables = sa._flip_tables(free, solver, maps, candidates, Q0, rev, st.start_lo, st.start_hi, st.bound)
        calibration = np.random.default_rng(20261219)
        Qc = st.start_lo + (st.start_hi - st.start_lo) * calibration.random((6, n))
        previous = sa._flips_reaching_another_orbit(free, solver, maps, candidates, Qc, rev, st.start_lo, st.start_hi)
        chosen = list(zip(st.flip_signs, st.flip_shifts))
        for rule, flips in (("greedy closure (solve_all)", chosen), ("reach another class (previous)", previous)):
            index = [next(i for i, (s, a) in enumerate(candidates) if np.array_equal(s, fs) and np.allclose(a, fa))
                     for fs, fa in flips]
            reach, complete, spent = sa._closure(tables, index)
            text = ", ".join(describe(s, a) for s, a in flips) or "none"
            print(f"| {name} | {rule} | {text} | {reach:.1%} | {complete:.1%} | {spent:.0f} |")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
