"""The peer protocol (TRAC-IK's): targets, seeds and success rule shared by the benchmark scripts.

Implemented in the package (`directik.protocol`, also run by `directik bench`) and
re-exported here with the suite's target count and the scripts' key=value parser.

Per robot: `count` joint vectors uniform within limits (fixed seed) -> targets by FK;
seed = mid-point of the limits (or a random configuration, second run); success =
every component of the pose error below 1e-5 (position in m, orientation as the small
rotation vector in rad), the solution within limits, and the solve within 5 ms.
Success is decided here, from the returned joint vector, never by a solver's own flag.
"""

from __future__ import annotations

import ast
import os

import numpy as np  # noqa: F401  (kept for scripts that import it from here)

from directik.protocol import (  # noqa: F401  (re-exported for the benchmark scripts)
    ROBOTS,
    TARGET_SEED,
    TIME_LIMIT_S,
    TOLERANCE,
    ProtocolResult,
    finite_limits,
    is_success,
    pose_error,
    run_protocol,
)
from directik import protocol as _protocol

#: Short mode (CI): fewer targets so the whole suite executes in minutes.
SHORT = os.environ.get("DIRECTIK_BENCH_FULL", "") != "1"
COUNT = 100 if SHORT else 1000


def make_targets(robot, count: int = COUNT, seed: int = TARGET_SEED):
    """(q_true (count, n), targets (count, 4, 4)) from uniform joint vectors within limits."""
    return _protocol.make_targets(robot, count, seed)


def random_seeds(robot, count: int = COUNT, seed: int = TARGET_SEED + 1):
    """Second-run seeds: uniform random configurations within limits."""
    return _protocol.random_seeds(robot, count, seed)


def parse_options(items) -> dict:
    """Solver options from the scripts' key=value arguments (values as Python literals, else strings)."""
    out = {}
    for item in items:
        key, _, value = item.partition("=")
        try:
            out[key] = ast.literal_eval(value)
        except (ValueError, SyntaxError):
            out[key] = value
    return out
