"""solve_all: one call per target on the PUMA 560 (6 joints, up to 8 branches plus joint-6
twins) and the Panda (7 joints: a sample of the self-motion, bounded by max_starts).

Group solve-all-vs-eaik-<arm>: solve_all and EAIK (benchmarks/peers/eaik.py, the analytic
reference) on the same 20 reachable targets of each 6-joint arm; one round solves every target
once; extra_info holds the targets where solve_all found every verified EAIK class (modulo
2π, within the limits). EAIK not installed: skipped (a failure under DIRECTIK_REQUIRE_PEERS=1).

Run:  PYTHONPATH=build/<dir>/site python3 -m pytest benchmarks/test_bench_solve_all.py -q
Completeness and the table against EAIK: benchmarks/solve_all_completeness.py.
"""

from __future__ import annotations

import numpy as np
import pytest

import directik
import solve_all_completeness
from peers.eaik import eaik_solver, wrap
from protocol import make_targets

EAIK_TARGETS = 20


@pytest.mark.parametrize("name", ["puma560", "panda"])
def test_solve_all(benchmark, name):
    robot = directik.robots.load(name)
    _, targets = make_targets(robot, 8)
    state = {"i": 0}

    def one():
        T = targets[state["i"] % len(targets)]
        state["i"] += 1
        return directik.solve_all(robot, T, max_time=0.05)

    benchmark.group = "solve-all"
    S = benchmark(one)
    benchmark.extra_info.update(rows_last_call=len(S))
    assert S.ndim == 2 and S.shape[1] == robot.dof and len(S) >= 1


def test_completeness_script_runs():
    """The figure script on a few targets (its own check: no row outside the analytic set)."""
    rows = solve_all_completeness.run(4, [50.0])
    assert rows[0]["spurious"] == 0 and 0 < rows[0]["solutions_found"] <= 1


@pytest.mark.parametrize("solver", ["solve_all", "eaik"])
@pytest.mark.parametrize("arm", solve_all_completeness.ARMS)
def test_solve_all_vs_eaik(benchmark, arm, solver):
    robot = solve_all_completeness.load_arm(arm)
    eaik = eaik_solver(robot)
    if not eaik:
        pytest.skip(eaik.reason)
    rng = np.random.default_rng(solve_all_completeness.TARGET_SEED)
    targets = robot.fk(rng.uniform(robot.lower, robot.upper, size=(EAIK_TARGETS, robot.dof)))
    directik.solve_all(robot, targets[0])  # the per-robot structure, outside the timing
    benchmark.group = f"solve-all-vs-eaik-{arm}"
    if solver == "eaik":
        out = benchmark(lambda: [eaik.solve_all(T)[0] for T in targets])
        assert all(len(Q) >= 1 for Q in out)
        return
    out = benchmark(lambda: [directik.solve_all(robot, T) for T in targets])
    complete = 0
    for T, S in zip(targets, out):
        ref = eaik.solutions(T)[0]
        complete += all(len(S) and np.min(np.max(np.abs(wrap(S - r)), axis=1)) <= 1e-3 for r in ref)
    benchmark.extra_info.update(targets=EAIK_TARGETS, complete=complete)
