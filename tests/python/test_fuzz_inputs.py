"""Property-based abuse of the public API (hypothesis, bounded examples): every call either
returns a well-formed finite result or raises a documented exception — never crashes,
hangs or returns garbage."""

import json
import warnings

import numpy as np
import pytest
from hypothesis import HealthCheck, example, given, settings
from hypothesis import strategies as st
from hypothesis.extra import numpy as hnp

import directik
from conftest import DATA
from directik import InvalidArgumentError

SETTINGS = settings(max_examples=60, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
PUMA = directik.robots.load("puma560")
# Valid inputs the strategies below seldom draw: explicit examples make sure the checks after
# each `except DOCUMENTED: return` run (they do for every example, random ones included).
VALID_TARGETS = PUMA.fk(np.array([[0.3, -0.5, 0.4, 0.2, 0.6, -0.1], [0.0, 0.2, -0.3, 0.1, -0.4, 0.5],
                                  [0.5, 0.1, 0.2, -0.6, 0.3, 0.2]]))
DOCUMENTED = (InvalidArgumentError, TypeError)
# Solves here are bounded by evaluations, not by the clock (max_time far away): the outcome is
# the same on any machine, and "bounded" is checked on the evaluation count. The budget is
# tested between iterations, so a solve may overrun it by at most one iteration's trials.
EVALS = 3000
BOUNDED = dict(max_evaluations=EVALS, max_time=60.0)

floats_any = st.floats(allow_nan=True, allow_infinity=True, width=64)
_shapes = hnp.array_shapes(min_dims=0, max_dims=3, min_side=0, max_side=8)
arrays_any = st.one_of(
    hnp.arrays(np.float64, _shapes, elements=floats_any),
    hnp.arrays(np.float32, _shapes, elements=st.floats(allow_nan=True, allow_infinity=True, width=32)),
    hnp.arrays(np.int64, _shapes, elements=st.integers(-10, 10)),
    st.just(np.array(["a"] * 6)),
    st.lists(st.floats(allow_nan=True), max_size=8),
)


def _well_formed_pose(T):
    return T.shape == (4, 4) and np.all(np.isfinite(T)) and np.allclose(T[:3, :3].T @ T[:3, :3], np.eye(3), atol=1e-9)


@SETTINGS
@given(q=arrays_any)
def test_kinematics_on_arbitrary_arrays(q):
    for call in (PUMA.fk, PUMA.jacobian, lambda x: PUMA.jdot_qd(x, x), PUMA.link_frames):
        try:
            out = call(q)
        except DOCUMENTED:
            continue
        assert np.all(np.isfinite(out))
        if call is PUMA.fk and np.ndim(q) == 1:
            assert _well_formed_pose(out)


@SETTINGS
@given(q=hnp.arrays(np.float64, 6, elements=st.floats(-1e6, 1e6)))
def test_huge_joint_values_stay_rigid(q):
    assert _well_formed_pose(PUMA.fk(q))


@SETTINGS
@given(
    rows=st.lists(
        st.tuples(floats_any, floats_any, floats_any, floats_any, st.sampled_from(["R", "P", "x", 3])),
        min_size=0, max_size=8,
    ),
    lower=st.none() | hnp.arrays(np.float64, st.integers(0, 8), elements=floats_any),
    upper=st.none() | hnp.arrays(np.float64, st.integers(0, 8), elements=floats_any),
)
def test_dh_loader_on_arbitrary_tables(rows, lower, upper):
    try:
        robot = directik.Robot.from_modified_dh(rows, lower, upper)
    except DOCUMENTED:
        return
    assert robot.dof == len(rows)
    assert np.all(robot.lower <= robot.upper)
    assert _well_formed_pose(robot.fk(np.zeros(robot.dof)))


@SETTINGS
@given(M=hnp.arrays(np.float64, st.sampled_from([(4, 4), (3, 4), (4,), (16,)]), elements=floats_any))
def test_arbitrary_base_transform(M):
    try:
        robot = directik.Robot.from_modified_dh([(0, 0, 0, 0, "R")], base=M)
    except DOCUMENTED:
        return
    assert _well_formed_pose(robot.base)


json_values = st.recursive(
    st.none() | st.booleans() | st.floats(allow_nan=False) | st.text(max_size=5) | st.integers(),
    lambda children: st.lists(children, max_size=4) | st.dictionaries(st.text(max_size=8), children, max_size=4),
    max_leaves=20,
)


@SETTINGS
@given(data=json_values, keep=st.sets(st.sampled_from(["dh", "joint_limits", "base_transform", "inertial", "gravity"])))
def test_model_file_on_arbitrary_json(tmp_path_factory, data, keep):
    base = json.loads((directik.robots.path("puma560")).read_text())
    doc = {k: (data if k in keep else v) for k, v in base.items()}
    p = tmp_path_factory.mktemp("m") / "robot.json"
    p.write_text(json.dumps(doc))
    try:
        with warnings.catch_warnings():  # a corrupted inertia may load with a ModelWarning
            warnings.simplefilter("ignore", directik.ModelWarning)
            robot = directik.Robot.from_file(p)
    except DOCUMENTED:
        return
    assert _well_formed_pose(robot.fk(robot.mid_configuration()))


URDF = DATA / "urdf" / "panda.urdf"


@SETTINGS
@given(cut=st.integers(0, 20000), junk=st.text(max_size=20))
def test_urdf_loader_on_truncated_and_corrupted_xml(cut, junk):
    text = URDF.read_text()
    broken = text[:cut] + junk + text[cut + len(junk):]
    try:
        with warnings.catch_warnings():  # a corrupted inertia may load with a ModelWarning
            warnings.simplefilter("ignore", directik.ModelWarning)
            robot = directik.Robot.from_urdf(broken, "panda_link0", "panda_link8")
    except DOCUMENTED:
        return
    assert _well_formed_pose(robot.fk(robot.mid_configuration()))


DOCUMENTED_NUMERIC = DOCUMENTED + (directik.SingularJacobianError,)
matrices_any = st.one_of(
    hnp.arrays(np.float64, st.sampled_from([(4, 4), (3, 3), (4,), (2, 4, 4), (0,)]), elements=floats_any),
    hnp.arrays(np.float64, (4, 4), elements=st.floats(-2, 2)),
    st.just(np.eye(4) * 2.0),
    st.just(np.diag([1.0, 1.0, -1.0, 1.0])),
    st.just("target"),
)


@SETTINGS
@given(target=matrices_any, seed=st.none() | arrays_any)
@example(target=VALID_TARGETS[0], seed=None)
@example(target=VALID_TARGETS[1], seed=PUMA.mid_configuration())
def test_solve_on_arbitrary_targets_and_seeds(target, seed):
    try:
        res = directik.solve(PUMA, target, seed, **BOUNDED)
    except DOCUMENTED:
        return
    assert res.q.shape == (6,) and np.all(np.isfinite(res.q))
    assert PUMA.within_limits(res.q, 1e-12)
    assert res.success == (res.status == directik.Status.Converged)
    beyond = np.linalg.norm(target[:3, 3] - PUMA.reach_center) > PUMA.reach_radius + 2e-6  # sqrt(3) tolerance
    assert (res.status == directik.Status.OutOfReach) == beyond
    assert (res.evaluations == 0) if beyond else (0 < res.evaluations <= 2 * EVALS)


option_values = st.one_of(floats_any, st.integers(-10**12, 10**12), st.text(max_size=6), st.none(), st.booleans())


@SETTINGS
@given(name=st.sampled_from(["tolerance", "max_time", "initial_step", "contraction", "expansion", "max_restarts",
                             "max_evaluations", "pattern", "decision", "error_function", "orientation_scale", "resolution",
                             "nonsense"]),
       value=option_values)
def test_solver_on_arbitrary_options(name, value):
    try:
        # the fuzzed option itself overrides the bound it names (an arbitrary max_evaluations is
        # then bounded by a short max_time instead)
        bound = dict(BOUNDED) if name != "max_evaluations" else dict(max_time=0.002)
        bound[name] = value
        solver = directik.Solver(PUMA, **bound)
    except DOCUMENTED:
        return
    res = solver.solve(PUMA.fk(np.full(6, 0.3)))
    assert np.all(np.isfinite(res.q))
    if name != "max_evaluations":
        assert 0 < res.evaluations <= 2 * EVALS


@SETTINGS
@given(targets=hnp.arrays(np.float64, st.sampled_from([(3, 4, 4), (2, 3, 3), (5,), (0, 4, 4)]), elements=floats_any),
       seeds=st.none() | hnp.arrays(np.float64, st.sampled_from([(3, 6), (2, 6), (3, 5)]), elements=floats_any),
       threads=st.none() | st.integers(-2, 4))
@example(targets=VALID_TARGETS, seeds=None, threads=2)
def test_batch_on_arbitrary_arrays(targets, seeds, threads):
    try:
        res = directik.solve_batch(PUMA, targets, seeds, threads=threads, **BOUNDED)
    except DOCUMENTED:
        return
    assert res.q.shape == (len(targets), 6) and np.all(np.isfinite(res.q))


@SETTINGS
@given(targets=hnp.arrays(np.float64, st.sampled_from([(3, 4, 4), (2, 3, 3)]), elements=floats_any),
       seed=arrays_any, step=floats_any)
@example(targets=VALID_TARGETS, seed=PUMA.mid_configuration(), step=1.0)
def test_path_on_arbitrary_arrays(targets, seed, step):
    try:
        res = directik.solve_path(PUMA, targets, seed, max_joint_step=step, **BOUNDED)
    except DOCUMENTED:
        return
    assert res.q.shape == (len(targets), 6) and np.all(np.isfinite(res.q))


@SETTINGS
@given(q=arrays_any, v=arrays_any, damping=floats_any)
def test_dynamics_and_rates_on_arbitrary_arrays(q, v, damping):
    calls = [
        lambda: PUMA.inverse_dynamics(q, v, v),
        lambda: PUMA.mass_matrix(q),
        lambda: PUMA.bias(q, v),
        lambda: PUMA.gravity_torque(q),
        lambda: PUMA.forward_dynamics(q, v, v),
        lambda: directik.rates.min_joint_speed(PUMA, q, v, damping=damping),
        lambda: directik.rates.min_kinetic_energy(PUMA, q, v, damping=damping),
        lambda: directik.rates.min_joint_acceleration(PUMA, q, v, v, damping=damping),
        lambda: directik.rates.min_joint_torque(PUMA, q, v, v, damping=damping),
    ]
    for call in calls:
        try:
            out = call()
        except DOCUMENTED_NUMERIC:
            continue
        assert all(np.all(np.isfinite(np.asarray(o))) for o in (out if isinstance(out, tuple) else (out,)))


def _rigid(quat, translation):
    x, y, z, w = np.asarray(quat) / np.linalg.norm(quat)
    T = np.eye(4)
    T[:3, :3] = [
        [1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
        [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
        [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)],
    ]
    T[:3, 3] = translation
    return T


rigid_targets = st.builds(
    _rigid,
    hnp.arrays(np.float64, 4, elements=st.floats(-1, 1)).filter(lambda v: np.linalg.norm(v) > 0.1),
    hnp.arrays(np.float64, 3, elements=st.floats(-1e7, 1e7) | st.floats(-2, 2)),
)


@SETTINGS
@given(target=rigid_targets, seed=st.integers(0, 2**32 - 1))
def test_solve_on_valid_rigid_targets_reachable_or_not(target, seed):
    # Valid input always gets an answer within budget: a solution, or a failure status with
    # the best configuration found (finite, within limits) and honest errors.
    res = directik.solve(PUMA, target, rng_seed=seed, **BOUNDED)
    assert np.all(np.isfinite(res.q)) and PUMA.within_limits(res.q, 1e-12)
    beyond = np.linalg.norm(target[:3, 3] - PUMA.reach_center) > PUMA.reach_radius + 2e-6  # sqrt(3) tolerance
    assert (res.status == directik.Status.OutOfReach) == beyond
    assert (res.evaluations == 0) if beyond else (0 < res.evaluations <= 2 * EVALS)
    F = PUMA.fk(res.q)
    assert res.position_error == pytest.approx(np.linalg.norm(F[:3, 3] - target[:3, 3]), rel=1e-9, abs=1e-12)
    if np.linalg.norm(target[:3, 3]) > 10.0:
        assert not res.success and res.status != directik.Status.Converged
    batch = directik.solve_batch(PUMA, target[None], rng_seed=seed, **BOUNDED)
    assert np.all(np.isfinite(batch.q))
