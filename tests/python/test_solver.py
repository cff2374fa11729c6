"""Direct-search IK solver: exploration counts, round trips, singular targets against a plain
Newton iteration, the exhaustive local-minimum property, determinism, threads, bad input."""

from __future__ import annotations

import concurrent.futures
import math
import threading

import numpy as np
import pytest

import directik
from directik import Decision, ErrorFunction, InvalidArgumentError, Pattern, Status

from conftest import random_configurations, within_tolerance

PATTERNS = [Pattern.Simple, Pattern.Factorial, Pattern.Exhaustive, Pattern.ExactCoordinate]
DECISIONS = [Decision.SteepestDescent, Decision.Opportunistic, Decision.PatternMove]


def squared_error(robot, c, T_target, q):
    """The solver's default error, written from robot.fk: |dp|^2 + (c^2 / 2) |R - R_D|_F^2."""
    T = robot.fk(q)
    return np.sum((T[:3, 3] - T_target[:3, 3]) ** 2) + 0.5 * c * c * np.sum((T[:3, :3] - T_target[:3, :3]) ** 2)


# ---------------------------------------------------------------- trials per exploration
@pytest.mark.parametrize("name", ["planar3r", "puma560"])
@pytest.mark.parametrize(
    "pattern, expected",
    [(Pattern.Simple, lambda n: 2 * n), (Pattern.Factorial, lambda n: 2**n), (Pattern.Exhaustive, lambda n: 3**n - 1)],
)
def test_trials_per_exploration(name, pattern, expected):
    robot = directik.robots.load(name)
    q = random_configurations(robot, 2, seed=3)
    T = robot.fk(q[1])
    # One exploration (max_iterations=1) with steepest descent evaluates the whole pattern,
    # plus the one evaluation of the start.
    res = directik.solve(robot, T, q[0], pattern=pattern, decision="steepest_descent", max_iterations=1, max_restarts=0)
    assert res.status == Status.MaxIterations
    assert res.iterations == 1
    assert res.evaluations == 1 + expected(robot.dof)
    # Shared prefixes: no more than 2 link products per trial on average.
    assert res.link_products <= 2 * (res.evaluations - 1) + 3 * robot.dof


# ---------------------------------------------------------------- round trips
@pytest.mark.slow
def test_round_trip_default(robot):
    qs = random_configurations(robot, 200, seed=11)
    targets = robot.fk(qs)
    solver = directik.Solver(robot)
    solved = 0
    for T in targets:
        res = solver.solve(T)
        assert robot.within_limits(res.q, 1e-12)
        T_q = robot.fk(res.q)
        assert res.position_error == pytest.approx(np.linalg.norm(T_q[:3, 3] - T[:3, 3]), abs=1e-12)
        assert res.success == within_tolerance(robot, T, res.q, 1e-6)
        solved += res.success
    assert solved >= 198, f"{robot.name}: {solved}/200 solved"


@pytest.mark.parametrize("pattern", PATTERNS)
@pytest.mark.parametrize("decision", DECISIONS)
def test_every_combination_solves_planar(pattern, decision):
    robot = directik.robots.load("planar3r")
    qs = random_configurations(robot, 6, seed=5)
    # Plain exact sweeps (no pattern move) converge only linearly: restart on no progress only.
    solver = directik.Solver(robot, pattern=pattern, decision=decision, max_time=0.5, rng_seed=1, stall_factor=0.99)
    for T in robot.fk(qs):
        res = solver.solve(T)
        assert res.success, (pattern, decision, res)
        assert robot.within_limits(res.q)


@pytest.mark.parametrize("error", ["sum_rotation_elements", "sum_xyz_angles"])
def test_source_error_forms_solve(error):
    robot = directik.robots.load("puma560")
    qs = random_configurations(robot, 3, seed=8)
    solver = directik.Solver(robot, pattern="simple", decision="pattern_move", error_function=error, max_time=0.5)
    ok = sum(solver.solve(T).success for T in robot.fk(qs))
    assert ok >= 2


def _rot_y(angle):
    c, s = np.cos(angle), np.sin(angle)
    T = np.eye(4)
    T[:3, :3] = [[c, 0, s], [0, 1, 0], [-s, 0, c]]
    return T


@pytest.mark.parametrize("beta", [np.pi / 2, -np.pi / 2])
def test_xyz_angle_error_degenerate_case(beta):
    # A one-joint arm whose flange is RotY(beta) RotZ(q): at q = 0 the XYZ fixed angles are at
    # their singularity (eq. 3.53), and q = 1e-7 is a regular pose 1e-7 rad away.
    robot = directik.Robot.from_modified_dh([(0, 0, 0, 0, "R")], base=_rot_y(beta))
    solver = directik.Solver(robot, pattern="simple", error_function="sum_xyz_angles", orientation_scale=1.0)
    T_deg = robot.fk(np.zeros(1))
    assert solver.error_at(T_deg, np.zeros(1)) == pytest.approx(0.0, abs=1e-12)
    for dq in (1e-7, -1e-7, 1e-4):
        # The error is continuous across the singularity: about the rotation angle.
        assert solver.error_at(T_deg, np.array([dq])) == pytest.approx(abs(dq), rel=1e-3, abs=1e-9)
        # ... seen from either side (the regular pose as target).
        assert solver.error_at(robot.fk(np.array([dq])), np.zeros(1)) == pytest.approx(abs(dq), rel=1e-3, abs=1e-9)
    assert solver.error_at(T_deg, np.array([0.3])) == pytest.approx(0.3, rel=1e-6)


# ---------------------------------------------------------------- singular targets
from singular_cases import SINGULAR, newton_pinv  # noqa: E402  (shared with benchmarks/stress_protocol.py)


@pytest.mark.parametrize("case", list(SINGULAR))
def test_singular_targets_direct_search_vs_newton_convergence(case):
    name, make_q = SINGULAR[case]
    robot = directik.robots.load(name)
    q_true = make_q()
    sv = np.linalg.svd(robot.jacobian(q_true), compute_uv=False)
    assert sv[-1] < 1e-9 * sv[0], "the target configuration is singular"
    T = robot.fk(q_true)
    seed = np.clip(q_true + 0.2 * np.array([1, -1, 1, -1, 1, -1])[: robot.dof], robot.lower, robot.upper)

    # Degenerate minima converge sublinearly: a patient progress test (the defaults restart
    # after the error falls by less than a factor 0.999 over 8 iterations, tuned for regular targets).
    res = directik.solve(robot, T, seed, tolerance=1e-9, max_time=0.5, stall_iterations=20, stall_factor=0.9)
    assert res.success and within_tolerance(robot, T, res.q, 1e-9)

    # Newton from the same seed, the same number of iterations as a regular target needs. At a
    # singular target it still converges, but only linearly (it reaches 1e-9 after ~14
    # iterations where a regular target is at 1e-12 after 8): slower, not stalled. The stall
    # is shown from a singular seed below.
    regular = np.array([0.4, -0.3, 0.7, 0.5, 0.8, -0.6])[: robot.dof]
    assert np.linalg.svd(robot.jacobian(regular), compute_uv=False)[-1] > 1e-2
    h_regular = newton_pinv(robot, robot.fk(regular), regular + 0.2 * np.array([1, -1, 1, -1, 1, -1])[: robot.dof], 8)
    h_singular = newton_pinv(robot, T, seed, 8)
    assert h_regular[-1] < 1e-12, "Newton converges quadratically on the regular target"
    if case == "puma560 wrist q5=0":
        # Measured: at the wrist singularity the solutions form a curve (q4 + q6 fixed) and
        # plain Newton still converges quadratically — the direct search has no edge here
        # beyond not needing J. Asserted so that a change in this behaviour is noticed.
        assert h_singular[-1] < 1e-12
    else:
        # At a boundary singularity Newton degrades to linear convergence (error / 4 per
        # iteration): after 8 iterations it is still far from 1e-9 where the regular target is at 1e-12.
        assert h_singular[-1] > 1e-7
        ratios = h_singular[4:8] / h_singular[3:7]
        assert np.all(ratios > 0.1), ratios


def _expm_so3(w):
    theta = np.linalg.norm(w)
    if theta < 1e-15:
        return np.eye(3)
    k = w / theta
    K = np.array([[0, -k[2], k[1]], [k[2], 0, -k[0]], [-k[1], k[0], 0]])
    return np.eye(3) + np.sin(theta) * K + (1 - np.cos(theta)) * K @ K


def _target_outside_jacobian_range(robot, q, eps=0.05):
    """The pose eps away from fk(q) along the task direction J(q) cannot produce (its left
    null vector), signed towards the base where it translates (inside the workspace)."""
    J, T = robot.jacobian(q), robot.fk(q)
    rows = np.flatnonzero(np.abs(J).max(axis=1) > 1e-12)  # a planar arm has rows of zeros
    U, S, _ = np.linalg.svd(J[rows])
    assert S[-1] < 1e-9 * S[0], "the seed is singular"
    u = np.zeros(6)
    u[rows] = U[:, -1]
    if np.linalg.norm(u[:3]) > 1e-6:
        if u[:3] @ (T[:3, 3] - robot.base[:3, 3]) > 0:
            u = -u
    elif u[3 + np.argmax(np.abs(u[3:]))] < 0:
        u = -u
    out = T.copy()
    out[:3, 3] += eps * u[:3]
    out[:3, :3] = _expm_so3(eps * u[3:]) @ T[:3, :3]
    return out


@pytest.mark.parametrize("case", ["planar3r stretched", "ur5 elbow stretched", "puma560 wrist q5=0"])
def test_from_a_singular_seed_newton_stalls_where_direct_search_solves(case):
    # The robot sits exactly at the singularity (the text's base point is its current
    # configuration) and the target lies along the one direction its Jacobian cannot move:
    # the pseudo-inverse step is zero and Newton never leaves the seed.
    name, make_q = SINGULAR[case]
    robot = directik.robots.load(name)
    q_singular = make_q()
    T = _target_outside_jacobian_range(robot, q_singular)
    history = newton_pinv(robot, T, q_singular.copy(), 50)
    assert history[0] > 0.03
    assert history[-1] > 0.999 * history[0], "Newton stalls at the singular seed"
    res = directik.solve(robot, T, q_singular, tolerance=1e-9, max_time=0.5)
    assert res.success, res.status
    assert within_tolerance(robot, T, res.q, 1e-9)
    assert robot.within_limits(res.q)


# ---------------------------------------------------------------- value-only decisions
def _two_joint_arm():
    """A spatial RR arm with a tool offset, no limits: every joint moves the flange origin, and a
    point off its surface has distinct local minima of the distance (restarts run)."""
    tool = np.eye(4)
    tool[:3, 3] = [0.4, 0.0, 0.1]
    return directik.Robot.from_modified_dh([(0, 0, 0, 0, "R"), (0.3, np.pi / 2, 0, 0, "R")], tool=tool)


def _solve_both_forms(robot, task, seed, **options):
    """The same solve with the squared error and with the source's sum form. On a position task
    the sum form is E_p = |p - p_D|, the square root of the squared form's |p - p_D|^2."""
    a = directik.solve(robot, task, seed, **options)
    b = directik.solve(robot, task, seed, error_function="sum_rotation_elements", **options)
    assert b.error == pytest.approx(np.sqrt(a.error), rel=1e-12) and a.error != b.error  # two different errors
    return a, b


def _same_search(a, b):
    return a.q.tobytes() == b.q.tobytes() and (a.status, a.iterations, a.evaluations, a.restarts) == (
        b.status, b.iterations, b.evaluations, b.restarts)


# The tree patterns decide by comparing error values and use nothing else of the error
# (docs/search.md, "What each mode evaluates"), so a strictly increasing transform of the error
# cannot change their search: the same trials, the same moves, bit for bit. Excluded, because
# its search compares two roundings of one configuration's error (the exploration about the
# pattern point can include the current best point), which a transform may turn into a tie:
# Decision.PatternMove. Targets off the arm's surface make every start end at a local minimum,
# so the restarts run too; resolution 1e-4 ends each start while compared values still differ
# by far more than rounding. All lie inside the arm's reach bound (0.71 m), so they are searched.
OFF_SURFACE = [(0.2, 0.1, 0.6), (0.65, 0.0, 0.0), (0.1, 0.5, -0.4), (0.4, -0.3, 0.4)]


@pytest.mark.parametrize("pattern", [Pattern.Simple, Pattern.Factorial, Pattern.Exhaustive])
def test_tree_patterns_decide_by_comparisons_of_error_values_only(pattern):
    robot = _two_joint_arm()
    reachable = robot.fk(np.array([0.7, -1.1]))[:3, 3]
    for point in OFF_SURFACE + [tuple(reachable)]:
        for decision in (Decision.SteepestDescent, Decision.Opportunistic):
            for scaling in ("uniform", "lever_arm"):
                a, b = _solve_both_forms(robot, directik.Task.position(point), np.array([0.3, -0.4]), pattern=pattern,
                                         decision=decision, scaling=scaling, tolerance=1e-4, resolution=1e-4,
                                         max_time=np.inf, max_restarts=20, rng_seed=0)
                assert _same_search(a, b), (point, decision, scaling, a, b)
                assert a.status == (Status.Converged if point == tuple(reachable) else Status.LocalMinimum)
                assert point == tuple(reachable) or a.restarts == 20


def test_annealing_weighs_error_differences_so_the_transform_changes_it():
    # Negative control of the test above: the annealing strategy's Metropolis rule accepts a worse
    # end point with probability exp(-(E - E_current) / temperature), a function of error
    # magnitudes, so the square root of the error changes which starts follow, and the same
    # comparison tells the two searches apart.
    robot = _two_joint_arm()
    differ = 0
    for point in OFF_SURFACE:
        for pattern in (Pattern.Simple, Pattern.Factorial, Pattern.Exhaustive):
            a, b = _solve_both_forms(robot, directik.Task.position(point), np.array([0.3, -0.4]), pattern=pattern,
                                     decision=Decision.SteepestDescent, scaling="uniform", tolerance=1e-6,
                                     resolution=1e-4, max_time=np.inf, max_restarts=20, rng_seed=0,
                                     strategy="annealing")
            differ += not _same_search(a, b)
    assert differ >= 6, differ  # 9 of the 12 differ


# ---------------------------------------------------------------- exhaustive local minimum
@pytest.mark.parametrize("name", ["planar3r", "puma560"])
def test_exhaustive_local_minimum_has_no_better_neighbour(name):
    robot = directik.robots.load(name)
    T = robot.fk(random_configurations(robot, 1, seed=2)[0])
    # Unreachable, but inside the reach bound (so searched): the search ends at a minimum.
    T[:3, 3] = robot.reach_center + 0.995 * robot.reach_radius * np.array([3.0, -2.0, 1.5]) / np.linalg.norm([3.0, -2.0, 1.5])
    solver = directik.Solver(robot, pattern="exhaustive", decision="steepest_descent", max_restarts=0,
                             resolution=1e-4, initial_step=0.2, max_scale_adaptations=0, max_time=5.0)
    res = solver.solve(T)
    assert res.status == Status.LocalMinimum
    c = solver.orientation_scale
    e0 = squared_error(robot, c, T, res.q)
    assert e0 == pytest.approx(res.error, rel=1e-12)
    n = robot.dof
    lo, hi = robot.lower, robot.upper
    grid = np.array(np.meshgrid(*[[-1, 0, 1]] * n, indexing="ij")).reshape(n, -1).T
    grid = grid[np.any(grid != 0, axis=1)]
    assert len(grid) == 3**n - 1
    neighbours = np.clip(res.q + grid * res.step, lo, hi)
    errors = np.array([squared_error(robot, c, T, q) for q in neighbours])
    assert errors.min() >= e0 - 1e-12 * max(1.0, e0)


# ---------------------------------------------------------------- determinism, threads
def test_same_rng_seed_bit_identical():
    robot = directik.robots.load("panda")
    targets = robot.fk(random_configurations(robot, 30, seed=21))
    opts = dict(rng_seed=1234, max_time=10.0, max_evaluations=2_000_000)
    a = [directik.Solver(robot, **opts).solve(T) for T in targets]
    b = [directik.Solver(robot, **opts).solve(T) for T in targets]
    assert sum(r.restarts for r in a) > 0, "some solves must use restarts for this to test the generator"
    for ra, rb in zip(a, b):
        assert np.array_equal(ra.q, rb.q)
        assert (ra.status, ra.evaluations, ra.restarts, ra.iterations) == (rb.status, rb.evaluations, rb.restarts, rb.iterations)


def test_threads_with_own_solver_match_single_thread():
    robot = directik.robots.load("kuka_iiwa14")
    targets = robot.fk(random_configurations(robot, 40, seed=9))
    opts = dict(rng_seed=7, max_time=10.0, max_evaluations=2_000_000)
    single = [directik.Solver(robot, **opts).solve(T).q for T in targets]
    out = [None] * len(targets)

    def work(indices):
        solver = directik.Solver(robot, **opts)
        for i in indices:
            out[i] = solver.solve(targets[i]).q

    threads = [threading.Thread(target=work, args=(range(k, len(targets), 4),)) for k in range(4)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    for a, b in zip(single, out):
        assert np.array_equal(a, b)


def test_continuous_joints_wrap():
    robot = directik.Robot.from_modified_dh(
        [(0, 0, 0, 0), (0.5, 0, 0, 0), (0.4, 0, 0, 0)], lower=[-np.inf] * 3, upper=[np.inf] * 3,
        tool=np.array([[1, 0, 0, 0.3], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1.0]]),
    )
    T = robot.fk(np.array([3.0, 2.5, -3.0]))
    res = directik.solve(robot, T, np.array([-3.0, -2.0, 3.0]))
    assert res.success
    assert np.all(np.abs(res.q) <= np.pi)


def test_budgets_are_reported():
    robot = directik.robots.load("puma560")
    T = robot.fk(random_configurations(robot, 1, seed=2)[0])
    T[:3, 3] = robot.reach_center + [0.995 * robot.reach_radius, 0, 0]  # unreachable, inside the reach bound
    res = directik.solve(robot, T, max_evaluations=500, max_restarts=10**6)
    assert res.status == Status.MaxEvaluations and not res.success
    res = directik.solve(robot, T, max_time=2e-3, max_restarts=10**6)
    assert res.status == Status.TimeLimit and not res.success  # how far past 2 ms: benchmarks/test_bench_solver.py


# ---------------------------------------------------------------- bad input
def test_bad_input_raises():
    robot = directik.robots.load("puma560")
    solver = directik.Solver(robot)
    T = robot.fk(robot.mid_configuration())
    bad = T.copy()
    bad[:3, :3] *= 1.1
    with pytest.raises(InvalidArgumentError, match="orthonormal"):
        solver.solve(bad)
    with pytest.raises(InvalidArgumentError, match="shape"):
        solver.solve(T[:3])
    nan = T.copy()
    nan[0, 3] = np.nan
    with pytest.raises(InvalidArgumentError):
        solver.solve(nan)
    with pytest.raises(InvalidArgumentError, match="expected shape"):
        solver.solve(T, np.zeros(5))
    seed = robot.mid_configuration()
    seed[0] = robot.upper[0] + 0.5
    with pytest.raises(InvalidArgumentError, match="within"):
        solver.solve(T, seed)
    seed[0] = np.nan
    with pytest.raises(InvalidArgumentError):
        solver.solve(T, seed)
    with pytest.raises(InvalidArgumentError, match="tolerance"):
        directik.Solver(robot, tolerance=-1e-6)
    with pytest.raises(InvalidArgumentError, match="unknown option"):
        directik.Solver(robot, tolerence=1e-6)
    with pytest.raises(InvalidArgumentError, match="pattern"):
        directik.Solver(robot, pattern="spiral")
    with pytest.raises(InvalidArgumentError, match="contraction"):
        directik.Solver(robot, pattern="simple", contraction=1.5)
    with pytest.raises(InvalidArgumentError, match="ExactCoordinate"):
        directik.Solver(robot, error_function=ErrorFunction.SumXYZAngles)


def test_tree_patterns_refused_above_their_joint_limit():
    rows = [(0.1, 0, 0, 0)] * 11
    robot = directik.Robot.from_modified_dh(rows, lower=[-1.0] * 11, upper=[1.0] * 11)
    with pytest.raises(InvalidArgumentError, match="Exhaustive"):
        directik.Solver(robot, pattern="exhaustive")
    directik.Solver(robot, pattern="factorial")  # 2^11 is still accepted
    directik.Solver(robot)  # and the default pattern has no limit


def test_enums_and_strings_are_equivalent():
    robot = directik.robots.load("planar3r")
    a = directik.Solver(robot, pattern=Pattern.Exhaustive, decision=Decision.PatternMove)
    b = directik.Solver(robot, pattern="exhaustive", decision="pattern_move")
    assert a.options.pattern == b.options.pattern == Pattern.Exhaustive
    assert a.options.decision == b.options.decision == Decision.PatternMove


# ---------------------------------------------------------------- unlimited and one-sided joints
@pytest.mark.parametrize("pattern", ["simple", "exact_coordinate"])
def test_unlimited_prismatic_joint_is_not_wrapped(pattern):
    # Revolute base joint, then a prismatic joint along z with no limits: d = 5 m must be reached.
    robot = directik.Robot.from_modified_dh([(0, 0, 0, 0, "R"), (0.3, np.pi / 2, 0, 0, "P")])
    assert np.isinf(robot.lower).all()
    q_true = np.array([0.4, 5.0])
    T = robot.fk(q_true)
    res = directik.solve(robot, T, np.array([0.0, 4.0]), pattern=pattern, tolerance=1e-8, max_time=0.5)
    assert res.success, res.status
    assert res.q[1] == pytest.approx(5.0, abs=1e-6)


def test_one_sided_limits_restart_from_finite_points():
    lower, upper = np.array([-np.inf, -2.0, -2.0]), np.array([3.0, 2.0, np.inf])
    robot = directik.Robot.from_modified_dh([(0, 0, 0, 0, "R"), (1.0, 0, 0, 0, "R"), (0.8, 0, 0, 0, "R")], lower, upper)
    solver = directik.Solver(robot, pattern="simple", max_restarts=50, max_time=0.5, rng_seed=3)
    rng = np.random.default_rng(5)
    solved = 0
    for _ in range(10):
        q = rng.uniform([-2.5, -1.9, -1.5], [2.5, 1.9, 1.5])
        res = solver.solve(robot.fk(q))
        assert np.all(np.isfinite(res.q)) and robot.within_limits(res.q)
        solved += res.success
    assert solved >= 9


# ---------------------------------------------------------------- tolerance, curvature model
@pytest.mark.parametrize("tolerance", [1e-3, 1e-6, 1e-9])
def test_success_exactly_when_every_component_is_below_tolerance(tolerance):
    # Budgets from 1 to 12 iterations stop the search at every stage, so both outcomes occur;
    # success must agree with the component test computed here from q (conftest, numpy).
    robot = directik.robots.load("panda")
    qs = random_configurations(robot, 40, seed=5)
    outcomes = set()
    for k, T in enumerate(robot.fk(qs)):
        res = directik.solve(robot, T, tolerance=tolerance, max_iterations=1 + k % 12, max_restarts=0)
        assert res.success == within_tolerance(robot, T, res.q, tolerance), (k, res)
        assert res.success == (res.status == Status.Converged)
        outcomes.add(res.success)
    assert outcomes == {True, False}


def nine_joint_arm():
    """A 9-joint modified-DH arm of our own (offsets in every direction, no spherical wrist)."""
    h = np.pi / 2
    rows = [(0, 0, 0.30, 0, "R"), (0, -h, 0.05, 0, "R"), (0.25, h, 0.10, 0.2, "R"), (0.05, -h, 0.22, 0, "R"),
            (0.02, h, 0.0, 0, "R"), (0.18, -h, 0.08, 0, "R"), (0, h, 0.15, 0.3, "R"), (0.04, -h, 0.02, 0, "R"),
            (0.0, h, 0.09, 0, "R")]
    return directik.Robot.from_modified_dh(rows, lower=[-2.8] * 9, upper=[2.8] * 9, name="nine")


def near_singular(robot, count, samples, seed=3):
    qs = random_configurations(robot, samples, seed=seed)
    smin = np.array([np.linalg.svd(robot.jacobian(q), compute_uv=False)[-1] for q in qs])
    return qs[np.argsort(smin)[:count]]


@pytest.mark.slow
@pytest.mark.parametrize("name", ["puma560", "kuka_iiwa14", "nine"])
def test_tight_tolerance_and_near_singular_targets(name):
    # What the curvature model is for: 1e-12 on uniform targets and 1e-9 on the most nearly
    # singular of 600 samples, on 6, 7 and 9 joints alike (generous time budget: no timing here).
    robot = nine_joint_arm() if name == "nine" else directik.robots.load(name)
    solver = directik.Solver(robot, tolerance=1e-12, max_time=0.5, rng_seed=1)
    uniform = robot.fk(random_configurations(robot, 60, seed=21))
    ok = [solver.solve(T).success for T in uniform]
    assert np.mean(ok) >= 59 / 60
    solver = directik.Solver(robot, tolerance=1e-9, max_time=0.5, rng_seed=1)
    hard = robot.fk(near_singular(robot, 20, 600))
    ok = [within_tolerance(robot, T, solver.solve(T).q, 1e-9) for T in hard]
    assert np.mean(ok) >= 19 / 20


@pytest.mark.parametrize("search_step", ["gauss_newton", "curvature", "secant", "off"])
def test_every_search_step_solves_and_only_the_model_steps_take_model_steps(search_step):
    # How many iterations each step saves is a cost, reported by benchmarks/search_counts.py --search-steps.
    robot = directik.robots.load("ur5")
    targets = robot.fk(random_configurations(robot, 30, seed=8))
    res = [directik.solve(robot, T, tolerance=1e-9, max_time=0.5, search_step=search_step) for T in targets]
    assert all(r.success for r in res)
    assert all((r.model_steps > 0) == (search_step != "off") for r in res if r.iterations > 3)


def test_progress_aware_restarts_keep_a_slowly_converging_start():
    # Sweeps alone (search_step="off") near a singular configuration of the iiwa (sigma_min
    # 1.5e-3) converge linearly: slowly, but steadily. The start is kept and converges.
    robot = directik.robots.load("kuka_iiwa14")
    q = random_configurations(robot, 400, seed=4)[205]
    assert np.linalg.svd(robot.jacobian(q), compute_uv=False)[-1] < 2e-3
    T = robot.fk(q)
    seed = np.clip(q + 0.05, robot.lower, robot.upper)
    kept = directik.solve(robot, T, seed, tolerance=1e-9, search_step="off", max_time=2.0)
    assert kept.success and kept.restarts == 0 and kept.iterations > 50, kept
    # Negative controls: a fixed-factor rule (the error must halve every 12 iterations)
    # throws the same start away, and so does a budget that the observed rate cannot meet.
    halving = directik.solve(robot, T, seed, tolerance=1e-9, search_step="off", max_time=2.0,
                             stall_iterations=12, stall_factor=0.5)
    assert halving.restarts > 0, halving
    cut = directik.solve(robot, T, seed, tolerance=1e-9, search_step="off", max_time=2.0,
                         max_iterations=kept.iterations // 3, max_restarts=3)
    assert cut.restarts > 0, cut


def test_continuous_joint_never_returns_minus_pi():
    # The exact minimiser atan2(-0.0, x < 0) is -pi; continuous joints are documented in (-pi, pi].
    arm = directik.Robot.from_modified_dh([(0, 0, 0, 0, "R")], lower=[-np.inf], upper=[np.inf])
    T = np.eye(4)
    T[:2, :2] = -np.eye(2)
    for step in ["gauss_newton", "curvature", "off"]:
        res = directik.solve(arm, T, search_step=step)
        assert res.success
        assert -np.pi < res.q[0] <= np.pi, res.q


def test_annealing_strategy_is_deterministic_and_solves():
    robot = directik.robots.load("puma560")
    qs = random_configurations(robot, 30, seed=14)
    lo, hi = robot.lower, robot.upper
    seeds = lo + hi - qs  # far seeds: the mirror images across the mid-point of the limits
    solver = directik.Solver(robot, strategy="annealing", tolerance=1e-6, max_time=1.0, rng_seed=3,
                             max_evaluations=2_000_000)
    moved = 0
    for q, s in zip(qs, seeds):
        T = robot.fk(q)
        a, b = solver.solve(T, s), solver.solve(T, s)
        assert np.array_equal(a.q, b.q) and a.evaluations == b.evaluations  # seeded, no clock in the decisions
        assert a.success == within_tolerance(robot, T, a.q, 1e-6)
        moved += a.restarts > 0
    assert moved > 0  # the annealing moves ran


@pytest.mark.parametrize("option", [{"annealing_step": 0.0}, {"annealing_step": 1.5}, {"annealing_cooling": 1.0},
                                    {"annealing_cooling": 0.0}])
def test_bad_annealing_options_raise(option):
    with pytest.raises(InvalidArgumentError, match=next(iter(option))):
        directik.Solver(directik.robots.load("puma560"), strategy="annealing", **option)


# --- SolverOptions from keywords ----------------------------------------------------------------

def test_solver_options_take_keywords_like_solver_does():
    opts = directik.SolverOptions(tolerance=1e-8, pattern="exhaustive", decision=Decision.Opportunistic,
                                  objective="none", max_time=0.5)
    assert opts.tolerance == 1e-8 and opts.max_time == 0.5
    assert opts.pattern == Pattern.Exhaustive and opts.decision == Decision.Opportunistic
    assert opts.objective == directik.Objective.First
    assert directik.SolverOptions().tolerance == 1e-6  # no keywords: the defaults
    # The same rules as every **options of the package (one code path): make_options is this.
    assert repr(directik.solver.make_options(tolerance=1e-8, pattern="exhaustive")) == repr(
        directik.SolverOptions(tolerance=1e-8, pattern="exhaustive"))


@pytest.mark.parametrize("options, message", [
    (dict(tolrance=1e-8), r"unknown option 'tolrance'; expected one of: .*tolerance"),
    (dict(pattern="spiral"), r"pattern: expected one of Simple, Factorial, Exhaustive, ExactCoordinate .* got 'spiral'"),
    (dict(pattern=Decision.Opportunistic), r"pattern: expected one of"),
    (dict(tolerance="small"), r"tolerance: expected a float, got 'small'"),
    (dict(max_restarts=1.5), r"max_restarts: expected a int, got 1.5"),
])
def test_solver_options_refuse_unknown_names_and_wrong_kinds(options, message):
    with pytest.raises(InvalidArgumentError, match=message):
        directik.SolverOptions(**options)
    with pytest.raises(InvalidArgumentError, match=message):
        directik.Solver(directik.robots.load("ur5"), **options)


def test_solver_options_repr_lists_the_fields_that_differ_from_the_defaults():
    assert repr(directik.SolverOptions()) == "SolverOptions()"
    opts = directik.SolverOptions(tolerance=1e-8, pattern="simple", objective_weights=[1.0, 2.0])
    text = repr(opts)
    assert text.startswith("SolverOptions(") and text.endswith(")")
    assert "tolerance=1e-08" in text and "Pattern.Simple" in text and "objective_weights=array([1., 2.])" in text
    assert "max_time" not in text  # a default is left out
    assert repr(directik.Solver(directik.robots.load("ur5"), tolerance=1e-7).options) == "SolverOptions(tolerance=1e-07)"


# --- Out of reach ---------------------------------------------------------------------------------

@pytest.mark.parametrize("name", directik.robots.names())
def test_reach_bound_contains_every_sampled_flange_position(name):
    """Sound: no flange position of 20,000 uniform configurations (FK, the independent reference)
    lies farther from reach_center than reach_radius."""
    robot = directik.robots.load(name)
    T = robot.fk(random_configurations(robot, 20000, seed=5))
    distance = np.linalg.norm(T[:, :3, 3] - robot.reach_center, axis=1)
    assert distance.max() <= robot.reach_radius + 1e-12
    np.testing.assert_allclose(robot.reach_center, (robot.base @ robot.links[0].fixed)[:3, 3])


def test_target_beyond_the_reach_bound_is_out_of_reach_at_once():
    robot = directik.robots.load("ur5")
    far = np.eye(4)
    far[0, 3] = 5.0  # 5 m: the UR5 reaches about 1 m
    r = directik.solve(robot, far, max_time=30.0)  # searched, this would take the whole 30 s
    assert r.status == Status.OutOfReach and not r.success
    assert r.evaluations == 0 and r.restarts == 0 and r.elapsed < 1.0
    np.testing.assert_allclose(r.q, robot.mid_configuration())
    assert r.position_error == pytest.approx(np.linalg.norm(robot.fk(r.q)[:3, 3] - far[:3, 3]))
    for task in (directik.Task.position(far[:3, 3]), directik.Task.pointing(far[:3, 3], [0, 0, 1])):
        assert directik.solve(robot, task).status == Status.OutOfReach
    batch = directik.solve_batch(robot, np.repeat(far[None], 3, axis=0), threads=2)
    assert list(batch.status) == [Status.OutOfReach.value] * 3
    # Negative control: inside the bound but beyond what the arm reaches, the search runs and the
    # status says the target was not reached for its own reason (here the iteration budget).
    near = np.eye(4)
    near[:3, 3] = [0.99, 0.0, 0.089159]
    inside = directik.solve(robot, near, max_iterations=200, max_time=math.inf)
    assert inside.status == Status.MaxIterations and inside.evaluations > 0
    for status in Status:  # the text of every other failure says so
        if status in (Status.InCollision, Status.ConstraintViolated):  # the task met, infeasibly
            assert status.__doc__.startswith("reached, but only"), (status, status.__doc__)
        elif status not in (Status.Converged, Status.OutOfReach):
            assert status.__doc__.startswith("not reached"), (status, status.__doc__)


# ------------------------------------------------------- directik.solve's cache of Solvers


def test_solve_matches_a_fresh_solver_on_many_targets():
    """directik.solve (a cached Solver after the first call) gives what a freshly constructed
    Solver gives, target after target, for two option sets used alternately."""
    robot = directik.robots.load("puma560")
    rng = np.random.default_rng(41)
    targets = robot.fk(rng.uniform(robot.lower, robot.upper, size=(30, 6)))
    for i, T in enumerate(targets):
        opts = dict(max_time=math.inf, max_evaluations=20000, tolerance=1e-7 if i % 2 else 1e-6)
        a = directik.solve(robot, T, **opts)
        b = directik.Solver(robot, **opts).solve(T)
        np.testing.assert_array_equal(a.q, b.q)
        assert a.status == b.status and a.evaluations == b.evaluations


def test_solve_cache_is_per_thread_and_bounded():
    """Concurrent directik.solve calls from threads give the sequential results; each thread's
    cache holds at most SOLVER_CACHE_SIZE Solvers."""
    from directik import solver as solver_module

    robot = directik.robots.load("puma560")
    rng = np.random.default_rng(42)
    targets = robot.fk(rng.uniform(robot.lower, robot.upper, size=(24, 6)))
    opts = dict(max_time=math.inf, max_evaluations=20000)
    expected = [directik.Solver(robot, **opts).solve(T).q for T in targets]
    sizes = []

    def work(k):
        out = [directik.solve(robot, T, **opts).q for T in targets[k::4]]
        for seed_value in range(2 * solver_module.SOLVER_CACHE_SIZE):
            directik.solve(robot, targets[0], rng_seed=seed_value, max_evaluations=100, max_time=math.inf)
        sizes.append(len(solver_module._solvers.cache))
        return out

    with concurrent.futures.ThreadPoolExecutor(4) as pool:
        results = list(pool.map(work, range(4)))
    for k, rows in enumerate(results):
        for q, e in zip(rows, expected[k::4]):
            np.testing.assert_array_equal(q, e)
    assert sizes == [solver_module.SOLVER_CACHE_SIZE] * 4


def test_solve_cache_does_not_keep_the_robot_alive():
    """A robot used through directik.solve is freed once the caller drops it (the cache holds it
    weakly), and its cache entries go with it; a control reference keeps it."""
    import gc
    import weakref

    from directik import solver as solver_module

    robot = directik.robots.load("ur5")
    T = robot.fk(robot.mid_configuration() + 0.1)
    directik.solve(robot, T, max_evaluations=1000, max_time=math.inf)
    ref = weakref.ref(robot)
    keep = robot
    del robot
    gc.collect()
    assert ref() is not None  # negative control: still referenced by `keep`
    del keep
    gc.collect()
    assert ref() is None
    assert all(ref() is not None for ref, _ in solver_module._solvers.cache.values())
    assert solver_module._solvers.cache.last is None  # the last call's entry went too


def test_solve_fast_path_tells_option_sets_apart():
    """The last call's Solver is reused only for the same robot and equal options: a changed
    value, another robot, or an array where a tuple was (whose == is not a bool) takes the
    keyed path, and every result equals a fresh Solver's."""
    puma, ur5 = directik.robots.load("puma560"), directik.robots.load("ur5")
    calls = [(puma, dict(tolerance=1e-6)), (puma, dict(tolerance=1e-6)), (puma, dict(tolerance=1e-8)),
             (ur5, dict(tolerance=1e-8)), (puma, dict(objective="joint_centering", objective_weights=(1.0,) * 6)),
             (puma, dict(objective="joint_centering", objective_weights=np.full(6, 2.0)))]
    for robot, opts in calls:
        T = robot.fk(robot.mid_configuration() + 0.3)
        opts = dict(opts, max_time=math.inf, max_evaluations=5000)
        a = directik.solve(robot, T, **opts)
        b = directik.Solver(robot, **opts).solve(T)
        np.testing.assert_array_equal(a.q, b.q)
        assert a.evaluations == b.evaluations
    # The path itself: equal options again skip the keyed cache (the last call's Solver); a changed
    # value goes through it (the control).
    from directik import solver as solver_module

    keyed = []
    original = solver_module._cached_solver

    def counting(robot, options):
        keyed.append(dict(options))
        return original(robot, options)

    T = puma.fk(puma.mid_configuration() + 0.3)
    solver_module._cached_solver = counting
    try:
        directik.solve(puma, T, tolerance=1e-6, max_time=math.inf, max_evaluations=5000)
        directik.solve(puma, T, tolerance=1e-6, max_time=math.inf, max_evaluations=5000)
        directik.solve(puma, T, tolerance=1e-7, max_time=math.inf, max_evaluations=5000)
    finally:
        solver_module._cached_solver = original
    assert [k["tolerance"] for k in keyed] == [1e-6, 1e-7]


def test_solve_with_unhashable_options_still_solves():
    """Options the cache cannot key (an array of weights) take the uncached path, same result."""
    robot = directik.robots.load("puma560")
    T = robot.fk(robot.mid_configuration() + 0.2)
    w = np.ones(6)
    a = directik.solve(robot, T, objective="joint_centering", objective_weights=w, max_evaluations=5000, max_time=math.inf)
    b = directik.Solver(robot, objective="joint_centering", objective_weights=w, max_evaluations=5000,
                        max_time=math.inf).solve(T)
    np.testing.assert_array_equal(a.q, b.q)
