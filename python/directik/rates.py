"""Analytic rate-level inverse kinematics (the source's §3.1, by Lagrange multipliers).

Each function resolves a desired flange velocity or acceleration into joint rates that
minimise one criterion:

=========================  =====================  ===========================================
function                   criterion              solution
=========================  =====================  ===========================================
`min_joint_speed`          q̇ᵀq̇                    q̇ = Jᵀ(JJᵀ)⁻¹ẋ (eq. 3.18)
`min_kinetic_energy`       q̇ᵀM q̇                  q̇ = M⁻¹Jᵀ(JM⁻¹Jᵀ)⁻¹ẋ (eq. 3.27)
`min_joint_acceleration`   q̈ᵀq̈                    q̈ = Jᵀ(JJᵀ)⁻¹(ẍ − J̇q̇) (eq. 3.37)
`min_joint_torque`         τᵀτ                    τ = M⁻¹Jᵀ(JM⁻²Jᵀ)⁻¹(ẍ − J̇q̇ + JM⁻¹(c + g))
                                                  (eq. 3.46 with its sign error corrected)
=========================  =====================  ===========================================

Conventions
-----------
* The task has 6 entries ``[v; ω]`` (the geometric Jacobian of the flange origin, world
  frame, m/s and rad/s; accelerations classical, as `Robot.jdot_qd`) or 3 entries
  (position only: the first three rows of J). Redundant arms (n > task dimension) and
  square ones both work.
* Singularities: the rank of the (weighted) task Jacobian A (J, J·L⁻ᵀ with M = LLᵀ, or
  J·M⁻¹) is the number of its singular values above ``RANK_TOLERANCE`` (1e-10) times the
  largest. With ``damping=0`` a rank below the task dimension raises
  `directik.SingularJacobianError` (message: the rank and the smallest singular value).
  With ``damping=λ > 0`` the damped least-squares form Aᵀ(AAᵀ + λ²I)⁻¹ is used, finite
  everywhere; it trades constraint accuracy for boundedness (the residual ‖Jq̇ − ẋ‖
  shrinks as λ → 0).
* ``damping`` must be finite and ≥ 0, shapes must match, values must be finite:
  otherwise `directik.InvalidArgumentError`; so does a result that overflows (finite inputs
  such as ẋ = 1e308), as `Robot.fk` does, instead of returning inf or NaN. The two dynamics-based solutions need link
  inertias (`directik.MissingDataError` otherwise).

Thread safety: calls may run concurrently on a shared robot (per-thread workspaces).
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from . import _core

RANK_TOLERANCE: float = _core.RATE_RANK_TOLERANCE
"""Relative singular-value threshold of the rank decision (σ_i > RANK_TOLERANCE · σ_max)."""

__all__ = [
    "RANK_TOLERANCE",
    "TorqueSolution",
    "min_joint_acceleration",
    "min_joint_speed",
    "min_joint_torque",
    "min_kinetic_energy",
]


class TorqueSolution(NamedTuple):
    """Result of `min_joint_torque`: unpacks as ``tau, qdd = ...``."""

    tau: np.ndarray
    """(n,) joint torques / forces (N m | N)."""
    qdd: np.ndarray
    """(n,) joint accelerations the torques produce, M⁻¹(τ − c − g)."""


def min_joint_speed(robot, q, xd, *, damping: float = 0.0) -> np.ndarray:
    """Minimum-norm joint velocities for a flange velocity: q̇ = Jᵀ(JJᵀ)⁻¹ẋ (eq. 3.18).

    Minimises q̇ᵀq̇ subject to J(q) q̇ = ẋ.

    Parameters
    ----------
    robot : directik.Robot
    q : (n,) array
        Joint positions.
    xd : (6,) or (3,) array
        Flange velocity [v; ω] in the world frame, or v only.
    damping : float, keyword-only
        λ ≥ 0; with λ > 0 returns Jᵀ(JJᵀ + λ²I)⁻¹ẋ.

    Returns
    -------
    (n,) array
        q̇.

    Raises
    ------
    SingularJacobianError
        ``damping == 0`` and the task Jacobian is rank-deficient.
    InvalidArgumentError
        Wrong shapes, non-finite values, negative or non-finite damping.
    """
    return _core.min_joint_speed(robot, q, xd, damping=damping)


def min_kinetic_energy(robot, q, xd, *, damping: float = 0.0) -> np.ndarray:
    """Joint velocities of least kinetic energy: q̇ = M⁻¹Jᵀ(JM⁻¹Jᵀ)⁻¹ẋ (eq. 3.27).

    Minimises ½q̇ᵀM(q)q̇ subject to J(q) q̇ = ẋ, with M the joint-space inertia matrix
    (the source's I*).

    Parameters
    ----------
    robot : directik.Robot
        Needs link inertias.
    q : (n,) array
    xd : (6,) or (3,) array
        Flange velocity [v; ω] (world frame) or v only.
    damping : float, keyword-only
        λ ≥ 0; with λ > 0 returns M⁻¹Jᵀ(JM⁻¹Jᵀ + λ²I)⁻¹ẋ.

    Returns
    -------
    (n,) array
        q̇.

    Raises
    ------
    SingularJacobianError
        ``damping == 0`` and the weighted task Jacobian J·L⁻ᵀ (M = LLᵀ) is rank-deficient.
    InvalidArgumentError
        Bad shapes/values/damping, or M(q) not positive definite.
    MissingDataError
        The robot has no link inertias.
    """
    return _core.min_kinetic_energy(robot, q, xd, damping=damping)


def min_joint_acceleration(robot, q, qd, xdd, *, damping: float = 0.0) -> np.ndarray:
    """Minimum-norm joint accelerations: q̈ = Jᵀ(JJᵀ)⁻¹(ẍ − J̇q̇) (eq. 3.37).

    Minimises q̈ᵀq̈ subject to J q̈ + J̇q̇ = ẍ.

    Parameters
    ----------
    robot : directik.Robot
    q, qd : (n,) arrays
        Joint positions and velocities.
    xdd : (6,) or (3,) array
        Flange acceleration [a; α] (classical linear acceleration of the flange origin and
        angular acceleration, world frame) or a only.
    damping : float, keyword-only
        λ ≥ 0; with λ > 0 uses (JJᵀ + λ²I)⁻¹.

    Returns
    -------
    (n,) array
        q̈.

    Raises
    ------
    SingularJacobianError
        ``damping == 0`` and the task Jacobian is rank-deficient.
    InvalidArgumentError
        Wrong shapes, non-finite values, negative or non-finite damping.
    """
    return _core.min_joint_acceleration(robot, q, qd, xdd, damping=damping)


def min_joint_torque(robot, q, qd, xdd, *, damping: float = 0.0) -> TorqueSolution:
    """Joint torques of least norm that produce a flange acceleration — eq. 3.46, corrected.

    Minimises ½τᵀτ subject to J M⁻¹(τ − c − g) + J̇q̇ = ẍ (eq. 3.41), c = C(q, q̇)q̇,
    g = g(q). With A = J M⁻¹ the constraint is A τ = ẍ − J̇q̇ + A(c + g), so

        τ = M⁻¹Jᵀ (J M⁻² Jᵀ)⁻¹ (ẍ − J̇q̇ + J M⁻¹ (c + g)).

    The source prints ``− J M⁻¹(c + g)`` in the last bracket (a sign error: those torques
    miss ẍ by 2 J M⁻¹(c + g)); this function uses the corrected sign.

    Parameters
    ----------
    robot : directik.Robot
        Needs link inertias.
    q, qd : (n,) arrays
    xdd : (6,) or (3,) array
        Flange acceleration [a; α] (world frame, classical) or a only.
    damping : float, keyword-only
        λ ≥ 0; with λ > 0 uses (JM⁻²Jᵀ + λ²I)⁻¹.

    Returns
    -------
    TorqueSolution
        Named tuple ``(tau, qdd)``: the torques and the joint accelerations
        M⁻¹(τ − c − g) they produce (what `Robot.forward_dynamics` returns for them).

    Raises
    ------
    SingularJacobianError
        ``damping == 0`` and J M⁻¹ is rank-deficient.
    InvalidArgumentError
        Bad shapes/values/damping, or M(q) not positive definite.
    MissingDataError
        The robot has no link inertias.
    """
    tau, qdd = _core.min_joint_torque(robot, q, qd, xdd, damping=damping)
    return TorqueSolution(tau, qdd)
