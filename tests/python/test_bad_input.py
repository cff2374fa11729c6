"""Every bad input of the foundation API raises directik.InvalidArgumentError (a
ValueError) whose message names the expected and the actual value."""

import json

import numpy as np
import pytest

import directik
from directik import InvalidArgumentError

PUMA_ROWS = [
    (0.0, 0.0, 0.67183, 0.0, "R"),
    (0.0, np.pi / 2, 0.0, 0.0, "R"),
    (0.4318, 0.0, 0.15005, 0.0, "R"),
    (0.0203, -np.pi / 2, 0.4318, 0.0, "R"),
    (0.0, np.pi / 2, 0.0, 0.0, "R"),
    (0.0, -np.pi / 2, 0.0, 0.0, "R"),
]


def test_error_is_a_value_error():
    assert issubclass(InvalidArgumentError, ValueError)


def test_wrong_q_length(puma):
    with pytest.raises(InvalidArgumentError, match=r"expected shape \(6,\), got \(5,\)"):
        puma.fk(np.zeros(5))


def test_wrong_q_shape(puma):
    with pytest.raises(InvalidArgumentError, match=r"expected shape \(N, 6\), got \(3, 7\)"):
        puma.fk(np.zeros((3, 7)))
    with pytest.raises(InvalidArgumentError, match=r"expected shape \(6,\), got \(2, 6\)"):
        puma.jacobian(np.zeros((2, 6)))


@pytest.mark.parametrize("bad", [np.nan, np.inf, -np.inf])
def test_non_finite_q(puma, bad):
    q = np.zeros(6)
    q[2] = bad
    with pytest.raises(InvalidArgumentError, match="expected finite values"):
        puma.fk(q)
    with pytest.raises(InvalidArgumentError, match="expected finite values"):
        puma.jdot_qd(np.zeros(6), q)
    with pytest.raises(InvalidArgumentError, match="expected finite values"):
        puma.fk(np.stack([np.zeros(6), q]))


def test_non_homogeneous_transform():
    base = np.eye(4)
    base[3, 0] = 0.5
    with pytest.raises(InvalidArgumentError, match=r"base transform: expected last row \[0 0 0 1\]"):
        directik.Robot.from_modified_dh(PUMA_ROWS, base=base)


def test_non_orthonormal_rotation():
    tool = np.eye(4)
    tool[0, 0] = 1.2
    with pytest.raises(InvalidArgumentError, match="tool transform: expected an orthonormal rotation block"):
        directik.Robot.from_modified_dh(PUMA_ROWS, tool=tool)


def test_reflection_is_not_a_rotation():
    tool = np.diag([1.0, 1.0, -1.0, 1.0])
    with pytest.raises(InvalidArgumentError, match=r"expected a proper rotation \(det = \+1\), got det = -1"):
        directik.Robot.from_modified_dh(PUMA_ROWS, tool=tool)


def test_transform_wrong_shape():
    with pytest.raises(InvalidArgumentError, match=r"expected shape \(4, 4\), got \(3, 3\)"):
        directik.Robot.from_modified_dh(PUMA_ROWS, base=np.eye(3))


def test_lower_above_upper():
    lower, upper = np.full(6, -1.0), np.full(6, 1.0)
    lower[3] = 2.0
    with pytest.raises(InvalidArgumentError, match="joint 4 limits: expected lower <= upper, got lower = 2 > upper = 1"):
        directik.Robot.from_modified_dh(PUMA_ROWS, lower, upper)


def test_limit_length_mismatch():
    with pytest.raises(InvalidArgumentError, match=r"lower limits: expected shape \(6,\), got \(5,\)"):
        directik.Robot.from_modified_dh(PUMA_ROWS, np.zeros(5), np.ones(6))


def test_nan_limit():
    lower = np.full(6, -1.0)
    lower[0] = np.nan
    with pytest.raises(InvalidArgumentError, match="expected a number or"):
        directik.Robot.from_modified_dh(PUMA_ROWS, lower, np.ones(6))


def test_non_physical_inertia():
    # Symmetric, positive diagonal, but one principal moment is negative (-1 against 3): the robot
    # loads for kinematics with a warning naming the link; its dynamics raise MissingDataError.
    bad = directik.Inertia(1.0, np.zeros(3), np.array([[1.0, 2.0, 0.0], [2.0, 1.0, 0.0], [0.0, 0.0, 3.0]]))
    message = r"inertia of link 1 \(joint 'q1'\): expected non-negative principal moments"
    with pytest.warns(directik.ModelWarning, match=message):
        robot = directik.Robot.from_modified_dh([(0, 0, 0, 0, "R")], inertias=[bad])
    assert not robot.has_inertias and robot.inertias is None
    assert robot.fk(np.array([0.3])).shape == (4, 4)
    with pytest.raises(directik.MissingDataError, match="no usable link inertias.*" + message):
        robot.gravity_torque(np.zeros(1))


def test_empty_chain():
    with pytest.raises(InvalidArgumentError, match="expected at least 1 row, got 0"):
        directik.Robot.from_modified_dh([])
    with pytest.raises(InvalidArgumentError, match="expected at least 1 joint, got 0"):
        directik.Robot([])


def test_malformed_dh_row():
    with pytest.raises(InvalidArgumentError, match="DH row 2: expected .* got 3 entries"):
        directik.Robot.from_modified_dh([(0, 0, 0, 0, "R"), (0, 0, 0)])
    with pytest.raises(InvalidArgumentError, match="DH row 1: expected joint type 'R' or 'P', got 'X'"):
        directik.Robot.from_modified_dh([(0, 0, 0, 0, "X")])
    with pytest.raises(InvalidArgumentError, match="DH row 1: expected finite values"):
        directik.Robot.from_modified_dh([(0, np.nan, 0, 0, "R")])


def test_model_file_invalid_json(tmp_path):
    p = tmp_path / "bad.json"
    p.write_text("{ not json")
    with pytest.raises(InvalidArgumentError, match="expected valid JSON"):
        directik.Robot.from_file(p)


def test_model_file_missing_key(tmp_path):
    p = tmp_path / "nodh.json"
    p.write_text(json.dumps({"name": "x", "joint_limits": {"lower": [0], "upper": [1]}}))
    with pytest.raises(InvalidArgumentError, match="expected key 'dh'"):
        directik.Robot.from_file(p)


def test_model_file_wrong_limit_length(tmp_path):
    p = tmp_path / "lim.json"
    p.write_text(json.dumps({"dh": [{"a": 0, "alpha": 0, "d": 0, "theta_offset": 0, "type": "R"}],
                             "joint_limits": {"lower": [0, 1], "upper": [1]}}))
    with pytest.raises(InvalidArgumentError, match=r"joint_limits.lower: expected shape \(1,\), got \(2,\)"):
        directik.Robot.from_file(p)


def test_model_file_missing_file(tmp_path):
    with pytest.raises(InvalidArgumentError, match="expected a readable file"):
        directik.Robot.from_file(tmp_path / "absent.json")


URDF_TWO_LINKS = """<robot name="t">
  <link name="a"/><link name="b"/><link name="c"/>
  <joint name="j1" type="{kind}"><parent link="a"/><child link="b"/><axis xyz="0 0 1"/>
    <limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
</robot>"""


def test_urdf_malformed_xml():
    with pytest.raises(InvalidArgumentError, match="expected well-formed XML"):
        directik.Robot.from_urdf("<robot><link name='a'></robot>", "a", "b")


def test_urdf_missing_link():
    with pytest.raises(InvalidArgumentError, match="expected a link named 'zz'"):
        directik.Robot.from_urdf(URDF_TWO_LINKS.format(kind="revolute"), "a", "zz")


def test_urdf_not_a_chain():
    # c is not a descendant of a: there is no serial chain between them.
    with pytest.raises(InvalidArgumentError, match="got no serial chain between them"):
        directik.Robot.from_urdf(URDF_TWO_LINKS.format(kind="revolute"), "a", "c")
    with pytest.raises(InvalidArgumentError, match="got no serial chain between them"):
        directik.Robot.from_urdf(URDF_TWO_LINKS.format(kind="revolute"), "b", "a")


def test_urdf_cycle_is_an_error_not_a_hang():
    cyclic = """<robot name="c"><link name="base"/><link name="a"/><link name="b"/>
      <joint name="ab" type="revolute"><parent link="a"/><child link="b"/><limit lower="-1" upper="1"/></joint>
      <joint name="ba" type="revolute"><parent link="b"/><child link="a"/><limit lower="-1" upper="1"/></joint>
    </robot>"""
    with pytest.raises(InvalidArgumentError, match="got a cycle of joints"):
        directik.Robot.from_urdf(cyclic, "base", "b")


def test_urdf_unsupported_joint_type():
    with pytest.raises(InvalidArgumentError, match="got 'floating'"):
        directik.Robot.from_urdf(URDF_TWO_LINKS.format(kind="floating"), "a", "b")


def test_urdf_bad_number():
    bad = URDF_TWO_LINKS.format(kind="revolute").replace('xyz="0 0 1"', 'xyz="0 zero 1"')
    with pytest.raises(InvalidArgumentError, match="axis: expected 3 numbers, got '0 zero 1'"):
        directik.Robot.from_urdf(bad, "a", "b")


def test_unknown_bundled_robot():
    with pytest.raises(InvalidArgumentError, match="expected one of .*got 'r2d2'"):
        directik.robots.load("r2d2")


@pytest.mark.parametrize("bad", [np.zeros(6, dtype=complex), np.zeros(6, dtype=bool), np.array(["0"] * 6),
                                 np.array([0.0] * 6, dtype=object)])
def test_non_real_arrays_are_refused_not_cast(puma, bad):
    # numpy would cast these (dropping an imaginary part, parsing strings): refuse instead.
    with pytest.raises(TypeError):
        puma.fk(bad)
    with pytest.raises(TypeError):
        puma.mass_matrix(bad)
