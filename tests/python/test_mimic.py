"""Coupled (URDF <mimic>) joints: a mimic joint moves by multiplier * q_master + offset, and the
robot's coordinates are the independent (master) joints. Checked against Pinocchio's mimic models
(buildModelFromUrdf(..., mimic=True): FK, frame Jacobian, RNEA, CRBA), central differences, the
uncoupled chain evaluated at the link values, and IK success read back through FK."""

import importlib.util
import json
import math
import os
import pathlib
import pickle

import warnings

import numpy as np
import pytest

import directik
from directik import InvalidArgumentError

REQUIRED = os.environ.get("CI") == "true" and not os.environ.get("DIRECTIK_SKIP_PEERS")


def _need(module: str):
    if importlib.util.find_spec(module) is None:
        if REQUIRED:
            pytest.fail(f"{module} is required in CI (scripts/test.sh installs it) but missing")
        pytest.skip(f"{module} not installed")


def _inertial(mass, com=(0.01, 0.02, 0.05)):
    return (f'<inertial><origin xyz="{com[0]} {com[1]} {com[2]}" rpy="0.1 0.2 0.3"/><mass value="{mass}"/>'
            f'<inertia ixx="0.02" ixy="0.001" ixz="0.002" iyy="0.03" iyz="0.003" izz="0.04"/></inertial>')


# A chain base -> l4 with an in-chain mimic (j2 follows j1: multiplier -0.5, offset 0.2), a
# prismatic joint and an outside master (j4 follows j0, which hangs off the base on its own
# massless branch; Pinocchio visits the joints in name order and wants a master before its
# mimics); j1 therefore drives two links. Coordinates: j1, j3, j0 (dof 3, 4 links).
COUPLED = f"""<robot name="coupled">
  <link name="base"/>
  <link name="l1">{_inertial(1.5)}</link><link name="l2">{_inertial(1.2)}</link>
  <link name="l3">{_inertial(0.8)}</link><link name="l4">{_inertial(0.5)}</link>
  <link name="lm"/>
  <joint name="j0" type="revolute"><parent link="base"/><child link="lm"/><origin xyz="0 0.5 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/><limit lower="-0.8" upper="0.8" effort="1" velocity="1"/></joint>
  <joint name="j1" type="revolute"><parent link="base"/><child link="l1"/><origin xyz="0 0 0.3" rpy="0 0 0"/>
    <axis xyz="0 0 1"/><limit lower="-2" upper="2" effort="1" velocity="1"/></joint>
  <joint name="j2" type="revolute"><parent link="l1"/><child link="l2"/><origin xyz="0.2 0 0.1" rpy="0.3 0 0"/>
    <axis xyz="0 1 0"/><limit lower="-0.3" upper="0.5" effort="1" velocity="1"/>
    <mimic joint="j1" multiplier="-0.5" offset="0.2"/></joint>
  <joint name="j3" type="prismatic"><parent link="l2"/><child link="l3"/><origin xyz="0 0.1 0.25" rpy="0 0.4 0"/>
    <axis xyz="1 0 1"/><limit lower="-0.1" upper="0.2" effort="1" velocity="1"/></joint>
  <joint name="j4" type="revolute"><parent link="l3"/><child link="l4"/><origin xyz="0.1 0 0.15" rpy="0 0 0.5"/>
    <axis xyz="1 0 0"/><limit lower="-1" upper="1" effort="1" velocity="1"/>
    <mimic joint="j0" multiplier="2" offset="0.1"/></joint>
</robot>"""


@pytest.fixture(scope="module")
def coupled(tmp_path_factory):
    path = tmp_path_factory.mktemp("mimic") / "coupled.urdf"
    path.write_text(COUPLED)
    return path, directik.Robot.from_urdf(path, "base", "l4")


def _pin_model(path):
    import pinocchio as pin

    model = pin.buildModelFromUrdf(str(path), mimic=True)
    return model, model.createData()


def _pin_q(pin, model, robot, q):
    """Pinocchio's configuration with each of the robot's coordinates set (others neutral)."""
    out = pin.neutral(model)
    for name, v in zip(robot.joint_names, q):
        jid = model.getJointId(name)
        i = model.idx_qs[jid]
        if model.nqs[jid] == 2:  # continuous: (cos q, sin q)
            out[i], out[i + 1] = math.cos(v), math.sin(v)
        else:
            out[i] = v
    return out


def _pin_v_index(model, robot):
    return [model.idx_vs[model.getJointId(name)] for name in robot.joint_names]


def _random_q(robot, rng):
    lo = np.where(np.isfinite(robot.lower), robot.lower, -math.pi)
    hi = np.where(np.isfinite(robot.upper), robot.upper, math.pi)
    return rng.uniform(lo, hi)


def test_coordinates_couplings_and_limits(coupled):
    _, robot = coupled
    assert robot.coupled and robot.dof == 3 and len(robot.links) == 4
    assert robot.joint_names == ["j1", "j3", "j0"]
    assert [l.joint_name for l in robot.links] == ["j1", "j2", "j3", "j4"]
    assert robot.couplings == [(0, 1.0, 0.0), (0, -0.5, 0.2), (1, 1.0, 0.0), (2, 2.0, 0.1)]
    assert robot.joint_types == [directik.JointType.Revolute, directik.JointType.Prismatic,
                                 directik.JointType.Revolute]
    # j1: [-2, 2] with j2's [-0.3, 0.5] mapped back through (theta - 0.2) / -0.5 = [-0.6, 1.0];
    # j0: its own [-0.8, 0.8] with j4's [-1, 1] mapped back through (theta - 0.1) / 2 = [-0.55, 0.45].
    np.testing.assert_allclose(robot.lower, [-0.6, -0.1, -0.55], rtol=0, atol=1e-15)
    np.testing.assert_allclose(robot.upper, [1.0, 0.2, 0.45], rtol=0, atol=1e-15)
    assert len(robot.link_frames(robot.mid_configuration())) == len(robot.links) + 2


def test_fk_and_jacobian_match_pinocchio_mimic_model(coupled):
    _need("pinocchio")
    import pinocchio as pin

    path, robot = coupled
    model, data = _pin_model(path)
    assert model.nq == 3  # Pinocchio's mimic model has the same independent coordinates
    tip = model.getFrameId("l4", pin.FrameType.BODY)
    cols = _pin_v_index(model, robot)
    rng = np.random.default_rng(1)
    for _ in range(20):
        q = _random_q(robot, rng)
        qp = _pin_q(pin, model, robot, q)
        pin.framesForwardKinematics(model, data, qp)
        np.testing.assert_allclose(robot.fk(q), data.oMf[tip].homogeneous, rtol=0, atol=1e-12)
        J_pin = pin.computeFrameJacobian(model, data, qp, tip, pin.ReferenceFrame.LOCAL_WORLD_ALIGNED)
        np.testing.assert_allclose(robot.jacobian(q), J_pin[:, cols], rtol=0, atol=1e-12)


def test_jacobian_matches_central_differences(coupled):
    _, robot = coupled
    q = np.array([0.3, 0.05, -0.2])
    J = robot.jacobian(q)
    h = 1e-6
    for c in range(robot.dof):
        dq = np.zeros(robot.dof)
        dq[c] = h
        Tp, Tm = robot.fk(q + dq), robot.fk(q - dq)
        np.testing.assert_allclose(J[:3, c], (Tp[:3, 3] - Tm[:3, 3]) / (2 * h), atol=1e-8)
        W = (Tp[:3, :3] - Tm[:3, :3]) / (2 * h) @ robot.fk(q)[:3, :3].T  # [omega]x
        np.testing.assert_allclose(J[3:, c], [W[2, 1], W[0, 2], W[1, 0]], atol=1e-8)


def test_dynamics_match_pinocchio_rnea_and_crba(coupled):
    _need("pinocchio")
    import pinocchio as pin

    path, robot = coupled
    model, data = _pin_model(path)
    cols = _pin_v_index(model, robot)
    rng = np.random.default_rng(2)
    for _ in range(10):
        q = _random_q(robot, rng)
        qd, qdd = rng.normal(size=3), rng.normal(size=3)
        qp = _pin_q(pin, model, robot, q)
        v, a = np.zeros(model.nv), np.zeros(model.nv)
        v[cols], a[cols] = qd, qdd
        tau = pin.rnea(model, data, qp, v, a)[cols]
        np.testing.assert_allclose(robot.inverse_dynamics(q, qd, qdd), tau, rtol=0, atol=1e-11)
        # CRBA on a fresh Data: on a mimic model it leaves entries of the Data's previous M in place.
        M = pin.crba(model, model.createData(), qp)
        M = np.triu(M) + np.triu(M, 1).T
        np.testing.assert_allclose(robot.mass_matrix(q), M[np.ix_(cols, cols)], rtol=0, atol=1e-11)
        # and Pinocchio's RNEA columns: tau(qdd = e_k) - tau(0) = M e_k.
        zero = pin.rnea(model, data, qp, v, np.zeros(model.nv))[cols]
        for k, col in enumerate(cols):
            e = np.zeros(model.nv)
            e[col] = 1.0
            np.testing.assert_allclose(robot.mass_matrix(q)[:, k], pin.rnea(model, data, qp, v, e)[cols] - zero,
                                       rtol=0, atol=1e-11)
        np.testing.assert_allclose(robot.gravity_torque(q), pin.computeGeneralizedGravity(model, data, qp)[cols],
                                   rtol=0, atol=1e-11)


def test_jdot_qd_and_min_speed_rates_on_coupled_joints(coupled):
    _, robot = coupled
    q, qd = np.array([0.2, 0.1, -0.1]), np.array([0.4, -0.3, 0.7])
    # J̇q̇ against the central difference of J along qd.
    h = 1e-6
    num = (robot.jacobian(q + h * qd) - robot.jacobian(q - h * qd)) / (2 * h) @ qd
    np.testing.assert_allclose(robot.jdot_qd(q, qd), num, atol=1e-7)
    # Minimum kinetic energy through the coupled M and J meets a flange velocity the coordinates
    # can make (xd = J qd). The position task has rank 2 (the flange origin lies on j4's axis, so
    # j0 does not move it): a slightly damped solve.
    xd = robot.jacobian(q) @ qd
    out = directik.rates.min_kinetic_energy(robot, q, xd[:3], damping=1e-9)
    np.testing.assert_allclose(robot.jacobian(q)[:3] @ out, xd[:3], atol=1e-7)


def _link_robot(robot, inertias=None):
    """The same chain with every link independent (no couplings)."""
    return directik.Robot(robot.links, None, None, robot.base, robot.tool, robot.gravity, inertias, "links")


def test_coupled_robot_is_the_link_chain_at_the_link_values(coupled):
    # A second path: the uncoupled chain of the same links at theta = A q + b.
    _, robot = coupled
    links = _link_robot(robot)
    rng = np.random.default_rng(3)
    for _ in range(5):
        q = _random_q(robot, rng)
        theta = np.array([m * q[c] + b for c, m, b in robot.couplings])
        np.testing.assert_array_equal(robot.fk(q), links.fk(theta))
        A = np.zeros((len(robot.links), robot.dof))
        for i, (c, m, _) in enumerate(robot.couplings):
            A[i, c] = m
        np.testing.assert_allclose(robot.jacobian(q), links.jacobian(theta) @ A, rtol=0, atol=1e-14)


def test_pickle_and_copy_keep_the_couplings(coupled):
    import copy

    _, robot = coupled
    q = np.array([0.1, 0.05, 0.2])
    for clone in (pickle.loads(pickle.dumps(robot)), copy.deepcopy(robot), directik.Robot(robot)):
        assert clone.couplings == robot.couplings and clone.joint_names == robot.joint_names
        np.testing.assert_array_equal(clone.lower, robot.lower)
        np.testing.assert_array_equal(clone.fk(q), robot.fk(q))
        np.testing.assert_array_equal(clone.mass_matrix(q), robot.mass_matrix(q))


def test_tampered_coupling_state_is_refused(coupled):
    _, robot = coupled
    version, core, geometry, extra, (per_link, names) = robot.__getstate__()
    fresh = directik.Robot.__new__(directik.Robot)
    with pytest.raises(InvalidArgumentError, match=r"expected 4 couplings \(one per link\), got 3"):
        fresh.__setstate__((version, core, geometry, extra, (per_link[:3], names)))
    with pytest.raises(InvalidArgumentError, match=r"expected 2 entries, got 1"):
        fresh.__setstate__((version, core, geometry, extra, (per_link,)))
    with pytest.raises(InvalidArgumentError, match=r"Robot.lower: expected shape \(3,\), got \(2,\)"):  # 3 coordinates
        fresh.__setstate__((version, (core[0], core[1][:2]) + tuple(core[2:]), geometry, extra, (per_link, names)))
    bad = [(0, 0.0, 0.0)] + list(per_link[1:])
    with pytest.raises(InvalidArgumentError, match=r"expected a finite non-zero multiplier, got 0"):
        fresh.__setstate__((version, core, geometry, extra, (bad, names)))
    fresh.__setstate__((version, core, geometry, extra, (per_link, names)))  # the untampered state loads
    assert fresh.couplings == robot.couplings


def test_constructor_couplings_are_checked():
    links = directik.Robot.from_modified_dh([(0, 0, 0.1, 0, "R")] * 3).links
    ok = directik.Robot(links, [-1, -2], [1, 2], couplings=[(0, 1, 0), (1, 1, 0), (0, -1, 0.5)])
    assert ok.dof == 2 and ok.joint_names == ["q1", "q2"]
    with pytest.raises(InvalidArgumentError, match=r"coupling of link 3 \(joint 'q3'\): expected a finite non-zero "
                                                   r"multiplier, got 0"):
        directik.Robot(links, [-1, -2], [1, 2], couplings=[(0, 1, 0), (1, 1, 0), (0, 0, 0.5)])
    with pytest.raises(InvalidArgumentError, match=r"expected a coordinate index in \[0, 2\), got -1"):
        directik.Robot(links, [-1, -2], [1, 2], couplings=[(0, 1, 0), (1, 1, 0), (-1, 1, 0)])
    with pytest.raises(InvalidArgumentError, match=r"expected every coordinate to drive a link, got none for "
                                                   r"coordinate 2 of 3"):
        directik.Robot(links, [-1] * 3, [1] * 3, couplings=[(0, 1, 0), (2, 1, 0), (0, 1, 0)], joint_names=["a", "b", "c"])
    with pytest.raises(InvalidArgumentError, match=r"couplings: expected one per link \(3\), got 2"):
        directik.Robot(links, couplings=[(0, 1, 0), (1, 1, 0)])
    with pytest.raises(InvalidArgumentError, match=r"(lower|upper) limits: expected shape \(2,\), got \(3,\)"):
        directik.Robot(links, [-1] * 3, [1] * 3, couplings=[(0, 1, 0), (1, 1, 0), (0, 2, 0)])
    # The identity couplings are the uncoupled robot.
    assert not directik.Robot(links, couplings=[(0, 1, 0), (1, 1, 0), (2, 1, 0)]).coupled


def _urdf_with_mimic(mimic: str, master_type="revolute", master_mimic=""):
    return f"""<robot name="t"><link name="a"/><link name="b"/><link name="c"/>
      <joint name="j0" type="{master_type}"><parent link="a"/><child link="c"/><axis xyz="0 0 1"/>{master_mimic}</joint>
      <joint name="j1" type="revolute"><parent link="a"/><child link="b"/><axis xyz="0 0 1"/>
        <limit lower="-1" upper="1" effort="1" velocity="1"/>{mimic}</joint></robot>"""


def test_bad_mimic_input_is_refused_clearly():
    with pytest.raises(InvalidArgumentError, match=r"joint 'j1' <mimic>: expected a non-zero multiplier, got 0"):
        directik.Robot.from_urdf(_urdf_with_mimic('<mimic joint="j0" multiplier="0"/>'), "a", "b")
    with pytest.raises(InvalidArgumentError, match=r"expected a master joint named 'nowhere' in the file"):
        directik.Robot.from_urdf(_urdf_with_mimic('<mimic joint="nowhere"/>'), "a", "b")
    with pytest.raises(InvalidArgumentError, match=r"expected a master joint that is independent, got 'j0', itself "
                                                   r"a mimic of 'j1' \(chained mimic joints are not supported"):
        directik.Robot.from_urdf(_urdf_with_mimic('<mimic joint="j0"/>', master_mimic='<mimic joint="j1"/>'), "a", "b")
    with pytest.raises(InvalidArgumentError, match=r"expected master joint 'j0' of type revolute, continuous or "
                                                   r"prismatic, got 'fixed'"):
        directik.Robot.from_urdf(_urdf_with_mimic('<mimic joint="j0"/>', master_type="fixed"), "a", "b")
    with pytest.raises(InvalidArgumentError, match=r"mimic multiplier"):
        directik.Robot.from_urdf(_urdf_with_mimic('<mimic joint="j0" multiplier="abc"/>'), "a", "b")
    # Negative control: the same file with a valid mimic loads; the outside master is the coordinate.
    robot = directik.Robot.from_urdf(_urdf_with_mimic('<mimic joint="j0" multiplier="-2" offset="0.5"/>'), "a", "b")
    assert robot.joint_names == ["j0"] and robot.couplings == [(0, -2.0, 0.5)]
    # j0 is continuous (unlimited); j1's [-1, 1] mapped back: (theta - 0.5) / -2 in [-0.25, 0.75].
    np.testing.assert_allclose([robot.lower[0], robot.upper[0]], [-0.25, 0.75])


def test_model_file_couplings_round_trip(tmp_path):
    spec = {"dh": [{"a": 0.1, "alpha": 0.2, "d": 0.3, "theta_offset": 0.0},
                   {"a": 0.2, "alpha": -0.5, "d": 0.0, "theta_offset": 0.1},
                   {"a": 0.1, "alpha": 0.3, "d": 0.1, "theta_offset": 0.0, "type": "P"}],
            "couplings": [{"coordinate": 0}, {"coordinate": 0, "multiplier": -1.5, "offset": 0.25},
                          {"coordinate": 1}],
            "joint_names": ["shoulder", "slide"],
            "joint_limits": {"lower": [-1, -0.1], "upper": [1, 0.2]}, "name": "coupled-dh"}
    path = tmp_path / "coupled.json"
    path.write_text(json.dumps(spec))
    robot = directik.Robot.from_file(path)
    assert robot.dof == 2 and robot.joint_names == ["shoulder", "slide"]
    assert robot.couplings == [(0, 1.0, 0.0), (0, -1.5, 0.25), (1, 1.0, 0.0)]
    plain = directik.Robot.from_modified_dh([(r["a"], r["alpha"], r["d"], r["theta_offset"], r.get("type", "R"))
                                             for r in spec["dh"]])
    q = np.array([0.4, 0.15])
    np.testing.assert_array_equal(robot.fk(q), plain.fk(np.array([0.4, -1.5 * 0.4 + 0.25, 0.15])))
    with pytest.raises(InvalidArgumentError, match=r"'couplings': expected a list of 3 entries \(one per dh row\), "
                                                   r"got 2"):
        path.write_text(json.dumps(dict(spec, couplings=spec["couplings"][:2])))
        directik.Robot.from_file(path)
    with pytest.raises(InvalidArgumentError, match=r"joint_limits.lower: expected shape \(2,\), got \(3,\)"):
        path.write_text(json.dumps(dict(spec, joint_limits={"lower": [-1, -1, -1], "upper": [1, 1, 1]})))
        directik.Robot.from_file(path)
    with pytest.raises(InvalidArgumentError, match=r"couplings\[1\].coordinate: expected an integer"):
        path.write_text(json.dumps(dict(spec, couplings=[{"coordinate": 0}, {"coordinate": 0.5}, {"coordinate": 1}])))
        directik.Robot.from_file(path)


# ---- the example-robot-data corpus ----

def _corpus_urdf(rel):
    from importlib import metadata

    try:
        metadata.distribution("example-robot-data")
    except metadata.PackageNotFoundError:
        if REQUIRED:
            pytest.fail("example-robot-data is required in CI (scripts/test.sh installs it) but missing")
        pytest.skip("example-robot-data not installed")
    for f in metadata.distribution("example-robot-data").files or ():
        if str(f).replace("\\", "/").endswith(rel):
            return pathlib.Path(metadata.distribution("example-robot-data").locate_file(f))
    pytest.skip(f"{rel} not in this example-robot-data")


def _solve_and_check(robot, rng, targets=5):
    solver = directik.Solver(robot, max_time=float("inf"), max_evaluations=2_000_000)
    for _ in range(targets):
        q_true = _random_q(robot, rng)
        target = robot.fk(q_true)
        res = solver.solve(target)
        assert res.success, res.status
        assert robot.within_limits(res.q)
        T = robot.fk(res.q)  # success read from the returned q
        assert np.max(np.abs(T[:3, 3] - target[:3, 3])) < 1e-6
        assert np.max(np.abs(T[:3, :3] - target[:3, :3])) < 1e-5


def test_panda_finger_chain_matches_pinocchio_and_solves():
    _need("pinocchio")
    import pinocchio as pin

    path = _corpus_urdf("panda_description/urdf/panda.urdf")
    with pytest.warns(directik.ModelWarning, match="STL collision meshes"):  # its meshes become bounding shapes
        robot = directik.Robot.from_urdf(path, "panda_link0", "panda_rightfinger")
    model, data = _pin_model(path)
    assert model.nq == 8  # Pinocchio's mimic Panda: 7 arm joints and finger joint 1
    assert robot.dof == 8 and robot.joint_names[-1] == "panda_finger_joint1"
    assert robot.links[-1].joint_name == "panda_finger_joint2" and robot.couplings[-1] == (7, 1.0, 0.0)
    tip = model.getFrameId("panda_rightfinger", pin.FrameType.BODY)
    rng = np.random.default_rng(4)
    for _ in range(10):
        q = _random_q(robot, rng)
        pin.framesForwardKinematics(model, data, _pin_q(pin, model, robot, q))
        np.testing.assert_allclose(robot.fk(q), data.oMf[tip].homogeneous, rtol=0, atol=1e-12)
    _solve_and_check(robot, rng)


def _pin_fk_at_mimic_values(pin, path, robot, tip, q):
    """Pinocchio's pose of tip: its mimic model where it builds one, else its plain model with
    every chain joint at the value the file's <mimic> (read here) gives it."""
    import xml.etree.ElementTree as ET

    try:
        model, data = _pin_model(path)
        qp = _pin_q(pin, model, robot, q)
    except ValueError:  # Pinocchio 4.1: a master after its mimic in its joint order
        model = pin.buildModelFromUrdf(str(path))
        data = model.createData()
        mimic = {j.get("name"): j.find("mimic") for j in ET.parse(path).getroot().findall("joint")}
        qp = pin.neutral(model)
        for link in robot.links:
            m = mimic.get(link.joint_name)
            master, mult, off = (link.joint_name, 1.0, 0.0) if m is None else (
                m.get("joint"), float(m.get("multiplier", "1")), float(m.get("offset", "0")))
            v = mult * q[robot.joint_names.index(master)] + off
            jid = model.getJointId(link.joint_name)
            i = model.idx_qs[jid]
            if model.nqs[jid] == 2:
                qp[i], qp[i + 1] = math.cos(v), math.sin(v)
            else:
                qp[i] = v
    pin.framesForwardKinematics(model, data, qp)
    return data.oMf[model.getFrameId(tip, pin.FrameType.BODY)].homogeneous


def test_in_chain_mimic_chains_match_pinocchio_and_solve():
    _need("pinocchio")
    import pinocchio as pin

    for rel, tip, master in (("pr2_description/urdf/pr2.urdf", "l_gripper_l_finger_tip_link", "l_gripper_l_finger_joint"),
                             ("romeo_description/urdf/romeo.urdf", "LFinger13Link", "LHand")):
        path = _corpus_urdf(rel)
        with warnings.catch_warnings():  # STL meshes as bounding shapes, coupled limits: the loader says so
            warnings.simplefilter("ignore", directik.ModelWarning)
            robot = directik.Robot.from_urdf(path, None, tip)
        assert len(robot.links) > robot.dof and master in robot.joint_names
        rng = np.random.default_rng(5)
        for _ in range(5):
            q = _random_q(robot, rng)
            np.testing.assert_allclose(robot.fk(q), _pin_fk_at_mimic_values(pin, path, robot, tip, q), rtol=0, atol=1e-12)
        _solve_and_check(robot, rng, targets=3)
        with pytest.raises(InvalidArgumentError, match=r"objective: expected First for a robot with a coordinate that "
                                                       r"drives several links"):
            directik.Solver(robot, objective=directik.Objective.Distance)
