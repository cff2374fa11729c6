"""Collision-free solving: scene=, self_collision=, clearance= in every entry point.

The clearance of a returned q is recomputed here independently of directik's distance code: the
test robot's links are capsules whose axes run between consecutive frame origins, and a capsule's
distance to a sphere is a point-to-segment distance in numpy. The pose is checked by FK. Negative
controls: the same targets without the scene return configurations inside the obstacle, and a
target whose every solution collides is reported as InCollision."""

from __future__ import annotations

import math
import os
import pickle
import site

import numpy as np
import pytest

import directik
from directik import Status

from conftest import random_configurations, within_tolerance

RADIUS = 0.04
BUDGET = dict(tolerance=1e-6, max_time=math.inf, max_evaluations=300_000)


def capsule_robot(name="ur5"):
    # directik.collision.capsule_links; its capsules are checked against `axes` (numpy, from the
    # link frames) wherever a clearance is compared with clearance_to_sphere.
    return directik.collision.capsule_links(directik.robots.load(name), RADIUS)


def axes(robot, q):
    frames = robot.link_frames(q)
    out = []
    for i in range(robot.dof):
        nxt = robot.links[i + 1].fixed[:3, 3] if i + 1 < robot.dof else robot.tool[:3, 3]
        if np.linalg.norm(nxt) > 1e-6:
            F = frames[i + 1]
            out.append((F[:3, 3], F[:3, :3] @ nxt + F[:3, 3]))
    return out


def clearance_to_sphere(robot, q, center, radius):
    """min over link capsules of |center - segment| - RADIUS - radius, in numpy."""
    best = math.inf
    for a, b in axes(robot, q):
        ab = b - a
        t = np.clip(np.dot(center - a, ab) / np.dot(ab, ab), 0.0, 1.0)
        best = min(best, float(np.linalg.norm(center - (a + t * ab))))
    return best - RADIUS - radius


def obstacle_cases(robot, count, seed):
    """(T, centre, radius): the free solve's forearm inside the sphere, the generating q 5 cm clear."""
    cases = []
    for q_gen in random_configurations(robot, 40 * count, seed=seed):
        T = robot.fk(q_gen)
        free = directik.solve(robot, T, **BUDGET)
        if not free.success or np.max(np.abs(free.q - q_gen)) < 1e-3:
            continue
        segs = axes(robot, free.q)
        points = [a + t * (b - a) for a, b in segs[1:-1] for t in np.linspace(0, 1, 11)]
        rooms = [clearance_to_sphere(robot, q_gen, p, 0.0) for p in points]
        k = int(np.argmax(rooms))
        radius = min(0.1, rooms[k] - 0.05)
        if radius >= 0.02:
            cases.append((T, points[k], radius, free.q))
        if len(cases) == count:
            break
    return cases


@pytest.fixture(scope="module")
def ur5():
    return capsule_robot("ur5")


@pytest.fixture(scope="module")
def ur5_cases(ur5):
    return obstacle_cases(ur5, 12, seed=31)


def test_a_scene_is_kept_clear_with_the_clearance_and_collided_without_it(ur5, ur5_cases):
    assert len(ur5_cases) == 12
    for T, center, radius, q_free in ur5_cases:
        assert clearance_to_sphere(ur5, q_free, center, radius) < 0  # negative control: the free solve collides
        scene = directik.Scene([directik.Sphere(center, radius)])
        r = directik.solve(ur5, T, scene=scene, clearance=0.02, **BUDGET)
        assert r.success and r.status == Status.Converged
        assert within_tolerance(ur5, T, r.q, 1e-6)
        assert clearance_to_sphere(ur5, r.q, center, radius) >= 0.02 - 1e-9
        assert r.clearance == pytest.approx(clearance_to_sphere(ur5, r.q, center, radius), abs=1e-9)
        assert np.isnan(r.constraint_value)


def test_the_clearance_of_a_far_scene_is_reported_exactly(ur5, ur5_cases):
    # The search checks the clearance capped at 2 cm (a value >= the cap above it); the reported
    # clearance is the exact distance: at the search's last checked point it reuses that query's
    # frames, elsewhere (an objective moved the result) it is computed anew. Checked against the
    # numpy distance: about 10 m, where the capped value would read 0.02. The reported pose
    # errors come from the same query's frames at the search's last checked point (Robot.fk
    # elsewhere): they must equal the free solve's, whose search a far scene does not change.
    for T, center, radius, _ in ur5_cases[:6]:
        far = center + np.array([10.0, 0.0, 0.0])
        scene = directik.Scene([directik.Sphere(far, radius)])
        for objective in ("first", "distance"):
            r = directik.solve(ur5, T, scene=scene, clearance=0.02, objective=objective, **BUDGET)
            assert r.success
            expected = clearance_to_sphere(ur5, r.q, far, radius)
            assert expected > 9.0
            assert r.clearance == pytest.approx(expected, abs=1e-9)
            assert r.clearance == ur5.distance(r.q, scene=scene, self_collision=False)  # the same query, bit for bit
            free = directik.solve(ur5, T, objective=objective, **BUDGET)
            np.testing.assert_array_equal(r.q, free.q)
            assert (r.position_error, r.orientation_error) == (free.position_error, free.orientation_error)
            assert r.evaluations == free.evaluations


def test_a_far_scene_reports_the_free_solves_pose_errors_on_an_arm_with_a_tool():
    # The Panda's flange is 10.7 cm past its last joint frame: the pose read from the clearance
    # query's frames must be the last one (flange with the tool), not the last link's. A far
    # scene does not change the search, so q, counts and errors must be the free solve's, whose
    # errors come from Robot.fk. (Without a tool the last two frames coincide, hence this robot.)
    panda = capsule_robot("panda")
    assert np.linalg.norm(panda.tool[:3, 3]) > 0.1
    rng = np.random.default_rng(8)
    scene = directik.Scene([directik.Sphere([10.0, 0.0, 0.0], 0.1)])
    for _ in range(6):
        T = panda.fk(rng.uniform(panda.lower, panda.upper))
        for objective in ("first", "distance"):
            r = directik.solve(panda, T, scene=scene, clearance=0.02, objective=objective, **BUDGET)
            free = directik.solve(panda, T, objective=objective, **BUDGET)
            assert r.success and r.clearance > 9.0
            np.testing.assert_array_equal(r.q, free.q)
            assert (r.position_error, r.orientation_error) == (free.position_error, free.orientation_error)
            assert r.evaluations == free.evaluations


def test_capsule_links_puts_one_capsule_on_each_link_and_refuses_a_bad_radius(ur5):
    # The distance of a point-sized sphere from every capsule is the numpy distance from the
    # segments of `axes` less RADIUS, on random configurations; a robot without them has none.
    rng = np.random.default_rng(5)
    bare = directik.robots.load("ur5")
    assert bare.distance(np.zeros(6), scene=directik.Scene([directik.Sphere([0.3, 0.2, 0.4], 1e-9)]),
                         self_collision=False) == math.inf  # control: no geometry before
    for q in random_configurations(ur5, 5, seed=9):
        p = rng.uniform(-0.5, 0.5, 3)
        scene = directik.Scene([directik.Sphere(p, 1e-9)])
        assert ur5.distance(q, scene=scene, self_collision=False) == pytest.approx(
            clearance_to_sphere(ur5, q, p, 1e-9), abs=1e-9)
    for bad in (0.0, -0.01, math.inf, math.nan):
        with pytest.raises(ValueError, match="radius"):
            directik.collision.capsule_links(bare, bad)


def test_a_target_reached_only_in_collision_says_so(ur5):
    q = np.array([0.4, -2.2, -1.6, -0.9, 1.2, 0.3])
    T = ur5.fk(q)
    wrist = ur5.link_frames(q)[5][:3, 3]  # every solution puts its wrist here (a spherical wrist)
    scene = directik.Scene([directik.Sphere(wrist, 0.05)])
    r = directik.solve(ur5, T, scene=scene, tolerance=1e-6, max_time=math.inf, max_evaluations=100_000)
    assert r.status == Status.InCollision and not r.success
    assert within_tolerance(ur5, T, r.q, 1e-6)  # reached
    assert r.clearance < 0 and r.clearance == pytest.approx(ur5.distance(r.q, scene=scene, self_collision=False))
    assert "collision" in Status.InCollision.__doc__


def test_every_entry_point_takes_the_scene(ur5, ur5_cases):
    T, center, radius, _ = ur5_cases[0]
    scene = directik.Scene([directik.Sphere(center, radius)])
    Ts = np.array([c[0] for c in ur5_cases[:4]])
    batch = directik.solve_batch(ur5, Ts, threads=2, scene=scene, clearance=0.02, **BUDGET)
    for q, ok in zip(batch.q, batch.success):
        assert not ok or clearance_to_sphere(ur5, q, center, radius) >= 0.02 - 1e-9
    assert batch.success[0]
    path = directik.solve_path(ur5, np.repeat(T[None], 3, axis=0), scene=scene, clearance=0.02, **BUDGET)
    assert path.success.all()
    for q in path.q:
        assert clearance_to_sphere(ur5, q, center, radius) >= 0.02 - 1e-9
    solver = directik.Solver(ur5, scene=scene, clearance=0.02, **BUDGET)
    assert solver.options.scene is not None and solver.options.clearance == 0.02
    opts = pickle.loads(pickle.dumps(solver.options))  # to a worker: the scene travels
    assert repr(opts.scene) == repr(scene)


def test_reachability_map_with_a_scene_records_it_and_saves(ur5, tmp_path):
    wall = directik.Scene([directik.HalfSpace([1.0, 0.0, 0.0], 0.3)])  # obstacle: x < 0.3
    free = directik.reachability_map(ur5, resolution=0.25, orientations=2, threads=1)
    walled = directik.reachability_map(ur5, resolution=0.25, orientations=2, threads=1, scene=wall)
    assert walled.reachable.sum() < free.reachable.sum()  # the wall takes cells away
    assert not (walled.reachable & ~free.reachable).any()  # and adds none
    walled.save(tmp_path / "m.npz")
    back = directik.ReachabilityMap.load(tmp_path / "m.npz")
    assert back.solve_options["scene"] == {"scene": [repr(s) for s in wall]}


def _panda_collision():
    for sp in site.getsitepackages():
        share = os.path.join(sp, "cmeel.prefix/share/example-robot-data/robots/panda_description")
        if os.path.isdir(share):
            return directik.Robot.from_urdf(os.path.join(share, "urdf", "panda_collision.urdf"), "panda_link0",
                                            "panda_link8", srdf=os.path.join(share, "srdf", "panda.srdf"))
    pytest.skip("example-robot-data is not installed")


def test_self_collision_results_are_free_of_self_collision():
    robot = _panda_collision()
    qs = [q for q in random_configurations(robot, 300, seed=5) if not robot.in_collision(q, self_collision=True)][:20]
    for q in qs:
        T = robot.fk(q)
        r = directik.solve(robot, T, self_collision=True, **BUDGET)
        assert r.success and within_tolerance(robot, T, r.q, 1e-6)
        assert not robot.in_collision(r.q, self_collision=True)
        assert r.clearance == pytest.approx(robot.distance(r.q, self_collision=True), abs=1e-12)


def test_solve_all_returns_the_solutions_clear_of_the_scene(ur5, ur5_cases):
    T, center, radius, q_free = ur5_cases[0]
    scene = directik.Scene([directik.Sphere(center, radius)])
    every = directik.solve_all(ur5, T, max_time=5.0)
    clear = directik.solve_all(ur5, T, max_time=5.0, scene=scene, clearance=0.02)
    expected = [q for q in every if clearance_to_sphere(ur5, q, center, radius) >= 0.02]
    assert 0 < len(clear) < len(every)  # the free solution's branch is among those dropped
    assert len(clear) == len(expected)
    for q in clear:
        assert clearance_to_sphere(ur5, q, center, radius) >= 0.02 - 1e-9
    held = directik.solve_all(ur5, T, max_time=5.0, constraints=[lambda q: q[0]])
    assert all(q[0] >= 0 for q in held) and len(held) == sum(q[0] >= 0 for q in every)
