"""Many targets at once (`solve_batch`, a C++ thread pool) and paths (`solve_path`,
warm-started from the previous solution). Both return arrays, not N Python objects.

Thread safety: a Robot may be shared by any number of threads; each `Solver` must be used
by one thread at a time. `solve_batch` makes one Solver (one workspace) per worker thread.
Ctrl-C during either raises KeyboardInterrupt once the solves in flight are done (each is
bounded by ``max_time``) and every worker thread has been joined.
"""

from __future__ import annotations

import dataclasses
from typing import Any, Optional

import numpy as np

from . import _core
from ._convert import real_array
from ._core import InvalidArgumentError, Status
from .solver import make_options, require_robot

__all__ = ["BatchResult", "PathResult", "solve_batch", "solve_path"]


@dataclasses.dataclass(frozen=True, repr=False)
class BatchResult:
    """Per-target outcomes of `solve_batch` (N targets, n joints).

    Attributes
    ----------
    q : (N, n) float array
        Best joint vector found for each target (within limits).
    success : (N,) bool array
    status : (N,) int array
        `directik.Status` values; `statuses()` gives the enum members.
    position_error : (N,) float array, m
    orientation_error : (N,) float array, rad
    elapsed : (N,) float array, s per solve
    evaluations : (N,) int array
    restarts : (N,) int array
    threads : int
        Worker threads used.
    """

    q: np.ndarray
    success: np.ndarray
    status: np.ndarray
    position_error: np.ndarray
    orientation_error: np.ndarray
    elapsed: np.ndarray
    evaluations: np.ndarray
    restarts: np.ndarray
    threads: int = 1

    def statuses(self) -> list:
        """`status` as a list of `directik.Status` members."""
        return [Status(int(s)) for s in self.status]

    @property
    def solve_rate(self) -> float:
        return float(np.mean(self.success)) if len(self.success) else 0.0

    def _summary(self) -> str:
        n = len(self.success)
        median = f", median {1e6 * float(np.median(self.elapsed)):.1f} us" if n else ""
        return f"{n} solves, {int(np.sum(self.success))} solved ({100 * self.solve_rate:.1f}%){median}"

    def __repr__(self) -> str:
        # The arrays are the attributes; printing them all would bury the summary.
        return f"BatchResult({self._summary()}, threads={self.threads})"


@dataclasses.dataclass(frozen=True, repr=False)
class PathResult(BatchResult):
    """Per-point outcomes of `solve_path`: those of `BatchResult` plus

    Attributes
    ----------
    jump : (N,) bool array
        True where the path breaks: the point failed (no solution), or its solution moved more
        than max_joint_step from the previous solution (the last point that converged; the seed
        before the first).
    joint_step : (N,) float array
        Largest joint change from that previous solution (rad / m; continuous joints wrapped);
        NaN at a failed point.
    total_time : float
        Seconds for the whole path.
    """

    jump: np.ndarray = None  # type: ignore[assignment]
    joint_step: np.ndarray = None  # type: ignore[assignment]
    total_time: float = 0.0

    def __repr__(self) -> str:
        return (f"PathResult({self._summary()}, {int(np.sum(self.jump))} jumps, "
                f"total_time={self.total_time:.4g} s)")


def progress_bar(total: int, unit: str) -> Any:
    """A tqdm bar for `total` items. tqdm is optional (the ``progress`` extra): asked for without it,
    this raises before any work starts instead of showing nothing."""
    try:
        from tqdm import tqdm
    except ImportError as exc:
        raise InvalidArgumentError('progress=True: needs tqdm, which is not installed (pip install tqdm, or '
                                   'pip install ".[progress]" from the directik source tree)') from exc
    return tqdm(total=total, unit=unit)


def _floats(value: Any, what: str) -> np.ndarray:
    return np.ascontiguousarray(real_array(value, what))


def _targets(targets: Any):
    """(N, 4, 4) float array, or a list of Tasks (kept as given; 4x4 entries mean Task.pose)."""
    if isinstance(targets, (list, tuple)) and any(isinstance(t, _core.Task) for t in targets):
        return list(targets)
    if isinstance(targets, _core.Task):
        return [targets]
    a = _floats(targets, "targets")
    if a.shape == (4, 4):
        a = a[None]
    return np.ascontiguousarray(a)


def solve_batch(
    robot: _core.Robot,
    targets: Any,
    seeds: Optional[Any] = None,
    *,
    threads: Optional[int] = None,
    progress: bool = False,
    chunk_size: int = 1000,
    **options: Any,
) -> BatchResult:
    """Solve many IK targets on a C++ thread pool (GIL released, one workspace per thread).

    Results are identical to solving the targets one by one with `directik.solve` and the same
    options (every solve reseeds its restart generator from ``rng_seed``), except where a solve
    runs into ``max_time``, which depends on the machine's load.

    Parameters
    ----------
    robot : Robot
    targets : (N, 4, 4) array, or a list of `directik.Task`
        Desired flange poses (rigid transforms), or tasks (position, pointing, bounded poses).
    seeds : (N, n) array, optional
        Start per target (within limits); default the mid-point of the limits.
    threads : int, optional
        Worker threads; default all cores (at most 4 per core and one per target are started).
    progress : bool
        Show a tqdm progress bar (needs tqdm: ``pip install tqdm``, or the ``progress`` extra),
        advanced as targets finish, solving in chunks of `chunk_size`.
    **options
        Solver options, as for `directik.Solver`.

    Raises
    ------
    TypeError
        `robot` is not a Robot.
    InvalidArgumentError
        Bad shapes, a non-rigid target, a seed outside the limits, an unknown option.
    KeyboardInterrupt
        On Ctrl-C (SIGINT): no new target is started, the worker threads are joined, then it is
        raised (the calling thread checks for signals every 10 ms; the solves in flight finish
        first, each within ``max_time``).
    """
    require_robot(robot, "solve_batch")
    T = _targets(targets)
    opts = make_options(**options)
    nthreads = _thread_count(threads)
    if chunk_size < 1:
        raise InvalidArgumentError(f"chunk_size: expected >= 1, got {chunk_size!r}")
    S = None if seeds is None else _floats(seeds, "seeds")
    bar = progress_bar(len(T), "target") if progress else None
    update = None if bar is None else bar.update
    try:
        parts = [_core.solve_batch(robot, opts, T[start:stop], _seed_rows(S, len(T), start, stop), nthreads, update)
                 for start, stop in _chunks(len(T), chunk_size if progress else len(T))]
    finally:
        if bar is not None:
            bar.close()
    merged = {k: np.concatenate([p[k] for p in parts]) for k in parts[0] if k != "threads"}
    return BatchResult(threads=max(p["threads"] for p in parts), **merged)


def _thread_count(threads: Optional[int]) -> int:
    """0 (the core's default: all cores) for None, else a count >= 1."""
    if threads is None:
        return 0
    if int(threads) < 1:
        raise InvalidArgumentError(f"threads: expected >= 1 or None, got {threads!r}")
    return int(threads)


def _chunks(count: int, step: int):
    """(start, stop) of consecutive chunks of at most `step` items; one empty chunk for none."""
    step = max(step, 1)
    return [(start, min(start + step, count)) for start in range(0, max(count, 1), step)]


def _seed_rows(S: Optional[np.ndarray], count: int, start: int, stop: int) -> Optional[np.ndarray]:
    """The seeds of targets start..stop; seeds of a wrong shape go whole to the core, which
    reports them with their full shape."""
    if S is not None and S.ndim == 2 and S.shape[0] == count:
        return S[start:stop]
    return S


def solve_path(
    robot: _core.Robot,
    targets: Any,
    seed: Any = None,
    *,
    max_joint_step: float = 0.5,
    progress: bool = False,
    **options: Any,
) -> PathResult:
    """Solve a sequence of poses, each warm-started from the previous solution.

    The source's base point is the robot's current configuration: point k starts from the
    solution of the last point that converged (point 0 from `seed`). Points whose solution
    moves more than `max_joint_step` (rad / m, any joint) from that configuration are flagged
    in `jump`. A failed point is failed in every per-point field: ``success`` False, its
    failure ``status``, ``jump`` True and ``joint_step`` NaN (its ``q`` is the best
    configuration found, not a solution); the next point starts from the last solution.

    Parameters
    ----------
    robot : Robot
    targets : (N, 4, 4) array, or a list of `directik.Task`
    seed : (n,) array, optional
        The robot's configuration before the path (within limits); None: the mid-point of the
        limits, as for `solve` and `solve_batch`.
    max_joint_step : float
        Jump threshold, > 0.
    progress : bool
        Show a tqdm progress bar (if tqdm is installed).
    **options
        Solver options, as for `directik.Solver`. For tracking, ``max_restarts=0`` keeps the
        solution on the seed's branch (a restart may land on another branch: a jump).
    """
    require_robot(robot, "solve_path")
    T = _targets(targets)
    try:
        step = float(max_joint_step)
    except (TypeError, ValueError) as exc:
        raise InvalidArgumentError(f"max_joint_step: expected a number, got {max_joint_step!r}") from exc
    bar = progress_bar(len(T), "point") if progress else None
    try:
        q0 = robot.mid_configuration() if seed is None else _floats(seed, "seed")
        r = _core.solve_path(robot, make_options(**options), T, q0, step,
                             None if bar is None else bar.update)
    finally:
        if bar is not None:
            bar.close()
    return PathResult(**r)
