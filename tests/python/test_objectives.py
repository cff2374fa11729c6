"""Objectives for the freedom a task leaves (redundant arms): distance to the seed,
manipulability, joint centering. Every figure is recomputed here with numpy from the returned q
(robot.jacobian for the manipulability), independent of the solver's own scoring."""

from __future__ import annotations

import numpy as np
import pytest

import directik
from directik import InvalidArgumentError, Task

from conftest import random_configurations, within_tolerance


def manipulability(robot, q):
    J = robot.jacobian(q)
    return float(np.sqrt(max(0.0, np.linalg.det(J @ J.T))))


def centering(robot, q):
    mid, half = 0.5 * (robot.upper + robot.lower), 0.5 * (robot.upper - robot.lower)
    return float(np.mean(((q - mid) / half) ** 2))


@pytest.fixture(scope="module")
def cases():
    robot = directik.robots.load("kuka_iiwa14")
    qs = random_configurations(robot, 40, seed=5)
    rng = np.random.default_rng(1)
    seeds = np.clip(qs + rng.normal(0, 0.3, qs.shape), robot.lower, robot.upper)
    return robot, qs, robot.fk(qs), seeds


def solve_all_cases(cases, **options):
    robot, qs, Ts, seeds = cases
    out = [directik.solve(robot, T, s, tolerance=1e-6, max_time=float("inf"), max_evaluations=400_000,
                           **options) for T, s in zip(Ts, seeds)]
    for r, T in zip(out, Ts):
        assert r.success and within_tolerance(robot, T, r.q, 1e-6)  # the task is always met
    return out


def test_distance_is_never_farther_than_the_generating_configuration(cases):
    robot, qs, _, seeds = cases
    res = solve_all_cases(cases, objective="distance")
    not_farther = [np.linalg.norm(r.q - s) <= np.linalg.norm(q - s) + 1e-9 for r, q, s in zip(res, qs, seeds)]
    assert np.mean(not_farther) >= 0.95
    for r, s in zip(res, seeds):
        assert r.objective_value == pytest.approx(np.linalg.norm(r.q - s), rel=1e-12)
    first = solve_all_cases(cases, objective="none")
    assert all(np.isnan(r.objective_value) for r in first)
    assert np.mean([r.objective_value for r in res]) < np.mean([np.linalg.norm(r.q - s) for r, s in zip(first, seeds)])


def test_weighted_distance_moves_the_heavy_joint_least(cases):
    robot, _, Ts, seeds = cases
    w = np.ones(7)
    w[0] = 100.0
    plain = solve_all_cases(cases, objective="distance")
    heavy = solve_all_cases(cases, objective="distance", objective_weights=w)
    assert np.mean([abs(r.q[0] - s[0]) for r, s in zip(heavy, seeds)]) < \
        np.mean([abs(r.q[0] - s[0]) for r, s in zip(plain, seeds)])
    for r, s in zip(heavy, seeds):
        assert r.objective_value == pytest.approx(np.sqrt(np.sum(w * (r.q - s) ** 2)), rel=1e-12)


def test_manipulability_rises_at_least_ten_percent(cases):
    robot = cases[0]
    first = solve_all_cases(cases)
    best = solve_all_cases(cases, objective="manipulability")
    m0 = np.mean([manipulability(robot, r.q) for r in first])
    m1 = np.mean([manipulability(robot, r.q) for r in best])
    assert m1 >= 1.10 * m0, (m0, m1)
    for r in best:
        assert r.objective_value == pytest.approx(manipulability(robot, r.q), rel=1e-9)


def test_manipulability_is_near_the_best_that_solve_all_samples():
    # The reference: the largest manipulability over the solutions solve_all returns for T (400
    # starts, a dense sample of the self-motion), recomputed with numpy. The screen of the default
    # objective_starts (16) reaches 95% of it on at least 18 of 20 targets; the control, no screen
    # (objective_starts=0), falls short on more targets (16/20 when measured).
    robot = directik.robots.load("kuka_iiwa14")
    qs = random_configurations(robot, 20, seed=9)
    best = [max(manipulability(robot, s) for s in
                directik.solve_all(robot, robot.fk(q), max_time=60.0, max_starts=400, patience=400)) for q in qs]
    bounded = dict(tolerance=1e-6, max_time=float("inf"), max_evaluations=400_000)

    def near_best(**options):
        res = [directik.solve(robot, robot.fk(q), objective="manipulability", **bounded, **options) for q in qs]
        assert all(r.success and within_tolerance(robot, robot.fk(q), r.q, 1e-6) for r, q in zip(res, qs))
        return sum(manipulability(robot, r.q) >= 0.95 * b for r, b in zip(res, best))

    assert near_best() >= 18
    assert near_best(objective_starts=0) < 18


def test_joint_centering_moves_away_from_the_limits(cases):
    robot = cases[0]
    first = solve_all_cases(cases)
    centred = solve_all_cases(cases, objective="joint_centering")
    assert np.mean([centering(robot, r.q) for r in centred]) < 0.9 * np.mean([centering(robot, r.q) for r in first])
    for r in centred:
        assert r.objective_value == pytest.approx(centering(robot, r.q), rel=1e-12)


def test_objectives_work_on_partial_tasks():
    robot = directik.robots.load("panda")
    q = random_configurations(robot, 1, seed=12)[0]
    p = robot.fk(q)[:3, 3]
    seed = robot.mid_configuration()
    bounded = dict(tolerance=1e-6, max_time=float("inf"), max_evaluations=400_000)  # no clock: same under load
    a = directik.solve(robot, Task.position(p), seed, **bounded)
    b = directik.solve(robot, Task.position(p), seed, objective="distance", **bounded)
    assert a.success and b.success
    assert np.linalg.norm(b.q - seed) <= np.linalg.norm(a.q - seed) + 1e-12


@pytest.mark.parametrize("weights", [np.ones(3), -np.ones(7), np.full(7, np.nan)])
def test_bad_objective_weights_raise(weights):
    robot = directik.robots.load("kuka_iiwa14")
    with pytest.raises(InvalidArgumentError, match="objective_weights"):
        directik.Solver(robot, objective="distance", objective_weights=weights)
