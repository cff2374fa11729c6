"""Goals known by their values: what collision checks, constraints and a user's objective cost
a solve (pytest-benchmark; never pass/fail on timing).

    PYTHONPATH=build/dev/site python3 -m pytest benchmarks/test_bench_value_goals.py --benchmark-only

Groups (the same 30 targets and a reused Solver in each benchmark of a group, so medians compare):
- value-goals-<robot>: the free solve; a scene 10 m away (an inactive check: one distance query per
  start that meets the task, whose value and frames the result reuses); a Python constraint that always holds; the same constraint as a
  numpy-free lambda (the floor of a Python call: GIL, array, float); self-collision on the
  capsule robot of benchmarks/collision_protocol.py is left to that script (its capsules touch at
  co-located frames, so it measures a model, not the search).
- python-callable: one call of a trivial Python callable through the solver's wrapper, measured as
  the difference between a solve with 1 and with 1001 constraints that hold (per call: the median
  difference / 1000).
"""

from __future__ import annotations

import numpy as np
import pytest

import directik

from collision_protocol import capsule_robot
from protocol import make_targets

COUNT = 30
OPTIONS = dict(tolerance=1e-5, max_time=0.005)


def _solve_all(solver, targets):
    for T in targets:
        solver.solve(T)


@pytest.mark.parametrize("robot_name", ["ur5", "kuka_iiwa14"])
@pytest.mark.parametrize("goal", ["free", "far_scene", "python_constraint", "trivial_constraint"])
def test_value_goal_cost(benchmark, robot_name, goal):
    robot = capsule_robot(robot_name)
    _, targets = make_targets(robot, COUNT)
    far = directik.Scene([directik.Sphere([10.0, 0.0, 0.0], 0.1)])
    extra = {
        "free": {},
        "far_scene": dict(scene=far, clearance=0.02),
        "python_constraint": dict(constraints=[lambda q: float(np.cos(q[0])) + 2.0]),
        "trivial_constraint": dict(constraints=[lambda q: 1.0]),
    }[goal]
    solver = directik.Solver(robot, **OPTIONS, **extra)
    benchmark.group = f"value-goals-{robot_name}"
    benchmark(_solve_all, solver, targets)
    benchmark.extra_info.update({"targets": COUNT, "goal": goal})


@pytest.mark.parametrize("constraints", [1, 1001])
def test_python_callable_call_cost(benchmark, constraints):
    robot = directik.robots.load("ur5")
    _, targets = make_targets(robot, 1)
    solver = directik.Solver(robot, **OPTIONS, constraints=[lambda q: 1.0] * constraints)
    benchmark.group = "python-callable"
    r = benchmark(solver.solve, targets[0])
    assert r.success
    benchmark.extra_info.update({"constraints": constraints, "calls_per_solve": constraints * (r.restarts + 1)})
