"""Rigid-body dynamics: reference data, structural identities, energy, and bad input.

Independent references: tests/data/reference/{puma560,panda}_dynamics.json (rtb, cross-checked
with Pinocchio), finite differences of the potential energy, and the same robots loaded from
their URDFs (different link frames, same physics).
"""

import threading

import numpy as np
import pytest

import directik
from conftest import DATA, random_configurations, reference

DYNAMIC_ROBOTS = [name for name in directik.robots.names() if directik.robots.load(name).has_inertias]


@pytest.fixture(params=DYNAMIC_ROBOTS)
def drobot(request):
    """Each bundled robot that has link inertias."""
    return directik.robots.load(request.param)


def states(robot, count, seed):
    rng = np.random.default_rng(seed)
    q = random_configurations(robot, count, seed)
    return q, rng.normal(size=q.shape), rng.normal(size=q.shape)


@pytest.mark.parametrize("name", ["puma560", "panda"])
def test_reference_values(name):
    robot = directik.robots.load(name)
    data = reference(name)
    assert len(data["samples"]) == 20
    for s in data["samples"]:
        q, qd, qdd = (np.array(s[k]) for k in ("q", "qd", "qdd"))
        np.testing.assert_allclose(robot.mass_matrix(q), s["M"], rtol=0, atol=1e-9)
        np.testing.assert_allclose(robot.bias(q, qd), s["C_qd"], rtol=0, atol=1e-9)
        np.testing.assert_allclose(robot.gravity_torque(q), s["g"], rtol=0, atol=1e-9)
        np.testing.assert_allclose(robot.inverse_dynamics(q, qd, qdd), s["tau"], rtol=0, atol=1e-9)


def test_panda_from_urdf_matches_reference():
    # The URDF chain has other link frames and inertials expressed in them: same torques.
    robot = directik.Robot.from_urdf(DATA / "urdf" / "panda.urdf", "panda_link0", "panda_link8")
    for s in reference("panda")["samples"][:5]:
        q, qd, qdd = (np.array(s[k]) for k in ("q", "qd", "qdd"))
        np.testing.assert_allclose(robot.mass_matrix(q), s["M"], rtol=0, atol=1e-9)
        np.testing.assert_allclose(robot.inverse_dynamics(q, qd, qdd), s["tau"], rtol=0, atol=1e-9)


def test_mass_matrix_symmetric_positive_definite(drobot):
    for q in random_configurations(drobot, 20, seed=1):
        M = drobot.mass_matrix(q)
        assert M.shape == (drobot.dof, drobot.dof)
        np.testing.assert_array_equal(M, M.T)
        assert np.linalg.eigvalsh(M).min() > 0.0


def test_inverse_dynamics_splits_into_terms(drobot):
    for q, qd, qdd in zip(*states(drobot, 10, seed=2)):
        tau = drobot.inverse_dynamics(q, qd, qdd)
        parts = drobot.mass_matrix(q) @ qdd + drobot.bias(q, qd) + drobot.gravity_torque(q)
        np.testing.assert_allclose(tau, parts, rtol=0, atol=1e-10 * (1 + np.abs(tau).max()))
        np.testing.assert_allclose(
            drobot.nonlinear_effects(q, qd), drobot.bias(q, qd) + drobot.gravity_torque(q), rtol=0, atol=1e-12
        )
        # bias is quadratic in qd and free of gravity
        np.testing.assert_allclose(drobot.bias(q, 2 * qd), 4 * drobot.bias(q, qd), rtol=1e-12, atol=1e-12)
        np.testing.assert_array_equal(drobot.bias(q, np.zeros(drobot.dof)), np.zeros(drobot.dof))


def test_forward_dynamics_inverts_inverse_dynamics(drobot):
    for q, qd, qdd in zip(*states(drobot, 10, seed=3)):
        tau = drobot.inverse_dynamics(q, qd, qdd)
        np.testing.assert_allclose(drobot.forward_dynamics(q, qd, tau), qdd, rtol=0, atol=1e-10)


def potential_energy(robot, q):
    frames = robot.link_frames(q)
    V = 0.0
    for i, inertia in enumerate(robot.inertias):
        com = frames[i + 1][:3, :3] @ inertia.com + frames[i + 1][:3, 3]
        V -= inertia.mass * robot.gravity @ com
    return V


def test_gravity_torque_is_gradient_of_potential_energy(drobot):
    h = 1e-6
    for q in random_configurations(drobot, 5, seed=4):
        g = drobot.gravity_torque(q)
        grad = [
            (potential_energy(drobot, q + h * e) - potential_energy(drobot, q - h * e)) / (2 * h)
            for e in np.eye(drobot.dof)
        ]
        np.testing.assert_allclose(g, grad, rtol=0, atol=1e-6)


def test_gravity_follows_the_model_gravity():
    base = directik.robots.load("puma560")
    links = base.links
    flipped = directik.Robot(links, base.lower, base.upper, base=base.base, tool=base.tool,
                             gravity=-base.gravity, inertias=base.inertias)
    q = random_configurations(base, 1, seed=5)[0]
    np.testing.assert_allclose(flipped.gravity_torque(q), -base.gravity_torque(q), rtol=0, atol=1e-12)
    weightless = directik.Robot(links, gravity=np.zeros(3), inertias=base.inertias)
    np.testing.assert_array_equal(weightless.gravity_torque(q), np.zeros(6))


def test_robot_without_inertias_raises_missing_data():
    robot = directik.robots.load("stanford")
    assert not robot.has_inertias
    q = np.zeros(robot.dof)
    calls = [
        lambda: robot.inverse_dynamics(q, q, q),
        lambda: robot.mass_matrix(q),
        lambda: robot.bias(q, q),
        lambda: robot.gravity_torque(q),
        lambda: robot.forward_dynamics(q, q, q),
    ]
    for call in calls:
        with pytest.raises(directik.MissingDataError, match="no link inertias"):
            call()


@pytest.mark.parametrize(
    "bad",
    [np.zeros(5), np.zeros((6, 1)), np.array([0, 0, np.nan, 0, 0, 0.0]), np.array([0, np.inf, 0, 0, 0, 0.0])],
    ids=["short", "2d", "nan", "inf"],
)
def test_bad_input_raises(bad):
    robot = directik.robots.load("puma560")
    ok = np.zeros(6)
    with pytest.raises(directik.InvalidArgumentError):
        robot.inverse_dynamics(ok, ok, bad)
    with pytest.raises(directik.InvalidArgumentError):
        robot.mass_matrix(bad)
    with pytest.raises(directik.InvalidArgumentError):
        robot.bias(ok, bad)
    with pytest.raises(directik.InvalidArgumentError):
        robot.gravity_torque(bad)
    with pytest.raises(directik.InvalidArgumentError):
        robot.forward_dynamics(ok, ok, bad)


def test_shape_message_names_expected_and_actual():
    robot = directik.robots.load("panda")
    with pytest.raises(directik.InvalidArgumentError, match=r"expected shape \(7,\), got \(6,\)"):
        robot.mass_matrix(np.zeros(6))


def test_shared_robot_across_threads():
    robot = directik.robots.load("panda")
    q, qd, qdd = states(robot, 50, seed=6)
    expected = [robot.inverse_dynamics(*s) for s in zip(q, qd, qdd)]
    expected_M = [robot.mass_matrix(s) for s in q]
    errors = []

    def work():
        other = directik.robots.load("puma560")  # a second robot size in the same thread
        for _ in range(20):
            for k in range(len(q)):
                other.mass_matrix(np.zeros(6))
                if not np.array_equal(robot.inverse_dynamics(q[k], qd[k], qdd[k]), expected[k]):
                    errors.append(k)
                if not np.array_equal(robot.mass_matrix(q[k]), expected_M[k]):
                    errors.append(k)

    threads = [threading.Thread(target=work) for _ in range(4)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert errors == []


def test_standard_dh_inertias_give_the_same_dynamics_as_modified_dh():
    # The PUMA reference (robotics-toolbox) is a standard-DH robot with inertias in the distal
    # frames; tests/data/robots/puma560.json carries them moved to Craig's frames. Write the
    # table back in standard DH (a_i, alpha_i move up one row), move each inertia back to its
    # distal frame by hand, and the loader must reproduce the reference torques.
    import json

    with open(DATA / "robots" / "puma560.json", encoding="utf-8") as f:
        table = json.load(f)
    dh = table["dh"]
    mdh = directik.robots.load("puma560")
    rows_s = []
    for i, row in enumerate(dh):
        a_next, alpha_next = (dh[i + 1]["a"], dh[i + 1]["alpha"]) if i + 1 < len(dh) else (0.0, 0.0)
        rows_s.append((a_next, alpha_next, row["d"], row["theta_offset"], "R"))
    assert dh[0]["a"] == 0.0 and dh[0]["alpha"] == 0.0  # nothing before joint 1 in Craig's form
    inertias_s = []
    for (a, alpha, *_), I in zip(rows_s, mdh.inertias):
        c, s = np.cos(alpha), np.sin(alpha)
        R = np.array([[1, 0, 0], [0, c, -s], [0, s, c]])  # distal frame i = Craig frame i TransX(a) RotX(alpha)
        com = R.T @ (I.com - np.array([a, 0.0, 0.0]))
        inertias_s.append(directik.Inertia(I.mass, com, R.T @ I.inertia_com @ R))
    sdh = directik.Robot.from_standard_dh(rows_s, mdh.lower, mdh.upper, inertias=inertias_s)
    for sample in reference("puma560")["samples"][:5]:
        q, qd, qdd = (np.array(sample[k]) for k in ("q", "qd", "qdd"))
        np.testing.assert_allclose(sdh.fk(q), sample["flange_pose"], atol=1e-12)
        np.testing.assert_allclose(sdh.inverse_dynamics(q, qd, qdd), sample["tau"], atol=1e-9)
