"""The instructions a scene adds to a solve, counted by callgrind (repeatable, unlike times on a
shared machine): the collision protocol's capsule arm and 30 targets chosen as
`collision_protocol.scene_cases` chooses them (fixed seed, without its 5 ms budget per free solve),
each solved once by a reused Solver, without a scene (``free``), with the protocol's sphere moved
10 m away (``far``), or with it in place (``scene``: the active scene, whose first solution collides).

    PYTHONPATH=build/dev/site valgrind --tool=callgrind --toggle-collect='directik::Solver::solve*' \\
        --callgrind-out-file=/tmp/cg_free.out python3 benchmarks/far_scene_counts.py panda free
    (the same with ``far`` and /tmp/cg_far.out; then callgrind_annotate --inclusive=yes each file)

`python3` must be the interpreter itself (not a pyenv shim) for valgrind to follow it. The
"Collected" total of each run is the instructions of the 30 solves; their difference is what the
scene costs, and `callgrind_annotate` splits it by function: Robot::distance at the start's end
point (its Robot::link_frames and the exact distances; SolveResult.clearance and the reported pose
reuse it), less the Robot::fk of the result that it saves. With `--cache-sim=yes` the same runs count
the cache misses (`callgrind_annotate --inclusive=yes --sort=I1mr`). Given the same build, the
counts repeat to within about 1,000 instructions (the clock reads of the budget checks).
"""

from __future__ import annotations

import math
import pathlib
import sys

import numpy as np

import directik

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent))
import collision_protocol as cp  # noqa: E402


def main(argv: list[str]) -> int:
    name, kind = argv[0], argv[1]
    if kind not in ("free", "far", "scene"):
        raise SystemExit(f"kind: expected 'free', 'far' or 'scene', got {kind!r}")
    robot = cp.capsule_robot(name)
    # No time budget anywhere: valgrind runs 50-100x slower, and a budget would make the targets and
    # the counts depend on the machine's speed.
    cases = cp.scene_cases(robot, 30, np.random.default_rng(5), max_time=math.inf)
    solvers = []
    for T, centre, radius in cases:
        offset = np.array([10.0, 0, 0]) if kind == "far" else np.zeros(3)
        scene = directik.Scene([directik.Sphere(centre + offset, radius)])
        options = {} if kind == "free" else dict(scene=scene, clearance=cp.CLEARANCE)
        solvers.append((T, directik.Solver(robot, tolerance=cp.TOL, max_time=math.inf, **options)))
    for T, solver in solvers:
        solver.solve(T)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
