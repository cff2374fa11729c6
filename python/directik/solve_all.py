"""Every solution of one pose target: `solve_all`, many short seeded solves of the compiled
direct search, each result verified and de-duplicated.

A 6-joint arm has at most 16 solutions modulo 2π per revolute joint, at most 8 when three
consecutive axes meet in a point (a spherical wrist) or are parallel (Pieper's arms: the
PUMA 560, the UR5); a limited revolute joint whose range exceeds one turn adds q ± 2πk twins
of each, which are distinct configurations of the arm. The direct search finds one solution
per start, the one whose basin the start lies in, so completeness is a matter of starting in
every basin and knowing when to stop.

**Modulo 2π.** On arms of up to 6 joints the starts run on a copy of the robot with its
revolute limits removed (part of the robot's *structure*, built once per robot and cached while
the robot lives): every solution class modulo 2π is one basin there, whole, instead of being cut
into pieces by the limits. A redundant arm keeps its limits: its solutions form a self-motion,
most of which would lie outside them.
Each class found is then placed within the robot's limits: every combination of q_j + 2πk
within them (none when no k fits: that class is outside the limits), at most 4096 per class,
each joint keeping its turns nearest the class's representative in [-π, π) (k = 0, -1, 1,
...; the 4096 shared evenly among the joints, 64 each for two joints of ±2000 rad). Where every
class has at most 4096 placements and the limited revolute joints have both limits within 64
turns, the core places, checks and sorts the rows (`directik::place_classes`); otherwise this
module does, by the rule above.

**Starts.** The first start is the seed (on the robot itself, which validates it). Each new
class queues its *flip starts*: the robot's branch flips applied to it (below). Then, when no
flip start is queued, rounds of starts from a generator seeded with ``rng_seed`` (mt19937_64),
each round (2n starts, at least 8) a Latin hypercube over one turn of each revolute joint and the
limits of each prismatic one (every joint's range cut into as many strata as the round has
starts, each used once, a uniform point within it). The loop runs in the compiled core
(`directik._core.solve_all_classes`): no Python per start.

**Branch structure.** A map q -> s ⊙ q + a (s_j = ±1, a_j ∈ {0, π} on revolute joints) that
leaves the forward kinematics unchanged maps every solution to a solution: for a spherical
wrist (q4 + π, -q5, q6 + π). These maps are found numerically once per robot (all 4^n
candidates on arms of up to 7 joints, each tested on three random configurations to 1e-9)
and applied to every new class, whose images join the set (verified) without a search. Flips
that are *not* exact (q_j -> -q_j, q_j + π, q_j + π on two joints, the wrist-like
(q_j + π, -q_{j+1}, q_{j+2} + π), the mirror-like (q_j + π, π - q_{j+1})) are calibrated once per
robot too, from the solutions of fk(q0) for 12 fixed random q0. With a count bound (a 6R arm)
every class of each such target is found first (an exhaustive search, 40 starts per joint),
each candidate applied to every class and solved from there, and the flips chosen greedily (at
most four): each the one whose addition lets the loop's *flip closure* (a class found queues its
flips; its map images are found with it) reach the most classes, from each class in turn, the
fewest evaluations breaking ties; none that adds nothing. On the UR5 (no exact map) the chosen
(q3 + π, π - q4), (q2 + π, q6 + π), (q5 + π, q6 + π), (q2 + π, q3 + π) let the closure alone
find every class on 92.6% of held-out targets; the flips that reach another class most often on
their own (the previous rule) did on 5.6% (`benchmarks/flip_closure.py`). Without a count bound
(a redundant arm, whose solutions form a self-motion) the flips kept are those whose start from
q0 reaches a solution outside q0's orbit on at least half of the first six q0, the two best.

Each start's SEARCH step joins from its second iteration (``search_switch=0``, not the
solver's 0.3): from a flip start, which lies near a solution but outside the region where
sweeps alone cut the error fast, that takes fewer evaluations (median 65-69 -> 50 on the UR5's
flip starts, `benchmarks/solve_all_starts.py`) and finds the same classes.

**Stopping** (``stop="estimate"``, the default), checked before each start, with a stated basis:

* the count bound of the arm class, when it is known (16 for a 6R arm, 8 for a 6R arm with
  three consecutive axes intersecting or parallel, read from the robot's axes at q = 0), is
  reached: no further class can exist;
* else the Good–Turing estimate of the probability that the next random start lands in a basin
  not yet found, f1 / N (N: random starts so far, the seed's and the Latin-hypercube ones; f1:
  solution orbits, a class with its map images, found by exactly one of them; flip starts aim
  at a branch and are no random draws, so they count in neither), is at most 1/(4 (k + 1))
  with k the orbits found, after at least two rounds of random starts (eight when the arm has
  a count bound: a target whose classes fall short of the bound is rare, and a basin too small
  for the first rounds is then the likelier reason). A redundant arm, where every start finds a
  new point of the self-motion, never meets it and runs to ``max_starts`` or ``max_time``.

``stop="exhaust"`` uses neither and runs to ``max_starts``, ``patience`` or ``max_time``.
``patience`` (optional) stops after that many consecutive starts found no new class.

Each start runs with ``max_restarts=0`` (the diversity is ours, not the solver's generator's),
bounded by an iteration budget (``max_iterations``, default 500 here, well above what a
converging start takes) and by no time budget of its own, so that which start ends where does
not depend on the machine's speed. A start's result is kept only if it passes the check made
here, not the solver's flag: every pose-error component (position in m, rotation vector of
R_target^T R in rad) below ``tolerance``; every returned row also within the limits. A new
class is first polished: solved again from itself to 10^-3 x tolerance (at least 1e-12),
within the same iteration budget. Near a singular configuration a pose within ``tolerance``
leaves the joints loose by far more than ``separation``, and loose copies of one solution
would pass as distinct; a polish that stops short of its tolerance leaves the row a verified
solution, only less precise in joint space.

Stopping also at ``max_time`` (wall clock, checked before each start, so a call may overrun it
by one start and its polish: at most 2 x max_iterations iterations, typically well under a
millisecond) and after ``max_starts`` starts. Ctrl-C is polled between starts (and inside a
start that runs longer than 10 ms) and raises KeyboardInterrupt. The result is deterministic for given inputs and ``rng_seed`` unless the call is cut
off by ``max_time``, which depends on the machine's speed and load.
"""

from __future__ import annotations

import itertools
import math
import threading
import time
import weakref
from typing import Any, Optional

import numpy as np

from . import _core
from ._convert import real_array
from ._core import InvalidArgumentError, JointType
from .protocol import pose_error
from .solver import _options_key, make_options, require_robot

__all__ = ["solve_all"]

_TWO_PI = 2.0 * math.pi
_MAX_SOLUTIONS = 100_000  # guard against an unbounded set (a target on a continuum of solutions)
_MAX_TWINS = 4096  # 2π placements per class found, the nearest ones (see _Joints.placements)
# Solver options that are goals known by their values: solve_all keeps the solutions that meet them.
_VALUE_GOALS = ("scene", "self_collision", "clearance", "constraints")
_MAP_TOL = 1e-9  # a candidate map leaves the FK unchanged to this (m and rotation-matrix units)
_MAX_MAP_DOF = 7  # 4^n candidate maps are tested on arms of up to this many joints
# The starts of the flip calibration, as solve_all runs them by default.
_CALIBRATION_OPTIONS = make_options(max_restarts=0, max_iterations=500, max_time=math.inf, search_switch=0.0)
_STOP_RULES = ("estimate", "exhaust")


_options_cache: dict = {}  # options key -> SolverOptions (never mutated once made)
_OPTIONS_CACHE_SIZE = 64


def _solver_options(options: dict) -> _core.SolverOptions:
    """`make_options(**options)`, remembered for hashable options (a SolverOptions is built
    from scratch only the first time a set of options is seen; at most 64 sets are kept)."""
    key = _options_key(options)
    found = None if key is None else _options_cache.get(key)
    if found is None:
        found = make_options(**options)
        if key is not None:
            if len(_options_cache) >= _OPTIONS_CACHE_SIZE:
                _options_cache.clear()
            _options_cache[key] = found
    return found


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


def _pose_errors(T: np.ndarray, Ts: np.ndarray) -> np.ndarray:
    """`pose_error(T, Ts[k])` for every k at once: (k, 6), position (m) and rotation vector
    of R_target^T R (rad)."""
    dp = Ts[:, :3, 3] - T[:3, 3]
    R = T[:3, :3].T @ Ts[:, :3, :3]
    w = np.stack([R[:, 2, 1] - R[:, 1, 2], R[:, 0, 2] - R[:, 2, 0], R[:, 1, 0] - R[:, 0, 1]], axis=1)
    s = 0.5 * np.linalg.norm(w, axis=1)
    c = 0.5 * (np.trace(R, axis1=1, axis2=2) - 1.0)
    angle = np.arctan2(s, c)
    scale = np.where(s > 1e-12, 0.5 * angle / np.maximum(s, 1e-300), 0.5)
    return np.concatenate([dp, w * scale[:, None]], axis=1)


def _verified(robot: _core.Robot, T: np.ndarray, Q: np.ndarray, tolerance: float, limits: bool = True) -> np.ndarray:
    """`_is_solution` for every row of Q at once: (k,) bool. With limits=False only the pose
    (and finiteness) is checked."""
    ok = np.all(np.isfinite(Q), axis=1)
    if limits:
        ok &= np.all((Q >= robot.lower) & (Q <= robot.upper), axis=1)
    if ok.any():
        Ts = np.asarray(robot.fk(Q[ok])).reshape(-1, 4, 4)
        ok[ok] = np.all(np.abs(_pose_errors(T, Ts)) < tolerance, axis=1)
    return ok


class _Joints:
    """Per-joint facts solve_all needs: sampling interval, continuity, placement modulo 2π."""

    def __init__(self, robot: _core.Robot) -> None:
        n = robot.dof
        self.lower = np.asarray(robot.lower, dtype=float)
        self.upper = np.asarray(robot.upper, dtype=float)
        self.revolute = np.array([t == JointType.Revolute for t in robot.joint_types])
        lo_f, hi_f = np.isfinite(self.lower), np.isfinite(self.upper)
        # q_j + 2π is the same pose only if every link coordinate j drives turns by a whole
        # multiple of it (coupled, mimic, joints with a fractional multiplier do not).
        whole = np.ones(n, dtype=bool)
        for c, m, _ in robot.couplings:
            whole[c] &= float(m).is_integer()
        # The solver's own sampling interval (Robot::sample_interval): the limits; one turn (one
        # metre for a prismatic joint) next to a missing limit, centred on 0 with none.
        span = np.where(self.revolute, _TWO_PI, 1.0)
        self.revolute = self.revolute & whole  # a fractional coupling: no turns, like a prismatic joint
        self.continuous = self.revolute & ~lo_f & ~hi_f
        self.any_continuous = bool(self.continuous.any())
        self.lo = np.where(lo_f, self.lower, np.where(hi_f, self.upper - span, -0.5 * span))
        self.hi = np.where(hi_f, self.upper, np.where(lo_f, self.lower + span, 0.5 * span))
        self.limited = self.revolute & (lo_f | hi_f)  # placed by turns within the limits
        # place_all's fast path: both limits finite on every limited joint, ranges of a few turns.
        width = np.where(self.limited, np.minimum(self.upper, 1e300) - np.maximum(self.lower, -1e300), 0.0)
        self.fast = bool(np.all(lo_f[self.limited] & hi_f[self.limited]) and np.all(width < 64 * _TWO_PI))
        self.n = n

    def wrap(self, q: np.ndarray) -> np.ndarray:
        """Continuous joints into [-π, π); others unchanged (a new array)."""
        return _wrap_where(q, self.continuous) if self.any_continuous else np.array(q, dtype=float)

    def difference(self, a: np.ndarray, b: np.ndarray) -> np.ndarray:
        """a - b with continuous joints wrapped into [-π, π)."""
        d = np.asarray(a, dtype=float) - np.asarray(b, dtype=float)
        return _wrap_where(d, self.continuous) if self.any_continuous else d

    def place_all(self, classes: np.ndarray) -> np.ndarray:
        """`placements` of every class, concatenated; vectorised where the limits span few turns
        and a class has at most _MAX_TWINS placements (the same rows, in order of ascending k
        per joint), `placements` itself otherwise."""
        if not self.fast:
            rows = [self.placements(c) for c in classes]
            return np.concatenate(rows) if rows else np.zeros((0, self.n))
        L = self.limited
        klo = np.where(L, np.ceil((self.lower - classes) / _TWO_PI - 1e-12), 0.0)
        khi = np.where(L, np.floor((self.upper - classes) / _TWO_PI + 1e-12), 0.0)
        counts = (khi - klo + 1).astype(np.int64)
        valid = np.all(counts >= 1, axis=1)
        classes, klo, counts = classes[valid], klo[valid], counts[valid]
        if not len(classes):
            return np.zeros((0, self.n))
        base = classes + _TWO_PI * klo
        most = counts.max(axis=0)
        if np.prod(most) <= _MAX_TWINS:
            # One grid of turn offsets for all classes, each keeping the offsets within its counts.
            grid = np.stack(np.meshgrid(*[np.arange(m) for m in most], indexing="ij"), axis=-1).reshape(-1, self.n)
            keep = np.all(grid[None, :, :] < counts[:, None, :], axis=2)
            rows = (base[:, None, :] + _TWO_PI * grid[None, :, :])[keep]
            return np.clip(rows, self.lower, self.upper)
        blocks = []
        for i in range(len(classes)):
            if np.prod(counts[i]) > _MAX_TWINS:
                blocks.append(self.placements(classes[i]))
                continue
            grid = np.stack(np.meshgrid(*[np.arange(c) for c in counts[i]], indexing="ij"), axis=-1).reshape(-1, self.n)
            blocks.append(np.clip(base[i] + _TWO_PI * grid, self.lower, self.upper))
        return np.concatenate(blocks)

    def placements(self, q: np.ndarray) -> np.ndarray:
        """(m, n): the class of q modulo 2π (q's revolute joints in [-π, π)) placed within the
        limits: every q_j + 2πk within them on each limited revolute joint, continuous joints in
        [-π, π); m = 0 when some joint has no turn within its limits. At most _MAX_TWINS rows:
        when the combinations number more, each joint keeps its turns nearest k = 0 (0, -1, 1,
        -2, 2, ...), as many per joint as the bound allows shared evenly (64 each for two joints
        of ±2000 rad, whose full product is 4e5)."""
        joints = np.flatnonzero(self.limited)
        ranges = []
        for j in joints:
            # Floats: for limits near 1e308 the turn counts exceed any int range numpy has.
            lo, hi = self.lower[j], self.upper[j]
            k_lo = math.ceil((lo - q[j]) / _TWO_PI - 1e-12) if math.isfinite(lo) else -math.inf
            k_hi = math.floor((hi - q[j]) / _TWO_PI + 1e-12) if math.isfinite(hi) else math.inf
            if k_lo > k_hi:
                return np.zeros((0, self.n))
            if not (math.isfinite(k_lo) and math.isfinite(k_hi)):
                k_lo = k_hi = k_lo if math.isfinite(k_lo) else k_hi  # one limit: the turn nearest it
                k_lo = k_hi = max(k_lo, 0) if math.isfinite(lo) else min(k_hi, 0)
            ranges.append((k_lo, k_hi))
        counts = [hi - lo + 1 for lo, hi in ranges]
        keep = [0] * len(ranges)
        budget = _MAX_TWINS
        for rank, i in enumerate(sorted(range(len(ranges)), key=lambda i: counts[i])):
            share = max(1, int(budget ** (1.0 / (len(ranges) - rank)) + 1e-9))
            keep[i] = min(counts[i], share)
            budget //= keep[i]
        turns = [_nearest_turns(lo, hi, m) for (lo, hi), m in zip(ranges, keep)]
        base = self.wrap(q)
        if not len(joints):
            return base[None]
        values = [np.clip(q[j] + _TWO_PI * np.array(t, dtype=float), self.lower[j], self.upper[j])
                  for j, t in zip(joints, turns)]
        rows = np.repeat(base[None], math.prod(len(v) for v in values), axis=0)
        rows[:, joints] = np.stack(np.meshgrid(*values, indexing="ij"), axis=-1).reshape(-1, len(joints))
        return rows


def _wrap_where(q: np.ndarray, mask: np.ndarray) -> np.ndarray:
    out = np.array(q, dtype=float)
    out[..., mask] = (out[..., mask] + math.pi) % _TWO_PI - math.pi
    return out


def _nearest_turns(lo: int, hi: int, count: int) -> list[int]:
    """The `count` integers of [lo, hi] nearest 0: 0, -1, 1, -2, 2, ... (from the end of the
    range nearest 0 when it does not hold 0)."""
    if lo > 0:
        return [lo + i for i in range(count)]
    if hi < 0:
        return [hi - i for i in range(count)]
    out = [0]
    step = 1
    while len(out) < count:
        for k in (-step, step):
            if lo <= k <= hi and len(out) < count:
                out.append(k)
        step += 1
    return out


# ------------------------------------------------------------------ structure of the robot
class _Structure:
    """What solve_all learns once per robot (module docstring): `free`, the robot with its
    revolute limits removed (or the robot itself if a copy would not reproduce its FK);
    `map_signs`, `map_shifts` (m, n), the exact solution maps; `flip_signs`, `flip_shifts`, the
    branch flips whose starts tend to reach another orbit; `start_lo`, `start_hi`, the box the
    starts are drawn from; `bound`, the count bound of the arm class
    modulo 2π (None when unknown)."""

    def __init__(self, robot: _core.Robot) -> None:
        # Up to 6 joints the solutions are isolated points: the search runs modulo 2π. On a
        # redundant arm they form a self-motion that mostly lies outside the limits there.
        self.free = _free_robot(robot) if robot.dof <= 6 else robot
        maps = _solution_maps(self.free)
        n = robot.dof
        self.map_signs, self.map_shifts = _stacked(maps, n)
        self.bound = _count_bound(robot)
        self.joints = _Joints(robot)
        # The starts' box: one turn of each revolute joint of `free`, the limits of the others.
        j = _Joints(self.free)
        self.start_lo = np.where(j.continuous, -math.pi, j.lo)
        self.start_hi = np.where(j.continuous, math.pi, j.hi)
        flips = _branch_flips(self.free, maps, self.start_lo, self.start_hi, self.bound)
        self.flip_signs, self.flip_shifts = _stacked(flips, n)


_structures: "weakref.WeakKeyDictionary[_core.Robot, _Structure]" = weakref.WeakKeyDictionary()
_structures_lock = threading.Lock()


def _structure(robot: _core.Robot) -> _Structure:
    """The cached `_Structure` of `robot` (a Robot is immutable; the cache holds it weakly)."""
    with _structures_lock:
        found = _structures.get(robot)
    if found is None:
        found = _Structure(robot)  # outside the lock: two threads may both build it, the same thing
        with _structures_lock:
            found = _structures.setdefault(robot, found)
    return found


def _check_configurations(robot: _core.Robot, count: int) -> np.ndarray:
    j = _Joints(robot)
    rng = np.random.default_rng(20261218)
    u = rng.random((count, robot.dof))
    lo = np.where(j.revolute, -math.pi, j.lo)
    hi = np.where(j.revolute, math.pi, j.hi)
    return (1.0 - u) * lo + u * hi


def _free_robot(robot: _core.Robot) -> _core.Robot:
    """The robot with every revolute limit removed (continuous joints), the same FK."""
    revolute = np.array([t == JointType.Revolute for t in robot.joint_types])
    if not revolute.any():
        return robot
    lower = np.where(revolute, -np.inf, np.asarray(robot.lower, dtype=float))
    upper = np.where(revolute, np.inf, np.asarray(robot.upper, dtype=float))
    try:
        free = _core.Robot(robot.links, lower, upper, robot.base, robot.tool, name=robot.name)
    except (InvalidArgumentError, TypeError, ValueError):
        return robot
    Q = np.clip(_check_configurations(robot, 4), np.where(revolute, -np.inf, robot.lower), np.where(revolute, np.inf, robot.upper))
    same = np.max(np.abs(np.asarray(free.fk(Q)) - np.asarray(robot.fk(Q)))) <= 1e-12
    return free if same else robot


def _solution_maps(robot: _core.Robot) -> list[tuple[np.ndarray, np.ndarray]]:
    """Every map q -> s ⊙ q + a (s_j = ±1, a_j ∈ {0, π} on revolute joints, identity on
    prismatic ones) but the identity that leaves the FK unchanged on three random
    configurations to _MAP_TOL; none above _MAX_MAP_DOF joints."""
    n = robot.dof
    revolute = [t == JointType.Revolute for t in robot.joint_types]
    if n > _MAX_MAP_DOF or not any(revolute):
        return []
    options = [((1.0, 0.0), (1.0, math.pi), (-1.0, 0.0), (-1.0, math.pi)) if r else ((1.0, 0.0),) for r in revolute]
    combos = np.array(list(itertools.product(*options))[1:])  # (C, n, 2); the first is the identity
    if len(combos) == 0:
        return []
    s, a = combos[:, :, 0], combos[:, :, 1]
    Q = _check_configurations(robot, 3)
    ref = np.asarray(robot.fk(Q)).reshape(1, 3, 4, 4)
    M = (s[:, None, :] * Q[None, :, :] + a[:, None, :]).reshape(-1, n)
    F = np.asarray(robot.fk(M)).reshape(len(combos), 3, 4, 4)
    good = np.max(np.abs(F - ref), axis=(1, 2, 3)) < _MAP_TOL
    return [(s[i].copy(), a[i].copy()) for i in np.flatnonzero(good)]


def _stacked(maps: list[tuple[np.ndarray, np.ndarray]], n: int) -> tuple[np.ndarray, np.ndarray]:
    """(signs, shifts) of the maps q -> signs * q + shifts, as two (len(maps), n) arrays."""
    return np.array([s for s, _ in maps]).reshape(-1, n), np.array([a for _, a in maps]).reshape(-1, n)


def _flip_candidates(revolute: list) -> list[tuple[np.ndarray, np.ndarray]]:
    """q_j -> -q_j and q_j -> q_j + π on each revolute joint; q_j + π on two at once; the
    wrist-like (q_j + π, -q_{j+1}, q_{j+2} + π) and the mirror-like (q_j + π, π - q_{j+1}) on
    consecutive revolute joints."""
    n = len(revolute)
    out = []
    joints = [j for j in range(n) if revolute[j]]
    for j in joints:
        for sign, shift in ((-1.0, 0.0), (1.0, math.pi)):
            s, a = np.ones(n), np.zeros(n)
            s[j], a[j] = sign, shift
            out.append((s, a))
    for j, k in itertools.combinations(joints, 2):
        a = np.zeros(n)
        a[[j, k]] = math.pi
        out.append((np.ones(n), a))
    for j in range(n - 1):
        if revolute[j] and revolute[j + 1]:
            s, a = np.ones(n), np.zeros(n)
            s[j + 1], a[j], a[j + 1] = -1.0, math.pi, math.pi
            out.append((s, a))
        if j + 2 < n and revolute[j] and revolute[j + 1] and revolute[j + 2]:
            s, a = np.ones(n), np.zeros(n)
            s[j + 1], a[j], a[j + 2] = -1.0, math.pi, math.pi
            out.append((s, a))
    return out


def _branch_flips(free: _core.Robot, maps: list, lo: np.ndarray, hi: np.ndarray, bound: Optional[int],
                  configurations: int = 12, keep: int = 4) -> list[tuple[np.ndarray, np.ndarray]]:
    """The branch flips worth a start (module docstring), found once per robot from the
    solutions of fk(q0) for `configurations` fixed random q0. With a count bound (a 6R arm):
    the calibration tables (`_flip_tables`), and the flips chosen greedily, at most `keep`, each
    the one whose addition lets the loop's flip closure reach the most classes (`_closure`),
    fewest evaluations breaking ties; none that adds nothing. Without one: the candidates whose
    start from q0 reaches another orbit (`_flips_reaching_another_orbit`). None on arms of more
    than _MAX_MAP_DOF joints."""
    n = free.dof
    revolute = [t == JointType.Revolute for t in free.joint_types]
    if n > _MAX_MAP_DOF or not any(revolute):
        return []
    rev = np.array(revolute)
    solver = _core.Solver(free, _CALIBRATION_OPTIONS)
    rng = np.random.default_rng(20261219)
    Q0 = lo + (hi - lo) * rng.random((configurations, n))
    candidates = _flip_candidates(revolute)
    if bound is None:
        return _flips_reaching_another_orbit(free, solver, maps, candidates, Q0[:6], rev, lo, hi)
    tables = _flip_tables(free, solver, maps, candidates, Q0, rev, lo, hi, bound)
    chosen: list[int] = []
    best = _closure(tables, chosen)[0]
    while len(chosen) < keep:
        scores = {i: _closure(tables, chosen + [i]) for i in range(len(candidates)) if i not in chosen}
        i = max(scores, key=lambda i: (scores[i][0], -scores[i][2]))
        if scores[i][0] <= best + 1e-12:
            break
        chosen.append(i)
        best = scores[i][0]
    return [candidates[i] for i in chosen]


def _flip_tables(free: _core.Robot, solver: _core.Solver, maps: list, candidates: list, Q0: np.ndarray,
                 rev: np.ndarray, lo: np.ndarray, hi: np.ndarray, bound: int) -> list:
    """Per target fk(q0), q0 in `Q0`: (members, reached, cost). Its classes come from an
    exhaustive search (40 starts per joint); members[c] lists the classes in class c's orbit
    (c and its map images); reached[i][c] is the class that a solve from candidate flip i applied
    to class c reaches (-1: none), cost[i][c] that solve's evaluations."""
    n = free.dof
    signs, shifts = _stacked(maps, n)
    none = np.zeros((0, n))
    flip_signs, flip_shifts = _stacked(candidates, n)
    tables = []
    for q0 in Q0:
        T = np.asarray(free.fk(q0))
        # Every class: 40 starts per joint, no flip starts, no stopping rule but the count bound.
        found = _core.solve_all_classes(
            free, free, _CALIBRATION_OPTIONS, T, q0, separation=1e-3, max_starts=40 * n, patience=0, estimate=False,
            count_bound=bound, max_time=math.inf, rng_seed=0, round_size=max(8, 2 * n), polish_tolerance=1e-12,
            map_signs=signs, map_shifts=shifts, flip_signs=none, flip_shifts=none, start_lo=lo, start_hi=hi, max_twins=0)
        classes, orbit = np.asarray(found["classes"]).reshape(-1, n), np.asarray(found["orbit"])
        starts = np.clip(_wrap_where(flip_signs[:, None, :] * classes[None] + flip_shifts[:, None, :], rev), lo, hi)
        ends = np.empty_like(starts)
        cost = np.zeros(starts.shape[:2])
        for i, c in np.ndindex(*cost.shape):
            r = solver.solve(T, starts[i, c])
            ends[i, c] = r.q if r.success else np.nan
            cost[i, c] = r.evaluations
        reached = np.full(cost.shape, -1)
        if len(classes):
            d = np.max(np.abs(_wrap_where(ends[:, :, None, :] - classes[None, None], rev)), axis=3)  # (flip, from, to)
            reached = np.where(np.min(d, axis=2) <= 1e-3, np.argmin(d, axis=2), -1)
        members = [np.flatnonzero(orbit == o).tolist() for o in orbit]
        tables.append((members, reached.tolist(), cost.tolist()))
    return tables


def _closure(tables: list, flips: list[int]) -> tuple[float, float, float]:
    """The flip closure of `flips` (indices of candidates) as solve_all_classes runs it: a class
    found queues its flips in turn, its map images are found with it. Started from each class of
    each target of `tables` (`_flip_tables`) in turn: the mean fraction of the target's classes
    it reaches, the fraction of closures that reach them all, and the mean evaluations spent."""
    reach, spent = [], []
    for members, reached, cost in tables:
        for first in range(len(members)):
            found = set(members[first])
            queue, evaluations = [first], 0.0
            while queue and len(found) < len(members):
                c = queue.pop(0)
                for i in flips:
                    evaluations += cost[i][c]
                    j = reached[i][c]
                    if j >= 0 and j not in found:
                        found.update(members[j])
                        queue.append(j)
            reach.append(len(found) / len(members))
            spent.append(evaluations)
    if not reach:
        return 0.0, 0.0, 0.0
    return sum(reach) / len(reach), sum(r == 1.0 for r in reach) / len(reach), sum(spent) / len(spent)


def _flips_reaching_another_orbit(free: _core.Robot, solver: _core.Solver, maps: list, candidates: list,
                                  Q0: np.ndarray, rev: np.ndarray, lo: np.ndarray, hi: np.ndarray,
                                  keep: int = 2) -> list:
    """The candidates whose start from q0 reaches a solution outside q0's orbit on at least half
    of the `Q0`, the `keep` best (`_branch_flips` without a count bound)."""
    scores = np.zeros(len(candidates))
    for q0 in Q0:
        T = np.asarray(free.fk(q0))
        orbit = np.array([q0] + [s * q0 + a for s, a in maps])
        for i, (s, a) in enumerate(candidates):
            r = solver.solve(T, np.clip(_wrap_where(s * q0 + a, rev), lo, hi))
            q = np.asarray(r.q, dtype=float)
            if r.success and not np.any(np.all(np.abs(_wrap_where(orbit - q, rev)) <= 1e-3, axis=1)):
                scores[i] += 1
    order = [i for i in np.argsort(-scores, kind="stable") if scores[i] >= 0.5 * len(Q0)][:keep]
    return [candidates[i] for i in order]


def _count_bound(robot: _core.Robot) -> Optional[int]:
    """Solutions modulo 2π of a 6R arm: 8 when three consecutive axes meet in a point or are
    parallel (read at q = 0; both properties hold at every q), else 16; None otherwise."""
    if robot.dof != 6 or any(t != JointType.Revolute for t in robot.joint_types):
        return None
    F = np.asarray(robot.link_frames(np.zeros(6)))
    z = F[1:7, :3, 2]
    o = F[1:7, :3, 3]
    scale = 1.0 + float(np.max(np.linalg.norm(o - o[0], axis=1)))
    for i in range(4):
        zi, oi = z[i:i + 3], o[i:i + 3]
        if all(np.linalg.norm(np.cross(zi[a], zi[b])) < 1e-9 for a, b in ((0, 1), (1, 2), (0, 2))):
            return 8
        P = [np.eye(3) - np.outer(v, v) for v in zi]
        p = np.linalg.lstsq(sum(P), sum(Pk @ ok for Pk, ok in zip(P, oi)), rcond=None)[0]
        if max(np.linalg.norm(Pk @ (p - ok)) for Pk, ok in zip(P, oi)) < 1e-9 * scale:
            return 8
    return 16


def solve_all(
    robot: _core.Robot,
    target: np.ndarray,
    seed: Optional[np.ndarray] = None,
    *,
    max_time: float = 0.05,
    separation: float = 1e-3,
    max_starts: Optional[int] = None,
    patience: Optional[int] = None,
    stop: str = "estimate",
    **options: Any,
) -> np.ndarray:
    """Distinct inverse-kinematics solutions of `robot` for the flange pose `target`.

    Many short direct-search solves from deterministic, diverse starts (the seed, then
    Latin-hypercube rounds from a generator seeded with ``rng_seed``) on the robot with its
    revolute limits removed, so that each solution class modulo 2π is found whole, and from
    branch flips of the classes found; each result verified, polished and de-duplicated; the
    exact solution maps of the robot
    (e.g. a spherical wrist's (q4 + π, -q5, q6 + π)) applied to each class; every class
    placed within the limits (its q + 2πk, at most 4096 per class, the nearest). It stops at
    the count bound of the arm class or by a Good–Turing estimate of the unseen solutions
    (module docstring).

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
        Wall-clock budget of the call (s), > 0; checked before each start (the first call for a
        robot builds its structure outside it: Notes).
    separation : float, keyword-only
        Two solutions are distinct when some joint differs by more than this (rad or m;
        continuous joints wrapped), > 0.
    max_starts : int, optional, keyword-only
        Most local solves; default 64 per joint (384 on a 6-joint arm).
    patience : int, optional, keyword-only
        If given, also stop once this many consecutive starts found no new solution class.
    stop : {"estimate", "exhaust"}, keyword-only
        ``"estimate"`` (default): stop at the arm class's count bound or when the Good–Turing
        estimate of the chance that a start finds a new class is small (module docstring);
        ``"exhaust"``: only by ``max_starts``, ``patience`` or ``max_time``.
    **options
        `SolverOptions` fields for each local solve (tolerance, pattern, ...). Here
        ``max_restarts`` defaults to 0, ``max_iterations`` (the budget of each start) to 500 and
        ``search_switch`` to 0 (the SEARCH step from a start's second iteration: Notes);
        ``rng_seed`` (default 0) seeds the starts generator; ``max_time`` is the total above
        (a local solve has no time budget of its own). ``scene``, ``self_collision``,
        ``clearance`` and ``constraints`` select among the solutions found: only those clear
        of the scene (and of the robot's own links) by the clearance, with every g(q) >= 0,
        are returned.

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
        max_time, separation, max_starts or patience not > 0, an unknown `stop`, unknown or
        invalid solver options.

    Notes
    -----
    Deterministic for given inputs and ``rng_seed`` unless the call is cut off by
    ``max_time``, when it returns the solutions found so far, which depend on the machine's
    speed and load. The first call for a robot also finds its structure (about 4^n forward
    kinematics for the solution maps and about 6,000 short solves to calibrate the flip starts,
    0.1-0.2 s on 6 joints, `benchmarks/solve_all_starts.py`; cached while the robot lives), which
    ``max_time`` does not count.
    Near a singular configuration the solutions form a continuum (e.g. q4 + q6 fixed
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
    patience = None if patience is None else _positive("patience", patience, integer=True)
    if stop not in _STOP_RULES:
        raise InvalidArgumentError(f"solve_all: stop: expected one of {', '.join(map(repr, _STOP_RULES))}, got {stop!r}")
    options = dict(options)
    # The value-only goals filter the solutions found (_feasible); the search itself finds them all.
    goals = {k: options.pop(k) for k in _VALUE_GOALS if k in options}
    goal_options = _solver_options(goals) if goals else None  # checks their types
    options.setdefault("max_restarts", 0)
    options.setdefault("max_iterations", 500)
    options.setdefault("search_switch", 0.0)  # a start's SEARCH step from its second iteration (Notes)
    # No time budget per start: the deadline is checked between starts (module docstring).
    options["max_time"] = math.inf
    solver_options = _solver_options(options)  # also rejects unknown options up front
    tolerance = solver_options.tolerance

    deadline = t0 + max_time
    T = _pose_target(target)
    if seed is None:
        seed_q = np.asarray(robot.mid_configuration(), dtype=float)
    else:
        seed_q = real_array(seed, "seed", "an (n,) array of real numbers")
    rng_seed = solver_options.rng_seed

    # The structure is built once per robot, outside the budget (t0 moves past it).
    building = robot not in _structures
    t_build = time.perf_counter()
    structure = _structure(robot)
    if building:
        deadline += time.perf_counter() - t_build
    round_size = max(8, 2 * n)
    remaining = max(0.0, deadline - time.perf_counter())
    found = _core.solve_all_classes(
        robot, structure.free, solver_options, T, seed_q, separation, max_starts, patience or 0, stop == "estimate",
        structure.bound or 0, remaining, rng_seed, round_size, max(1e-12, 1e-3 * tolerance), structure.map_signs,
        structure.map_shifts, structure.flip_signs, structure.flip_shifts, structure.start_lo, structure.start_hi,
        _MAX_TWINS)
    if found["rows"] is not None:  # placed, verified and sorted by the core (directik::place_classes)
        rows = np.ascontiguousarray(found["rows"], dtype=np.float64).reshape(-1, n)
    else:
        rows = _placed(robot, structure.joints, T, tolerance, found["classes"], seed_q)
    return _feasible(robot, rows, goal_options) if goals else rows


def _feasible(robot: _core.Robot, rows: np.ndarray, goals: _core.SolverOptions) -> np.ndarray:
    """The rows that meet the value-only goals: clear of the scene (and of the robot's own links
    with self_collision) by the clearance, and g(q) >= 0 for every constraint."""
    collisions = goals.scene is not None or goals.self_collision
    keep = np.ones(len(rows), dtype=bool)
    for i, q in enumerate(rows):
        if collisions and robot.in_collision(q, scene=goals.scene, self_collision=goals.self_collision,
                                             clearance=goals.clearance):
            keep[i] = False
        elif any(not (float(g(q)) >= 0.0) for g in goals.constraints):
            keep[i] = False
    return np.ascontiguousarray(rows[keep])


def _placed(robot: _core.Robot, joints: _Joints, T: np.ndarray, tolerance: float, classes: np.ndarray,
            seed_q: np.ndarray) -> np.ndarray:
    """Every class placed within the limits, verified, distinct, sorted by distance to the seed."""
    n = robot.dof
    sols = joints.place_all(np.asarray(classes, dtype=float).reshape(-1, n))
    sols = sols[_verified(robot, T, sols, tolerance)]
    # Classes are distinct modulo 2π, and the placements of one class differ by whole turns.
    if len(sols) > _MAX_SOLUTIONS:
        sols = sols[:_MAX_SOLUTIONS]
    dist = np.linalg.norm(joints.difference(sols, seed_q), axis=1)
    order = np.lexsort((np.arange(len(sols)), dist))  # stable: ties keep discovery order
    return np.ascontiguousarray(sols[order], dtype=np.float64).reshape(-1, n)
