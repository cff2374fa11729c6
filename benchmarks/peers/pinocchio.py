"""The Pinocchio peer (PyPI pin): its model of the chain, FK timings and damped-Newton IK.

A Pinocchio model of the DH chain, FK per call from Python and from a C++ loop (pin_fk_bench
in benchmarks/native, when Pinocchio's headers are there), and the damped-Newton IK loop of
Pinocchio's inverse-kinematics example, in Python."""

from __future__ import annotations

import time
import warnings
from typing import Callable

import numpy as np

from protocol import TIME_LIMIT_S, finite_limits

from .common import Unavailable, check_configurations, check_fk, craig_transform, dh_chain
from .native import cpp_fk_ns


def _import_pin():
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            import pinocchio
    except ImportError as exc:
        return Unavailable(f"Pinocchio not installed (pip install pin): {exc}")
    return pinocchio


class PinModel:
    """A Pinocchio model of the DH chain: one z joint per row placed at base*F_1, F_2, ...
    (F_i = craig_transform(a, alpha, d, offset)); the tool is the fixed `tool` SE3 on the
    last joint. `fk(q)` gives the flange pose (checked against directik on construction)."""

    def __init__(self, pin, robot):
        self.pin = pin
        chain = dh_chain(robot)
        model = pin.Model()
        parent = 0
        for i, (a, alpha, d, offset, kind) in enumerate(chain.rows):
            placement = craig_transform(a, alpha, d, offset)
            if i == 0:
                placement = chain.base @ placement
            joint = pin.JointModelPZ() if kind == "P" else pin.JointModelRZ()
            lo, hi = np.array([chain.lower[i]]), np.array([chain.upper[i]])
            big = np.array([1e10])
            parent = model.addJoint(parent, joint, pin.SE3(placement), f"joint{i + 1}",
                                    big, big, np.where(np.isfinite(lo), lo, -1e10), np.where(np.isfinite(hi), hi, 1e10))
        self.model, self.data = model, model.createData()
        self.joint_id = parent
        self.tool = pin.SE3(chain.tool)
        self.tool_inv = self.tool.inverse()
        self.robot = robot
        check_fk("Pinocchio", self.fk, robot, check_configurations(robot))

    def fk(self, q: np.ndarray) -> np.ndarray:
        self.pin.forwardKinematics(self.model, self.data, q)
        return (self.data.oMi[self.joint_id] * self.tool).homogeneous


def pin_model(robot):
    pin = _import_pin()
    if not pin:
        return pin
    return PinModel(pin, robot)


def pin_fk_call(pm: PinModel) -> Callable[[np.ndarray], None]:
    """One Pinocchio FK per call from Python: forwardKinematics then the flange SE3."""
    pin, model, data, jid, tool = pm.pin, pm.model, pm.data, pm.joint_id, pm.tool

    def fk(q):
        pin.forwardKinematics(model, data, q)
        return data.oMi[jid] * tool

    return fk


def pin_fk_ns_cpp(robot, fk_calls: int = 200_000):
    """Pinocchio C++ forwardKinematics ns per call (pin_fk_bench), or Unavailable."""
    return cpp_fk_ns("pin_fk_bench", robot, fk_calls)


def pin_ik_solver(robot, eps: float = 1e-6, damp: float = 1e-6, iterations_per_start: int = 20,
                  time_limit_s: float = TIME_LIMIT_S, seed: int = 0):
    """Pinocchio's damped-Newton IK example as a protocol `solve`, or Unavailable.

    Per iteration: forwardKinematics, err = log6(oMi^-1 * oMdes) (local frame),
    J = -Jlog6(iMd^-1) * computeJointJacobian, v = -J^T (J J^T + damp I)^-1 err,
    q <- clamp(integrate(q, v), limits) (full step: the example's DT = 0.1 is only for
    illustration). Stops at |err| < eps (so every component is below it), restarts from
    a random configuration within limits after `iterations_per_start`, and gives up at
    the time limit. eps = 1e-6 < the protocol's 1e-5: log6's translation is not exactly
    the world position error away from convergence.
    """
    pm = pin_model(robot)
    if not pm:
        return pm
    pin, model, data, jid = pm.pin, pm.model, pm.data, pm.joint_id
    lo, hi = robot.lower, robot.upper
    flo, fhi = finite_limits(robot)
    rng = np.random.default_rng(seed)
    eye6 = np.eye(6)
    tool_inv = pm.tool_inv

    def solve(T, q0):
        t0 = time.perf_counter()
        deadline = t0 + time_limit_s
        oMdes = pin.SE3(T) * tool_inv  # desired pose of the last joint frame
        q = np.array(q0, dtype=float)
        it = 0
        while True:
            pin.forwardKinematics(model, data, q)
            iMd = data.oMi[jid].actInv(oMdes)
            err = pin.log(iMd).vector
            if np.linalg.norm(err) < eps or time.perf_counter() > deadline:
                break
            if it >= iterations_per_start:
                q = rng.uniform(flo, fhi)
                it = 0
                continue
            J = pin.computeJointJacobian(model, data, q, jid)
            J = -pin.Jlog6(iMd.inverse()) @ J
            v = -J.T @ np.linalg.solve(J @ J.T + damp * eye6, err)
            q = np.clip(pin.integrate(model, q, v), lo, hi)
            it += 1
        return q, time.perf_counter() - t0

    solve.model = pm
    return solve
