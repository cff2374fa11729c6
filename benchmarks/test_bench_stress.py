"""Stress-protocol benchmarks (benchmarks/stress_protocol.py; pytest-benchmark, never pass/fail
on timing).

    PYTHONPATH=build/dev/site python3 -m pytest benchmarks/test_bench_stress.py --benchmark-only
    DIRECTIK_BENCH_FULL=1 ...   (300 uniform and 100 near-singular of 3000 targets, as the script)

Groups:
- stress-<robot>: directik and robotics-toolbox ik_LM on the same uniform and near-singular
  targets at eps 1e-5, 1e-9, 1e-12 (mid-point seed, 5 ms budget); extra_info holds solve rate,
  median, p99 and max µs (failures included). KDL's LMA runs in the script (its C++ program
  times itself), not here.
- search-step: directik's SEARCH step variants (curvature, secant, off) on the near-singular
  targets at 1e-9.
"""

from __future__ import annotations

import numpy as np
import pytest

import directik

from protocol import ROBOTS, SHORT
import peers
import stress_protocol as sp

UNIFORM, SINGULAR, SAMPLES = (30, 20, 600) if SHORT else (300, 100, 3000)
_TARGETS: dict = {}


def targets(robot_name: str, kind: str):
    key = (robot_name, kind)
    if key not in _TARGETS:
        robot = directik.robots.load(robot_name)
        if kind == "uniform":
            T = sp.uniform_targets(robot, UNIFORM)[1]
        else:
            T = sp.near_singular_targets(robot, SINGULAR, SAMPLES)[1]
        _TARGETS[key] = (robot, T)
    return _TARGETS[key]


def run(robot, T, solver_name, eps, **options):
    seeds = sp.seeds_for(robot, "mid", len(T))
    out = sp.run_solver(solver_name, robot, T, seeds, eps, options)
    if out is None:
        pytest.skip(f"{solver_name} unavailable: {peers.rtb_ik_solver(robot).reason}")
    q, el = out
    ok = np.array([sp.success(robot, t, x, e, eps) for t, x, e in zip(T, q, el)])
    us = el * 1e6
    return {"targets": len(T), "rate": float(ok.mean()), "median_us": float(np.median(us)),
            "p99_us": float(np.percentile(us, 99)), "max_us": float(us.max())}


@pytest.mark.parametrize("solver_name", ["directik", "rtb_ik_LM"])
@pytest.mark.parametrize("eps", [1e-5, 1e-9, 1e-12])
@pytest.mark.parametrize("kind", ["uniform", "near-singular"])
@pytest.mark.parametrize("robot_name", ROBOTS)
def test_stress(benchmark, robot_name, kind, eps, solver_name):
    robot, T = targets(robot_name, kind)
    benchmark.group = f"stress-{robot_name}"
    info = benchmark.pedantic(run, args=(robot, T, solver_name, eps), rounds=1, iterations=1)
    benchmark.extra_info.update({"set": kind, "eps": eps, **info})


@pytest.mark.parametrize("search_step", ["gauss_newton", "curvature", "secant", "off"])
@pytest.mark.parametrize("robot_name", ROBOTS)
def test_search_step(benchmark, robot_name, search_step):
    robot, T = targets(robot_name, "near-singular")
    benchmark.group = "search-step"
    info = benchmark.pedantic(run, args=(robot, T, "directik", 1e-9), kwargs={"search_step": search_step},
                              rounds=1, iterations=1)
    benchmark.extra_info.update({"robot": robot_name, "search_step": search_step, **info})
