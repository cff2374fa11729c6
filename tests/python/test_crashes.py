"""Inputs that once crashed, hung or exhausted the process. Each case runs in a child process,
so a crash fails its test with the signal that killed the child instead of killing pytest, a
hang fails it at the child's timeout (a hang detector far above the time the case takes, not a
timing test), and a runaway allocation fails it at the child's address-space limit."""

import copy
import copyreg
import json
import math
import os
import pickle
import signal
import subprocess
import sys
import textwrap

import numpy as np
import pytest

import directik
from directik import _core
from conftest import pose_error_components

HANG_TIMEOUT = 300  # s: far above what any case here takes when it works


def run_child(code: str, *args: str, memory_gib: float = 4.0, timeout: float = HANG_TIMEOUT) -> str:
    """Runs `code` in a fresh interpreter (address space limited to memory_gib); returns its
    stdout, failing the test if the child crashed, hung or exited non-zero."""
    limit = int(memory_gib * 2**30)
    prelude = f"import resource\nresource.setrlimit(resource.RLIMIT_AS, ({limit}, {limit}))\n"
    try:
        p = subprocess.run([sys.executable, "-c", prelude + textwrap.dedent(code), *args], capture_output=True,
                           text=True, timeout=timeout)
    except subprocess.TimeoutExpired as exc:
        pytest.fail(f"child hung (no exit within {timeout} s); stderr: {exc.stderr!s:.2000}")
    if p.returncode < 0:
        pytest.fail(f"child killed by {signal.Signals(-p.returncode).name}; stderr:\n{p.stderr[-3000:]}")
    assert p.returncode == 0, f"child exited with {p.returncode}; stderr:\n{p.stderr[-3000:]}"
    return p.stdout


def raised(code: str, *args: str, **kw) -> dict:
    """Runs `code` (which sets `call`, a function of no arguments) in a child; returns
    {"type": exception class name or None, "message": str}."""
    out = run_child(textwrap.dedent(code) + textwrap.dedent(
        """
        import json
        try:
            call()
            print(json.dumps({"type": None, "message": ""}))
        except Exception as e:
            print(json.dumps({"type": type(e).__name__, "message": str(e)}))
        """), *args, **kw)
    return json.loads(out.strip().splitlines()[-1])


# --- Arguments that are not arrays of numbers --------------------------------------------------

ROBOT_ARGUMENTS = [
    ("base", '"abc"', "base transform"),
    ("base", "object()", "base transform"),
    ("base", '[[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, "x"]]', "base transform"),
    ("tool", '"abc"', "tool transform"),
    ("tool", "{}", "tool transform"),
    ("gravity", '[0, 0, "x"]', "gravity"),
    ("gravity", "object()", "gravity"),
    ("lower", '["a"]', "lower limits"),
    ("upper", "object()", "upper limits"),
]


@pytest.mark.parametrize("name, value, what", ROBOT_ARGUMENTS)
def test_unconvertible_robot_argument(name, value, what):
    r = raised(f"""
        import directik
        call = lambda: directik.Robot.from_modified_dh([(0, 0, 0.3, 0, "R")], {name}={value})
        """)
    assert r["type"] == "InvalidArgumentError", r
    assert r["message"].startswith(what + ": expected"), r
    assert "got" in r["message"], r


def test_unconvertible_robot_argument_control():
    """The conversion guard passes arrays of numbers through unchanged."""
    base = np.eye(4)
    base[2, 3] = 0.1
    robot = directik.Robot.from_modified_dh([(0, 0, 0.3, 0, "R")], base=base.tolist(), gravity=[0, 0, -1],
                                            lower=[-1], upper=[2])
    np.testing.assert_array_equal(robot.base, base)
    np.testing.assert_array_equal(robot.gravity, [0, 0, -1])
    np.testing.assert_array_equal(robot.lower, [-1])


# --- Tampered pickle states --------------------------------------------------------------------

def _state(obj):
    """The (class, state) pair pickle protocol 2 uses for obj."""
    reduced = obj.__reduce_ex__(2)
    return reduced[1][0], reduced[2]


def _tampered_task_states():
    T = np.eye(4)
    pose = directik.Task.pose(T, bounds=np.zeros(6))
    _, state = _state(pose)
    out = []
    for bounds in (np.zeros(0), np.zeros(2), np.zeros(7), np.zeros((2, 3))):
        out.append(("Task bounds", (state[0], state[1], bounds, state[3], state[4])))
    pointing = directik.Task.pointing([0.1, 0, 0.5], [0, 0, 1])
    _, state = _state(pointing)
    out.append(("Task direction", (state[0], state[1], state[2], np.zeros(2), state[4])))
    out.append(("Task axis", (state[0], state[1], state[2], state[3], np.zeros(0))))
    return out


def _tampered_model_states():
    robot = directik.Robot.from_modified_dh([(0, 0, 0.3, 0, "R"), (0.2, 0, 0, 0, "R")],
                                            inertias=[directik.Inertia(1.0, [0, 0, 0], np.eye(3))] * 2)
    robot = robot.with_collision_shapes(1, [directik.Sphere([0, 0, 0], 0.1)])
    _, (version, core, geometry, extra, couplings) = _state(robot)
    out = []
    for index, label, bad in [(1, "lower", np.zeros(1)), (2, "upper", np.zeros(3)), (5, "gravity", np.zeros(2)),
                              (5, "gravity", np.zeros(0)), (3, "base", np.eye(3)), (3, "base", "abc")]:
        c = list(core)
        c[index] = bad
        out.append((f"Robot {label}", (version, tuple(c), geometry, extra, couplings)))
    inertia = core[6][0]
    for label, bad in [("com", (inertia[0], np.zeros(2), inertia[2])),
                       ("inertia_com", (inertia[0], inertia[1], np.zeros((2, 2)))),
                       ("inertia_com", (inertia[0], inertia[1], np.zeros(0)))]:
        c = list(core)
        c[6] = [bad, core[6][1]]
        out.append((f"Robot inertia {label}", (version, tuple(c), geometry, extra, couplings)))
    link = core[0][0]
    c = list(core)
    c[0] = [(np.eye(3), link[1], link[2]), core[0][1]]
    out.append(("Robot link fixed", (version, tuple(c), geometry, extra, couplings)))
    # The couplings entry (a coupled robot's): wrong sizes and types are refused.
    per_link = [(0, 1.0, 0.0), (0, -1.0, 0.5)]
    for label, bad in [("couplings size", (per_link[:1], ["q1"])), ("coupling entry", ([(0, 1.0), (0, 1.0, 0.0)], ["q1"])),
                       ("couplings tuple", (per_link,)), ("coupling coordinate", ([(0, 1.0, 0.0), (5, 1.0, 0.0)], ["q1"])),
                       ("coupling multiplier", ([(0, 1.0, 0.0), (0, float("nan"), 0.0)], ["q1"]))]:
        c = list(core)
        c[1], c[2] = np.zeros(1), np.ones(1)  # one coordinate
        out.append((f"Robot {label}", (version, tuple(c), geometry, extra, bad)))
    names, shapes, disabled, problems = geometry
    for label, bad in [("body names", (names[:2], shapes, disabled, problems)),
                       ("body names", (["a", "a", "b"], shapes, disabled, problems)),
                       ("shapes", (names, shapes + [[]], disabled, problems)),
                       ("shapes", (names, [[], ["ball"], []], disabled, problems)),
                       ("shapes", (names, [[], [directik.HalfSpace([0, 0, 1], 0)], []], disabled, problems)),
                       ("disabled", (names, shapes, [(0, 7)], problems)),
                       ("disabled", (names, shapes, [(0,)], problems)),
                       ("problems", (names, shapes, disabled, problems[:1])),
                       ("geometry", (names, shapes))]:
        out.append((f"Robot collision {label}", (version, core, bad, extra, couplings)))
    return out


TAMPERED = _tampered_task_states() + _tampered_model_states()


@pytest.mark.parametrize("label, state", TAMPERED, ids=[f"{i}-{label}" for i, (label, _) in enumerate(TAMPERED)])
def test_tampered_pickle_state_is_refused(label, state):
    cls = directik.Task if label.startswith("Task") else _core.Robot
    r = raised("""
        import pickle, sys
        import directik
        from directik import _core
        cls = directik.Task if sys.argv[1] == "Task" else _core.Robot
        state = pickle.loads(bytes.fromhex(sys.argv[2]))
        def call():
            obj = cls.__new__(cls)
            obj.__setstate__(state)
            return repr(obj)
        """, cls.__name__, pickle.dumps(state).hex())
    assert r["type"] in ("InvalidArgumentError", "TypeError"), r
    assert "expected" in r["message"] and "got" in r["message"], r


def test_tampered_pickle_state_control():
    """Untampered states of the same objects load (the size checks accept the right sizes)."""
    for obj in (directik.Task.pose(np.eye(4), bounds=np.arange(6.0)), directik.Task.pointing([0.1, 0, 0.5], [0, 0, 1]),
                directik.Robot.from_modified_dh([(0, 0, 0.3, 0, "R")], inertias=[directik.Inertia(1.0, [0, 0, 0.1], np.eye(3))])):
        back = pickle.loads(pickle.dumps(obj))
        assert repr(back) == repr(obj)
    task = pickle.loads(pickle.dumps(directik.Task.pose(np.eye(4), bounds=np.arange(6.0))))
    np.testing.assert_array_equal(task.bounds, np.arange(6.0))


# --- Objects no constructor initialised --------------------------------------------------------

BOUND_CLASSES = sorted(name for name, c in vars(_core).items()
                       if isinstance(c, type) and type(c).__name__ == "pybind11_type")

UNINITIALISED_CHILD = """
    import copy, copyreg, pickle, sys
    import numpy as np
    import directik
    from directik import _core

    cls = getattr(_core, sys.argv[1])

    class Stateless:
        # A pickle of cls without a state: unpickling makes cls.__new__(cls) and nothing else.
        def __reduce__(self):
            return (copyreg.__newobj__, (cls,))

    outcomes = []
    for obj in (cls.__new__(cls), pickle.loads(pickle.dumps(Stateless(), protocol=1))):
        uses = [lambda: pickle.dumps(obj), lambda: copy.deepcopy(obj), lambda: copy.copy(obj)]
        if "__repr__" in vars(cls):
            uses.append(lambda: repr(obj))
        for name in dir(cls):
            if isinstance(getattr(cls, name, None), property):
                uses.append(lambda name=name: getattr(obj, name))
        for use in uses:
            try:
                use()
                outcomes.append("no error")
            except TypeError as e:
                # Solver and ModelFile cannot be pickled at all; every other refusal names the reason.
                ok = "not initialised" in str(e) or str(e).startswith("cannot pickle")
                outcomes.append("TypeError" if ok else "TypeError: " + str(e))
            except Exception as e:
                outcomes.append(type(e).__name__ + ": " + str(e))
    print(sorted(set(outcomes)))
    """


@pytest.mark.parametrize("name", BOUND_CLASSES)
def test_uninitialised_object_is_refused(name):
    """Cls.__new__(Cls) and a state-less pickle of Cls give an object every use of which raises
    TypeError ('... is not initialised'), never a crash or a read of uninitialised memory."""
    assert BOUND_CLASSES  # the enumeration found the bound classes
    out = run_child(UNINITIALISED_CHILD, name)
    assert out.strip() == "['TypeError']", out


def test_uninitialised_object_passed_as_argument():
    r = raised("""
        from directik import _core
        eye = [[1.0 if i == j else 0.0 for j in range(4)] for i in range(4)]
        cases = [
            lambda: _core.Robot([_core.Link.__new__(_core.Link)]),
            lambda: _core.Robot([_core.Link(eye)], inertias=[_core.Inertia.__new__(_core.Inertia)]),
            lambda: _core.Robot(_core.Robot.__new__(_core.Robot)),
            lambda: _core.Solver(_core.Robot.__new__(_core.Robot)),
            lambda: _core.Solver(_core.Robot([_core.Link(eye)]), _core.SolverOptions.__new__(_core.SolverOptions)),
            lambda: _core.links_from_dh([_core.DHRow.__new__(_core.DHRow)], _core.DHConvention.Modified),
            lambda: _core.Solver(_core.Robot([_core.Link(eye)])).solve(_core.Task.__new__(_core.Task)),
        ]
        def call():
            refused = 0
            for case in cases:
                try:
                    case()
                except TypeError as e:
                    refused += "not initialised" in str(e)
            if refused != len(cases):
                raise RuntimeError(f"{refused} of {len(cases)} refused")
        """)
    assert r["type"] is None, r


def test_initialised_objects_pass_the_guard(puma):
    """Control: objects made by constructors, loaders, results, copies and references into
    other objects (Solver.options) all pass the initialisation check."""
    solver = directik.Solver(puma)
    result = solver.solve(puma.fk(np.full(6, 0.2)))
    assert result.step.shape == (6,)
    assert solver.options.tolerance > 0  # a reference into the solver, not an owned copy
    link = puma.links[0]
    assert link.fixed.shape == (4, 4)
    assert copy.deepcopy(result).status == result.status
    assert pickle.loads(pickle.dumps(puma)).dof == 6
    assert directik.Robot(puma).dof == 6


# --- Nested JSON in model files ----------------------------------------------------------------

def _model_file(tmp_path, **extra) -> str:
    data = {"dh": [{"a": 0.0, "alpha": 0.0, "d": 0.3, "theta_offset": 0.0}]}
    path = tmp_path / "model.json"
    path.write_text(json.dumps(data)[:-1] + "".join(f', "{k}": {v}' for k, v in extra.items()) + "}")
    return str(path)


def nested(depth: int) -> str:
    return "[" * depth + "0" + "]" * depth


@pytest.mark.parametrize("depth", [60, 60_000])
def test_nested_json_is_refused(tmp_path, depth):
    """60,000 levels overflowed the stack (parse checks, dump); 60 took 2^60 steps (the shape
    check recursed twice per level). Now: a depth limit at parse, and linear shape checks."""
    path = _model_file(tmp_path, gravity=nested(depth))
    r = raised("""
        import sys, directik
        call = lambda: directik.Robot.from_file(sys.argv[1])
        """, path)
    assert r["type"] == "InvalidArgumentError", r
    assert path in r["message"], r
    if depth > 64:
        assert "nesting depth" in r["message"], r
    else:
        assert "gravity" in r["message"], r


def test_nesting_at_the_depth_limit(tmp_path):
    """Control: JSON nested exactly to the limit parses (and fails only its shape check);
    one level more is refused by the depth check."""
    # The top-level object is level 1, so the gravity value may hold 63 array levels.
    ok = _model_file(tmp_path, gravity=nested(63))
    (tmp_path / "deep").mkdir()
    deep = _model_file(tmp_path / "deep", gravity=nested(64))
    code = """
        import sys, directik
        call = lambda: directik.Robot.from_file(sys.argv[1])
        """
    r = raised(code, ok)  # in a child: before linear shape checks, 63 levels took 2^63 steps
    assert r["type"] == "InvalidArgumentError" and "gravity: expected" in r["message"], r
    r = raised(code, deep)
    assert r["type"] == "InvalidArgumentError" and "nesting depth" in r["message"], r


@pytest.mark.parametrize("number", ["1e999", "-1e999", "1" + "0" * 400])
def test_json_number_overflow(tmp_path, number):
    path = _model_file(tmp_path, gravity=f"[0, 0, {number}]")
    with pytest.raises(directik.InvalidArgumentError, match="model file '.*model.json'"):
        directik.Robot.from_file(path)


# --- Unbounded values --------------------------------------------------------------------------

def test_stall_iterations_is_bounded(puma):
    with pytest.raises(directik.InvalidArgumentError, match=r"stall_iterations: expected <= 100000, got 134217728"):
        directik.Solver(puma, stall_iterations=2**27)
    assert directik.Solver(puma, stall_iterations=100_000).options.stall_iterations == 100_000  # control


@pytest.mark.parametrize("loader", ["from_file", "from_urdf"])
def test_device_file_is_refused(loader):
    r = raised("""
        import sys, directik
        call = lambda: getattr(directik.Robot, sys.argv[1])("/dev/zero", *(["a", "b"] if sys.argv[1] == "from_urdf" else []))
        """, loader, memory_gib=2.0)
    assert r["type"] == "InvalidArgumentError", r
    assert "expected a regular file" in r["message"] and "/dev/zero" in r["message"], r


@pytest.mark.parametrize("loader", ["from_file", "from_urdf"])
def test_oversized_file_is_refused(tmp_path, loader):
    path = tmp_path / "big"
    with open(path, "wb") as f:
        f.truncate(64 * 2**20 + 1)  # sparse: takes no disk space
    with pytest.raises(directik.InvalidArgumentError, match=r"expected at most 67108864 bytes, got 67108865"):
        getattr(directik.Robot, loader)(str(path), *(["a", "b"] if loader == "from_urdf" else []))


# --- solve_all with wide or huge revolute limits -----------------------------------------------

WIDE_CHILD = """
    import json, math, sys
    import numpy as np
    import directik

    limit = float(sys.argv[1])
    robot = directik.Robot.from_modified_dh([(0, 0, 0, 0, "R"), (0.5, 0, 0, 0, "R")],
                                            tool=np.array([[1, 0, 0, 0.4], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1.0]]),
                                            lower=[-limit, -limit], upper=[limit, limit])
    q = np.array([0.3, 0.7])
    T = robot.fk(q)
    sols = directik.solve_all(robot, T, seed=q, max_time=1e9, max_starts=3, patience=3)
    print(json.dumps({"q": sols.tolist(), "T": T.tolist()}))
    """


@pytest.mark.parametrize("limit", [2000.0, 1e16, 1e308])
def test_solve_all_wide_revolute_limits(limit):
    """Twins q + 2 pi k of wide joints: at most 4096 per solution, the nearest ones, instead of
    the whole product (±2000 rad: 4e5 twins per solution, hours; ±1e16: out of memory)."""
    out = json.loads(run_child(WIDE_CHILD, repr(limit), memory_gib=4.0).strip().splitlines()[-1])
    sols, T = np.array(out["q"]), np.array(out["T"])
    assert 4096 <= len(sols) <= 3 * 4096  # at most 4096 per solution found (3 starts)
    robot = directik.Robot.from_modified_dh([(0, 0, 0, 0, "R"), (0.5, 0, 0, 0, "R")],
                                            tool=np.array([[1, 0, 0, 0.4], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1.0]]))
    for s in sols:
        assert np.all(np.abs(s) <= limit)
        assert np.all(np.abs(pose_error_components(T, robot.fk(s))) < 1e-6)
    k = (sols - np.array([0.3, 0.7])) / (2 * math.pi)
    np.testing.assert_allclose(k, np.round(k), atol=1e-6)  # all twins of the one solution
    # Those of the seed's solution are the nearest: 64 turns per joint, k = 0, -1, 1, ..., -32.
    turns = {tuple(t) for t in np.round(k).astype(int).tolist()}
    assert {(a, b) for a in range(-32, 32) for b in range(-32, 32)} <= turns


def test_solve_all_twins_placed_after_the_search(monkeypatch):
    """The 2π placements of the classes found are made after the search, vectorised and bounded
    by count (at most 4096 per class), not by max_time: on a Python clock that advances 1 s per
    reading the call still returns the seed's class with all its 13 x 13 twins, as without a
    deadline; the search itself (its deadline on the compiled core's clock) ran at least the seed."""
    module = sys.modules["directik.solve_all"]

    robot = directik.Robot.from_modified_dh([(0, 0, 0, 0, "R"), (0.5, 0, 0, 0, "R")],
                                            tool=np.array([[1, 0, 0, 0.4], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1.0]]),
                                            lower=[-40, -40], upper=[40, 40])
    q = np.array([0.3, 0.7])
    all_twins = directik.solve_all(robot, robot.fk(q), seed=q, max_starts=1, max_time=1e9)  # control: no deadline
    assert len(all_twins) == 13 * 13

    clock = iter(range(10**6))
    monkeypatch.setattr(module.time, "perf_counter", lambda: float(next(clock)))
    sols = directik.solve_all(robot, robot.fk(q), seed=q, max_time=2.5)
    np.testing.assert_array_equal(sols, all_twins)


def test_huge_limits_default_seed():
    """The default seed (the mid-point of the limits) and the start samples stay finite for
    limits near the largest double, where upper + lower or upper - lower overflow. solve_all
    failed with 'seed: expected finite values, got inf' (its starts) though no seed was given."""
    shifted = directik.Robot.from_modified_dh([(0, 0, 0, 0, "P")], lower=[0.5e308], upper=[1.5e308])
    np.testing.assert_allclose(shifted.mid_configuration(), [1e308])
    for joint in ("P", "R"):
        robot = directik.Robot.from_modified_dh([(0, 0, 0, 0, joint)], lower=[-1e308], upper=[1e308])
        q = np.array([0.25])
        sols = directik.solve_all(robot, robot.fk(q), max_starts=4)  # overflow warnings are errors here
        assert len(sols) >= 1
        assert np.all(np.isfinite(sols))
        assert np.any(np.all(np.abs(sols - q) < 1e-6, axis=1))


# --- Exit while a solve runs -------------------------------------------------------------------

EXIT_CHILD = """
    import sys, threading, time
    import numpy as np
    import directik

    robot = directik.robots.load("ur5")
    far = np.eye(4)
    far[:3, 3] = [0.99, 0.0, 0.089159]  # unreachable but inside the reach bound: each solve runs to max_time
    qs = np.zeros((20000, 6))
    kind = sys.argv[1]

    def work():
        while True:
            if kind == "solve":
                directik.solve(robot, far, max_time=0.05)
            elif kind == "fk":
                robot.fk(qs)
            elif kind == "batch":
                directik.solve_batch(robot, np.repeat(far[None], 4, axis=0), threads=2, max_time=0.01)

    threads = [threading.Thread(target=work, daemon=True) for _ in range(2)]
    for t in threads:
        t.start()
    time.sleep(0.3)
    print("exiting", flush=True)
    """


@pytest.mark.parametrize("kind", ["solve", "fk", "batch"])
def test_exit_while_a_daemon_thread_is_in_a_call(kind):
    """Interpreter exit while daemon threads are inside GIL-releasing calls: the threads stay
    parked in C++ and the process exits with 0 (it died of SIGABRT: the thread took the GIL
    back during finalisation). A race, so run several times."""
    for _ in range(5):
        assert run_child(EXIT_CHILD, kind).strip() == "exiting"
