"""Building and repairing poses: `pose` (position + one rotation form -> 4x4) and
`orthonormalize` (the nearest rigid transform to a drifted matrix).

Every function that takes a pose (`solve`, `Solver.solve`, `solve_batch`, `solve_path`, a
robot's base and tool, link transforms) applies one rule, in the compiled core: a (4, 4)
array of real numbers (float32 included) whose last row is [0 0 0 1] and whose rotation block
R has an orthonormality defect max|RᵀR − I| of at most `ROTATION_TOLERANCE` (1e-6, above
float32 round-off, a few 1e-7) is accepted, R replaced by the nearest rotation (polar
decomposition); a larger defect is refused with an `InvalidArgumentError` that names
`orthonormalize`, which repairs it explicitly.
"""

from __future__ import annotations

from typing import Any, Optional

import numpy as np

from . import _core
from ._convert import real_array
from ._core import InvalidArgumentError

__all__ = ["ROTATION_TOLERANCE", "orthonormalize", "pose", "quat_xyzw"]

ROTATION_TOLERANCE: float = _core.ROTATION_TOLERANCE
"""Largest orthonormality defect max|RᵀR − I| of a pose's rotation block that is accepted (and
projected onto SO(3)); also the tolerance on a quaternion's norm in `pose`."""


def _numbers(value: Any, count: int, what: str) -> np.ndarray:
    a = real_array(value, what, f"{count} real numbers")
    if a.shape != (count,):
        raise InvalidArgumentError(f"{what}: expected shape ({count},), got {a.shape}")
    if not np.all(np.isfinite(a)):
        raise InvalidArgumentError(f"{what}: expected finite values, got {a.tolist()}")
    return a


def _from_quaternion(q_xyzw: Any) -> np.ndarray:
    q = _numbers(q_xyzw, 4, "quat_xyzw")
    norm = float(np.linalg.norm(q))
    if abs(norm - 1.0) > ROTATION_TOLERANCE:
        raise InvalidArgumentError(
            f"quat_xyzw: expected a unit quaternion (| |q| - 1 | <= {ROTATION_TOLERANCE:g}), got |q| = {norm:.9g}; "
            "divide it by its norm if it is meant as a rotation"
        )
    x, y, z, w = q / norm
    return np.array(
        [
            [1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
            [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
            [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)],
        ]
    )


def _from_rpy(rpy: Any) -> np.ndarray:
    roll, pitch, yaw = _numbers(rpy, 3, "rpy")
    cr, sr, cp, sp, cy, sy = np.cos(roll), np.sin(roll), np.cos(pitch), np.sin(pitch), np.cos(yaw), np.sin(yaw)
    # R = Rz(yaw) Ry(pitch) Rx(roll), multiplied out
    return np.array(
        [
            [cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr],
            [sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr],
            [-sp, cp * sr, cp * cr],
        ]
    )


def pose(
    position: Any,
    *,
    quat_xyzw: Optional[Any] = None,
    rpy: Optional[Any] = None,
    rotation: Optional[Any] = None,
) -> np.ndarray:
    """A (4, 4) float64 pose from a position and exactly one rotation form.

    Parameters
    ----------
    position : (3,) array
        Translation (m).
    quat_xyzw : (4,) array, optional
        Unit quaternion, scalar last (x, y, z, w), as ROS and scipy write it. Its norm must be
        1 within `ROTATION_TOLERANCE`; it is then normalised.
    rpy : (3,) array, optional
        Roll, pitch, yaw (rad) in the URDF convention: R = Rz(yaw) · Ry(pitch) · Rx(roll)
        (rotations about the fixed x, y, z axes, in that order).
    rotation : (3, 3) array, optional
        Rotation matrix; one within `ROTATION_TOLERANCE` of orthonormal (float32) is projected
        onto the nearest rotation.

    Returns
    -------
    (4, 4) float64 array
        [R p; 0 0 0 1].

    Raises
    ------
    TypeError
        Not exactly one of quat_xyzw, rpy, rotation given.
    InvalidArgumentError
        Wrong shapes, non-finite values, a quaternion that is not of unit norm, a rotation
        matrix that is not a rotation (the message names `orthonormalize`).

    Examples
    --------
    >>> T = pose([0.4, 0.0, 0.3], rpy=[0.0, np.pi, 0.0])   # flange pointing down
    """
    given = {k: v for k, v in (("quat_xyzw", quat_xyzw), ("rpy", rpy), ("rotation", rotation)) if v is not None}
    if len(given) != 1:
        got = ", ".join(given) if given else "none"
        raise TypeError(f"pose(): expected exactly one of quat_xyzw=, rpy=, rotation=; got {got}")
    T = np.eye(4)
    T[:3, 3] = _numbers(position, 3, "position")
    if quat_xyzw is not None:
        T[:3, :3] = _from_quaternion(quat_xyzw)
    elif rpy is not None:
        T[:3, :3] = _from_rpy(rpy)
    else:
        R = real_array(rotation, "rotation", "a (3, 3) array of real numbers")
        if R.shape != (3, 3):
            raise InvalidArgumentError(f"rotation: expected shape (3, 3), got {R.shape}")
        T[:3, :3] = R
    return _core.checked_pose(T, "pose")  # the one acceptance rule: refuses, or projects onto SO(3)


def quat_xyzw(R: Any) -> np.ndarray:
    """The unit quaternion (x, y, z, w), w >= 0, of a rotation matrix: the inverse of
    ``pose(p, quat_xyzw=...)`` (Shepperd's method: the largest of w, x, y, z is computed first,
    so no branch divides by a small number)."""
    if np.shape(R) == (3, 3):
        R = np.block([[real_array(R, "R", "a (3, 3) array of real numbers"), np.zeros((3, 1))], [np.zeros((1, 3)), 1.0]])
    M = _core.checked_pose(R, "R")[:3, :3]
    t = np.trace(M)
    if t > max(M[0, 0], M[1, 1], M[2, 2]):
        s = 2.0 * np.sqrt(1.0 + t)
        q = [(M[2, 1] - M[1, 2]) / s, (M[0, 2] - M[2, 0]) / s, (M[1, 0] - M[0, 1]) / s, 0.25 * s]
    elif M[0, 0] >= M[1, 1] and M[0, 0] >= M[2, 2]:
        s = 2.0 * np.sqrt(1.0 + M[0, 0] - M[1, 1] - M[2, 2])
        q = [0.25 * s, (M[0, 1] + M[1, 0]) / s, (M[0, 2] + M[2, 0]) / s, (M[2, 1] - M[1, 2]) / s]
    elif M[1, 1] >= M[2, 2]:
        s = 2.0 * np.sqrt(1.0 + M[1, 1] - M[0, 0] - M[2, 2])
        q = [(M[0, 1] + M[1, 0]) / s, 0.25 * s, (M[1, 2] + M[2, 1]) / s, (M[0, 2] - M[2, 0]) / s]
    else:
        s = 2.0 * np.sqrt(1.0 + M[2, 2] - M[0, 0] - M[1, 1])
        q = [(M[0, 2] + M[2, 0]) / s, (M[1, 2] + M[2, 1]) / s, 0.25 * s, (M[1, 0] - M[0, 1]) / s]
    q = np.array(q)
    return -q if q[3] < 0 else q


def orthonormalize(T: Any) -> np.ndarray:
    """The nearest rigid transform(s) to (..., 4, 4) matrices, or nearest rotation(s) to
    (..., 3, 3) ones: each rotation block replaced by U Vᵀ from its SVD U S Vᵀ (the nearest
    rotation in the Frobenius norm), translations kept. For matrices whose rotation block has
    drifted beyond `ROTATION_TOLERANCE` (accumulated products, rounding), which pose inputs
    refuse.

    Raises
    ------
    InvalidArgumentError
        Other shapes, non-finite values, a last row other than [0 0 0 1], a rotation block with
        det <= 0 (a reflection has no nearby rotation).
    """
    a = real_array(T, "T")
    if a.ndim < 2 or a.shape[-2:] not in ((4, 4), (3, 3)):
        raise InvalidArgumentError(f"T: expected shape (..., 4, 4) or (..., 3, 3), got {a.shape}")
    one = _core.orthonormalize if a.shape[-1] == 4 else _core.nearest_rotation
    flat = np.ascontiguousarray(a).reshape((-1,) + a.shape[-2:])
    out = np.empty_like(flat)
    for k, M in enumerate(flat):
        out[k] = one(M)
    return out.reshape(a.shape)
