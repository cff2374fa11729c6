"""Reachability maps: orientation sampling, the reach bound, determinism over threads and
chunks, a real dask.distributed LocalCluster giving the same map as local, the .npz format,
the PNG slice, and the forward-kinematics check of what the map calls reachable."""

import math
import os

import numpy as np
import pytest

import directik
from conftest import random_configurations
from directik import InvalidArgumentError
from directik.reach import ReachabilityMap, approach_directions, orientation_frames, reach_sphere

SMALL = dict(resolution=0.25, orientations=6)


@pytest.fixture(scope="module")
def local_map(ur5):
    return directik.reachability_map(ur5, threads=2, **SMALL)


@pytest.mark.parametrize("K", [1, 7, 32, 200])
def test_approach_directions_are_even_on_the_sphere(K):
    d = approach_directions(K)
    assert d.shape == (K, 3)
    np.testing.assert_allclose(np.linalg.norm(d, axis=1), 1.0, atol=1e-15)
    if K >= 7:
        assert np.linalg.norm(d.mean(axis=0)) < 1.0 / K  # balanced
        # Even: the largest empty cap is small. Every point of a dense reference sampling has
        # a direction within an angle ~ 4 / sqrt(K) (the spacing of K even points is ~ 3.5 / sqrt(K)).
        ref = np.random.default_rng(0).normal(size=(5000, 3))
        ref /= np.linalg.norm(ref, axis=1, keepdims=True)
        worst = np.arccos(np.clip((ref @ d.T).max(axis=1), -1, 1)).max()
        assert worst < 4.0 / math.sqrt(K)
    np.testing.assert_array_equal(d, approach_directions(K))  # deterministic
    R = orientation_frames(K)
    np.testing.assert_allclose(R @ R.transpose(0, 2, 1), np.broadcast_to(np.eye(3), R.shape), atol=1e-14)
    np.testing.assert_allclose(np.linalg.det(R), 1.0, atol=1e-14)
    np.testing.assert_array_equal(R[:, :, 2], d)
    with pytest.raises(InvalidArgumentError, match="orientations: expected an integer >= 1, got 0"):
        approach_directions(0)


@pytest.mark.parametrize("name", directik.robots.names())
def test_reach_sphere_contains_every_flange_position(name):
    robot = directik.robots.load(name)
    centre, radius = reach_sphere(robot)
    p = robot.fk(random_configurations(robot, 3000, seed=1))[:, :3, 3]
    assert np.linalg.norm(p - centre, axis=1).max() <= radius + 1e-12


def test_reach_sphere_refuses_an_unlimited_prismatic_joint():
    arm = directik.Robot.from_modified_dh([(0, 0, 0, 0, "R"), (0.3, 0, 0, 0, "P")])
    with pytest.raises(InvalidArgumentError, match="expected finite prismatic limits"):
        reach_sphere(arm)


def test_map_layout_and_what_it_calls_reachable(ur5, local_map):
    m = local_map
    X, Y, Z, K = m.shape
    assert K == 6 and m.index.shape == (X, Y, Z) and m.centers.shape == (X, Y, Z, 3)
    centre, radius = reach_sphere(ur5)
    # The grid covers the reach sphere and nothing beyond it is solved or reachable.
    assert np.all(m.origin <= centre - radius + 1e-12) and np.all(m.origin + np.array(m.shape[:3]) * m.resolution >= centre + radius - 1e-12)
    outside = np.linalg.norm(m.centers - centre, axis=-1) > radius
    assert not m.solved[outside].any() and not m.reachable[outside].any()
    assert 0.05 < m.index.mean() < 0.9
    # Every pose called reachable is: solving it again gives a q whose FK is that pose
    # (voxel centre, orientation k), i.e. the map's bookkeeping matches the poses it names.
    rng = np.random.default_rng(0)
    hits = np.argwhere(m.reachable)
    for i, j, k, o in hits[rng.choice(len(hits), 15, replace=False)]:
        T = np.eye(4)
        T[:3, :3] = m.rotations[o]
        T[:3, 3] = m.centers[i, j, k]
        res = directik.solve(ur5, T, **directik.reach.MAP_SOLVE_OPTIONS)
        assert res.success
        F = ur5.fk(res.q)
        assert np.abs(F[:3, 3] - m.centers[i, j, k]).max() < 1e-5 and np.abs(F[:3, 2] - m.directions[o]).max() < 1e-4
    # And a pose called unreachable that lies far outside the arm's reach really is far.
    misses = np.argwhere(~m.reachable.any(axis=-1) & m.solved)
    far = np.linalg.norm(m.centers[tuple(misses.T)] - centre, axis=1)
    assert far.size and far.max() > 0.85  # the UR5's reach is about 0.85 m from the shoulder


def test_map_is_identical_over_threads_and_chunks(ur5, local_map):
    again = directik.reachability_map(ur5, threads=1, chunk_size=7, **SMALL)
    np.testing.assert_array_equal(again.reachable, local_map.reachable)
    np.testing.assert_array_equal(again.solved, local_map.solved)


def _count_robot_loads(dask_worker):
    # Count every Robot unpickled in this worker process (the scattered copy, and any copy that
    # travelled with a task): the count, not what the worker still holds once the map's futures
    # are released, shows how often the robot crossed the wire.
    import directik as worker_directik

    original = worker_directik.Robot.__setstate__
    dask_worker.robot_loads = 0

    def counting(self, state):
        dask_worker.robot_loads += 1
        original(self, state)

    worker_directik.Robot.__setstate__ = counting


def _robot_loads(dask_worker):
    return dask_worker.robot_loads


def test_map_on_a_dask_local_cluster_equals_the_local_map(ur5, local_map):
    distributed = pytest.importorskip("distributed")
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None) as cluster, \
            distributed.Client(cluster) as client:
        client.run(_count_robot_loads)
        remote = directik.reachability_map(ur5, client=client, chunk_size=40, **SMALL)
        loads = client.run(_robot_loads)
        # Negative control: the same robot sent with each task arrives once per task.
        client.run(_count_robot_loads)
        client.gather(client.map(lambda r, i: r.dof, [ur5] * 6, range(6), pure=False))
        per_task = client.run(_robot_loads)
    np.testing.assert_array_equal(remote.reachable, local_map.reachable)
    np.testing.assert_array_equal(remote.solved, local_map.solved)
    # The robot was scattered once to each worker: each unpickled it exactly once.
    assert sorted(loads.values()) == [1, 1]
    assert sum(per_task.values()) >= 6


def test_save_load_round_trip_and_format(tmp_path, local_map):
    path = tmp_path / "map.npz"
    local_map.save(path)
    back = ReachabilityMap.load(path)
    for name in ("reachable", "solved", "origin", "rotations"):
        np.testing.assert_array_equal(getattr(back, name), getattr(local_map, name))
    assert back.resolution == local_map.resolution and back.robot_name == "ur5"
    assert back.solve_options == {"max_time": "inf", "max_restarts": 10, "rng_seed": 0, "tolerance": 1e-05}
    with np.load(path) as f:  # the documented layout: one bit per pose
        assert f["reachable_bits"].dtype == np.uint8
        assert f["reachable_bits"].size == math.ceil(local_map.reachable.size / 8)
    np.savez(tmp_path / "other.npz", format=np.array("something-else"))
    with pytest.raises(InvalidArgumentError, match="expected a directik-reachability-map file"):
        ReachabilityMap.load(tmp_path / "other.npz")


def test_maps_with_numpy_option_values_save_and_load(tmp_path, ur5, local_map):
    # a map computed with numpy option values records them as the solver held them
    m = directik.reachability_map(ur5, resolution=0.5, orientations=1, rng_seed=np.int64(3),
                                  tolerance=np.float64(1e-5), max_restarts=np.int32(2))
    m.save(tmp_path / "numpy.npz")
    back = ReachabilityMap.load(tmp_path / "numpy.npz")
    assert back.solve_options == {"max_time": "inf", "max_restarts": 2, "rng_seed": 3, "tolerance": 1e-05}
    np.testing.assert_array_equal(back.reachable, m.reachable)
    # a map whose options were set by hand: numpy scalars and arrays become numbers and lists
    import dataclasses

    hand = dataclasses.replace(local_map, solve_options={"rng_seed": np.int64(3), "w": np.array([1.0, 2.0])})
    hand.save(tmp_path / "hand.npz")
    assert ReachabilityMap.load(tmp_path / "hand.npz").solve_options == {"rng_seed": 3, "w": [1.0, 2.0]}


def test_save_is_atomic(tmp_path, local_map, monkeypatch):
    import dataclasses

    path = tmp_path / "map.npz"
    local_map.save(path)
    before = path.read_bytes()
    # an option JSON cannot hold: refused before anything is written
    bad = dataclasses.replace(local_map, solve_options={"x": object()})
    with pytest.raises(InvalidArgumentError, match="solve_options: expected values JSON can hold"):
        bad.save(path)
    assert path.read_bytes() == before

    def fails_midway(file, **arrays):  # a disk that fills up after a few bytes
        (open(file, "wb") if isinstance(file, (str, os.PathLike)) else file).write(b"partial")
        raise OSError("No space left on device")

    monkeypatch.setattr(np, "savez_compressed", fails_midway)
    with pytest.raises(OSError, match="No space left"):
        local_map.save(path)
    assert path.read_bytes() == before  # the earlier map is intact
    assert sorted(p.name for p in tmp_path.iterdir()) == ["map.npz"]  # no temporary file left
    monkeypatch.undo()
    # negative control: a successful save does replace the file
    dataclasses.replace(local_map, robot_name="other").save(path)
    assert path.read_bytes() != before and ReachabilityMap.load(path).robot_name == "other"


def _tampered(tmp_path, local_map, **changes):
    path = tmp_path / "map.npz"
    local_map.save(path)
    with np.load(path) as f:
        arrays = {k: f[k] for k in f.files}
    arrays.update(changes)
    for k in [k for k, v in changes.items() if v is None]:
        del arrays[k]
    out = tmp_path / "tampered.npz"
    np.savez(out, **arrays)
    return out


def test_load_validates_the_file_against_its_shape(tmp_path, local_map):
    X, Y, Z, K = local_map.shape
    bits = np.packbits(local_map.reachable.ravel())
    cases = {
        "reachable_bits: expected": dict(reachable_bits=bits[:-1]),  # truncated: would load zero-padded
        "solved_bits: expected": dict(solved_bits=np.zeros(0, np.uint8)),
        "shape: expected 4 integers >= 1": dict(shape=np.array([X, Y, Z, 0])),  # K = 0
        "shape: expected 4 integers": dict(shape=np.array([X, Y, Z])),
        "rotations": dict(rotations=np.zeros((K + 1, 3, 3))),
        "cannot be read .*KeyError": dict(origin=None),  # an entry missing
    }
    for message, change in cases.items():
        path = _tampered(tmp_path, local_map, **change)
        with pytest.raises(InvalidArgumentError, match=f"tampered.npz: .*{message}"):
            ReachabilityMap.load(path)
    (tmp_path / "junk.npz").write_bytes(b"PK\x03\x04 not really a zip")
    with pytest.raises(InvalidArgumentError, match="junk.npz: expected a directik-reachability-map file, got one that"):
        ReachabilityMap.load(tmp_path / "junk.npz")
    # negative control: the untampered archive, rewritten the same way, loads
    back = ReachabilityMap.load(_tampered(tmp_path, local_map))
    np.testing.assert_array_equal(back.reachable, local_map.reachable)


def test_plot_writes_a_png_slice(tmp_path, local_map):
    pytest.importorskip("matplotlib")
    z = local_map.plot(tmp_path / "slice.png", z=0.1)
    assert (tmp_path / "slice.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert abs(z - 0.1) <= local_map.resolution / 2
    with pytest.raises(InvalidArgumentError, match="z: expected a height within"):
        local_map.plot(tmp_path / "bad.png", z=50.0)


def test_bad_map_arguments(ur5):
    with pytest.raises(InvalidArgumentError, match="resolution: expected a finite value > 0 m, got 0"):
        directik.reachability_map(ur5, resolution=0)
    with pytest.raises(InvalidArgumentError, match="extent: expected"):
        directik.reachability_map(ur5, extent=[(0, 1), (0, 1)])
    with pytest.raises(InvalidArgumentError, match="unknown option 'no_such'"):
        directik.reachability_map(ur5, no_such=1)
    with pytest.raises(TypeError, match="expected a directik.Robot"):
        directik.reachability_map("ur5")


def test_forward_sampled_map_finds_the_workspace(ur5, local_map):
    from directik.reach import sampled_reachability_map

    s = sampled_reachability_map(ur5, samples=100_000, **SMALL)
    assert s.shape == local_map.shape
    np.testing.assert_array_equal(s.origin, local_map.origin)
    np.testing.assert_array_equal(s.rotations, local_map.rotations)
    # Every mark is a pose the arm reached by FK, so its voxel touches the reach sphere ...
    centre, radius = reach_sphere(ur5)
    marked = np.linalg.norm(s.centers[s.reachable.any(axis=-1)] - centre, axis=-1)
    assert marked.max() <= radius + math.sqrt(3) / 2 * s.resolution
    # ... and nearly every pose IK reaches has a sampled neighbour (same voxel, nearest direction).
    covered = (s.reachable & local_map.reachable).sum() / local_map.reachable.sum()
    assert covered > 0.95
    with pytest.raises(InvalidArgumentError, match="samples: expected an integer >= 1, got 0"):
        sampled_reachability_map(ur5, samples=0)


def test_map_repr_is_a_summary():
    robot = directik.robots.load("planar3r")
    m = directik.reachability_map(robot, resolution=0.5, orientations=2)
    text = repr(m)
    X, Y, Z, K = m.shape
    assert text.startswith(f"ReachabilityMap('{m.robot_name}', {X}x{Y}x{Z} voxels of 50 cm x {K} orientations"), text
    assert "\n" not in text and len(text) < 250, text
