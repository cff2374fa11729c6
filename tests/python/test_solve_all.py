"""directik.solve_all against an independent closed-form inverse kinematics of the PUMA 560
(tests/python/puma560_analytic.py: written from the bundled model file's DH table, checked
here against the compiled FK), plus a continuous-joint variant and 7-joint arms.
"""

import itertools
import math
import time

import numpy as np
import pytest

import directik
from conftest import within_tolerance
from puma560_analytic import TWO_PI, analytic_branches, analytic_solutions, puma_table, wrap as _wrap

MATCH = 1e-5  # rad: a returned solution "is" an analytic one when every joint agrees this well


@pytest.fixture(scope="module")
def table():
    return puma_table()


def random_targets(robot, count, seed):
    rng = np.random.default_rng(seed)
    q = rng.uniform(robot.lower, robot.upper, size=(count, robot.dof))
    return q, robot.fk(q)


def _closest(rows, q):
    return float(np.min(np.max(np.abs(rows - q), axis=1))) if len(rows) else math.inf


# ------------------------------------------------------------------- the reference itself


def test_analytic_reference_agrees_with_fk(puma, table):
    """Each analytic solution reproduces the target through the compiled FK to 1e-9, and the
    joint vector that generated the target is among them."""
    q_true, targets = random_targets(puma, 300, seed=11)
    counts = []
    for q, T in zip(q_true, targets):
        sols = analytic_solutions(table, T)
        counts.append(len(sols))
        assert _closest(sols, q) < 1e-9
        for s in sols:
            np.testing.assert_allclose(puma.fk(s), T, atol=1e-9, rtol=0)
            assert puma.within_limits(s, 0.0)
    assert max(counts) > 8  # joint 6's range exceeds a turn: twins occur
    assert min(counts) >= 1


def test_analytic_reference_fails_with_a_wrong_table(puma, table):
    """Negative control: the same check catches a reference built from a wrong parameter."""
    wrong = {k: v.copy() for k, v in table.items()}
    wrong["d"][2] = 0.0  # d3 (shoulder offset) dropped
    q_true, targets = random_targets(puma, 5, seed=12)
    wrong_solutions = [(T, s) for T in targets for s in analytic_solutions(wrong, T)]
    assert len(wrong_solutions) > 0  # the wrong table does give solutions, and the check rejects them
    assert all(not np.allclose(puma.fk(s), T, atol=1e-6) for T, s in wrong_solutions)


# ---------------------------------------------------------------------- solve_all on the PUMA


def test_finds_the_full_analytic_set(puma, table):
    """>= 95% of reachable random targets: every analytic solution within the limits found;
    every returned row a true solution (an analytic one), distinct, sorted by distance to the
    seed. The budget is generous for slow CI; benchmarks/solve_all_completeness.py reports
    completeness against max_time."""
    q_true, targets = random_targets(puma, 100, seed=13)
    seeds = random_targets(puma, 100, seed=14)[0]
    complete = 0
    for i, (T, seed) in enumerate(zip(targets, seeds)):
        ref = analytic_solutions(table, T)
        use_seed = seed if i % 2 else None
        S = directik.solve_all(puma, T, use_seed, max_time=0.5)
        assert S.dtype == np.float64 and S.ndim == 2 and S.shape[1] == 6
        for s in S:
            assert puma.within_limits(s, 0.0)
            assert within_tolerance(puma, T, s, 1e-6)
            assert _closest(ref, s) < MATCH, "a returned solution that is not an analytic one"
        gaps = [np.max(np.abs(a - b)) for a, b in itertools.combinations(S, 2)]
        assert not gaps or min(gaps) > 1e-3
        origin = puma.mid_configuration() if use_seed is None else seed
        dist = np.linalg.norm(S - origin, axis=1)
        assert np.all(np.diff(dist) >= 0)
        complete += all(_closest(S, r) < MATCH for r in ref)
    assert complete >= 0.95 * len(targets), f"full set for {complete} of {len(targets)} targets"


def test_twins_of_joint_6(puma, table):
    """Joint 6 spans more than a turn: a solution with q6 and q6 - 2π both within the limits
    comes back as two rows, identical except for exactly 2π in q6."""
    q = np.array([0.3, 0.8, -1.2, 0.4, 0.9, 3.5])  # q6 - 2π = -2.78 is within ±4.64
    T = puma.fk(q)
    S = directik.solve_all(puma, T, max_time=0.5)
    assert _closest(S, q) < MATCH
    twin = q.copy()
    twin[5] -= TWO_PI
    assert _closest(S, twin) < MATCH
    for s in S:
        others = [s.copy() for _ in range(2)]
        others[0][5] += TWO_PI
        others[1][5] -= TWO_PI
        expected = [o for o in others if puma.lower[5] <= o[5] <= puma.upper[5]]
        for o in expected:
            assert _closest(S, o) < 1e-9
    assert len(S) == len(analytic_solutions(table, T))


def test_deterministic_for_a_given_rng_seed(puma):
    T = random_targets(puma, 1, seed=15)[1][0]
    a = directik.solve_all(puma, T, max_time=2.0, rng_seed=3)
    b = directik.solve_all(puma, T, max_time=2.0, rng_seed=3)
    np.testing.assert_array_equal(a, b)


def test_separation_merges_close_solutions(puma):
    """With a separation larger than the joint ranges every solution is a duplicate of the
    first: one class, returned with its 2π twins within the limits (rows equal modulo 2π). With
    the default there are several classes."""
    T = random_targets(puma, 1, seed=16)[1][0]
    assert len(_classes(directik.solve_all(puma, T, max_time=0.5))) > 1
    one = directik.solve_all(puma, T, max_time=0.5, separation=100.0)
    assert len(one) >= 1 and len(_classes(one)) == 1
    for row in one:
        assert within_tolerance(puma, T, row, 1e-6)


def _classes(rows):
    """The rows' distinct classes modulo 2π (to 1e-6 rad)."""
    return {tuple(np.round(_wrap(np.asarray(r)), 6)) for r in rows}


def test_unreachable_target_gives_no_rows(puma):
    T = directik.pose([5.0, 0.0, 0.5], rpy=[0.0, 0.0, 0.0])
    S = directik.solve_all(puma, T, max_time=0.05, max_starts=20)
    assert S.shape == (0, 6) and S.dtype == np.float64


def test_stops_at_max_time(puma):
    """With unlimited starts and patience the wall-clock budget ends the call (what it found
    is still verified). The bound is loose on purpose: this checks the stop, not the speed."""
    T = random_targets(puma, 1, seed=17)[1][0]
    t = time.perf_counter()
    S = directik.solve_all(puma, T, max_time=0.05, max_starts=10**9, patience=10**9)
    assert time.perf_counter() - t < 2.0
    assert len(S) > 0
    for s in S:
        assert within_tolerance(puma, T, s, 1e-6)


def test_tolerance_option_is_applied(puma):
    T = random_targets(puma, 1, seed=18)[1][0]
    S = directik.solve_all(puma, T, max_time=0.5, tolerance=1e-10)
    assert len(S) > 0
    for s in S:
        assert within_tolerance(puma, T, s, 1e-10)


# ---------------------------------------------------------------- continuous joints, 7 joints


def test_continuous_joint_wrapped_and_distinct_after_wrapping():
    """The PUMA table with joint 1 unlimited (continuous): rows keep q1 in [-π, π), no two
    rows are one turn apart in q1 (distinct after wrapping), and the set is the analytic one
    with q1 taken mod 2π (one representative per class)."""
    tab = puma_table()
    rows = [[a, al, d, o, "R"] for a, al, d, o in zip(tab["a"], tab["alpha"], tab["d"], tab["theta_offset"])]
    lower, upper = tab["lower"].copy(), tab["upper"].copy()
    lower[0], upper[0] = -np.inf, np.inf
    robot = directik.Robot.from_modified_dh(rows, lower=lower, upper=upper)
    assert robot.lower[0] == -np.inf
    one_turn = dict(tab, lower=np.r_[-math.pi, tab["lower"][1:]], upper=np.r_[math.pi - 1e-12, tab["upper"][1:]])

    def closest_wrapped(rows_, q):
        d = rows_ - q
        d[:, 0] = _wrap(d[:, 0])
        return float(np.min(np.max(np.abs(d), axis=1))) if len(rows_) else math.inf

    targets = random_targets(directik.robots.load("puma560"), 10, seed=19)[1]
    seed = np.array([3.0, 0.5, -1.0, 0.0, 0.5, 0.0])  # near the wrap: -3.0 is 0.28 rad away
    complete = 0
    for T in targets:
        S = directik.solve_all(robot, T, seed, max_time=0.5)
        d = S - seed
        d[:, 0] = _wrap(d[:, 0])
        assert np.all(np.diff(np.linalg.norm(d, axis=1)) >= 0)  # sorted by the wrapped distance
        assert np.all((S[:, 0] >= -math.pi) & (S[:, 0] < math.pi))
        for a, b in itertools.combinations(S, 2):
            d = a - b
            d[0] = _wrap(d[0])
            assert np.max(np.abs(d)) > 1e-3
        ref = analytic_solutions(one_turn, T)
        for s in S:
            assert within_tolerance(robot, T, s, 1e-6)
            assert closest_wrapped(ref, s) < MATCH
        complete += all(closest_wrapped(S, r) < MATCH for r in ref)
    assert complete >= 9


@pytest.mark.parametrize("name", ["panda", "kuka_iiwa14"])
def test_seven_joint_arm_valid_distinct_sorted(name):
    robot = directik.robots.load(name)
    q_true, targets = random_targets(robot, 3, seed=20)
    seed = random_targets(robot, 1, seed=21)[0][0]
    for T in targets:
        S = directik.solve_all(robot, T, seed, max_time=0.3, max_starts=60)
        assert S.shape[1] == 7 and len(S) > 1  # a redundant arm: many solutions
        for s in S:
            assert robot.within_limits(s, 0.0)
            assert within_tolerance(robot, T, s, 1e-6)
        gaps = [np.max(np.abs(a - b)) for a, b in itertools.combinations(S, 2)]
        assert min(gaps) > 1e-3
        assert np.all(np.diff(np.linalg.norm(S - seed, axis=1)) >= 0)


# ---------------------------------------------------------------------------- bad input


def test_bad_input(puma):
    T = puma.fk(puma.mid_configuration())
    ok = directik.solve_all(puma, T, max_time=0.05, max_starts=5)  # negative control: no error
    assert ok.shape[1] == 6
    with pytest.raises(TypeError, match="expected a directik.Robot, got str"):
        directik.solve_all("puma560", T)
    with pytest.raises(TypeError, match="expected a directik.Robot, got NoneType"):
        directik.solve_all(None, T)
    with pytest.raises(directik.InvalidArgumentError, match="target"):
        directik.solve_all(puma, np.eye(3))
    with pytest.raises(directik.InvalidArgumentError, match="target"):
        directik.solve_all(puma, np.diag([2.0, 1.0, 1.0, 1.0]))  # not a rotation
    with pytest.raises(directik.InvalidArgumentError, match="target"):
        directik.solve_all(puma, np.full((4, 4), np.nan))
    for name in ("max_time", "separation", "max_starts", "patience"):
        for bad in (0, -1):
            with pytest.raises(directik.InvalidArgumentError, match=f"{name}: expected a finite value > 0, got {bad}"):
                directik.solve_all(puma, T, **{name: bad})
    for name in ("max_time", "separation"):
        with pytest.raises(directik.InvalidArgumentError, match=f"{name}: expected a finite value > 0, got nan"):
            directik.solve_all(puma, T, **{name: float("nan")})
    with pytest.raises(TypeError, match="max_time: expected a number > 0, got str"):
        directik.solve_all(puma, T, max_time="fast")
    with pytest.raises(TypeError, match="max_starts: expected an int > 0, got float"):
        directik.solve_all(puma, T, max_starts=10.5)
    with pytest.raises(directik.InvalidArgumentError, match="unknown option 'tolerence'"):
        directik.solve_all(puma, T, tolerence=1e-6)
    with pytest.raises(directik.InvalidArgumentError, match="tolerance"):
        directik.solve_all(puma, T, tolerance=-1.0)
    with pytest.raises(directik.InvalidArgumentError, match="max_iterations: expected >= 1, got 0"):
        directik.solve_all(puma, T, max_iterations=0)
    with pytest.raises(TypeError, match="target: expected a .4, 4. array of real numbers or a directik.Task, got None"):
        directik.solve_all(puma, None)
    with pytest.raises(TypeError, match="target: expected a .4, 4. array of real numbers or a directik.Task, got str"):
        directik.solve_all(puma, "pose")
    with pytest.raises(directik.InvalidArgumentError, match="seed"):
        directik.solve_all(puma, T, np.zeros(5))
    with pytest.raises(directik.InvalidArgumentError, match="seed: expected joint 2 within"):
        directik.solve_all(puma, T, np.array([0, 5.0, 0, 0, 0, 0]))


def test_solution_check_rejects_what_it_should(puma):
    """The guard every returned row passes: a true solution accepted; the same q moved off the
    target, outside the limits, or not finite, refused."""
    from directik.solve_all import _is_solution

    q = np.array([0.3, 0.8, -1.2, 0.4, 0.9, 3.5])
    T = puma.fk(q)
    assert _is_solution(puma, T, q, 1e-6)
    off = q.copy()
    off[1] += 1e-5
    assert not _is_solution(puma, T, off, 1e-6)
    assert _is_solution(puma, T, off, 1e-4)
    outside = q.copy()
    outside[5] = puma.upper[5] + 1e-9
    assert not _is_solution(puma, puma.fk(outside), outside, 1e-6)
    assert not _is_solution(puma, T, np.full(6, np.nan), 1e-6)


def test_twins_on_several_joints_ur5():
    """UR5: five joints span two turns (±2π), so every branch comes with up to 2^5 twin
    combinations. The returned set is closed under q_j ± 2π (within the limits), rows are
    true solutions and distinct."""
    robot = directik.robots.load("ur5")
    twin_joints = np.flatnonzero(robot.upper - robot.lower > TWO_PI)
    assert len(twin_joints) == 5
    T = random_targets(robot, 1, seed=22)[1][0]
    S = directik.solve_all(robot, T, max_time=2.0)
    assert len(S) >= 2 ** len(twin_joints)  # at least one branch with all of its twins
    for s in S:
        assert within_tolerance(robot, T, s, 1e-6)
        for j in twin_joints:
            for k in (-1, 1):
                o = s.copy()
                o[j] += k * TWO_PI
                if robot.lower[j] <= o[j] <= robot.upper[j]:
                    assert _closest(S, o) < 1e-9
    gaps = [np.max(np.abs(a - b)) for a, b in itertools.combinations(S, 2)]
    assert min(gaps) > 1e-3


def test_full_pose_task_accepted_partial_tasks_refused(puma):
    """Task.pose(T) without bounds is the 4x4 pose (same rows); a partial task has a continuum
    of solutions and is refused, naming what was given."""
    T = random_targets(puma, 1, seed=23)[1][0]
    np.testing.assert_array_equal(directik.solve_all(puma, directik.Task.pose(T), max_time=2.0),
                                  directik.solve_all(puma, T, max_time=2.0))
    partial = {
        "Task.pose with bounds": directik.Task.pose(T, bounds=[0, 0, 0, 0, 0, np.inf]),
        "Task.position": directik.Task.position(T[:3, 3]),
        "Task.pointing": directik.Task.pointing(T[:3, 3], T[:3, 2]),
    }
    for what, task in partial.items():
        with pytest.raises(directik.InvalidArgumentError, match=f"expected a full pose .* got a {what} task"):
            directik.solve_all(puma, task)


def test_max_iterations_bounds_each_start(puma):
    """Each start is bounded by max_iterations (no per-start time budget): with one iteration
    per start nothing converges at 1e-6, with the default the set is found."""
    T = random_targets(puma, 1, seed=24)[1][0]
    assert len(directik.solve_all(puma, T, max_time=2.0, max_iterations=1)) == 0
    assert len(directik.solve_all(puma, T, max_time=2.0)) >= 1


# ------------------------------------------------- structure: solution maps, count bound, stop


def _classes_equal(a, b):
    """Same rows modulo 2π (every joint to 1e-7), in any order."""
    if len(a) != len(b):
        return False
    return all(np.min(np.max(np.abs(_wrap(np.asarray(b) - r)), axis=1)) < 1e-7 for r in a)


def test_solution_maps_of_the_puma_map_the_analytic_set_onto_itself(puma, table):
    """The maps found numerically include the spherical wrist's (q4 + π, -q5, q6 + π), and every
    one maps the analytic solution set (mod 2π) of random targets onto itself."""
    from directik.solve_all import _solution_maps

    maps = _solution_maps(puma)
    pairs = [(tuple(s), tuple(np.round(a / math.pi))) for s, a in maps]
    assert ((1, 1, 1, 1, -1, 1), (0, 0, 0, 1, 0, 1)) in pairs
    for T in random_targets(puma, 20, seed=31)[1]:
        ref = np.array(analytic_branches(table, T))
        for s, a in maps:
            assert _classes_equal(ref, s * ref + a)


def test_solution_maps_negative_control():
    """A wrist whose axes do not meet (a5 = 3 cm on the PUMA's table) has no wrist flip: the
    candidate (q4 + π, -q5, q6 + π) fails the FK test, and it indeed moves the flange."""
    from directik.solve_all import _solution_maps

    tab = puma_table()
    a = tab["a"].copy()
    a[4] = 0.03
    rows = [[a[i], tab["alpha"][i], tab["d"][i], tab["theta_offset"][i], "R"] for i in range(6)]
    robot = directik.Robot.from_modified_dh(rows, lower=tab["lower"], upper=tab["upper"])
    pairs = [(tuple(s), tuple(np.round(sh / math.pi))) for s, sh in _solution_maps(robot)]
    assert ((1, 1, 1, 1, -1, 1), (0, 0, 0, 1, 0, 1)) not in pairs
    q = np.array([0.3, 0.8, -1.2, 0.4, 0.9, 1.5])
    flipped = q * [1, 1, 1, 1, -1, 1] + [0, 0, 0, math.pi, 0, math.pi]
    assert np.max(np.abs(robot.fk(flipped) - robot.fk(q))) > 1e-3


def test_count_bound_of_the_arm_class(puma, table):
    """8 for the PUMA (spherical wrist) and the UR5 (three parallel axes), 16 for a 6R arm with
    neither (the PUMA's table with a5 and d5 nonzero), none for 7 joints; the PUMA's analytic
    set (mod 2π) never exceeds its bound."""
    from directik.solve_all import _count_bound

    assert _count_bound(puma) == 8
    assert _count_bound(directik.robots.load("ur5")) == 8
    assert _count_bound(directik.robots.load("panda")) is None
    tab = puma_table()
    a, d = tab["a"].copy(), tab["d"].copy()
    a[4], d[4] = 0.03, 0.02
    rows = [[a[i], tab["alpha"][i], d[i], tab["theta_offset"][i], "R"] for i in range(6)]
    assert _count_bound(directik.Robot.from_modified_dh(rows)) == 16
    counts = [len(analytic_branches(table, T)) for T in random_targets(puma, 50, seed=32)[1]]
    assert max(counts) <= 8


def test_estimate_stop_finds_what_exhausting_finds(puma, table):
    """The stopping rule against running every start: on random targets the default call
    returns the same set as stop="exhaust" with 384 starts (the old default budget), with
    every analytic solution; and it ran fewer starts (it stopped, it was not cut)."""
    from directik import _core
    from directik.solve_all import _structure

    q_true, targets = random_targets(puma, 20, seed=33)
    for T in targets:
        quick = directik.solve_all(puma, T, max_time=10.0)
        full = directik.solve_all(puma, T, max_time=10.0, stop="exhaust", max_starts=384)
        assert len(quick) == len(full)
        assert all(_closest(full, r) < MATCH for r in quick) and all(_closest(quick, r) < MATCH for r in full)
        ref = analytic_solutions(table, T)
        assert all(_closest(quick, r) < MATCH for r in ref)
    s = _structure(puma)
    opts = directik.SolverOptions(max_restarts=0, max_iterations=500, max_time=math.inf)
    args = (puma, s.free, opts, targets[0], puma.mid_configuration(), 1e-3, 384, 0)
    tail = (s.bound, 10.0, 0, 12, 1e-9, s.map_signs, s.map_shifts, s.flip_signs, s.flip_shifts, s.start_lo, s.start_hi, 4096)
    stopped = _core.solve_all_classes(*args, True, *tail)
    exhausted = _core.solve_all_classes(*args, False, *tail)
    assert stopped["starts"] < 384 and exhausted["starts"] == 384 and not stopped["timed_out"]
    assert len(stopped["classes"]) == 8


def test_structure_cache_holds_the_robot_weakly():
    """The per-robot structure is cached while the robot lives, and freed with it."""
    import gc
    import weakref

    from directik.solve_all import _structures

    robot = directik.robots.load("puma560")
    T = robot.fk(robot.mid_configuration() + 0.2)
    directik.solve_all(robot, T, max_starts=20)
    assert robot in _structures
    ref = weakref.ref(robot)
    del robot
    gc.collect()
    assert ref() is None
    assert all(r is not None for r in list(_structures.keys()))


def test_bad_stop_rule(puma):
    T = puma.fk(puma.mid_configuration())
    with pytest.raises(directik.InvalidArgumentError, match="stop: expected one of 'estimate', 'exhaust', got 'never'"):
        directik.solve_all(puma, T, stop="never")
