"""Every solution of one pose target: `solve_all`, many short seeded solves of the compiled
direct search, each result verified and de-duplicated.

A 6-joint arm with a spherical wrist has up to 8 solutions (shoulder, elbow and wrist
branches); a limited revolute joint whose range exceeds one turn adds q ± 2πk twins of each,
which are distinct configurations of the arm. The direct search finds one solution per start,
the one whose basin the start lies in, so completeness is a matter of starting in every basin:

* the first start is the seed;
* then rounds of starts from a generator seeded with ``rng_seed``, each round a Latin
  hypercube over the joint ranges (every joint's range cut into as many strata as the round
  has starts, each stratum used once, a uniform point within it).

Starts derived from a solution found (each revolute joint moved half a turn, the relation of
the wrist and shoulder branches) were tried and dropped: they mostly fall back into the basin
they came from. How complete the set is against the number of starts and the time budget is
measured by ``benchmarks/solve_all_completeness.py`` against an analytic PUMA 560 IK.

Each start runs with ``max_restarts=0`` (the diversity is ours, not the solver's generator's),
bounded by an iteration budget (``max_iterations``, default 500 here, well above what a
converging start takes) and by no time budget of its own, so that which start ends where
does not depend on the machine's speed. A start's result is kept only if it passes the check made here, not the
solver's flag: within the limits, and every pose-error component (position in m, rotation
vector of R_target^T R in rad) below ``tolerance``. A new solution is first polished: solved
again from itself to 10^-3 x tolerance (at least 1e-12), within the same iteration budget.
Near a singular configuration a pose within ``tolerance`` leaves the joints loose by far more
than ``separation``, and loose copies of one solution would pass as distinct; a polish that
stops short of its tolerance leaves the row a verified solution, only less precise in joint
space.

The twins of one solution are enumerated lazily, nearest first, and at most 4096 of them are
added: when the combinations over the wide joints number more (two joints of ±2000 rad give
4 x 10^5), each joint keeps its turns nearest the solution (k = 0, -1, 1, -2, 2, ...), the
4096 shared evenly among the joints (64 turns each for two). ``max_time`` is checked before each
twin after the first as well.

Stopping: at ``max_time`` (wall clock, checked before each start, so a call may overrun it
by one start and its polish: at most 2 x max_iterations iterations, typically well under a
millisecond), after ``max_starts`` starts, or when ``patience`` consecutive starts found
nothing new. The result is deterministic for given inputs and ``rng_seed`` when the call ends
by ``max_starts`` or ``patience``; a call cut off by ``max_time`` returns what it had, which
depends on the machine's speed and load.
"""

from __future__ import annotations

import itertools
import math
import time
from typing import Any, Iterator, Optional

import numpy as np

from . import _core
from ._convert import real_array
from ._core import InvalidArgumentError, JointType
from .protocol import pose_error
from .solver import Solver, make_options, require_robot

__all__ = ["solve_all"]

_TWO_PI = 2.0 * math.pi
_MAX_SOLUTIONS = 100_000  # guard against an unbounded set (a target on a continuum of solutions)
_MAX_TWINS = 4096  # 2π twins added per solution found, the nearest ones (see _Joints.twins)


def _positive(name: str, value: Any, integer: bool = False) -> float:
    """`value` as a finite positive number (an int when `integer`); clear errors otherwise."""
    kind = "an int" if integer else "a number"
    if isinstance(value, bool) or not isinstance(value, (int, float, np.integer, np.floating)):
        raise TypeError(f"solve_all: {name}: expected {kind} > 0, got {type(value).__name__} ({value!r:.60})")
    if integer and not isinstance(value, (int, np.integer)):
        raise TypeError(f"solve_all: {name}: expected an int > 0, got {type(value).__name__} ({value!r})")
    if not (math.isfinite(float(value)) and value > 0):
        raise InvalidArgumentError(f"solve_all: {name}: expected a finite value > 0, got {value!r}")
    return int(value) if integer else float(value)


def _is_solution(robot: _core.Robot, T: np.ndarray, q: np.ndarray, tolerance: float) -> bool:
    """The check every returned row passes, made here from q alone (not the solver's flag):
    within the limits, and every pose-error component below `tolerance`."""
    if not np.all(np.isfinite(q)) or not robot.within_limits(q, 0.0):
        return False
    return bool(np.all(np.abs(pose_error(T, robot.fk(q))) < tolerance))


def _pose_target(target: Any) -> np.ndarray:
    """The (4, 4) pose of `target`: an array (checked as every pose input is) or a
    `Task.pose(T)` without bounds. Partial tasks are refused: their solutions form a continuum."""
    if isinstance(target, _core.Task):
        free = np.asarray(target.bounds) > 0
        if target.kind != _core.Task.Kind.Pose or free.any():
            what = f"Task.{target.kind.name.lower()}" + (" with bounds" if target.kind == _core.Task.Kind.Pose else "")
            raise InvalidArgumentError(
                f"solve_all: target: expected a full pose (a (4, 4) array or Task.pose(T) without bounds), got a "
                f"{what} task, whose solutions form a continuum; use directik.solve for one of them")
        return _core.checked_pose(target.target, "target")
    if target is None:
        raise TypeError("solve_all: target: expected a (4, 4) array of real numbers or a directik.Task, got None")
    T = real_array(target, "solve_all: target", "a (4, 4) array of real numbers or a directik.Task", error=TypeError)
    return _core.checked_pose(T, "target")


class _Joints:
    """Per-joint facts solve_all needs: sampling interval, continuity, 2π twins."""

    def __init__(self, robot: _core.Robot) -> None:
        n = robot.dof
        self.lower = np.asarray(robot.lower, dtype=float)
        self.upper = np.asarray(robot.upper, dtype=float)
        revolute = np.array([t == JointType.Revolute for t in robot.joint_types])
        lo_f, hi_f = np.isfinite(self.lower), np.isfinite(self.upper)
        # q_j + 2π is the same pose only if every link coordinate j drives turns by a whole
        # multiple of it (coupled, mimic, joints with a fractional multiplier do not).
        whole = np.ones(n, dtype=bool)
        for c, m, _ in robot.couplings:
            whole[c] &= float(m).is_integer()
        self.continuous = revolute & ~lo_f & ~hi_f & whole
        self.any_continuous = bool(self.continuous.any())
        # The solver's own sampling interval (Robot::sample_interval): the limits; one turn (one
        # metre for a prismatic joint) next to a missing limit, centred on 0 with none.
        span = np.where(revolute, _TWO_PI, 1.0)
        lo = np.where(lo_f, self.lower, np.where(hi_f, self.upper - span, -0.5 * span))
        hi = np.where(hi_f, self.upper, np.where(lo_f, self.lower + span, 0.5 * span))
        self.lo, self.hi = lo, hi
        # Twins q_j ± 2πk: limited (both sides) revolute joints whose range exceeds one turn.
        self.twin = revolute & whole & lo_f & hi_f & (0.5 * self.upper - 0.5 * self.lower > math.pi)  # no overflow at ±1e308
        self.n = n

    def wrap(self, q: np.ndarray) -> np.ndarray:
        """Continuous joints into [-π, π); others unchanged (a new array)."""
        out = np.array(q, dtype=float)
        if self.any_continuous:
            c = self.continuous
            out[..., c] = (out[..., c] + math.pi) % _TWO_PI - math.pi
        return out

    def difference(self, a: np.ndarray, b: np.ndarray) -> np.ndarray:
        """a - b with continuous joints wrapped into [-π, π)."""
        d = np.asarray(a, dtype=float) - np.asarray(b, dtype=float)
        if self.any_continuous:
            c = self.continuous
            d[..., c] = (d[..., c] + math.pi) % _TWO_PI - math.pi
        return d

    def twins(self, q: np.ndarray) -> Iterator[np.ndarray]:
        """q and its twins q + 2πk within the limits (k an integer per twin joint), at most
        _MAX_TWINS in all, lazily: when all combinations would number more, each joint keeps
        its turns nearest to q (k = 0, -1, 1, -2, 2, ...), as many per joint as the bound allows
        shared evenly (64 each for two joints of ±2000 rad, whose full product is 4e5)."""
        joints = np.flatnonzero(self.twin)
        ranges = []
        for j in joints:
            # Floats: for limits near 1e308 the turn counts exceed any int range numpy has.
            k_lo = math.ceil((self.lower[j] - q[j]) / _TWO_PI - 1e-12)
            k_hi = math.floor((self.upper[j] - q[j]) / _TWO_PI + 1e-12)
            ranges.append((min(k_lo, 0), max(k_hi, 0)))
        # The count per joint: the smallest ranges first, each taking its even share of what is left.
        counts = [hi - lo + 1 for lo, hi in ranges]
        keep = [0] * len(ranges)
        budget = _MAX_TWINS
        for rank, i in enumerate(sorted(range(len(ranges)), key=lambda i: counts[i])):
            share = max(1, int(budget ** (1.0 / (len(ranges) - rank)) + 1e-9))
            keep[i] = min(counts[i], share)
            budget //= keep[i]
        turns = [_nearest_turns(lo, hi, m) for (lo, hi), m in zip(ranges, keep)]
        for ks in itertools.product(*turns):
            t = np.array(q, dtype=float)
            for j, k in zip(joints, ks):
                t[j] = min(max(q[j] + _TWO_PI * k, self.lower[j]), self.upper[j])
            yield t


def _nearest_turns(lo: int, hi: int, count: int) -> list[int]:
    """The `count` integers of [lo, hi] (which holds 0) nearest 0: 0, -1, 1, -2, 2, ..."""
    out = [0]
    step = 1
    while len(out) < count:
        for k in (-step, step):
            if lo <= k <= hi and len(out) < count:
                out.append(k)
        step += 1
    return out


class _StartGenerator:
    """Deterministic stream of start configurations: Latin-hypercube rounds of `round_size`."""

    def __init__(self, joints: _Joints, rng: np.random.Generator, round_size: int) -> None:
        self.j = joints
        self.rng = rng
        self.round_size = round_size
        self.queue: list[np.ndarray] = []

    def _round(self) -> None:
        n, m = self.j.n, self.round_size
        strata = np.argsort(self.rng.random((m, n)), axis=0)  # (m, n): a permutation per joint
        u = (strata + self.rng.random((m, n))) / m
        # lo + (hi - lo) u, without overflowing hi - lo for limits beyond ±9e307.
        self.queue = list(np.minimum((1.0 - u) * self.j.lo + u * self.j.hi, self.j.hi)[::-1])  # popped from the end

    def next(self) -> np.ndarray:
        if not self.queue:
            self._round()
        return self.queue.pop()


def solve_all(
    robot: _core.Robot,
    target: np.ndarray,
    seed: Optional[np.ndarray] = None,
    *,
    max_time: float = 0.05,
    separation: float = 1e-3,
    max_starts: Optional[int] = None,
    patience: Optional[int] = None,
    **options: Any,
) -> np.ndarray:
    """Distinct inverse-kinematics solutions of `robot` for the flange pose `target`.

    Many short direct-search solves from deterministic, diverse starts (the seed, then
    Latin-hypercube rounds over the joint ranges from a generator seeded with ``rng_seed``);
    each result verified here, polished and de-duplicated; the 2π twins of joints whose limit
    range exceeds one turn added (at most 4096 per solution, the nearest; module docstring).

    Parameters
    ----------
    robot : Robot
    target : (4, 4) array or Task
        Desired T_base_flange (a rigid transform; checked as by `Solver.solve`), or
        ``Task.pose(T)`` without bounds. Partial tasks (bounds, position, pointing) are refused:
        their solutions form a continuum.
    seed : (n,) array, optional
        The configuration the solutions are sorted by distance to, and the first start;
        default the mid-point of the limits.
    max_time : float, keyword-only
        Wall-clock budget of the whole call (s), > 0; checked before each start and each 2π twin.
    separation : float, keyword-only
        Two solutions are distinct when some joint differs by more than this (rad or m;
        continuous joints wrapped), > 0.
    max_starts : int, optional, keyword-only
        Most local solves; default 64 per joint (384 on a 6-joint arm).
    patience : int, optional, keyword-only
        Stop once this many consecutive starts found no new solution; default 16 per joint
        (96 on a 6-joint arm).
    **options
        `SolverOptions` fields for each local solve (tolerance, pattern, ...). Here
        ``max_restarts`` defaults to 0 and ``max_iterations`` (the budget of each start) to 500;
        ``rng_seed`` (default 0) seeds the starts generator; ``max_time`` is the total above
        (a local solve has no time budget of its own).

    Returns
    -------
    (k, n) float64 array
        Distinct solutions, each within the limits and with every pose-error component
        (position, m; rotation vector of R_target^T R, rad) below ``tolerance``; continuous
        joints in [-π, π); sorted by distance to the seed (Euclidean in joint space, rad and
        m alike, continuous joints wrapped). k = 0 (a (0, n) array) when none was found.

    Raises
    ------
    TypeError
        `robot` is not a Robot; `target` neither an array nor a Task; a numeric parameter of
        the wrong type.
    InvalidArgumentError
        Non-rigid or non-finite target, a partial task, seed of the wrong length / outside the limits,
        max_time, separation, max_starts or patience not > 0, unknown or invalid solver
        options.

    Notes
    -----
    Deterministic for given inputs and ``rng_seed`` when the call ends by ``max_starts`` or
    ``patience``; a call cut off by ``max_time`` returns the solutions found so far, which depend on the machine's speed and
    load. Near a singular configuration the solutions form a continuum (e.g. q4 + q6 fixed
    at q5 = 0 on a spherical wrist); the result then holds several points of it, each a
    true solution, no two within `separation` of each other. On a redundant arm (7 joints
    and more) every start finds a new point of the self-motion, so the call ends by
    ``max_starts`` or ``max_time`` and the result is a sample of that family.
    """
    t0 = time.perf_counter()
    robot = require_robot(robot, "solve_all")
    max_time = _positive("max_time", max_time)
    separation = _positive("separation", separation)
    n = robot.dof
    max_starts = 64 * n if max_starts is None else _positive("max_starts", max_starts, integer=True)
    patience = 16 * n if patience is None else _positive("patience", patience, integer=True)
    options = dict(options)
    options.setdefault("max_restarts", 0)
    options.setdefault("max_iterations", 500)
    # No time budget per start: the deadline is checked between starts (module docstring).
    options["max_time"] = math.inf
    rng_seed = options.get("rng_seed", 0)
    tolerance = make_options(**options).tolerance  # also rejects unknown options up front

    deadline = t0 + max_time
    T = _pose_target(target)
    joints = _Joints(robot)
    solver = Solver(robot, **options)
    if seed is None:
        seed_q = np.asarray(robot.mid_configuration(), dtype=float)
    else:
        seed_q = real_array(seed, "seed", "an (n,) array of real numbers")
    first = solver.solve(T, seed_q)  # validates the seed (length, finiteness, limits) and the target
    try:
        rng = np.random.default_rng(int(rng_seed))
    except (TypeError, ValueError) as exc:  # make_options accepted it, so this is defensive
        raise InvalidArgumentError(f"solve_all: rng_seed: expected an int >= 0, got {rng_seed!r}") from exc
    starts = _StartGenerator(joints, rng, round_size=max(8, 2 * n))

    # Polish each new solution from itself (so it stays in its basin); see the module docstring.
    polish_tolerance = max(1e-12, 1e-3 * tolerance)
    polisher = Solver(robot, **{**options, "tolerance": polish_tolerance})
    found: list[np.ndarray] = []
    found_rows = np.zeros((0, n))  # `found` as one array, for the distinctness test

    def verified(q: np.ndarray) -> bool:
        return _is_solution(robot, T, q, tolerance)

    def known(q: np.ndarray) -> bool:
        return bool(np.any(np.all(np.abs(joints.difference(found_rows, q)) <= separation, axis=1)))

    def consider(result) -> None:
        """Verify, polish and add a start's result and its twins; reset `since_new` if new."""
        nonlocal since_new, found_rows
        since_new += 1
        q = joints.wrap(np.asarray(result.q, dtype=float))
        if not result.success or known(q):
            return
        polished = joints.wrap(np.asarray(polisher.solve(T, q).q, dtype=float))
        if verified(polished):
            q = polished
        elif not verified(q):
            return
        added = False
        for i, t in enumerate(joints.twins(q)):
            if i > 0 and time.perf_counter() >= deadline:
                break  # max_time bounds the twins too; q itself (the first) is always considered
            if verified(t) and not known(t):
                found.append(t)
                found_rows = np.vstack([found_rows, t])
                added = True
        if added:
            since_new = 0

    since_new = 0
    count = 1
    consider(first)
    while count < max_starts and since_new < patience and len(found) < _MAX_SOLUTIONS:
        if time.perf_counter() >= deadline:
            break
        result = solver.solve(T, starts.next())
        count += 1
        consider(result)

    if not found:
        return np.zeros((0, n))
    sols = np.asarray(found)
    dist = np.linalg.norm(joints.difference(sols, seed_q), axis=1)
    order = np.lexsort((np.arange(len(sols)), dist))  # stable: ties keep discovery order
    return np.ascontiguousarray(sols[order], dtype=np.float64)
