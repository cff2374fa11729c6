"""Goals the solver knows only by their values: a user's objective f(q) and constraints g(q) >= 0.

Every property is checked here from the returned q with the user's own function and the robot's
FK, not from the solver's report: the task is met (within_tolerance), each constraint holds, and
the objective is no worse than the best of an independent sample of task-satisfying
configurations (solve_all's). Negative controls: the same targets without the constraint give
configurations that violate it, and an unsatisfiable constraint is reported as such."""

from __future__ import annotations

import pickle

import numpy as np
import pytest

import directik
from directik import InvalidArgumentError, Objective, Status

from conftest import random_configurations, within_tolerance

BUDGET = dict(tolerance=1e-6, max_time=float("inf"), max_evaluations=400_000)


@pytest.fixture(scope="module")
def iiwa():
    return directik.robots.load("kuka_iiwa14")


def elbow_height(robot):
    """g(q) = z of frame 4 (the elbow) - 0.6 m: the elbow kept up (a cost without a closed form in the solver)."""
    def g(q):
        return float(robot.link_frames(q)[4][2, 3] - 0.6)
    return g


def module_level_cost(q):
    return float(np.sum(np.sin(q) ** 2))


def test_a_constraint_holds_on_every_result_and_is_violated_without_it(iiwa):
    g = elbow_height(iiwa)
    qs = [q for q in random_configurations(iiwa, 400, seed=11) if g(q) >= 0.02][:30]
    Ts = iiwa.fk(np.array(qs))
    free = [directik.solve(iiwa, T, **BUDGET) for T in Ts]
    held = [directik.solve(iiwa, T, constraints=[g], **BUDGET) for T in Ts]
    violated_free = sum(g(r.q) < 0 for r in free)
    assert violated_free >= 3  # negative control: the unconstrained solve breaks it on these targets
    for r, T in zip(held, Ts):
        assert r.success and r.status == Status.Converged
        assert within_tolerance(iiwa, T, r.q, 1e-6)
        assert g(r.q) >= 0.0
        assert r.constraint_value == pytest.approx(g(r.q), abs=1e-12)
        assert np.isnan(r.clearance)  # no collision check asked for


def test_an_unsatisfiable_constraint_is_reported_with_a_configuration_that_meets_the_task(iiwa):
    q = random_configurations(iiwa, 1, seed=3)[0]
    T = iiwa.fk(q)
    r = directik.solve(iiwa, T, constraints=[lambda q: -1.0], tolerance=1e-6, max_time=float("inf"),
                       max_evaluations=200_000)
    assert r.status == Status.ConstraintViolated and not r.success
    assert within_tolerance(iiwa, T, r.q, 1e-6)  # reached, only infeasibly
    assert r.constraint_value == -1.0


def test_callable_objective_is_no_worse_than_the_best_sampled_solution(iiwa):
    # Control: without a screen (objective_starts=0) the refinement stays on the first branch it
    # reached. (That the screen evaluates the exact branch images: tests/cpp/test_value_goals.cpp.)
    qs = random_configurations(iiwa, 12, seed=21)
    counts = {200: 0, 0: 0}
    for q in qs:
        T = iiwa.fk(q)
        sample = directik.solve_all(iiwa, T, max_time=60.0, max_starts=200, patience=200)
        best = min(module_level_cost(s) for s in sample)
        for starts in counts:
            r = directik.solve(iiwa, T, objective=module_level_cost, objective_starts=starts, **BUDGET)
            assert r.success and within_tolerance(iiwa, T, r.q, 1e-6)
            assert r.objective_value == pytest.approx(module_level_cost(r.q), rel=1e-12, abs=1e-15)
            counts[starts] += r.objective_value <= best + 1e-6
    assert counts[200] >= 11
    assert counts[0] <= 9  # negative control (6 of 12 when written)


def test_objective_keyword_takes_a_callable_and_sets_the_function_objective(iiwa):
    o = directik.SolverOptions(objective=module_level_cost)
    assert o.objective == Objective.Function and o.objective_function is module_level_cost
    o2 = pickle.loads(pickle.dumps(o))  # a module-level function pickles by reference
    assert o2.objective == Objective.Function and o2.objective_function is module_level_cost
    with pytest.raises(InvalidArgumentError, match="objective_function"):
        directik.Solver(iiwa, objective="function")  # Function without a function
    with pytest.raises(TypeError, match="callable"):
        directik.SolverOptions(constraints=[1.0])
    with pytest.raises(TypeError, match="list of callables"):
        directik.SolverOptions(constraints=module_level_cost)  # not a list


def test_a_raising_callable_ends_the_solve_with_its_exception(iiwa):
    T = iiwa.fk(random_configurations(iiwa, 1, seed=4)[0])
    calls = []

    def boom(q):
        calls.append(1)
        raise KeyError("from the user's cost")

    solver = directik.Solver(iiwa, objective=boom, **BUDGET)
    with pytest.raises(KeyError, match="from the user's cost"):
        solver.solve(T)
    assert len(calls) == 1
    with pytest.raises(TypeError, match="real number"):
        directik.solve(iiwa, T, constraints=[lambda q: "yes"], **BUDGET)
    assert directik.Solver(iiwa, **BUDGET).solve(T).success  # the library is usable afterwards
    with pytest.raises(KeyError):  # and so is the same Solver (not left busy)
        solver.solve(T)


def test_callables_work_in_batches_on_threads(iiwa):
    g = elbow_height(iiwa)
    qs = [q for q in random_configurations(iiwa, 200, seed=12) if g(q) >= 0.02][:12]
    Ts = iiwa.fk(np.array(qs))
    batch = directik.solve_batch(iiwa, Ts, threads=2, constraints=[g], **BUDGET)
    assert batch.success.all()
    for q, T in zip(batch.q, Ts):
        assert g(q) >= 0.0 and within_tolerance(iiwa, T, q, 1e-6)


def test_a_satisfied_constraint_changes_nothing(iiwa):
    """An inactive constraint (always met) leaves the search as it was: the same q, the same counts."""
    Ts = iiwa.fk(random_configurations(iiwa, 10, seed=8))
    for T in Ts:
        a = directik.solve(iiwa, T, **BUDGET)
        b = directik.solve(iiwa, T, constraints=[lambda q: 1.0], **BUDGET)
        assert np.array_equal(a.q, b.q) and a.evaluations == b.evaluations and b.constraint_value == 1.0


def test_value_only_goals_are_refused_on_coupled_robots():
    links = directik.Robot.from_modified_dh([(0, 0, 0.1, 0, "R")] * 3).links
    coupled = directik.Robot(links, [-1, -2], [1, 2], couplings=[(0, 1, 0), (1, 1, 0), (0, -1, 0.5)])
    for goal in (dict(constraints=[module_level_cost]), dict(objective=module_level_cost), dict(self_collision=True)):
        with pytest.raises(InvalidArgumentError, match="coupled|drives several links"):
            directik.Solver(coupled, **goal)
    directik.Solver(coupled)  # control: the coupled robot itself solves
    directik.Solver(directik.robots.load("ur5"), constraints=[module_level_cost])  # and an uncoupled one takes goals
