"""The instructions an inactive scene adds to a solve, counted by callgrind (deterministic, unlike
times on a shared machine): the collision protocol's capsule arm and targets (the first 30 of
`benchmarks/collision_protocol.py`'s kind, fixed seed), each solved once by a reused Solver,
without a scene (``free``) or with the protocol's sphere moved 10 m away (``far``).

    PYTHONPATH=build/dev/site valgrind --tool=callgrind --toggle-collect='directik::Solver::solve*' \\
        --callgrind-out-file=/tmp/cg_free.out python3 benchmarks/far_scene_counts.py panda free
    (the same with ``far`` and /tmp/cg_far.out; then callgrind_annotate --inclusive=yes each file)

`python3` must be the interpreter itself (not a pyenv shim) for valgrind to follow it. The
"Collected" total of each run is the instructions of the 30 solves; their difference is what the
scene costs, and `callgrind_annotate` splits it by function: Robot::distance at the start's end
point (its Robot::link_frames and the exact distances; SolveResult.clearance and the reported pose
reuse it), less the Robot::fk of the result that it saves. With `--cache-sim=yes` the same runs count
the cache misses (`callgrind_annotate --inclusive=yes --sort=I1mr`).
"""

from __future__ import annotations

import pathlib
import sys

import numpy as np

import directik

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent))
import collision_protocol as cp  # noqa: E402


def main(argv: list[str]) -> int:
    name, kind = argv[0], argv[1]
    if kind not in ("free", "far"):
        raise SystemExit(f"kind: expected 'free' or 'far', got {kind!r}")
    robot = cp.capsule_robot(name)
    cases = cp.scene_cases(robot, 30, np.random.default_rng(5))
    solvers = []
    for T, centre, radius in cases:
        far = directik.Scene([directik.Sphere(centre + np.array([10.0, 0, 0]), radius)])
        options = {} if kind == "free" else dict(scene=far, clearance=cp.CLEARANCE)
        solvers.append((T, directik.Solver(robot, tolerance=cp.TOL, max_time=1.0, **options)))
    for T, solver in solvers:
        solver.solve(T)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
