"""Pose input: `directik.pose` against independent constructions (Rodrigues' formula, rotations
multiplied out by hand, scipy where installed, a URDF origin read by the URDF loader), float32
poses accepted everywhere a pose is taken (projected onto SO(3)), larger defects refused with a
message naming `directik.orthonormalize`, and that helper against the polar decomposition."""

import numpy as np
import pytest

import directik
from conftest import random_configurations
from directik import InvalidArgumentError


def rot_x(a):
    c, s = np.cos(a), np.sin(a)
    return np.array([[1, 0, 0], [0, c, -s], [0, s, c]])


def rot_y(a):
    c, s = np.cos(a), np.sin(a)
    return np.array([[c, 0, s], [0, 1, 0], [-s, 0, c]])


def rot_z(a):
    c, s = np.cos(a), np.sin(a)
    return np.array([[c, -s, 0], [s, c, 0], [0, 0, 1]])


def rodrigues(axis, angle):
    u = np.asarray(axis, float) / np.linalg.norm(axis)
    K = np.array([[0, -u[2], u[1]], [u[2], 0, -u[0]], [-u[1], u[0], 0]])
    return np.eye(3) + np.sin(angle) * K + (1 - np.cos(angle)) * K @ K


def is_rotation(R, tol=1e-14):
    return np.abs(R.T @ R - np.eye(3)).max() <= tol and abs(np.linalg.det(R) - 1) <= tol


CASES = [((1, 0, 0), 0.3), ((0, 1, 0), -1.2), ((0, 0, 1), np.pi), ((1, 2, -3), 2.5), ((-1, 0.5, 0.2), 1e-9)]


@pytest.mark.parametrize("axis,angle", CASES)
def test_quaternion_is_rodrigues_rotation(axis, angle):
    u = np.asarray(axis, float) / np.linalg.norm(axis)
    q = np.concatenate([u * np.sin(angle / 2), [np.cos(angle / 2)]])  # x y z w
    T = directik.pose([0.1, -0.2, 0.3], quat_xyzw=q)
    assert T.dtype == np.float64 and T.shape == (4, 4)
    np.testing.assert_allclose(T[:3, :3], rodrigues(axis, angle), atol=1e-15)
    np.testing.assert_array_equal(T[:3, 3], [0.1, -0.2, 0.3])
    np.testing.assert_array_equal(T[3], [0, 0, 0, 1])
    # q and -q are the same rotation
    np.testing.assert_allclose(directik.pose([0, 0, 0], quat_xyzw=-q)[:3, :3], T[:3, :3], atol=1e-15)


@pytest.mark.parametrize("rpy", [(0.3, 0, 0), (0, -1.2, 0), (0, 0, 2.0), (0.3, -1.2, 2.0), (-2.9, 1.4, -0.7)])
def test_rpy_is_rz_ry_rx(rpy):
    roll, pitch, yaw = rpy
    T = directik.pose([1, 2, 3], rpy=rpy)
    np.testing.assert_allclose(T[:3, :3], rot_z(yaw) @ rot_y(pitch) @ rot_x(roll), atol=1e-15)
    assert is_rotation(T[:3, :3])


def test_against_scipy():
    Rotation = pytest.importorskip("scipy.spatial.transform").Rotation
    rng = np.random.default_rng(3)
    for _ in range(20):
        q = rng.normal(size=4)
        q /= np.linalg.norm(q)
        np.testing.assert_allclose(directik.pose([0, 0, 0], quat_xyzw=q)[:3, :3], Rotation.from_quat(q).as_matrix(),
                                   atol=1e-15)
        rpy = rng.uniform(-np.pi, np.pi, 3)
        # extrinsic x-y-z rotations by roll, pitch, yaw = Rz(yaw) Ry(pitch) Rx(roll)
        np.testing.assert_allclose(directik.pose([0, 0, 0], rpy=rpy)[:3, :3],
                                   Rotation.from_euler("xyz", rpy).as_matrix(), atol=1e-14)


def test_rpy_is_the_urdf_convention(tmp_path):
    """The URDF loader reads <origin rpy> independently: a fixed joint's origin must be pose(rpy=)."""
    xyz, rpy = (0.1, -0.2, 0.35), (0.4, -0.9, 2.2)
    urdf = f"""<robot name="r">
      <link name="base"/><link name="a"/><link name="tip"/>
      <joint name="j1" type="revolute"><parent link="base"/><child link="a"/><axis xyz="0 0 1"/>
        <limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
      <joint name="f" type="fixed"><parent link="a"/><child link="tip"/>
        <origin xyz="{xyz[0]} {xyz[1]} {xyz[2]}" rpy="{rpy[0]} {rpy[1]} {rpy[2]}"/></joint>
    </robot>"""
    path = tmp_path / "r.urdf"
    path.write_text(urdf)
    robot = directik.Robot.from_urdf(str(path), "base", "tip")
    np.testing.assert_allclose(robot.fk(np.zeros(1)), directik.pose(xyz, rpy=rpy), atol=1e-15)


def test_exactly_one_rotation_form():
    with pytest.raises(TypeError, match="exactly one of quat_xyzw=, rpy=, rotation=; got none"):
        directik.pose([0, 0, 0])
    with pytest.raises(TypeError, match="got quat_xyzw, rpy"):
        directik.pose([0, 0, 0], quat_xyzw=[0, 0, 0, 1], rpy=[0, 0, 0])


def test_bad_pose_arguments():
    with pytest.raises(InvalidArgumentError, match=r"position: expected shape \(3,\), got \(2,\)"):
        directik.pose([0, 0], rpy=[0, 0, 0])
    with pytest.raises(InvalidArgumentError, match="rpy: expected finite values"):
        directik.pose([0, 0, 0], rpy=[0, np.nan, 0])
    with pytest.raises(InvalidArgumentError, match=r"expected a unit quaternion .* got \|q\| = 2"):
        directik.pose([0, 0, 0], quat_xyzw=[0, 0, 0, 2])
    with pytest.raises(InvalidArgumentError, match=r"rotation: expected shape \(3, 3\), got \(4, 4\)"):
        directik.pose([0, 0, 0], rotation=np.eye(4))
    with pytest.raises(InvalidArgumentError, match=r"expected a proper rotation \(det = \+1\)"):
        directik.pose([0, 0, 0], rotation=np.diag([1.0, 1.0, -1.0]))


def test_quaternion_norm_tolerance():
    q = np.array([0.1, 0.2, 0.3, 0.9])
    q /= np.linalg.norm(q)
    R = directik.pose([0, 0, 0], quat_xyzw=q)[:3, :3]
    np.testing.assert_allclose(directik.pose([0, 0, 0], quat_xyzw=q * (1 + 5e-7))[:3, :3], R, atol=1e-15)
    with pytest.raises(InvalidArgumentError, match="unit quaternion"):
        directik.pose([0, 0, 0], quat_xyzw=q * (1 + 2e-6))


# ------------------------------------------------------------------ float32 and drifted poses
def _float32_case(robot, seed):
    q = random_configurations(robot, 1, seed=seed)[0]
    T = robot.fk(q)
    T32 = T.astype(np.float32)
    defect = np.abs(T32[:3, :3].astype(float).T @ T32[:3, :3].astype(float) - np.eye(3)).max()
    return T, T32, defect


def test_float32_defect_is_within_the_tolerance():
    robot = directik.robots.load("ur5")
    defects = [_float32_case(robot, s)[2] for s in range(50)]
    assert 1e-8 < max(defects) < directik.ROTATION_TOLERANCE  # real float32 error, below 1e-6
    assert directik.ROTATION_TOLERANCE == 1e-6


def test_float32_pose_accepted_everywhere_and_projected():
    robot = directik.robots.load("ur5")
    T, T32, defect = _float32_case(robot, 1)
    assert defect > 1e-9  # the old tolerance refused this
    P = directik.pose(T32[:3, 3], rotation=T32[:3, :3])
    assert is_rotation(P[:3, :3], 1e-14)  # orthonormal to round-off (the core keeps such blocks as given)
    np.testing.assert_allclose(P, T, atol=1e-6)
    # the projection is the nearest rotation: the polar factor M (M^T M)^(-1/2), by eigh
    M = T32[:3, :3].astype(float)
    w, V = np.linalg.eigh(M.T @ M)
    np.testing.assert_allclose(P[:3, :3], M @ V @ np.diag(w ** -0.5) @ V.T, atol=1e-14)

    opts = dict(tolerance=1e-10, max_time=2.0)
    ref = directik.solve(robot, P, **opts)  # a float64 rotation: the reference
    res = directik.solve(robot, T32, **opts)
    assert res.success and ref.success
    np.testing.assert_array_equal(res.q, ref.q)  # the float32 pose was solved as its projection
    np.testing.assert_array_equal(directik.Solver(robot, **opts).solve(T32).q, ref.q)
    np.testing.assert_array_equal(directik.solve_batch(robot, np.stack([T32, T32]), **opts).q[1], ref.q)
    path = directik.solve_path(robot, T32[None], robot.mid_configuration(), **opts)
    np.testing.assert_array_equal(path.q[0], ref.q)
    solver = directik.Solver(robot)
    assert solver.error_at(T32, ref.q) == solver.error_at(P, ref.q)
    # a robot's base and tool transforms take float32 too
    rows = [(0, 0, 0.3, 0, "R"), (0.4, 0, 0, 0, "R")]
    arm = directik.Robot.from_modified_dh(rows, base=T32, tool=T32)
    np.testing.assert_allclose(arm.base, P, atol=0)
    np.testing.assert_allclose(arm.tool, P, atol=0)


def test_defect_above_the_tolerance_is_refused_naming_the_helper():
    robot = directik.robots.load("puma560")
    T = robot.fk(robot.mid_configuration())
    drifted = T.copy()
    drifted[:3, :3] *= 1 + 2e-6  # defect 4e-6
    kept = T.copy()
    kept[:3, :3] *= 1 + 2e-7  # defect 4e-7: accepted
    assert directik.solve(robot, kept).success
    for call in (lambda M: directik.solve(robot, M), lambda M: directik.solve_batch(robot, M[None]),
                 lambda M: directik.pose(M[:3, 3], rotation=M[:3, :3])):
        with pytest.raises(InvalidArgumentError, match=r"orthonormal rotation block .* directik\.orthonormalize\(T\)"):
            call(drifted)
    repaired = directik.orthonormalize(drifted)
    assert is_rotation(repaired[:3, :3], 1e-14)
    np.testing.assert_allclose(repaired, T, atol=1e-15)  # a scaled rotation projects back onto itself
    assert directik.solve(robot, repaired).success


def test_orthonormalize_is_the_polar_factor():
    rng = np.random.default_rng(5)
    for _ in range(10):
        R0 = rodrigues(rng.normal(size=3), rng.uniform(-3, 3))
        M = R0 + 0.05 * rng.normal(size=(3, 3))
        w, V = np.linalg.eigh(M.T @ M)
        polar = M @ V @ np.diag(w ** -0.5) @ V.T
        R = directik.orthonormalize(M)
        assert is_rotation(R, 1e-14)
        np.testing.assert_allclose(R, polar, atol=1e-13)
        # nearest in the Frobenius norm: no random rotation near it is closer
        for _ in range(5):
            other = R @ rodrigues(rng.normal(size=3), 0.01)
            assert np.linalg.norm(M - R) < np.linalg.norm(M - other)
    stack = np.stack([np.eye(4) * 1.01, np.eye(4)])
    stack[:, 3, 3] = 1.0
    out = directik.orthonormalize(stack)
    assert out.shape == (2, 4, 4)
    np.testing.assert_allclose(out, np.stack([np.eye(4)] * 2), atol=1e-15)


def test_orthonormalize_refuses_what_has_no_nearby_rotation():
    with pytest.raises(InvalidArgumentError, match=r"expected a proper rotation \(det = \+1\), got det = -1"):
        directik.orthonormalize(np.diag([1.0, -1.0, 1.0]))
    with pytest.raises(InvalidArgumentError, match="proper rotation"):
        directik.orthonormalize(np.zeros((3, 3)))
    bad = np.eye(4)
    bad[3, 0] = 0.5
    with pytest.raises(InvalidArgumentError, match=r"expected last row \[0 0 0 1\]"):
        directik.orthonormalize(bad)
    with pytest.raises(InvalidArgumentError, match=r"expected shape \(\.\.\., 4, 4\) or \(\.\.\., 3, 3\)"):
        directik.orthonormalize(np.eye(2))
