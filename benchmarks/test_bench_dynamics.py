"""Dynamics and rate-level solutions: time per call from Python, beside Pinocchio.

Run:  PYTHONPATH=build/<dir>/site python3 -m pytest benchmarks/test_bench_dynamics.py \
          --benchmark-min-rounds=5 -q

One benchmark group per function; each group holds directik and (where it has the same
function) Pinocchio, on the PUMA 560 and the Panda. The Pinocchio models are built from the
same chain data as the bundled directik models (each link's fixed transform as the joint
placement, a revolute/prismatic joint about local z, the same link inertias and gravity), and
the fixture checks that both libraries agree before anything is timed. Pinocchio rows are
skipped, with the reason, when ``pinocchio`` (PyPI ``pin``) is not installed.

Pairs: inverse_dynamics / pin.rnea, mass_matrix / pin.crba (Pinocchio fills the upper
triangle only), jacobian / pin.computeJointJacobians (all joint Jacobians; directik: the
flange Jacobian), gravity_torque / pin.computeGeneralizedGravity, nonlinear_effects /
pin.nonLinearEffects, forward_dynamics / pin.aba. bias and the rate solutions have no
Pinocchio counterpart and run alone.
"""

import numpy as np
import pytest

import directik
from directik import rates

try:
    import pinocchio as pin
except ImportError:  # pragma: no cover - depends on the environment
    pin = None

ROBOTS = ["puma560", "panda"]


def pin_model(robot):
    """Pinocchio model of a directik robot, from the same link transforms and inertias."""
    model = pin.Model()
    model.name = robot.name
    parent = 0
    for i, (link, inertia) in enumerate(zip(robot.links, robot.inertias)):
        placement = link.fixed if i else robot.base @ link.fixed
        joint = pin.JointModelRZ() if link.type == directik.JointType.Revolute else pin.JointModelPZ()
        jid = model.addJoint(parent, joint, pin.SE3(placement[:3, :3], placement[:3, 3]), f"joint{i + 1}")
        model.appendBodyToJoint(jid, pin.Inertia(inertia.mass, inertia.com, inertia.inertia_com), pin.SE3.Identity())
        parent = jid
    model.gravity = pin.Motion(np.concatenate([robot.gravity, np.zeros(3)]))
    return model


class Case:
    def __init__(self, name):
        self.robot = directik.robots.load(name)
        n = self.robot.dof
        rng = np.random.default_rng(7)
        lo, hi = self.robot.lower, self.robot.upper
        self.q = rng.uniform(lo, hi)
        self.qd = rng.normal(size=n)
        self.qdd = rng.normal(size=n)
        self.tau = self.robot.inverse_dynamics(self.q, self.qd, self.qdd)
        self.xd = rng.normal(size=6)
        self.pin = None
        if pin is not None:
            self.pin = pin_model(self.robot)
            self.data = self.pin.createData()
            self.check_agreement()

    def check_agreement(self):
        r, m, d = self.robot, self.pin, self.data
        q, qd, qdd = self.q, self.qd, self.qdd
        np.testing.assert_allclose(pin.rnea(m, d, q, qd, qdd), r.inverse_dynamics(q, qd, qdd), atol=1e-9)
        M = pin.crba(m, d, q)
        M = np.triu(M) + np.triu(M, 1).T
        np.testing.assert_allclose(M, r.mass_matrix(q), atol=1e-9)
        np.testing.assert_allclose(pin.computeGeneralizedGravity(m, d, q), r.gravity_torque(q), atol=1e-9)
        np.testing.assert_allclose(pin.aba(m, d, q, qd, self.tau), qdd, atol=1e-8)


@pytest.fixture(scope="module", params=ROBOTS)
def case(request):
    return Case(request.param)


def need_pin(case):
    if case.pin is None:
        pytest.skip("pinocchio (PyPI 'pin') is not installed: no peer row")


@pytest.mark.benchmark(group="inverse_dynamics (rnea)")
def test_inverse_dynamics_directik(benchmark, case):
    out = benchmark(case.robot.inverse_dynamics, case.q, case.qd, case.qdd)
    assert np.allclose(out, case.tau)


@pytest.mark.benchmark(group="inverse_dynamics (rnea)")
def test_inverse_dynamics_pinocchio(benchmark, case):
    need_pin(case)
    out = benchmark(pin.rnea, case.pin, case.data, case.q, case.qd, case.qdd)
    assert np.allclose(out, case.tau)


@pytest.mark.benchmark(group="mass_matrix (crba)")
def test_mass_matrix_directik(benchmark, case):
    M = benchmark(case.robot.mass_matrix, case.q)
    assert M.shape == (case.robot.dof, case.robot.dof)


@pytest.mark.benchmark(group="mass_matrix (crba)")
def test_mass_matrix_pinocchio(benchmark, case):
    need_pin(case)
    M = benchmark(pin.crba, case.pin, case.data, case.q)
    assert M.shape == (case.robot.dof, case.robot.dof)


@pytest.mark.benchmark(group="jacobian")
def test_jacobian_directik(benchmark, case):
    J = benchmark(case.robot.jacobian, case.q)
    assert J.shape == (6, case.robot.dof)


@pytest.mark.benchmark(group="jacobian")
def test_jacobian_pinocchio(benchmark, case):
    need_pin(case)
    J = benchmark(pin.computeJointJacobians, case.pin, case.data, case.q)
    assert J.shape == (6, case.robot.dof)


@pytest.mark.benchmark(group="gravity_torque")
def test_gravity_torque_directik(benchmark, case):
    benchmark(case.robot.gravity_torque, case.q)


@pytest.mark.benchmark(group="gravity_torque")
def test_gravity_torque_pinocchio(benchmark, case):
    need_pin(case)
    benchmark(pin.computeGeneralizedGravity, case.pin, case.data, case.q)


@pytest.mark.benchmark(group="nonlinear_effects")
def test_nonlinear_effects_directik(benchmark, case):
    benchmark(case.robot.nonlinear_effects, case.q, case.qd)


@pytest.mark.benchmark(group="nonlinear_effects")
def test_nonlinear_effects_pinocchio(benchmark, case):
    need_pin(case)
    out = benchmark(pin.nonLinearEffects, case.pin, case.data, case.q, case.qd)
    assert np.allclose(out, case.robot.nonlinear_effects(case.q, case.qd))


@pytest.mark.benchmark(group="bias")
def test_bias_directik(benchmark, case):
    benchmark(case.robot.bias, case.q, case.qd)


@pytest.mark.benchmark(group="forward_dynamics")
def test_forward_dynamics_directik(benchmark, case):
    out = benchmark(case.robot.forward_dynamics, case.q, case.qd, case.tau)
    assert np.allclose(out, case.qdd)


@pytest.mark.benchmark(group="forward_dynamics")
def test_forward_dynamics_pinocchio(benchmark, case):
    need_pin(case)
    out = benchmark(pin.aba, case.pin, case.data, case.q, case.qd, case.tau)
    assert np.allclose(out, case.qdd)


@pytest.mark.benchmark(group="min_joint_speed")
def test_min_joint_speed(benchmark, case):
    benchmark(rates.min_joint_speed, case.robot, case.q, case.xd)


@pytest.mark.benchmark(group="min_kinetic_energy")
def test_min_kinetic_energy(benchmark, case):
    benchmark(rates.min_kinetic_energy, case.robot, case.q, case.xd)


@pytest.mark.benchmark(group="min_joint_acceleration")
def test_min_joint_acceleration(benchmark, case):
    benchmark(rates.min_joint_acceleration, case.robot, case.q, case.qd, case.xd)


@pytest.mark.benchmark(group="min_joint_torque")
def test_min_joint_torque(benchmark, case):
    benchmark(rates.min_joint_torque, case.robot, case.q, case.qd, case.xd)
