"""The EAIK peer (PyPI eaik): all inverse-kinematics solutions of a 6-joint arm in closed form.

EAIK (Ostermeier et al., subproblem decomposition) solves 6R arms whose axes intersect or are
parallel in the patterns it knows (a spherical wrist, three parallel axes, ...). Its robot is
built here from directik's robot at q = 0: joint axes H (the z axes of the link frames, world
frame) and offsets P (from the world origin to a point on axis 1, between consecutive axis
points, from axis 6's point to the flange). EAIK's flange orientation at q = 0 is the identity,
directik's is R0, so T_directik(q) = T_eaik(q) · diag(R0, 1): checked against directik's FK to
1e-10 before anything is timed, and the target handed to EAIK is T · diag(R0ᵀ, 1).

EAIK returns least-squares solutions too (``is_LS``) and every exact one in (-π, π]; each
returned row is verified here by directik's FK (every pose-error component below the
tolerance, as solve_all checks its own rows). `EaikRun.solutions` keeps the verified rows and
counts the others; whether a row lies within the limits is judged modulo 2π per revolute joint
(some q + 2πk within the limits), since EAIK knows no limits.
"""

from __future__ import annotations

import dataclasses
import math
import time

import numpy as np

import directik
from directik.protocol import pose_error

from .common import Unavailable, check_configurations, check_fk

TWO_PI = 2.0 * math.pi


def _import_eaik():
    try:
        from eaik.IK_HP import HPRobot
    except ImportError as exc:
        return Unavailable(f"EAIK not installed (pip install eaik): {exc}")
    return HPRobot


def axes_and_offsets(robot) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(H (n, 3), P (n + 1, 3), R0 (3, 3)): directik's robot at q = 0 in EAIK's H/P form, and
    the flange orientation at q = 0."""
    F = robot.link_frames(np.zeros(robot.dof))
    n = robot.dof
    H = np.array([F[i][:3, 2] for i in range(1, n + 1)])
    points = [np.zeros(3)] + [F[i][:3, 3] for i in range(1, n + 2)]
    P = np.diff(np.array(points), axis=0)
    return H, P, F[n + 1][:3, :3].copy()


@dataclasses.dataclass
class EaikRun:
    """An EAIK robot for one directik robot: `solve_all(T)` times one EAIK call, `solutions(T)`
    verifies its rows."""

    robot: object
    eaik: object
    R0: np.ndarray
    family: str

    def _eaik_target(self, T: np.ndarray) -> np.ndarray:
        Te = np.array(T, dtype=float)
        Te[:3, :3] = Te[:3, :3] @ self.R0.T
        return Te

    def solve_all(self, T: np.ndarray) -> tuple[np.ndarray, np.ndarray, tuple[float, float]]:
        """(Q (k, n), is_LS (k,), (wall s, CPU s)): EAIK's rows for T as it returns them; the
        times are of the EAIK call alone (the frame change is outside it); CPU time is this
        thread's."""
        Te = self._eaik_target(T)
        t0, c0 = time.perf_counter(), time.thread_time()
        sol = self.eaik.IK(Te)
        elapsed = (time.perf_counter() - t0, time.thread_time() - c0)
        Q = np.asarray(sol.Q, dtype=float).reshape(-1, self.robot.dof)
        return Q, np.asarray(sol.is_LS, dtype=bool).reshape(-1), elapsed

    def solutions(self, T: np.ndarray, tolerance: float = 1e-6) -> tuple[np.ndarray, int, tuple[float, float]]:
        """(verified (k, n), unverified count, (wall s, CPU s)): EAIK's rows that reproduce T by
        directik's FK (every pose-error component below `tolerance`) and lie within the
        limits modulo 2π, one row per class; the count of rows returned as exact (not is_LS)
        that failed the FK check; the times of the EAIK call."""
        Q, is_ls, elapsed = self.solve_all(T)
        keep, unverified = [], 0
        for q, ls in zip(Q, is_ls):
            ok = bool(np.all(np.isfinite(q))) and bool(np.all(np.abs(pose_error(T, self.robot.fk(q))) < tolerance))
            if not ok:
                unverified += not ls
                continue
            if within_limits_mod_2pi(self.robot, q) and not any(
                    float(np.max(np.abs(wrap(q - k)))) < 1e-9 for k in keep):
                keep.append(q)
        return (np.array(keep) if keep else np.zeros((0, self.robot.dof))), unverified, elapsed


def wrap(x: np.ndarray) -> np.ndarray:
    return (np.asarray(x, dtype=float) + math.pi) % TWO_PI - math.pi


def within_limits_mod_2pi(robot, q: np.ndarray) -> bool:
    """Some q + 2πk (k an integer per joint) within the limits of every (revolute) joint."""
    lo, hi = np.asarray(robot.lower, float), np.asarray(robot.upper, float)
    for j in range(robot.dof):
        if not (np.isfinite(lo[j]) or np.isfinite(hi[j])):
            continue
        base = lo[j] if np.isfinite(lo[j]) else hi[j] - TWO_PI
        k = math.ceil((base - q[j]) / TWO_PI - 1e-12)
        if q[j] + TWO_PI * k > hi[j] + 1e-12:
            return False
    return True


def eaik_solver(robot):
    """An `EaikRun` for a 6-joint, all-revolute robot whose kinematic family EAIK decomposes
    (its FK checked against directik's to 1e-10), or Unavailable."""
    HPRobot = _import_eaik()
    if not HPRobot:
        return HPRobot
    if robot.dof != 6 or any(t != directik.JointType.Revolute for t in robot.joint_types):
        return Unavailable(f"EAIK: {robot.name} is not a 6-joint all-revolute arm")
    H, P, R0 = axes_and_offsets(robot)
    e = HPRobot(H, P)
    if not e.hasKnownDecomposition():
        return Unavailable(f"EAIK: no known decomposition for {robot.name} ({e.getKinematicFamily()})")
    A = np.eye(4)
    A[:3, :3] = R0
    check_fk("EAIK", lambda q: np.asarray(e.fwdKin(q)) @ A, robot, check_configurations(robot))
    return EaikRun(robot, e, R0, str(e.getKinematicFamily()))


def irb140():
    """ABB IRB 140 (a spherical wrist) from robotics-toolbox's standard DH model
    (``rtb.models.DH.IRB140``: the ABB data sheet and ARTE's parameters): a = 70, 360, 0, 0,
    0, 0 mm; d = 352, 0, 0, 380, 0, 65 mm; alpha = -90, 0, -90, 90, -90, 0 deg; no offsets;
    limits ±180, ±100, -220..60, ±200, ±120, ±400 deg."""
    d = math.pi / 180.0
    a = [0.070, 0.360, 0.0, 0.0, 0.0, 0.0]
    alpha = [-90 * d, 0.0, -90 * d, 90 * d, -90 * d, 0.0]
    dd = [0.352, 0.0, 0.0, 0.380, 0.0, 0.065]
    rows = [[a[i], alpha[i], dd[i], 0.0, "R"] for i in range(6)]
    lower = np.array([-180, -100, -220, -200, -120, -400]) * d
    upper = np.array([180, 100, 60, 200, 120, 400]) * d
    return directik.Robot.from_standard_dh(rows, lower=lower, upper=upper, name="irb140")
