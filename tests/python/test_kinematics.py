"""Forward kinematics, Jacobian and J̇q̇ against independent references: the shared
reference data (rtb + Pinocchio cross-checked), URDF chains, central differences and a
second DH convention."""

import numpy as np
import pytest

import directik
from conftest import DATA, random_configurations, reference


@pytest.mark.parametrize("name", ["puma560", "panda"])
def test_matches_reference_data(name):
    robot = directik.robots.load(name)
    for s in reference(name)["samples"]:
        q, qd = np.array(s["q"]), np.array(s["qd"])
        np.testing.assert_allclose(robot.fk(q), s["flange_pose"], rtol=0, atol=1e-10)
        np.testing.assert_allclose(robot.jacobian(q), s["J"], rtol=0, atol=1e-10)
        np.testing.assert_allclose(robot.jdot_qd(q, qd), s["Jdot_qd"], rtol=0, atol=1e-10)


@pytest.mark.parametrize(
    "name, urdf, base_link, tip_link, world_from_dh",
    [
        ("ur5", "ur5_robot.urdf", "base_link", "tool0", np.diag([-1.0, -1.0, 1.0, 1.0])),  # RotZ(pi)
        ("panda", "panda.urdf", "panda_link0", "panda_link8", np.eye(4)),
    ],
)
def test_urdf_chain_matches_dh_table(name, urdf, base_link, tip_link, world_from_dh):
    dh = directik.robots.load(name)
    ur = directik.Robot.from_urdf(DATA / "urdf" / urdf, base_link, tip_link)
    assert ur.dof == dh.dof
    qs = random_configurations(dh, 200, seed=1)
    np.testing.assert_allclose(ur.fk(qs), world_from_dh @ dh.fk(qs), rtol=0, atol=1e-9)
    np.testing.assert_allclose(ur.lower, dh.lower, atol=1e-9)
    np.testing.assert_allclose(ur.upper, dh.upper, atol=1e-9)


def test_urdf_inertials_are_read():
    import xml.etree.ElementTree as ET

    ur = directik.Robot.from_urdf(DATA / "urdf" / "panda.urdf", "panda_link0", "panda_link8")
    assert ur.has_inertias
    # Every link after the base (moving or fixed to a moving one) contributes its mass once.
    root = ET.parse(DATA / "urdf" / "panda.urdf").getroot()
    chain = [f"panda_link{i}" for i in range(1, 9)]
    masses = {l.get("name"): float(l.find("inertial/mass").get("value")) for l in root.findall("link")
              if l.find("inertial") is not None}
    expected = sum(masses.get(name, 0.0) for name in chain)
    assert expected > 0
    assert sum(I.mass for I in ur.inertias) == pytest.approx(expected, rel=1e-12)


def _skew_to_vec(W):
    return np.array([W[2, 1], W[0, 2], W[1, 0]])


def test_jacobian_matches_central_differences(robot):
    eps = 1e-6
    for q in random_configurations(robot, 5, seed=2):
        J = robot.jacobian(q)
        T0 = robot.fk(q)
        for i in range(robot.dof):
            dq = np.zeros(robot.dof)
            dq[i] = eps
            Tp, Tm = robot.fk(q + dq), robot.fk(q - dq)
            v = (Tp[:3, 3] - Tm[:3, 3]) / (2 * eps)
            w = _skew_to_vec((Tp[:3, :3] - Tm[:3, :3]) / (2 * eps) @ T0[:3, :3].T)
            np.testing.assert_allclose(J[:3, i], v, atol=1e-8)
            np.testing.assert_allclose(J[3:, i], w, atol=1e-8)


def test_jdot_qd_matches_central_differences(robot):
    eps = 1e-6
    rng = np.random.default_rng(3)
    for q in random_configurations(robot, 5, seed=4):
        qd = rng.normal(size=robot.dof)
        fd = (robot.jacobian(q + eps * qd) - robot.jacobian(q - eps * qd)) @ qd / (2 * eps)
        np.testing.assert_allclose(robot.jdot_qd(q, qd), fd, atol=1e-6)


def _rot_x(a):
    c, s = np.cos(a), np.sin(a)
    return np.array([[1, 0, 0, 0], [0, c, -s, 0], [0, s, c, 0], [0, 0, 0, 1.0]])


def _trans(x, y, z):
    T = np.eye(4)
    T[:3, 3] = (x, y, z)
    return T


def test_standard_and_modified_dh_agree():
    # A 6-joint chain with a prismatic joint, written in standard DH and converted by hand
    # to modified DH (a_{i-1}, alpha_{i-1} move one row down; the last row's a, alpha go to the tool).
    sdh = [
        (0.1, np.pi / 2, 0.4, 0.0, "R"),
        (0.5, 0.0, 0.05, -np.pi / 2, "R"),
        (0.0, -np.pi / 2, 0.2, 0.0, "P"),
        (0.0, np.pi / 2, 0.45, 0.3, "R"),
        (0.02, -np.pi / 2, 0.0, 0.0, "R"),
        (0.0, 0.0, 0.08, 0.0, "R"),
    ]
    mdh = []
    prev_a, prev_alpha = 0.0, 0.0
    for a, alpha, d, off, kind in sdh:
        mdh.append((prev_a, prev_alpha, d, off, kind))
        prev_a, prev_alpha = a, alpha
    tool = np.eye(4)
    tool[:3, 3] = (0.0, 0.0, 0.1)
    lower, upper = np.full(6, -np.pi), np.full(6, np.pi)
    std = directik.Robot.from_standard_dh(sdh, lower, upper, tool=tool)
    mod = directik.Robot.from_modified_dh(mdh, lower, upper, tool=_trans(prev_a, 0, 0) @ _rot_x(prev_alpha) @ tool)
    qs = random_configurations(std, 100, seed=5)
    np.testing.assert_allclose(std.fk(qs), mod.fk(qs), atol=1e-12)


def test_standard_dh_matches_textbook_product():
    # Independent reference: the product of RotZ(theta) TransZ(d) TransX(a) RotX(alpha).
    rows = [(0.3, -np.pi / 2, 0.2, 0.1, "R"), (0.25, 0.0, 0.0, 0.0, "R"), (0.0, np.pi / 2, 0.1, 0.0, "P")]
    robot = directik.Robot.from_standard_dh(rows)
    q = np.array([0.4, -1.1, 0.3])
    T = np.eye(4)
    for (a, alpha, d, off, kind), qi in zip(rows, q):
        theta = off + (qi if kind == "R" else 0.0)
        dd = d + (qi if kind == "P" else 0.0)
        c, s = np.cos(theta), np.sin(theta)
        Rz = np.array([[c, -s, 0, 0], [s, c, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1.0]])
        T = T @ Rz @ _trans(0, 0, dd) @ _trans(a, 0, 0) @ _rot_x(alpha)
    np.testing.assert_allclose(robot.fk(q), T, atol=1e-14)


def test_batch_fk_equals_single_calls(robot):
    qs = random_configurations(robot, 20, seed=6)
    batch = robot.fk(qs)
    assert batch.shape == (20, 4, 4)
    for q, T in zip(qs, batch):
        np.testing.assert_array_equal(robot.fk(q), T)


def test_link_frames_end_at_flange_and_carry_joint_axes(robot):
    q = random_configurations(robot, 1, seed=7)[0]
    frames = robot.link_frames(q)
    assert frames.shape == (robot.dof + 2, 4, 4)
    np.testing.assert_allclose(frames[0], robot.base)
    np.testing.assert_allclose(frames[-1], robot.fk(q), atol=1e-14)
    J = robot.jacobian(q)
    for i, kind in enumerate(robot.joint_types):
        axis = J[3:, i] if kind == directik.JointType.Revolute else J[:3, i]
        np.testing.assert_allclose(frames[i + 1][:3, 2], axis, atol=1e-12)


def test_bundled_models_match_shared_tables(robot):
    # The package's own files encode the same facts as the verified tables in tests/data.
    table = directik.Robot.from_file(DATA / "robots" / f"{robot.name}.json")
    qs = random_configurations(robot, 20, seed=8)
    np.testing.assert_allclose(robot.fk(qs), table.fk(qs), atol=1e-15)
    np.testing.assert_array_equal(robot.lower, table.lower)
    np.testing.assert_array_equal(robot.upper, table.upper)


ODD_URDF = """<robot name="odd">
  <link name="world"/><link name="l1"/><link name="l2"/><link name="l2b">
    <inertial><origin xyz="0.1 0 0" rpy="0 0 0"/><mass value="2"/>
      <inertia ixx="0.1" ixy="0" ixz="0" iyy="0.2" iyz="0" izz="0.3"/></inertial></link>
  <link name="l3"/><link name="tip"/>
  <joint name="j1" type="continuous"><parent link="world"/><child link="l1"/>
    <origin xyz="0 0 0.3" rpy="0.1 0.2 0.3"/><axis xyz="0 1 0"/></joint>
  <joint name="j2" type="revolute"><parent link="l1"/><child link="l2"/>
    <origin xyz="0.2 0 0.1" rpy="0 0 0"/><axis xyz="1 1 0"/><limit lower="-2" upper="2" effort="1" velocity="1"/></joint>
  <joint name="fix" type="fixed"><parent link="l2"/><child link="l2b"/><origin xyz="0 0.1 0" rpy="0 1.5707963 0"/></joint>
  <joint name="j3" type="prismatic"><parent link="l2b"/><child link="l3"/>
    <origin xyz="0 0 0.2" rpy="0 0 0"/><axis xyz="1 0 0"/><limit lower="0" upper="0.5" effort="1" velocity="1"/></joint>
  <joint name="tool" type="fixed"><parent link="l3"/><child link="tip"/><origin xyz="0.05 0 0" rpy="3.14159 0 0"/></joint>
</robot>"""


def _rpy(r, p, y):
    def rx(a):
        return _rot_x(a)[:3, :3]

    def ry(a):
        c, s = np.cos(a), np.sin(a)
        return np.array([[c, 0, s], [0, 1, 0], [-s, 0, c]])

    def rz(a):
        c, s = np.cos(a), np.sin(a)
        return np.array([[c, -s, 0], [s, c, 0], [0, 0, 1]])

    return rz(y) @ ry(p) @ rx(r)


def _origin(xyz, rpy):
    T = np.eye(4)
    T[:3, :3] = _rpy(*rpy)
    T[:3, 3] = xyz
    return T


def _axis_angle(axis, angle):
    k = np.asarray(axis, float) / np.linalg.norm(axis)
    K = np.array([[0, -k[2], k[1]], [k[2], 0, -k[0]], [-k[1], k[0], 0]])
    T = np.eye(4)
    T[:3, :3] = np.eye(3) + np.sin(angle) * K + (1 - np.cos(angle)) * K @ K
    return T


def test_urdf_arbitrary_axes_fixed_and_prismatic_joints():
    robot = directik.Robot.from_urdf(ODD_URDF, "world", "tip")
    assert robot.dof == 3
    assert robot.joint_names == ["j1", "j2", "j3"]
    np.testing.assert_array_equal(robot.lower, [-np.inf, -2.0, 0.0])
    np.testing.assert_array_equal(robot.upper, [np.inf, 2.0, 0.5])
    rng = np.random.default_rng(9)
    for _ in range(20):
        q = rng.uniform([-3, -2, 0], [3, 2, 0.5])
        T = (
            _origin((0, 0, 0.3), (0.1, 0.2, 0.3)) @ _axis_angle((0, 1, 0), q[0])
            @ _origin((0.2, 0, 0.1), (0, 0, 0)) @ _axis_angle((1, 1, 0), q[1])
            @ _origin((0, 0.1, 0), (0, 1.5707963, 0))
            @ _origin((0, 0, 0.2), (0, 0, 0)) @ _trans(q[2], 0, 0)
            @ _origin((0.05, 0, 0), (3.14159, 0, 0))
        )
        np.testing.assert_allclose(robot.fk(q), T, atol=1e-12)
    # The inertial of l2b (rigidly fixed to l2) lands on the body moved by joint 2.
    masses = [I.mass for I in robot.inertias]
    assert masses == [0.0, 2.0, 0.0]
    q = np.array([0.3, -0.4, 0.2])
    frames = robot.link_frames(q)
    com_world = frames[2] @ np.append(robot.inertias[1].com, 1.0)
    # Independent: COM = world_T_l2b @ (0.1, 0, 0).
    T_l2b = (
        _origin((0, 0, 0.3), (0.1, 0.2, 0.3)) @ _axis_angle((0, 1, 0), q[0])
        @ _origin((0.2, 0, 0.1), (0, 0, 0)) @ _axis_angle((1, 1, 0), q[1]) @ _origin((0, 0.1, 0), (0, 1.5707963, 0))
    )
    np.testing.assert_allclose(com_world, T_l2b @ np.array([0.1, 0, 0, 1.0]), atol=1e-12)
