"""Robot.from_urdf / from_file through the C++ loaders: unsafe and unsupported input refused
with messages a user can act on, warnings for what loads but is suspicious, and the inertia rule
(round-off is zero, a genuinely negative tensor blocks dynamics only)."""

import pickle
import time
import warnings

import numpy as np
import pytest

import directik
from conftest import DATA

ONE_JOINT = """<robot name="t"><link name="a"/><link name="b">{link}</link>
  <joint name="j1" type="revolute"><parent link="a"/><child link="b"/><axis xyz="0 0 1"/>
    {limit}{extra}</joint></robot>"""
LIMIT = '<limit lower="-1" upper="1" effort="1" velocity="1"/>'


def one_joint(link="", extra="", limit=LIMIT):
    return ONE_JOINT.format(link=link, extra=extra, limit=limit)


def billion_laughs(levels=10):
    decl = ['<!ENTITY lol0 "lol">'] + [
        f'<!ENTITY lol{i} "{("&lol%d;" % (i - 1)) * 10}">' for i in range(1, levels)
    ]
    return f'<?xml version="1.0"?><!DOCTYPE robot [{"".join(decl)}]><robot name="&lol{levels - 1};"><link name="a"/></robot>'


def test_entity_expansion_is_refused_quickly():
    start = time.perf_counter()
    with pytest.raises(directik.InvalidArgumentError, match="expected a URDF without entity declarations"):
        directik.Robot.from_urdf(billion_laughs(), "a", "a")
    assert time.perf_counter() - start < 1.0  # refused before any expansion (10^9 "lol"s otherwise)


def test_external_entities_and_dtds_are_refused(tmp_path):
    secret = tmp_path / "secret.txt"
    secret.write_text("s3cret")
    xxe = f'<!DOCTYPE robot [<!ENTITY x SYSTEM "file://{secret}">]><robot name="&x;"><link name="a"/></robot>'
    with pytest.raises(directik.InvalidArgumentError, match="entity declarations") as info:
        directik.Robot.from_urdf(xxe, "a", "a")
    assert "s3cret" not in str(info.value)
    with pytest.raises(directik.InvalidArgumentError, match="without an external DTD"):
        directik.Robot.from_urdf('<!DOCTYPE robot SYSTEM "robot.dtd"><robot><link name="a"/></robot>', "a", "a")
    # negative control: a plain DOCTYPE is harmless and loads
    assert directik.Robot.from_urdf("<!DOCTYPE robot>" + one_joint(), "a", "b").dof == 1


def test_messages_name_the_file_and_list_the_links(tmp_path):
    path = DATA / "urdf" / "ur5_robot.urdf"
    with pytest.raises(directik.InvalidArgumentError) as info:
        directik.Robot.from_urdf(path, "base_link", "gripper")
    message = str(info.value)
    assert f"URDF '{path}'" in message
    assert "expected a link named 'gripper', got links [" in message and "'wrist_3_link'" in message
    with pytest.raises(directik.InvalidArgumentError, match="expected a readable file or XML text"):
        directik.Robot.from_urdf(tmp_path / "absent.urdf", "a", "b")
    with pytest.raises(TypeError, match="expected a path or XML text"):
        directik.Robot.from_urdf(3, "a", "b")


def test_base_defaults_to_the_root_and_tip_to_the_only_leaf():
    path = DATA / "urdf" / "ur5_robot.urdf"  # root 'world', leaves 'base', 'ee_link', 'tool0'
    with pytest.raises(directik.InvalidArgumentError) as info:
        directik.Robot.from_urdf(path)
    assert ("expected one leaf link below base 'world' to default tip_link to, got leaves "
            "['base', 'ee_link', 'tool0'] (root links ['world']); pass tip_link") in str(info.value)
    defaulted = directik.Robot.from_urdf(path, tip_link="tool0")
    named = directik.Robot.from_urdf(path, "world", "tool0")
    q = np.linspace(-1.0, 1.0, 6)
    np.testing.assert_array_equal(defaulted.fk(q), named.fk(q))
    # the one-joint chain a -> b has a single leaf: both ends default
    assert directik.Robot.from_urdf(one_joint()).joint_names == ["j1"]
    with pytest.raises(TypeError, match="expected a link name"):
        directik.Robot.from_urdf(one_joint(), 3)


def test_xacro_input_says_to_expand_it_first(tmp_path):
    p = tmp_path / "arm.urdf.xacro"
    p.write_text('<robot name="arm" xmlns:xacro="http://www.ros.org/wiki/xacro">'
                 '<xacro:property name="l" value="0.3"/><link name="a"/></robot>')
    with pytest.raises(directik.InvalidArgumentError, match=r"got xacro input \(<xacro:property>\); expand it first: "
                                                            r"xacro '.*arm.urdf.xacro' > robot.urdf"):
        directik.Robot.from_urdf(p, "a", "a")
    with pytest.raises(directik.InvalidArgumentError, match="xacro input"):
        directik.Robot.from_urdf(one_joint(limit='<limit lower="${-pi/2}" upper="1"/>'), "a", "b")
    # negative control: an expanded file that still declares the xacro namespace loads (panda.urdf does)
    assert directik.Robot.from_urdf(DATA / "urdf" / "panda.urdf", "panda_link0", "panda_link8").dof == 7


def test_a_mimic_joint_of_a_missing_master_is_refused_naming_both():
    with pytest.raises(directik.InvalidArgumentError,
                       match=r"joint 'j1' <mimic>: expected a master joint named 'j0' in the file, got no joint"):
        directik.Robot.from_urdf(one_joint(extra='<mimic joint="j0" multiplier="-1"/>'), "a", "b")


def test_names_that_are_not_utf8_are_refused_at_load(tmp_path):
    text = one_joint().replace('name="j1"', 'name="caf\u00e9"')
    bad = tmp_path / "latin1.urdf"
    bad.write_bytes(text.encode("latin-1"))  # e-acute as the single byte E9: not UTF-8
    with pytest.raises(directik.InvalidArgumentError,
                       match=r"latin1.urdf'?: expected UTF-8 names, got a <joint> named 'caf\?' whose name is not "
                             r"valid UTF-8"):
        directik.Robot.from_urdf(bad, "a", "b")
    # negative control: the same file saved as UTF-8 loads, and its names survive a pickle
    good = tmp_path / "utf8.urdf"
    good.write_bytes(text.encode("utf-8"))
    robot = directik.Robot.from_urdf(good, "a", "b")
    assert robot.joint_names == ["caf\u00e9"]
    assert pickle.loads(pickle.dumps(robot)).joint_names == ["caf\u00e9"]


def test_lower_equal_upper_warns_and_keeps_the_joint():
    with pytest.warns(directik.ModelWarning, match="joint 'j1': lower == upper == 0.25"):
        robot = directik.Robot.from_urdf(one_joint(limit='<limit lower="0.25" upper="0.25"/>'), "a", "b")
    assert robot.dof == 1 and robot.lower[0] == robot.upper[0] == 0.25
    with pytest.warns(directik.ModelWarning, match="neither lower nor upper"):
        directik.Robot.from_urdf(one_joint(limit='<limit effort="1" velocity="1"/>'), "a", "b")
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        directik.Robot.from_urdf(one_joint(), "a", "b")  # negative control: no warning


# icub.urdf's r_hip_2 (example-robot-data): a 0.526 kg body whose file moments are -5.42101e-20.
ROUND_OFF = ('<inertial><origin xyz="0 0 0.03045"/><mass value="0.526"/><inertia ixx="-5.42101e-20" ixy="0" '
             'ixz="0" iyy="-5.42101e-20" iyz="0" izz="0"/></inertial>')
# romeo_laas_small.urdf's LHipPitch_link: principal moments (-0.0027, 0.0395, 0.0540), not round-off.
NEGATIVE = ('<inertial><origin xyz="0.00 0.0 -0.1"/><mass value="4.71"/><inertia ixx="0.02" ixy="0.03" ixz="0" '
            'iyy="0.02" iyz="0" izz="0.05"/></inertial>')


def test_round_off_in_inertias_is_zero():
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        robot = directik.Robot.from_urdf(one_joint(link=ROUND_OFF), "a", "b")
    assert robot.has_inertias and robot.inertia_problem == ""
    # the point mass 0.03045 m along the joint axis: no gravity torque about that axis
    np.testing.assert_allclose(robot.gravity_torque(np.zeros(1)), [0.0], atol=1e-15)


def test_negative_inertia_blocks_dynamics_only():
    eig = np.linalg.eigvalsh([[0.02, 0.03, 0], [0.03, 0.02, 0], [0, 0, 0.05]])
    assert eig[0] < -0.005  # the reference: genuinely negative
    with pytest.warns(directik.ModelWarning, match=r"joint 'j1' moves \(URDF links 'b'\) is unusable for dynamics"):
        robot = directik.Robot.from_urdf(one_joint(link=NEGATIVE), "a", "b")
    assert not robot.has_inertias
    assert "inertia of link 1 (joint 'j1'): expected non-negative principal moments" in robot.inertia_problem
    # kinematics and IK unaffected
    T = robot.fk(np.array([0.4]))
    result = directik.solve(robot, T)
    assert result.status == directik.Status.Converged
    # dynamics and the dynamics-based rate solutions raise MissingDataError naming the link
    for call in (lambda: robot.gravity_torque(np.zeros(1)), lambda: robot.mass_matrix(np.zeros(1)),
                 lambda: directik.rates.min_kinetic_energy(robot, np.zeros(1), np.ones(6))):
        with pytest.raises(directik.MissingDataError, match=r"no usable link inertias.*link 1 \(joint 'j1'\)"):
            call()


def point_mass(mass, z=0.0):
    return (f'<inertial><origin xyz="0.1 0 {z}"/><mass value="{mass}"/>'
            '<inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial>')


def fixed_pair(mass_b, mass_c):
    """j1 moves link b, and link c hangs off b by a fixed joint: both merge into one body."""
    return f"""<robot name="t"><link name="a"/><link name="b">{point_mass(mass_b)}</link>
      <link name="c">{point_mass(mass_c, 0.2)}</link>
      <joint name="j1" type="revolute"><parent link="a"/><child link="b"/><axis xyz="0 0 1"/>{LIMIT}</joint>
      <joint name="f" type="fixed"><parent link="b"/><child link="c"/></joint></robot>"""


def test_negative_urdf_mass_is_refused_as_the_dh_path_refuses_it():
    match = r"joint 'j1' moves \(URDF links 'b'\) is unusable for dynamics: expected mass >= 0, got -1 kg"
    with pytest.warns(directik.ModelWarning, match=match):
        robot = directik.Robot.from_urdf(one_joint(link=point_mass(-1.0)), "a", "b")
    assert not robot.has_inertias
    assert "inertia of link 1 (joint 'j1'): expected mass >= 0, got -1 kg" in robot.inertia_problem
    # the DH path says the same about the same inertia
    I = directik.Inertia(-1.0, [0.1, 0, 0], np.eye(3) * 0.01)
    with pytest.warns(directik.ModelWarning, match="expected mass >= 0, got -1 kg"):
        dh = directik.Robot.from_modified_dh([(0, 0, 0, 0, "R")], inertias=[I])
    assert not dh.has_inertias
    # negative control: the same link with +1 kg loads silently, with the inertia as given
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        ok = directik.Robot.from_urdf(one_joint(link=point_mass(1.0)), "a", "b")
    assert ok.has_inertias and ok.inertias[0].mass == 1.0


def test_positive_and_negative_masses_merged_across_a_fixed_joint_do_not_cancel():
    match = r"joint 'j1' moves \(URDF links 'b', 'c'\) is unusable for dynamics: expected mass >= 0, got -1 kg"
    with pytest.warns(directik.ModelWarning, match=match):
        robot = directik.Robot.from_urdf(fixed_pair(1.0, -1.0), "a", "c")
    assert not robot.has_inertias and "expected mass >= 0" in robot.inertia_problem
    with pytest.warns(directik.ModelWarning, match="expected mass >= 0, got -1 kg"):
        directik.Robot.from_urdf(fixed_pair(-1.0, 1.0), "a", "c")  # either order
    # negative control: +1 and +2 kg merge into one 3 kg body, COM at the mass-weighted mean
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        ok = directik.Robot.from_urdf(fixed_pair(1.0, 2.0), "a", "c")
    assert ok.has_inertias and ok.inertias[0].mass == 3.0
    np.testing.assert_allclose(ok.inertias[0].com, [0.1, 0.0, 2.0 * 0.2 / 3.0], atol=1e-15)


def test_model_file_inertias_follow_the_same_rule(tmp_path):
    import json

    doc = json.loads((DATA / "robots" / "planar3r.json").read_text())
    doc["inertial"] = [{"mass": 1.0, "com": [0, 0, 0], "inertia_com": [[1, 2, 0], [2, 1, 0], [0, 0, 1]]}] * 3
    p = tmp_path / "bad.json"
    p.write_text(json.dumps(doc))
    with pytest.warns(directik.ModelWarning, match="inertia of link 1"):
        robot = directik.Robot.from_file(p)
    with pytest.raises(directik.MissingDataError, match="inertia of link 1"):
        robot.gravity_torque(np.zeros(3))


def test_read_model_file_gives_the_loader_arguments():
    from directik.model_file import read_model_file

    convention, spec = read_model_file(DATA / "robots" / "puma560.json")
    assert convention == "modified" and len(spec["rows"]) == 6 and spec["rows"][1][4] == "R"
    rebuilt = directik.Robot.from_modified_dh(**spec)
    q = np.array([0.1, 0.2, -0.3, 0.4, 0.5, -0.6])
    np.testing.assert_array_equal(rebuilt.fk(q), directik.Robot.from_file(DATA / "robots" / "puma560.json").fk(q))
