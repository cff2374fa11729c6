"""Pickling: robots from every loader, SolverOptions, SolveResult, BatchResult and PathResult
survive pickle/copy bit for bit, and a robot shipped to another process solves as it does here."""

import concurrent.futures
import copy
import multiprocessing
import pickle
import subprocess
import sys

import numpy as np
import pytest

import directik
from conftest import random_configurations
from directik import InvalidArgumentError

PROTOCOLS = range(2, pickle.HIGHEST_PROTOCOL + 1)
OPTS = dict(max_time=2.0, rng_seed=3)


def _properties(cls, writable_only=False):
    return sorted(
        name for name, v in vars(cls).items()
        if isinstance(v, property) and (not writable_only or v.fset is not None)
    )


def _bits_equal(a, b):
    """Same type, and for arrays the same dtype, shape and bytes (so -0.0, inf and NaN count)."""
    if isinstance(a, np.ndarray) or isinstance(b, np.ndarray):
        a, b = np.asarray(a), np.asarray(b)
        return a.dtype == b.dtype and a.shape == b.shape and a.tobytes() == b.tobytes()
    if isinstance(a, float) and isinstance(b, float):
        return np.float64(a).tobytes() == np.float64(b).tobytes()
    return type(a) is type(b) and a == b


URDF = """<robot name="two_axes">
  <link name="base"/>
  <link name="l1"><inertial><origin xyz="0 0 0.1" rpy="0 0 0"/><mass value="2.0"/>
    <inertia ixx="0.02" ixy="0" ixz="0" iyy="0.03" iyz="0" izz="0.01"/></inertial></link>
  <link name="l2"><inertial><origin xyz="0.2 0 0" rpy="0 0 0"/><mass value="1.0"/>
    <inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>
  <link name="tip"/>
  <joint name="j1" type="revolute"><parent link="base"/><child link="l1"/>
    <origin xyz="0 0 0.2" rpy="0 0 0.4"/><axis xyz="0 0.6 0.8"/><limit lower="-2" upper="2" effort="1" velocity="1"/></joint>
  <joint name="j2" type="prismatic"><parent link="l1"/><child link="l2"/>
    <origin xyz="0.1 0 0.3" rpy="0.2 0 0"/><axis xyz="1 0 0"/><limit lower="0" upper="0.4" effort="1" velocity="1"/></joint>
  <joint name="fixed_tip" type="fixed"><parent link="l2"/><child link="tip"/><origin xyz="0.05 0 0" rpy="0 0 0"/></joint>
</robot>"""


def _robots():
    """One robot per loader, with everything a robot can carry."""
    tilt = np.eye(4)
    tilt[:3, :3] = [[1, 0, 0], [0, np.cos(0.3), -np.sin(0.3)], [0, np.sin(0.3), np.cos(0.3)]]
    tilt[:3, 3] = [0.1, -0.2, 0.35]
    tool = np.eye(4)
    tool[:3, 3] = [0.0, 0.01, 0.123]
    inertias = [directik.Inertia(1.5 + i, [0.01 * i, 0.02, -0.03], np.diag([0.1, 0.2, 0.25 + i])) for i in range(3)]
    rows = [(0, 0, 0.3, 0.1, "R"), (0.05, np.pi / 2, 0, 0, "R"), (0.4, 0, 0.1, 0, "P")]
    mdh = directik.Robot.from_modified_dh(rows, lower=[-np.inf, -2.0, 0.0], upper=[np.inf, 2.5, 0.3], base=tilt,
                                          tool=tool, name="mdh_arm", gravity=[0.5, 0.0, -9.7], inertias=inertias)
    sdh = directik.Robot.from_standard_dh(rows, lower=[-3, -2, 0], upper=[3, 2, 0.3], tool=tool, name="sdh_arm",
                                          inertias=inertias)
    urdf = directik.Robot.from_urdf(URDF, "base", "tip")
    out = {"modified_dh": mdh, "standard_dh": sdh, "urdf": urdf}
    out.update({f"file:{name}": directik.robots.load(name) for name in directik.robots.names()})
    return out


KEYS = ["modified_dh", "standard_dh", "urdf"] + [f"file:{name}" for name in directik.robots.names()]


@pytest.fixture(scope="module")
def robots_by_loader():
    return _robots()


def _assert_same_robot(a, b):
    assert type(a) is type(b)
    assert (a.name, a.dof, a.joint_types, a.joint_names, a.has_inertias) == (
        b.name, b.dof, b.joint_types, b.joint_names, b.has_inertias)
    for attr in ("lower", "upper", "base", "tool", "gravity"):
        assert _bits_equal(getattr(a, attr), getattr(b, attr)), attr
    for la, lb in zip(a.links, b.links):
        assert _bits_equal(la.fixed, lb.fixed) and la.type == lb.type and la.joint_name == lb.joint_name
    if a.has_inertias:
        for ia, ib in zip(a.inertias, b.inertias):
            assert _bits_equal(ia.mass, ib.mass) and _bits_equal(ia.com, ib.com)
            assert _bits_equal(ia.inertia_com, ib.inertia_com)
    assert (a.body_names, a.disabled_collisions, a.collision_problem) == (
        b.body_names, b.disabled_collisions, b.collision_problem)
    assert repr(a.collision_shapes) == repr(b.collision_shapes)
    Q = random_configurations(a, 50, seed=5)
    assert _bits_equal(a.fk(Q), b.fk(Q))
    for q in Q[:5]:
        assert _bits_equal(a.jacobian(q), b.jacobian(q))
        assert all(_bits_equal(x, y) for x, y in zip(a.link_frames(q), b.link_frames(q)))
        if a.has_inertias:
            assert _bits_equal(a.mass_matrix(q), b.mass_matrix(q))


@pytest.mark.parametrize("key", KEYS)
@pytest.mark.parametrize("protocol", PROTOCOLS)
def test_robot_round_trip_is_bit_identical(robots_by_loader, key, protocol):
    robot = robots_by_loader[key]
    _assert_same_robot(robot, pickle.loads(pickle.dumps(robot, protocol=protocol)))


def test_robot_copy_deepcopy_and_python_attributes():
    robot = directik.robots.load("puma560")
    robot.note = {"cell": 3}  # a Python attribute on the Robot subclass travels too
    for clone in (copy.copy(robot), copy.deepcopy(robot), pickle.loads(pickle.dumps(robot))):
        _assert_same_robot(robot, clone)
        assert clone.note == {"cell": 3}
    plain = directik._core.Robot(robot.links, robot.lower, robot.upper)  # the bare core class too
    _assert_same_robot(plain, pickle.loads(pickle.dumps(plain)))


def test_model_state_guards():
    robot = directik.robots.load("ur5")
    version, core, geometry, extra, couplings = robot.__getstate__()
    assert couplings is None  # an uncoupled robot
    fresh = directik.Robot.__new__(directik.Robot)
    with pytest.raises(InvalidArgumentError, match="expected version 3, got 99"):
        fresh.__setstate__((99, core, geometry, extra, couplings))
    with pytest.raises(InvalidArgumentError, match="expected 5 entries, got 4"):
        fresh.__setstate__((version, core, geometry, extra))
    with pytest.raises(TypeError, match="expected a tuple, got list"):
        fresh.__setstate__([version, core, geometry, extra, couplings])
    # The restored robot goes through the Robot constructor's checks: a non-rigid link is refused.
    links = list(core[0])
    bad = np.array(links[0][0])
    bad[0, 0] = 2.0
    links[0] = (bad, links[0][1], links[0][2])
    with pytest.raises(InvalidArgumentError, match="orthonormal"):
        fresh.__setstate__((version, (links,) + tuple(core[1:]), geometry, extra, couplings))


def _non_default(value):
    """A valid value different from `value`, for any option type."""
    if isinstance(value, bool):
        return not value
    if isinstance(value, int) and not hasattr(value, "__members__"):
        return value + 3
    if isinstance(value, float):
        return value * 0.5 + 0.0625 if np.isfinite(value) else 1.0  # fixed point 0.125: no default
    if isinstance(value, np.ndarray):  # e.g. objective_weights (empty by default)
        return np.arange(1.0, value.size + 3.0)
    members = list(type(value).__members__.values())  # a pybind11 enum
    return members[(members.index(value) + 1) % len(members)]


def _pickled_cost(q):
    """A module-level function: pickled by reference, so it comes back as itself."""
    return float(np.sum(q))


# Options holding objects rather than numbers: a value other than the default (None / empty).
_OBJECT_OPTIONS = {
    "objective_function": lambda: _pickled_cost,
    "constraints": lambda: [_pickled_cost],
    "scene": lambda: directik.Scene([directik.Sphere([0.1, 0.2, 0.3], 0.05)]),
}


def _changed_options():
    opts = directik.SolverOptions()
    for name in _properties(directik.SolverOptions, writable_only=True):
        value = _OBJECT_OPTIONS[name]() if name in _OBJECT_OPTIONS else _non_default(getattr(opts, name))
        setattr(opts, name, value)
    return opts


def _same_options_field(a, b, name):
    x, y = getattr(a, name), getattr(b, name)
    if isinstance(x, directik.Scene) or isinstance(y, directik.Scene):
        return repr(x) == repr(y)  # the shapes' reprs print every number at full precision
    if isinstance(x, np.ndarray) or isinstance(y, np.ndarray):
        return _bits_equal(x, y)
    return _bits_equal(x, y) or x == y


def _same_options(a, b):
    return all(_same_options_field(a, b, n) for n in _properties(directik.SolverOptions, writable_only=True))


def test_solver_options_state_covers_every_bound_field():
    # Introspected independently of the binding's own helper: a field added with def_readwrite
    # must show up in the state (and below, survive the round trip with a non-default value).
    opts = _changed_options()
    assert sorted(opts.__getstate__()) == _properties(directik.SolverOptions, writable_only=True)
    for protocol in PROTOCOLS:
        back = pickle.loads(pickle.dumps(opts, protocol=protocol))
        assert _same_options(opts, back)
    fresh = directik.SolverOptions()
    unchanged = [n for n in _properties(directik.SolverOptions, writable_only=True)
                 if _same_options_field(opts, fresh, n)]
    assert unchanged == []  # every field was changed, so the round trip above tested each


def test_solver_options_round_trip_check_can_fail():
    # Negative control: a state that drops a field restores its default, and the check sees it.
    opts = _changed_options()
    state = opts.__getstate__()
    state.pop(sorted(state)[0])
    partial = directik.SolverOptions.__new__(directik.SolverOptions)
    partial.__setstate__(state)
    assert not _same_options(opts, partial)


def test_solver_options_state_guards():
    fresh = directik.SolverOptions.__new__(directik.SolverOptions)
    with pytest.raises(InvalidArgumentError, match="unknown field 'no_such_option'; expected one of pattern"):
        fresh.__setstate__({"no_such_option": 1})
    with pytest.raises(TypeError, match="expected a dict, got tuple"):
        fresh.__setstate__((1, 2))


def test_options_pickled_with_a_solver_give_the_same_solve():
    robot = directik.robots.load("panda")
    opts = pickle.loads(pickle.dumps(directik.solver.make_options(**OPTS, tolerance=1e-7)))
    target = robot.fk(random_configurations(robot, 1, seed=2)[0])
    a = directik.solve(robot, target, **OPTS, tolerance=1e-7)
    b = directik._core.Solver(pickle.loads(pickle.dumps(robot)), opts).solve(target)
    assert _bits_equal(a.q, b.q) and a.evaluations == b.evaluations


def _solve_result():
    robot = directik.robots.load("ur5")
    return directik.solve(robot, robot.fk(random_configurations(robot, 1, seed=4)[0]), **OPTS)


def test_solve_result_round_trip_covers_every_bound_field():
    res = _solve_result()
    names = _properties(directik.SolveResult)
    assert sorted(res.__getstate__()) == names
    for protocol in PROTOCOLS:
        back = pickle.loads(pickle.dumps(res, protocol=protocol))
        for name in names:
            assert _bits_equal(getattr(res, name), getattr(back, name)), name
    assert repr(back) == repr(res)


def test_solve_result_state_guards():
    fresh = directik.SolveResult.__new__(directik.SolveResult)
    state = _solve_result().__getstate__()
    state["not_a_field"] = 1.0
    with pytest.raises(InvalidArgumentError, match="field 'not_a_field' has no setter"):
        fresh.__setstate__(state)


def _assert_same_fields(a, b):
    import dataclasses

    assert type(a) is type(b)
    for f in dataclasses.fields(a):
        assert _bits_equal(getattr(a, f.name), getattr(b, f.name)), f.name


def test_batch_and_path_results_round_trip():
    robot = directik.robots.load("ur5")
    targets = robot.fk(random_configurations(robot, 12, seed=9))
    targets[3, :3, 3] += 5.0  # one unreachable target: a failure status travels too
    batch = directik.solve_batch(robot, targets, threads=2, **OPTS)
    path = directik.solve_path(robot, targets, robot.mid_configuration(), **OPTS)
    for result in (batch, path):
        for protocol in PROTOCOLS:
            _assert_same_fields(result, pickle.loads(pickle.dumps(result, protocol=protocol)))
    assert not batch.success[3] and isinstance(path, directik.PathResult)


def _solve_in_child(robot, options, targets):
    return directik._core.solve_batch(robot, options, targets, None, 1)["q"]


def test_robot_and_options_shipped_to_a_spawned_process_solve_identically():
    robot = directik.robots.load("kuka_iiwa14")
    targets = robot.fk(random_configurations(robot, 8, seed=1))
    options = directik.solver.make_options(**OPTS)
    here = _solve_in_child(robot, options, targets)
    ctx = multiprocessing.get_context("spawn")
    with concurrent.futures.ProcessPoolExecutor(max_workers=1, mp_context=ctx) as pool:
        there = pool.submit(_solve_in_child, robot, options, targets).result(timeout=120)
    assert _bits_equal(here, there)


def test_a_robot_with_unusable_inertias_keeps_the_reason_through_pickling():
    bad = directik.Inertia(1.0, np.zeros(3), np.array([[1.0, 2.0, 0.0], [2.0, 1.0, 0.0], [0.0, 0.0, 3.0]]))
    good = directik.Inertia(1.0, np.zeros(3), np.eye(3))
    with pytest.warns(directik.ModelWarning):
        robot = directik.Robot.from_modified_dh([(0, 0, 0, 0, "R"), (0.3, 0, 0, 0, "R")], inertias=[good, bad])
    assert robot.inertia_problem.startswith("inertia of link 2")
    for protocol in PROTOCOLS:
        back = pickle.loads(pickle.dumps(robot, protocol=protocol))
        assert not back.has_inertias and back.inertias is None
        assert back.inertia_problem == robot.inertia_problem
        with pytest.raises(directik.MissingDataError, match="no usable link inertias.*link 2"):
            back.gravity_torque(np.zeros(2))
    # Negative control: usable inertias travel as inertias, and the dynamics run.
    fine = directik.Robot.from_modified_dh([(0, 0, 0, 0, "R"), (0.3, 0, 0, 0, "R")], inertias=[good, good])
    again = pickle.loads(pickle.dumps(fine))
    assert again.has_inertias and again.inertia_problem == ""
    np.testing.assert_array_equal(again.gravity_torque(np.zeros(2)), fine.gravity_torque(np.zeros(2)))


def _picklable_objects():
    robot = directik.robots.load("puma560").with_collision_shapes(1, [directik.Sphere([0, 0, 0], 0.1)])
    return [robot, robot.links[0], directik.Task.position([0.1, 0.2, 0.3]), directik.SolverOptions(tolerance=1e-7),
            directik.Sphere([0, 0, 0], 1.0), directik.Capsule([0, 0, 0], [0, 0, 1], 0.1),
            directik.Box(np.eye(4), [0.1, 0.2, 0.3]), directik.HalfSpace([0, 0, 1], 0.0),
            directik.Scene([directik.Sphere([1, 0, 0], 0.2)]), directik.solve(robot, robot.fk(np.zeros(6)))]


@pytest.mark.parametrize("protocol", range(pickle.HIGHEST_PROTOCOL + 1))
def test_every_pickle_protocol_round_trips(protocol):
    for obj in _picklable_objects():
        back = pickle.loads(pickle.dumps(obj, protocol=protocol))
        assert type(back) is type(obj) and pickle.dumps(back, protocol=2) == pickle.dumps(obj, protocol=2)


def test_protocols_below_2_would_abort_without_the_module_reduce():
    # Negative control: the default reduction below protocol 2 (copyreg._reduce_ex) constructs
    # pybind11's base type directly, and pybind11 aborts the process; directik's own
    # __reduce_ex__ (bind_pickle.cpp) is what makes protocols 0 and 1 work.
    code = "import copyreg, directik; copyreg._reduce_ex(directik.Sphere([0, 0, 0], 1.0), 1)"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=60)
    assert out.returncode != 0 and "pybind11-registered base types" in out.stderr


@pytest.mark.parametrize("bad", ["\udcff", b"\xff"])
def test_pickled_names_must_be_text_utf8_can_hold(bad):
    # Found by scripts/fuzz.py: a name given as bytes (or a str with a lone surrogate) loaded, and
    # then every later read of the state raised UnicodeDecodeError.
    robot = directik.robots.load("puma560")
    version, core, geometry, extra, couplings = robot.__getstate__()
    fresh = directik.Robot.__new__(directik.Robot)
    with pytest.raises(InvalidArgumentError, match="Robot.name pickle state"):
        fresh.__setstate__((version, core[:7] + (bad,), geometry, extra, couplings))
    names = list(geometry[0])
    names[1] = bad
    with pytest.raises(InvalidArgumentError, match="body_names pickle state"):
        fresh.__setstate__((version, core, (names,) + tuple(geometry[1:]), extra, couplings))
    fresh.__setstate__((version, core, geometry, extra, couplings))  # the untampered state loads
    assert fresh.name == robot.name
