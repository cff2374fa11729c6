"""Inverse kinematics by search over joint vectors: `solve` and the reusable `Solver`.

By default each joint in turn moves to the exact minimiser of the error along it (closed form),
and a damped Gauss-Newton SEARCH step on the scalar error joins once those sweeps slow down; that
step evaluates the error's gradient and the Gauss-Newton part of its Hessian (from the flange's
derivatives along each joint, held as 3-vectors; no 6 x n matrix is formed or factorised) and
solves an n x n system by Cholesky. The source's direct searches (``pattern="simple"``,
``"factorial"``, ``"exhaustive"``), and the sweeps with ``search_step="off"``, decide from error
values and evaluate no derivative of the error. docs/search.md says what each mode evaluates.

The search itself lives in the compiled core (`directik._core.Solver`), and so does the
conversion of keyword options: `SolverOptions(**options)` accepts enum members or their names as
lowercase strings (e.g. ``pattern="exhaustive"``, ``decision="pattern_move"``) and rejects
unknown options with `InvalidArgumentError`.

Thread safety: a Robot may be shared; each thread needs its own `Solver`.
"""

from __future__ import annotations

import collections
import threading
import weakref
from typing import Any, Optional

import numpy as np

from . import _core
from ._core import (Decision, ErrorFunction, InvalidArgumentError, JointScaling, Objective, Pattern, SearchStep,
                    SolveResult, SolverOptions, Status, Strategy)

__all__ = ["Decision", "ErrorFunction", "JointScaling", "Objective", "Pattern", "SearchStep", "SolveResult", "Strategy", "Solver", "SolverOptions", "Status", "solve"]

OPTION_NAMES = tuple(
    name for name in dir(SolverOptions) if not name.startswith("_") and not callable(getattr(SolverOptions, name))
)


def require_robot(robot: Any, where: str) -> _core.Robot:
    """`robot` itself if it is a `Robot` (or any `directik._core.Robot`); TypeError naming the expected and
    the actual type otherwise (None included: the compiled core must never see it)."""
    if isinstance(robot, _core.Robot):
        return robot
    hint = f"; load a bundled robot with directik.robots.load({robot!r})" if isinstance(robot, str) else ""
    raise TypeError(f"{where}: expected a directik.Robot, got {type(robot).__name__} ({robot!r:.60}){hint}")


def make_options(**options: Any) -> SolverOptions:
    """`SolverOptions(**options)`: raises InvalidArgumentError on an unknown name or a value of the
    wrong kind. Value ranges are checked by the Solver constructor."""
    return SolverOptions(**options)


class Solver(_core.Solver):
    """IK solver for one robot, reusable for many targets without re-allocation.

    Parameters
    ----------
    robot : Robot
        The robot (shared, not copied).
    **options
        Any `SolverOptions` field; enum options also as lowercase names (``pattern="exhaustive"``).
        Defaults in brackets.

        * Success and budgets: ``tolerance`` [1e-6]: every component of the position error (m) and
          of the rotation vector of R_target^T R (rad) below it; ``max_time`` [0.02] s;
          ``max_evaluations`` [1e8]; ``max_iterations`` [1e8]; ``max_restarts`` [1000].
        * Error: ``error_function`` [``"squared"``; ``"sum_rotation_elements"``,
          ``"sum_xyz_angles"``: the source's eqs. 3.47-3.54]; ``orientation_scale`` c (m/rad)
          [0: automatic, 0.2 x (the summed link offsets + the tool offset)].
        * Search: ``pattern`` [``"exact_coordinate"``; ``"simple"``, ``"factorial"``,
          ``"exhaustive"``]; ``decision`` [``"pattern_move"``; ``"steepest_descent"``,
          ``"opportunistic"``]; ``search_step`` [``"gauss_newton"``; ``"curvature"`` (the exact
          Hessian), ``"secant"``, ``"off"``: the SEARCH step of the exact-coordinate pattern;
          ``"off"`` evaluates no derivative];
          ``search_switch`` [0.3].
        * Step control of the tree patterns: ``initial_step`` [0.25] rad; ``contraction`` [0.5];
          ``expansion`` [1.0]; ``scaling`` [``"lever_arm"``; ``"uniform"``];
          ``max_scale_adaptations`` [2]; ``resolution`` [1e-10] rad or m.
        * Restarts: ``stall_iterations`` [8]; ``stall_factor`` [0.999]; ``strategy``
          [``"restarts"``; ``"annealing"``]; ``annealing_step`` [0.3]; ``annealing_cooling`` [0.8];
          ``rng_seed`` [0]: same inputs and seed give the same result, unless cut off by max_time.
        * Objective (after the first solution): ``objective`` [``"none"``; ``"distance"``,
          ``"manipulability"``, ``"joint_centering"``, or a callable ``f(q) -> float`` to
          minimise]; ``objective_weights`` [all 1]; ``objective_starts`` [-1]: further solutions
          screened (solved, the objective evaluated once), the refinement run from the best; -1:
          16 for ``"distance"`` (half of them near the seed) and ``"manipulability"``, 0 for
          ``"joint_centering"`` and a callable.
        * Goals known by their values (docs/search.md): ``constraints`` [none]: callables
          ``g(q) -> float``, feasible when ``g(q) >= 0``; ``scene`` [None]: a `Scene` of obstacles
          (base frame); ``self_collision`` [False]: the robot's links against each other;
          ``clearance`` [0.0] m. Success then also needs the returned q feasible; a target met
          only infeasibly ends as ``Status.InCollision`` or ``Status.ConstraintViolated``.
          Callables run with the GIL held; an exception they raise ends the solve.

    Raises
    ------
    TypeError
        `robot` is not a Robot (None, a robot's name, ...).
    InvalidArgumentError
        Unknown option or invalid value.

    Notes
    -----
    `solve(target, seed=None)` returns a `SolveResult`; seed None = mid-point of the limits.
    The GIL is released while solving; use one Solver per thread.
    """

    def __init__(self, robot: _core.Robot, **options: Any) -> None:
        super().__init__(require_robot(robot, "Solver"), make_options(**options))
        self.robot = robot


def solve(robot: _core.Robot, target: np.ndarray, seed: Optional[np.ndarray] = None, **options: Any) -> SolveResult:
    """Solve the inverse kinematics of `robot` for flange pose `target`.

    Parameters
    ----------
    robot : Robot
    target : (4, 4) array
        Desired T_base_flange (a rigid transform).
    seed : (n,) array, optional
        Start within the limits; default the mid-point of the limits.
    **options
        As for `Solver`: defaults ``tolerance=1e-6``, ``max_time=0.02`` s, ``max_restarts=1000``,
        ``rng_seed=0``.

    Returns
    -------
    SolveResult
        q, success, status, position_error (m), orientation_error (rad), iterations,
        evaluations, link_products, restarts, elapsed (s); clearance (m) and constraint_value
        when collisions or constraints are checked.
    """
    robot = require_robot(robot, "solve")
    # Fast path: the same robot and options as this thread's last call (the common loop).
    cache = getattr(_solvers, "cache", None)
    last = None if cache is None else cache.last
    try:
        hit = (last is not None and last[0]() is robot and last[1] == options and not last[3].busy
               and last[2] == tuple(map(type, options.values())))
    except (TypeError, ValueError):  # a value whose == is not a bool (an array beside a tuple)
        hit = False
    if hit:
        solver = last[3]
        solver.busy = True
    else:
        solver = _cached_solver(robot, options)
    if solver is None:  # options not hashable (e.g. an array of objective weights), or this thread's solver busy
        return Solver(robot, **options).solve(target, seed)
    try:
        return solver.solve(target, seed)
    finally:
        solver.busy = False


#: Solvers per thread kept by `solve`, the most recently used ones (each holds a workspace).
SOLVER_CACHE_SIZE = 8


class _CachedSolver(_core.Solver):
    """A compiled Solver as `solve` caches it: no reference to the Python robot (the cache holds
    the robot weakly), a busy flag (one solve at a time)."""

    busy = False


class _SolverCache(collections.OrderedDict):
    """One thread's Solvers, least recently used first, and `last`: the entry of the most recent
    call, which `solve` compares with first (None when none, or when its robot was freed)."""

    last: Optional[tuple] = None


_solvers = threading.local()


def _options_key(options: dict) -> Optional[tuple]:
    """A hashable key of the options (value types included: rng_seed=True is not rng_seed=1),
    or None when a value is not hashable."""
    try:
        key = tuple(sorted((k, type(v), v) for k, v in options.items()))
        hash(key)
    except TypeError:
        return None
    return key


def _cached_solver(robot: _core.Robot, options: dict) -> Optional[_CachedSolver]:
    """This thread's Solver for (robot, options), made on first use and marked busy; None when
    the options are not hashable or that Solver is in use (a re-entrant call). Per thread (a
    Solver is not thread-safe), at most SOLVER_CACHE_SIZE per thread, least recently used
    dropped first; keyed on the robot weakly (a Robot is immutable), so a robot that is no
    longer referenced elsewhere is freed, and its Solvers with it."""
    key = _options_key(options)
    if key is None:
        return None
    cache = getattr(_solvers, "cache", None)
    if cache is None:
        cache = _solvers.cache = _SolverCache()
    entry_key = (id(robot), key)
    entry = cache.get(entry_key)
    if entry is not None and entry[0]() is robot:
        ref, solver = entry
        cache.move_to_end(entry_key)
    else:
        try:
            ref = weakref.ref(robot, _forget(cache, entry_key))
        except TypeError:  # a Robot that cannot be referenced weakly: no caching
            return None
        solver = _CachedSolver(robot, make_options(**options))
        cache[entry_key] = (ref, solver)
        while len(cache) > SOLVER_CACHE_SIZE:
            cache.popitem(last=False)
    if solver.busy:
        return None
    solver.busy = True
    # The fast path's entry: a weak reference (the robot stays freeable), the options as given
    # (a copy) and their types (rng_seed=True is not rng_seed=1, though they compare equal).
    cache.last = (ref, dict(options), tuple(map(type, options.values())), solver)
    return solver


def _forget(cache: _SolverCache, entry_key: tuple) -> Any:
    """A weakref callback dropping the cache entry of a robot that was freed."""
    cache_ref = weakref.ref(cache)

    def callback(dead: weakref.ref) -> None:
        c = cache_ref()
        entry = None if c is None else c.get(entry_key)
        if entry is not None and entry[0] is dead:
            del c[entry_key]
        if c is not None and c.last is not None and c.last[0] is dead:
            c.last = None

    return callback
