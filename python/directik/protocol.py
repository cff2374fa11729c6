"""The peer benchmark protocol (TRAC-IK's), shared by `directik bench` and the benchmark suite
(benchmarks/, which times the peers on the same targets).

Per robot: `count` joint vectors uniform within limits (fixed seed) -> targets by FK;
seed = mid-point of the limits (or a random configuration, second run); success =
every component of the pose error below 1e-5 (position in m, orientation as the small
rotation vector in rad), the solution within limits, and the solve within 5 ms.
Success is decided here, from the returned joint vector, never by a solver's own flag.
"""

from __future__ import annotations

import dataclasses
import time
from typing import Callable, Sequence

import numpy as np

__all__ = [
    "ROBOTS",
    "TARGET_SEED",
    "TIME_LIMIT_S",
    "TOLERANCE",
    "ProtocolResult",
    "directik_solve",
    "finite_limits",
    "is_success",
    "make_targets",
    "pose_error",
    "random_seeds",
    "run_protocol",
]

ROBOTS = ("puma560", "ur5", "panda", "kuka_iiwa14")
TOLERANCE = 1e-5
TIME_LIMIT_S = 5e-3
TARGET_SEED = 20261212


def finite_limits(robot) -> tuple[np.ndarray, np.ndarray]:
    """Joint limits with unlimited joints replaced by [-pi, pi]."""
    lo = np.where(np.isfinite(robot.lower), robot.lower, -np.pi)
    hi = np.where(np.isfinite(robot.upper), robot.upper, np.pi)
    return lo, hi


def make_targets(robot, count: int, seed: int = TARGET_SEED) -> tuple[np.ndarray, np.ndarray]:
    """(q_true (count, n), targets (count, 4, 4)) from uniform joint vectors within limits."""
    rng = np.random.default_rng(seed)
    lo, hi = finite_limits(robot)
    q = rng.uniform(lo, hi, size=(count, robot.dof))
    return q, robot.fk(q)


def random_seeds(robot, count: int, seed: int = TARGET_SEED + 1) -> np.ndarray:
    """Second-run seeds: uniform random configurations within limits."""
    rng = np.random.default_rng(seed)
    lo, hi = finite_limits(robot)
    return rng.uniform(lo, hi, size=(count, robot.dof))


def pose_error(T_target: np.ndarray, T: np.ndarray) -> np.ndarray:
    """6 components: position difference (m) and rotation vector of R_target^T R (rad)."""
    dp = T[:3, 3] - T_target[:3, 3]
    R = T_target[:3, :3].T @ T[:3, :3]
    w = np.array([R[2, 1] - R[1, 2], R[0, 2] - R[2, 0], R[1, 0] - R[0, 1]])
    s = 0.5 * np.linalg.norm(w)
    c = 0.5 * (np.trace(R) - 1.0)
    angle = np.arctan2(s, c)
    rotvec = w * (0.5 * angle / s) if s > 1e-12 else 0.5 * w
    return np.concatenate([dp, rotvec])


def is_success(robot, T_target: np.ndarray, q: np.ndarray, elapsed_s: float) -> bool:
    """The protocol's success test, computed from q alone."""
    if q is None or not np.all(np.isfinite(q)) or elapsed_s > TIME_LIMIT_S:
        return False
    if not robot.within_limits(q, 1e-12):
        return False
    return bool(np.all(np.abs(pose_error(T_target, robot.fk(q))) < TOLERANCE))


@dataclasses.dataclass
class ProtocolResult:
    solver: str
    robot: str
    times_s: np.ndarray  # per target, failures included
    success: np.ndarray  # per target

    @property
    def rate(self) -> float:
        return float(np.mean(self.success))

    @property
    def mean_us(self) -> float:
        return float(np.mean(self.times_s) * 1e6)

    @property
    def median_us(self) -> float:
        return float(np.median(self.times_s) * 1e6)

    @property
    def p99_us(self) -> float:
        """The 99th percentile of the solve times (failures included), µs."""
        return float(np.percentile(self.times_s, 99) * 1e6)

    def row(self) -> str:
        return f"{self.robot:<12} {self.solver:<28} {100 * self.rate:6.1f}% {self.mean_us:9.1f} {self.median_us:9.1f}"


def run_protocol(
    name: str,
    robot,
    solve: Callable[[np.ndarray, np.ndarray], tuple[np.ndarray, float]],
    targets: np.ndarray,
    seeds: Sequence[np.ndarray],
) -> ProtocolResult:
    """Run `solve(target, seed) -> (q, elapsed_s)` on every target; the solver reports its own
    elapsed time (measured around the solve call, single thread)."""
    times = np.empty(len(targets))
    ok = np.zeros(len(targets), dtype=bool)
    for k, (T, seed) in enumerate(zip(targets, seeds)):
        q, elapsed = solve(T, seed)
        times[k] = elapsed
        ok[k] = is_success(robot, T, q, elapsed)
    return ProtocolResult(name, robot.name, times, ok)


def directik_solve(robot, **options) -> Callable[[np.ndarray, np.ndarray], tuple[np.ndarray, float]]:
    """directik's solver under the protocol (default options, the protocol's 5 ms budget and a
    norm tolerance of 1e-5, which implies every component below 1e-5; `options` override) as a
    `solve(target, seed) -> (q, elapsed_s)`, timed around the call."""
    from .solver import Solver

    solver = Solver(robot, **{"tolerance": TOLERANCE, "max_time": TIME_LIMIT_S, **options})

    def solve(T, seed):
        t0 = time.perf_counter()
        result = solver.solve(T, seed=seed)
        return np.asarray(result.q), time.perf_counter() - t0

    solve.solver = solver
    return solve
