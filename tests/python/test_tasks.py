"""Partial tasks: position only, pointing, and full poses with per-component bounds (TRAC-IK's
semantics), on arms of 5, 6, 7 and 9 joints. Every success is re-checked here from the returned
q by forward kinematics and numpy (independent of the solver's own test)."""

from __future__ import annotations

import pickle

import numpy as np
import pytest

import directik
from directik import InvalidArgumentError, Task

from conftest import pose_error_components, random_configurations
from test_solver import nine_joint_arm


def five_joint_arm():
    """The PUMA 560's first five rows (an SO-100-class 5-joint arm: no arbitrary poses)."""
    puma = directik.robots.load("puma560")
    h = np.pi / 2
    rows = [(0, 0, 0.67183, 0, "R"), (0, h, 0, 0, "R"), (0.4318, 0, 0.15005, 0, "R"), (0.0203, -h, 0.4318, 0, "R"),
            (0, h, 0, 0, "R")]
    tool = np.eye(4)
    tool[2, 3] = 0.1
    return directik.Robot.from_modified_dh(rows, lower=puma.lower[:5], upper=puma.upper[:5], tool=tool, name="five")


ARMS = {
    "five": five_joint_arm,
    "puma560": lambda: directik.robots.load("puma560"),
    "kuka_iiwa14": lambda: directik.robots.load("kuka_iiwa14"),
    "nine": nine_joint_arm,
}


def axis_angle(u, v):
    return float(np.arctan2(np.linalg.norm(np.cross(u, v)), np.dot(u, v)))


@pytest.mark.parametrize("arm", list(ARMS))
def test_position_and_pointing_tasks(arm):
    robot = ARMS[arm]()
    qs = random_configurations(robot, 100, seed=31)
    Ts = robot.fk(qs)
    axis = np.array([0.0, 0.0, 1.0])
    solver = directik.Solver(robot, tolerance=1e-6, max_time=0.05, rng_seed=2)
    pos_ok = point_ok = 0
    for T in Ts:
        res = solver.solve(Task.position(T[:3, 3]))
        F = robot.fk(res.q)
        good = bool(np.all(np.abs(F[:3, 3] - T[:3, 3]) < 1e-6))
        assert res.success == good and robot.within_limits(res.q, 1e-12)
        assert res.orientation_error == 0.0  # nothing constrained
        pos_ok += good
        res = solver.solve(Task.pointing(T[:3, 3], T[:3, :3] @ axis, axis))
        F = robot.fk(res.q)
        good = bool(np.all(np.abs(F[:3, 3] - T[:3, 3]) < 1e-6)) and axis_angle(F[:3, :3] @ axis, T[:3, :3] @ axis) < 1e-6
        assert res.success == good
        if good:
            assert res.orientation_error == pytest.approx(axis_angle(F[:3, :3] @ axis, T[:3, :3] @ axis), abs=1e-12)
        point_ok += good
    assert pos_ok >= 99 and point_ok >= 99, (pos_ok, point_ok)


def _rot_z(a):
    c, s = np.cos(a), np.sin(a)
    return np.array([[c, -s, 0], [s, c, 0], [0, 0, 1.0]])


@pytest.mark.parametrize("name", ["puma560", "ur5", "kuka_iiwa14"])
def test_free_yaw_bounds_solve_targets_with_random_yaw(name):
    # Reachable poses turned by a random angle about their own z axis: generally unreachable as
    # full poses, reachable with the rotation about the target's z free.
    robot = directik.robots.load(name)
    rng = np.random.default_rng(4)
    Ts = robot.fk(random_configurations(robot, 100, seed=41))
    bounds = np.array([0, 0, 0, 0, 0, np.inf])
    solver = directik.Solver(robot, tolerance=1e-6, max_time=0.05)
    ok = 0
    for T in Ts:
        target = T.copy()
        target[:3, :3] = T[:3, :3] @ _rot_z(rng.uniform(-np.pi, np.pi))
        res = solver.solve(Task.pose(target, bounds))
        F = robot.fk(res.q)
        # target-frame components: position, and the tilt of the z axis (its x and y components)
        y = target[:3, :3].T @ F[:3, 2]
        cr = np.cross([0, 0, 1.0], y)
        tilt = cr * (axis_angle([0, 0, 1.0], y) / max(np.linalg.norm(cr), 1e-300))
        good = bool(np.all(np.abs(target[:3, :3].T @ (F[:3, 3] - target[:3, 3])) < 1e-6)) and \
            bool(np.all(np.abs(tilt[:2]) < 1e-6))
        assert res.success == good
        ok += good
    assert ok >= 99, ok


def test_finite_bounds_are_slack_in_the_target_frame():
    robot = directik.robots.load("panda")
    q = random_configurations(robot, 1, seed=3)[0]
    T = robot.fk(q)
    target = T.copy()
    target[:3, 3] += T[:3, :3] @ np.array([3e-3, 0, 0])  # 3 mm along the target's own x axis
    tight = Task.pose(target)
    loose = Task.pose(target, [4e-3, 0, 0, 0, 0, 0])
    assert not tight.satisfied(T, 1e-6) and loose.satisfied(T, 1e-6)
    assert not Task.pose(target, [2e-3, 0, 0, 0, 0, 0]).satisfied(T, 1e-6)
    assert not Task.pose(target, [0, 4e-3, 0, 0, 0, 0]).satisfied(T, 1e-6)
    res = directik.solve(robot, loose, q, tolerance=1e-6)
    assert res.success and res.iterations == 0  # the seed already meets the bounded task
    e = pose_error_components(target, robot.fk(res.q))
    assert abs(e[0]) < 4e-3 + 1e-6


def test_a_pose_array_means_task_pose():
    robot = directik.robots.load("ur5")
    T = robot.fk(random_configurations(robot, 1, seed=9)[0])
    a = directik.solve(robot, T, tolerance=1e-9)
    b = directik.solve(robot, Task.pose(T), tolerance=1e-9)
    assert np.array_equal(a.q, b.q) and a.evaluations == b.evaluations


def test_task_pickles_bit_identically():
    T = directik.pose([0.3, -0.2, 0.5], rpy=[0.1, 0.2, 0.3])
    for t in [Task.pose(T), Task.pose(T, [1e-3, 0, 0, 0, 0, np.inf]), Task.position([0.1, 0.2, 0.3]),
              Task.pointing([0.1, 0.2, 0.3], [0.3, -0.4, 0.8], [1.0, 0.0, 0.0])]:
        u = pickle.loads(pickle.dumps(t))
        assert u.kind == t.kind
        for field in ("target", "bounds", "axis", "direction"):
            assert np.array_equal(getattr(u, field), getattr(t, field)), field


@pytest.mark.parametrize("make, message", [
    (lambda: Task.pose(np.eye(4), [-1, 0, 0, 0, 0, 0]), "bounds"),
    (lambda: Task.pose(np.eye(4), [np.nan, 0, 0, 0, 0, 0]), "bounds"),
    (lambda: Task.pose(np.eye(4), [np.inf, 0, 0, 0, 0, 0]), "free position"),
    (lambda: Task.pose(np.eye(4), [0, 0, 0, np.inf, np.inf, 0]), "free rotation"),
    (lambda: Task.pose(np.eye(4), [0, 0, 0]), "bounds"),
    (lambda: Task.position([0, 0]), "position"),
    (lambda: Task.position([0, np.nan, 0]), "position"),
    (lambda: Task.pointing([0, 0, 0], [0, 0, 0]), "direction"),
    (lambda: Task.pointing([0, 0, 0], [0, 0, 1], [0, 0, 0]), "axis"),
])
def test_bad_tasks_raise(make, message):
    with pytest.raises(InvalidArgumentError, match=message):
        make()


def test_xyz_angle_error_needs_a_full_pose():
    robot = directik.robots.load("puma560")
    with pytest.raises(InvalidArgumentError, match="full-pose"):
        directik.solve(robot, Task.position([0.3, 0.2, 0.5]), pattern="simple", error_function="sum_xyz_angles")
    # the sum of norms works on any goal
    T = robot.fk(random_configurations(robot, 1, seed=2)[0])
    res = directik.solve(robot, Task.position(T[:3, 3]), pattern="simple", error_function="sum_rotation_elements",
                         tolerance=1e-4, max_time=0.5)
    assert res.success


def test_batch_and_path_take_tasks_and_equal_single_solves():
    robot = directik.robots.load("kuka_iiwa14")
    Ts = robot.fk(random_configurations(robot, 12, seed=17))
    tasks = [Task.position(T[:3, 3]) if k % 3 == 0 else Task.pointing(T[:3, 3], T[:3, 2]) if k % 3 == 1 else T
             for k, T in enumerate(Ts)]
    batch = directik.solve_batch(robot, tasks, tolerance=1e-8, threads=2, max_time=1.0)
    for k, t in enumerate(tasks):
        single = directik.solve(robot, t, tolerance=1e-8, max_time=1.0)
        assert np.array_equal(batch.q[k], single.q) and batch.success[k] == single.success
    assert batch.success.all()
    # a path of positions along a line, orientation free
    p0 = Ts[0][:3, 3]
    line = [Task.position(p0 + s * np.array([0.0, 0.05, 0.02])) for s in np.linspace(0, 1, 10)]
    path = directik.solve_path(robot, line, robot.mid_configuration(), max_joint_step=0.5, tolerance=1e-8)
    assert path.success.all()
    np.testing.assert_allclose(robot.fk(path.q)[:, :3, 3], [t.target[:3, 3] for t in line], atol=1e-8)


def test_cli_solves_position_and_pointing_tasks(capsys):
    from directik.cli import main

    robot = directik.robots.load("ur5")
    T = robot.fk(random_configurations(robot, 1, seed=23)[0])
    p, d = T[:3, 3], T[:3, 2]
    assert main(["solve", "ur5", "--position", *map(str, p)]) == 0
    assert "solved 1/1" in capsys.readouterr().out
    assert main(["solve", "ur5", "--pointing", *map(str, p), *map(str, d)]) == 0
    assert "solved 1/1" in capsys.readouterr().out
    far = p * 10
    assert main(["solve", "ur5", "--position", *map(str, far), "--max-time", "0.002"]) == 1
    capsys.readouterr()
    assert main(["solve", "ur5", "--position", "0", "0", "0.5", "--axis", "1", "0", "0"]) not in (0, 1)
    assert "--axis: only with --pointing" in capsys.readouterr().err
