"""Collision-geometry helpers for robots that come without link geometry (a DH table, a model
file, a bundled robot).

`capsule_links` gives each link a capsule along the segment between consecutive frame origins:
the model the collision protocol (benchmarks/collision_protocol.py), its tests and the
collisions example use. It is a coarse model: where two consecutive frames share an origin
(a spherical wrist) the body gets no capsule, and capsules of neighbouring bodies overlap at
the joints they share (adjacent bodies are never checked against each other).
"""

from __future__ import annotations

import math

import numpy as np

from ._core import Capsule, Robot

__all__ = ["capsule_links"]


def capsule_links(robot: Robot, radius: float) -> Robot:
    """A copy of `robot` where each link's body holds one capsule of `radius` (m) from its frame's
    origin to the next frame's origin (the flange for the last link).

    Body i + 1 (link i) gets the capsule from 0 to ``links[i + 1].fixed[:3, 3]`` in its own frame
    (``tool[:3, 3]`` for the last link), replacing its shapes; a body whose segment is shorter
    than 1e-6 m keeps its shapes. The base body (0) is left as it is.

    Parameters
    ----------
    robot : Robot
    radius : float
        Capsule radius (m), finite and > 0.

    Returns
    -------
    Robot
        The copy (`robot` itself is immutable and unchanged).

    Raises
    ------
    ValueError
        On a radius that is not finite and > 0.
    """
    radius = float(radius)
    if not (math.isfinite(radius) and radius > 0.0):
        raise ValueError(f"radius: expected a finite value > 0 (m), got {radius!r}")
    links = robot.links
    out = robot
    for i in range(len(links)):
        nxt = np.asarray(links[i + 1].fixed)[:3, 3] if i + 1 < len(links) else np.asarray(robot.tool)[:3, 3]
        if np.linalg.norm(nxt) > 1e-6:
            out = out.with_collision_shapes(i + 1, [Capsule(np.zeros(3), nxt, radius)])
    return out
