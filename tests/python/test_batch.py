"""solve_batch (thread pool), solve_path (warm-started tracking), concurrency and
unreachable targets."""

import sys
import threading

import numpy as np
import pytest

import directik
from conftest import random_configurations
from directik import InvalidArgumentError

# A generous time budget keeps every solve deterministic (no solve ends on the clock).
OPTS = dict(max_time=2.0, rng_seed=7)


@pytest.fixture(scope="module")
def targets(ur5):
    return ur5.fk(random_configurations(ur5, 60, seed=11))


def _same(result, sequential):
    np.testing.assert_array_equal(result.q, np.array([r.q for r in sequential]))
    np.testing.assert_array_equal(result.success, [r.success for r in sequential])
    np.testing.assert_array_equal(result.statuses(), [r.status for r in sequential])
    np.testing.assert_array_equal(result.evaluations, [r.evaluations for r in sequential])


def test_batch_equals_sequential_solves(ur5, targets):
    solver = directik.Solver(ur5, **OPTS)
    sequential = [solver.solve(T) for T in targets]
    for threads in (1, 2, 3):
        result = directik.solve_batch(ur5, targets, threads=threads, **OPTS)
        assert result.threads == threads
        _same(result, sequential)
    assert result.solve_rate >= 0.95
    ok = result.success
    # success = every pose-error component below the tolerance, so the norms are below sqrt(3) x it
    assert np.all(result.position_error[ok] < 3**0.5 * 1e-6) and np.all(result.orientation_error[ok] < 3**0.5 * 1e-6)


def test_batch_with_seeds_equals_sequential(ur5, targets):
    seeds = random_configurations(ur5, len(targets), seed=12)
    solver = directik.Solver(ur5, **OPTS)
    sequential = [solver.solve(T, s) for T, s in zip(targets, seeds)]
    _same(directik.solve_batch(ur5, targets, seeds, threads=2, **OPTS), sequential)


def test_batch_in_progress_chunks_equals_one_call(ur5, targets):
    whole = directik.solve_batch(ur5, targets, threads=2, **OPTS)
    chunked = directik.solve_batch(ur5, targets, threads=2, progress=True, chunk_size=7, **OPTS)
    np.testing.assert_array_equal(whole.q, chunked.q)


def test_python_threads_sharing_one_robot(ur5, targets):
    expected = [directik.Solver(ur5, **OPTS).solve(T).q for T in targets]
    got = [None] * len(targets)
    errors = []

    def worker(indices):
        solver = directik.Solver(ur5, **OPTS)  # one Solver per thread, the Robot shared
        try:
            for k in indices:
                got[k] = solver.solve(targets[k]).q
        except Exception as exc:  # pragma: no cover - reported below
            errors.append(exc)

    threads = [threading.Thread(target=worker, args=(range(t, len(targets), 6),)) for t in range(6)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert not errors
    for e, g in zip(expected, got):
        np.testing.assert_array_equal(e, g)


def test_one_solver_shared_by_two_threads_raises_instead_of_racing(ur5):
    solver = directik.Solver(ur5, max_time=0.02, max_restarts=10**9)
    far = np.eye(4)
    far[:3, 3] = (0.99, 0.0, 0.089159)  # unreachable inside the reach bound: every solve runs for its whole budget
    guard_errors, other_errors = [], []
    done = threading.Event()

    def hammer():
        for _ in range(500):  # bounded: at most 500 solves of 20 ms
            if done.is_set():
                return
            try:
                solver.solve(far)
            except InvalidArgumentError as exc:
                guard_errors.append(exc)
            except Exception as exc:  # pragma: no cover - reported below
                other_errors.append(exc)

    t = threading.Thread(target=hammer)
    t.start()
    for _ in range(500):
        try:
            solver.solve(far)
        except InvalidArgumentError as exc:
            guard_errors.append(exc)
        if guard_errors:
            break
    done.set()
    t.join()
    assert not other_errors, other_errors
    assert guard_errors, "two threads solving on one Solver at once must be refused"
    assert all("expected one thread at a time" in str(e) for e in guard_errors)
    assert solver.solve(ur5.fk(PATH_CASES["ur5"])).success  # usable again afterwards


def _rot_z(a):
    c, s = np.cos(a), np.sin(a)
    return np.array([[c, -s, 0], [s, c, 0], [0, 0, 1.0]])


def _line(T0, direction, length, count):
    out = np.repeat(T0[None], count, axis=0)
    d = np.asarray(direction, float) / np.linalg.norm(direction)
    out[:, :3, 3] += np.linspace(0, length, count)[:, None] * d
    return out


def _circle(T0, radius, count):
    out = np.repeat(T0[None], count, axis=0)
    t = np.linspace(0, 2 * np.pi, count)
    out[:, 0, 3] += radius * (np.cos(t) - 1.0)
    out[:, 1, 3] += radius * np.sin(t)
    return out


PATH_CASES = {
    "ur5": np.array([0.3, -1.2, 1.5, -1.9, -1.57, 0.2]),
    "panda": np.array([0.0, -0.3, 0.0, -2.2, 0.0, 2.0, 0.8]),
}


@pytest.mark.parametrize("name", sorted(PATH_CASES))
@pytest.mark.parametrize("shape", ["line", "circle"])
def test_path_is_tracked_without_jumps(name, shape):
    robot = directik.robots.load(name)
    q0 = PATH_CASES[name]
    T0 = robot.fk(q0)
    targets = _line(T0, (1.0, 0.5, -0.5), 0.2, 60) if shape == "line" else _circle(T0, 0.1, 80)
    result = directik.solve_path(robot, targets, q0, max_joint_step=0.2, **OPTS)
    assert result.success.all(), result.statuses()
    assert not result.jump.any(), result.joint_step.max()
    assert np.all(result.joint_step <= 0.2)
    assert np.all(result.position_error < 3**0.5 * 1e-6)
    assert result.total_time > 0
    np.testing.assert_allclose(robot.fk(result.q)[:, :3, 3], targets[:, :3, 3], atol=1e-6)


def test_path_flags_a_jump(ur5):
    q0 = PATH_CASES["ur5"]
    far = random_configurations(ur5, 1, seed=13)[0]
    targets = np.stack([ur5.fk(q0), ur5.fk(far)])
    result = directik.solve_path(ur5, targets, q0, max_joint_step=0.1, **OPTS)
    assert not result.jump[0]
    assert result.jump[1] == (result.joint_step[1] > 0.1)
    assert result.jump[1]


def test_unreachable_target_fails_within_budget_with_best_configuration(ur5):
    T = np.eye(4)
    T[:3, 3] = (0.99, 0.0, 0.089159)  # the UR5 reaches 0.95 m from its shoulder; its reach bound is 1.009 m
    # bounded by evaluations (the clock far away): the same outcome on any machine
    budget = dict(max_evaluations=20000, max_time=60.0)
    result = directik.solve(ur5, T, **budget)
    assert not result.success
    assert result.status != directik.Status.Converged
    assert 0 < result.evaluations <= 2 * 20000  # the budget is tested between iterations
    assert ur5.within_limits(result.q)
    # The best configuration found stretches towards the target: far better than the seed.
    seed_distance = np.linalg.norm(ur5.fk(ur5.mid_configuration())[:3, 3] - T[:3, 3])
    assert result.position_error < seed_distance
    assert result.position_error == pytest.approx(np.linalg.norm(ur5.fk(result.q)[:3, 3] - T[:3, 3]), abs=1e-12)
    batch = directik.solve_batch(ur5, np.stack([T, T]), **budget)
    assert not batch.success.any()
    np.testing.assert_array_equal(batch.q, [result.q, result.q])


def test_batch_and_path_bad_input(ur5, targets):
    with pytest.raises(InvalidArgumentError, match=r"targets: expected shape \(N, 4, 4\), got \(3, 4\)"):
        directik.solve_batch(ur5, np.zeros((3, 4)))
    bad = targets.copy()
    bad[2, 0, 0] = 3.0
    with pytest.raises(InvalidArgumentError, match=r"targets\[2\]: expected an orthonormal rotation"):
        directik.solve_batch(ur5, bad)
    with pytest.raises(InvalidArgumentError, match=r"seeds: expected shape \(60, 6\), got \(60, 5\)"):
        directik.solve_batch(ur5, targets, np.zeros((60, 5)))
    seeds = np.zeros((60, 6))
    seeds[4, 1] = 100.0
    with pytest.raises(InvalidArgumentError, match=r"seeds\[4\]: expected joint 2 within \[-6.28319, 6.28319\], got 100"):
        directik.solve_batch(ur5, targets, seeds)
    with pytest.raises(InvalidArgumentError, match="threads: expected >= 1"):
        directik.solve_batch(ur5, targets, threads=0)
    with pytest.raises(InvalidArgumentError, match="unknown option 'tolerence'"):
        directik.solve_batch(ur5, targets, tolerence=1e-3)
    with pytest.raises(InvalidArgumentError, match="max_joint_step: expected a finite value > 0, got -1"):
        directik.solve_path(ur5, targets[:3], np.zeros(6), max_joint_step=-1.0)
    with pytest.raises(InvalidArgumentError, match=r"seed: expected shape \(6,\), got \(2,\)"):
        directik.solve_path(ur5, targets[:3], np.zeros(2))


def test_failed_path_point_is_failed_in_every_field(ur5):
    q0 = PATH_CASES["ur5"]
    T0 = ur5.fk(q0)
    far = T0.copy()
    far[:3, 3] = (3.0, 0.0, 0.5)  # out of reach
    near = _line(T0, (0.0, 0.0, 1.0), 0.02, 2)[1]
    targets = np.stack([T0, far, near])
    result = directik.solve_path(ur5, targets, q0, max_joint_step=0.2, max_evaluations=20000, max_time=60.0, rng_seed=7)
    assert list(result.success) == [True, False, True]
    assert result.statuses()[1] != directik.Status.Converged
    assert list(result.jump) == [False, True, False]  # the failure breaks the path; the next point is tracked
    assert np.isnan(result.joint_step[1])
    assert result.position_error[1] > 1.0
    # point 2 started from (and is measured against) point 0's solution, where the robot still is
    step = np.abs(result.q[2] - result.q[0]).max()
    assert result.joint_step[2] == pytest.approx(step, abs=1e-15)
    alone = directik.solve(ur5, near, result.q[0], max_evaluations=20000, max_time=60.0, rng_seed=7)
    np.testing.assert_array_equal(result.q[2], alone.q)


def test_seed_limit_slack_is_the_solvers_everywhere(ur5, targets):
    """A seed 5e-13 past a limit is accepted by Solver, solve_batch and solve_path alike (round-off
    in a limit), and one 1e-9 past it is refused by all three."""
    T = targets[:2]
    for excess, ok in ((5e-13, True), (1e-9, False)):
        seed = PATH_CASES["ur5"].copy()
        seed[2] = ur5.upper[2] + excess
        calls = {
            "Solver": lambda: directik.Solver(ur5, **OPTS).solve(T[0], seed),
            "solve_batch": lambda: directik.solve_batch(ur5, T, np.stack([seed, seed]), **OPTS),
            "solve_path": lambda: directik.solve_path(ur5, T, seed, **OPTS),
        }
        for name, call in calls.items():
            if ok:
                call()
            else:
                with pytest.raises(InvalidArgumentError, match="expected joint 3 within"):
                    call()


def test_results_have_short_reprs(puma):
    T = puma.fk(np.tile(puma.mid_configuration() + 0.1, (50, 1)))
    b = directik.solve_batch(puma, T, threads=1)
    p = directik.solve_path(puma, T)
    for r, name in ((b, "BatchResult"), (p, "PathResult")):
        text = repr(r)
        assert text.startswith(name + "(50 solves, 50 solved (100.0%)"), text
        assert "\n" not in text and len(text) < 200, text
    assert "0 jumps" in repr(p)


def test_solve_path_seed_defaults_to_the_mid_point(puma):
    T = puma.fk(np.tile(puma.mid_configuration() + 0.05, (3, 1)))
    bounded = dict(max_restarts=0, max_time=float("inf"), max_evaluations=200_000)  # no clock: same on a loaded machine
    default = directik.solve_path(puma, T, **bounded)
    explicit = directik.solve_path(puma, T, puma.mid_configuration(), **bounded)
    np.testing.assert_array_equal(default.q, explicit.q)
    # the first point's step is measured from the mid-point: the seed really was used
    assert default.joint_step[0] == pytest.approx(np.max(np.abs(default.q[0] - puma.mid_configuration())), abs=1e-12)


def test_progress_without_tqdm_is_refused_before_solving(puma, monkeypatch):
    monkeypatch.setitem(sys.modules, "tqdm", None)
    T = puma.fk(puma.mid_configuration())
    for call in (lambda: directik.solve_batch(puma, T, progress=True),
                 lambda: directik.solve_path(puma, T, progress=True)):
        with pytest.raises(directik.InvalidArgumentError, match="progress=True: needs tqdm"):
            call()
