"""Solves on coupled (URDF <mimic>) chains of example-robot-data: success, median and largest
solve time and median evaluations over 50 seeded random reachable targets per chain, with the
default budget (max_time 0.02 s) and without a clock (max_time = inf), mid-point seed.

    PYTHONPATH=build/dev/site python3 benchmarks/mimic_chains.py

The PR2 and Romeo chains have a coordinate that drives several links (a master on the chain:
the value-only Hooke-Jeeves search, docs/search.md "Coupled joints"); the Panda finger chain's
master is off the chain (the default search in link coordinates).
"""

from __future__ import annotations

import math
import time
import warnings
from importlib import metadata

import numpy as np

import directik

CHAINS = (("pr2_description/urdf/pr2.urdf", "l_gripper_l_finger_tip_link"),
          ("romeo_description/urdf/romeo.urdf", "LFinger13Link"),
          ("panda_description/urdf/panda.urdf", "panda_rightfinger"))


def urdf(rel: str) -> str:
    dist = metadata.distribution("example-robot-data")
    return next(str(dist.locate_file(f)) for f in dist.files if str(f).replace("\\", "/").endswith(rel))


def main() -> None:
    warnings.simplefilter("ignore", directik.ModelWarning)
    print("| chain | dof | links | max_time | success | median ms | max ms | median evaluations |")
    print("|---|---|---|---|---|---|---|---|")
    for rel, tip in CHAINS:
        robot = directik.Robot.from_urdf(urdf(rel), None, tip)
        lo = np.where(np.isfinite(robot.lower), robot.lower, -math.pi)
        hi = np.maximum(lo, np.where(np.isfinite(robot.upper), robot.upper, math.pi))
        for budget in (0.02, float("inf")):
            rng = np.random.default_rng(11)
            solver = directik.Solver(robot, max_time=budget, max_evaluations=10**7)
            ok, times, evaluations = 0, [], []
            for _ in range(50):
                target = robot.fk(rng.uniform(lo, hi))
                t0 = time.perf_counter()
                res = solver.solve(target)
                times.append(time.perf_counter() - t0)
                evaluations.append(res.evaluations)
                ok += bool(res.success)
            print(f"| {rel.split('/')[0]} → {tip} | {robot.dof} | {len(robot.links)} | {budget} | {ok}/50 | "
                  f"{np.median(times) * 1e3:.2f} | {max(times) * 1e3:.1f} | {int(np.median(evaluations))} |")


if __name__ == "__main__":
    main()
