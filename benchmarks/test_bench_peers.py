"""directik beside its peers, in the same run, on the same targets (the peer protocol of
directik.protocol).

Run:  PYTHONPATH=build/<dir>/site python3 -m pytest benchmarks/test_bench_peers.py \\
          --benchmark-min-rounds=3 -q
      (DIRECTIK_BENCH_FULL=1 for the 1000-target protocol; the default is 100 targets.)

Groups:
- ``fk``: directik per call from Python, directik batch (reported per configuration in
  extra_info), Pinocchio per call from Python (forwardKinematics + flange SE3; its Python
  API has no batch FK). KDL's and Pinocchio's C++ FK loops are timed by the programs in
  benchmarks/native; their ns per call land in the KDL protocol rows' extra_info and in
  benchmarks/peer_protocol.py's table.
- ``protocol-<robot>``: one protocol run per solver (directik default; KDL NR_JL and LMA,
  each from the seed only and with random restarts; Pinocchio damped Newton;
  robotics-toolbox ik_LM) and seed rule (mid-point, random). The
  time is the whole run; solve rate, mean and median µs per solve go to extra_info.
  Success is decided by protocol.is_success only; the assertions are sanity (finite q of the
  right shape) and every verdict checked against conditions computed independently here;
  rates are figures, not pass/fail.
A peer that is not installed is skipped with the reason.
"""

from __future__ import annotations

import numpy as np
import pytest

import directik

import peers
from protocol import COUNT, ROBOTS, TIME_LIMIT_S, TOLERANCE, make_targets, random_seeds, run_protocol

FK_BATCH = 1000
KDL_FK_CALLS = 50_000  # short C++ FK loop inside the protocol run; the script times longer


@pytest.fixture(scope="module", params=ROBOTS)
def robot(request):
    return directik.robots.load(request.param)


@pytest.fixture(scope="module")
def problem(robot):
    """(targets, {"mid": seeds, "random": seeds}) for this robot, from protocol.py."""
    _, targets = make_targets(robot, COUNT)
    seeds = {"mid": np.tile(robot.mid_configuration(), (COUNT, 1)), "random": random_seeds(robot, COUNT)}
    return targets, seeds


def _configurations(robot, count):
    return peers.check_configurations(robot, count, seed=11)


def _require(peer):
    if not peer:
        pytest.skip(peer.reason)
    return peer


def _record(benchmark, result, robot):
    benchmark.extra_info.update(
        robot=robot.name,
        targets=len(result.times_s),
        solve_rate=result.rate,
        mean_us=result.mean_us,
        median_us=result.median_us,
    )


# --------------------------------------------------------------------------- fk
@pytest.mark.benchmark(group="fk")
def test_fk_directik_per_call(benchmark, robot):
    q = _configurations(robot, 1)[0]
    T = benchmark(robot.fk, q)
    assert T.shape == (4, 4)


@pytest.mark.benchmark(group="fk")
def test_fk_directik_batch(benchmark, robot):
    Q = _configurations(robot, FK_BATCH)
    T = benchmark(robot.fk, Q)
    assert T.shape == (FK_BATCH, 4, 4)
    assert np.allclose(T[0], robot.fk(Q[0]), atol=1e-14)
    benchmark.extra_info["configurations"] = FK_BATCH
    if benchmark.stats is not None:
        benchmark.extra_info["ns_per_configuration"] = benchmark.stats.stats.min * 1e9 / FK_BATCH


@pytest.mark.benchmark(group="fk")
def test_fk_pin_per_call(benchmark, robot):
    pm = _require(peers.pin_model(robot))  # asserts pin FK == directik FK to 1e-10
    fk = peers.pin_fk_call(pm)
    q = _configurations(robot, 1)[0]
    M = benchmark(fk, q)
    assert np.allclose(M.homogeneous, robot.fk(q), atol=1e-10)


# --------------------------------------------------------------------------- peer FK checks
def test_peer_models_match_directik(robot):
    """Every installed peer's model of the chain gives directik's flange pose (to 1e-10)."""
    checked = []
    pm = peers.pin_model(robot)
    if pm:
        checked.append("pin")  # PinModel asserts on construction
    ets = peers.rtb_ets(robot)
    if ets:
        checked.append("rtb")  # rtb_ets asserts on construction
    qs = _configurations(robot, 5)
    kdl = peers.run_kdl(robot, robot.fk(qs), qs, solvers=(), fk_calls=0)
    if kdl:
        assert kdl.fk_max_error < peers.FK_CHECK_TOL
        checked.append("kdl")
    if not checked:
        pytest.skip("no peer installed (KDL, pin, roboticstoolbox-python)")


# --------------------------------------------------------------------------- protocol
SOLVERS = ["directik", "kdl_nr_jl", "kdl_lma", "kdl_nr_jl_rr", "kdl_lma_rr", "pin_dnewton_py", "rtb_ik_LM"]


def _sanity(robot, result, q_all):
    assert len(result.times_s) == COUNT
    assert np.all(np.isfinite(result.times_s)) and np.all(result.times_s >= 0)
    for q in q_all:
        assert q.shape == (robot.dof,) and np.all(np.isfinite(q))


@pytest.mark.parametrize("seed_rule", ["mid", "random"])
@pytest.mark.parametrize("solver", SOLVERS)
def test_protocol(benchmark, robot, problem, solver, seed_rule):
    benchmark.group = f"protocol-{robot.name}"
    benchmark.name = f"{solver}[{seed_rule}]"
    targets, seed_sets = problem
    seeds = seed_sets[seed_rule]
    q_all = []

    if solver.startswith("kdl_"):
        # Solves are timed inside kdl_bench; the benchmark times the whole program run.
        kdl_solver = solver[len("kdl_"):]
        run = benchmark.pedantic(peers.run_kdl, args=(robot, targets, seeds),
                                 kwargs=dict(solvers=(kdl_solver,), fk_calls=KDL_FK_CALLS), rounds=1, iterations=1)
        run = _require(run)
        replay = run.solve(solver, targets)

        def solve(T, seed):
            q, elapsed = replay(T, seed)
            q_all.append(q)
            return q, elapsed

        result = run_protocol(solver, robot, solve, targets, seeds)
        benchmark.extra_info["fk_ns_cpp"] = run.fk_ns
        benchmark.extra_info["mean_starts"] = float(np.mean(run.starts[solver]))
    else:
        make = {
            "directik": peers.directik_solver,
            "pin_dnewton_py": peers.pin_ik_solver,
            "rtb_ik_LM": peers.rtb_ik_solver,
        }[solver]
        inner = _require(make(robot))

        def solve(T, seed):
            q, elapsed = inner(T, seed)
            q_all.append(np.asarray(q))
            return q, elapsed

        result = benchmark.pedantic(run_protocol, args=(solver, robot, solve, targets, seeds), rounds=1, iterations=1)
    _record(benchmark, result, robot)
    benchmark.extra_info["seed_rule"] = seed_rule
    _sanity(robot, result, q_all)
    _check_verdicts(robot, targets, q_all, result)


def _check_verdicts(robot, targets, q_all, result):
    """Every recorded verdict against necessary conditions computed here, not by protocol.py:
    a success has every position component below the tolerance and a rotation angle below
    sqrt(3) x the tolerance (the rotation vector's norm bound), is within limits and in time; a
    failure breaks one of: time, limits, a position component or a rotation angle >= tolerance
    (any rotation-vector component >= tolerance makes the angle >= tolerance)."""
    tol = TOLERANCE
    for k, (T, q) in enumerate(zip(targets, q_all)):
        F = robot.fk(q)
        dp = np.abs(F[:3, 3] - T[:3, 3]).max()
        # angle from the chordal distance: |R_t - R|_F = 2 sqrt(2) sin(angle / 2), accurate near 0
        angle = 2.0 * np.arcsin(min(1.0, np.linalg.norm(T[:3, :3] - F[:3, :3]) / (2.0 * np.sqrt(2.0))))
        in_time = result.times_s[k] <= TIME_LIMIT_S
        inside = bool(np.all(q >= robot.lower - 1e-12) and np.all(q <= robot.upper + 1e-12))
        if result.success[k]:
            assert in_time and inside and dp < tol and angle < np.sqrt(3.0) * tol * (1 + 1e-9), (k, dp, angle)
        else:
            assert not in_time or not inside or dp >= tol or angle >= tol * (1 - 1e-9), (k, dp, angle)
