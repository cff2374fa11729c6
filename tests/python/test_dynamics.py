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


def test_dynamics_and_rates_refuse_an_overflow_as_fk_does(puma):
    # Finite inputs whose result overflows: each call raises, as fk/jacobian do, instead of
    # returning inf or NaN.
    z, q = np.zeros(6), np.array([0.1, -0.4, 0.3, 0.2, 0.5, -0.3])
    fast, huge_tau, huge_x = np.full(6, 1e200), np.full(6, 1e308), np.full(6, 1e308)
    calls = {
        "inverse_dynamics": lambda v: puma.inverse_dynamics(q, v, z),
        "bias": lambda v: puma.bias(q, v),
        "nonlinear_effects": lambda v: puma.nonlinear_effects(q, v),
        "forward_dynamics": lambda v: puma.forward_dynamics(q, z, huge_tau if v is fast else v),
        "min_joint_speed": lambda v: directik.rates.min_joint_speed(puma, q, huge_x if v is fast else v),
        "min_kinetic_energy": lambda v: directik.rates.min_kinetic_energy(puma, q, huge_x if v is fast else v),
        "min_joint_acceleration": lambda v: directik.rates.min_joint_acceleration(puma, q, v, z),
        "min_joint_torque": lambda v: directik.rates.min_joint_torque(puma, q, v, z),
    }
    for name, call in calls.items():
        with pytest.raises(directik.InvalidArgumentError, match=f"{name}: expected a finite result, got an overflow"):
            call(fast)
        # negative control: moderate inputs give finite results
        out = call(np.full(6, 0.5))
        assert all(np.all(np.isfinite(o)) for o in (out if isinstance(out, tuple) else (out,)))


def test_mass_matrix_and_gravity_refuse_an_overflow():
    # usable inertias (m |com|^2 = 1e308 is finite) whose sums overflow: M11 = 2 (1e308 + 0.01),
    # g1 = 2 * 1e308 * 9.81 * 1 m
    big = directik.Inertia(1e308, [1.0, 0.0, 0.0], np.eye(3) * 0.01)
    rows = [(0, 0, 0, 0, "R"), (0, 0, 0, 0, "R")]
    robot = directik.Robot.from_modified_dh(rows, gravity=[0, -9.81, 0], inertias=[big, big])
    assert robot.has_inertias
    with pytest.raises(directik.InvalidArgumentError, match="mass_matrix: expected a finite result"):
        robot.mass_matrix(np.zeros(2))
    with pytest.raises(directik.InvalidArgumentError, match="gravity_torque: expected a finite result"):
        robot.gravity_torque(np.zeros(2))
    # negative control: 1 kg instead of 1e308 kg, against the point-mass reference
    one = directik.Inertia(1.0, [1.0, 0.0, 0.0], np.eye(3) * 0.01)
    ok = directik.Robot.from_modified_dh(rows, gravity=[0, -9.81, 0], inertias=[one, one])
    np.testing.assert_allclose(ok.mass_matrix(np.zeros(2)), [[2.02, 1.01], [1.01, 1.01]], rtol=1e-12)
    np.testing.assert_allclose(ok.gravity_torque(np.zeros(2)), [2 * 9.81, 9.81], rtol=1e-12)


def test_an_inertia_whose_scale_overflows_is_unusable():
    # com = 1e308: every entry finite, but m |com|^2 is not; dynamics must not run on it
    far = directik.Inertia(1.0, [1e308, 0.0, 0.0], np.eye(3) * 0.01)
    with pytest.warns(directik.ModelWarning, match="inertia scale .* that is finite, got an overflow"):
        robot = directik.Robot.from_modified_dh([(0, 0, 0, 0, "R")], inertias=[far])
    assert not robot.has_inertias
    with pytest.raises(directik.MissingDataError, match="no usable link inertias"):
        robot.mass_matrix(np.zeros(1))
