"""Reachability maps (capability maps, Zacharias et al. 2007; ROS's reuleaux): which poses of
a voxelised workspace a robot reaches, solved by IK pose by pose, locally on `solve_batch`'s
thread pool or on a Dask cluster.

Layout of a map with X x Y x Z voxels and K orientations:

* voxel (i, j, k) has its centre at ``origin + (i + 0.5, j + 0.5, k + 0.5) * resolution``
  (base/world frame, m);
* orientation k is a flange frame whose z axis is the approach direction ``d_k``: K points
  evenly on the unit sphere (Fibonacci / golden-angle spiral, z_k = 1 - (2k + 1)/K,
  azimuth k * pi * (3 - sqrt 5)), deterministic; the roll about d_k is fixed by the flange x axis
  = normalise(world_z x d_k) (never degenerate: abs(z_k) < 1);
* ``reachable[i, j, k, o]`` is True when IK converged for (centre, orientation o) within the
  solve tolerance; ``index = reachable.mean(-1)`` is the reachability index; voxels whose centre
  lies beyond the robot's reach (an upper bound from the link lengths, `reach_sphere`) are not
  solved (``solved`` False) and count as unreachable.

Determinism: every pose is solved independently from the mid-point of the limits with the
same options (``rng_seed`` fixed) and, by default, no wall-clock budget (``max_time`` = inf,
``max_restarts`` = 10 bound the work), so a map is identical whatever the chunking, the number of
threads or the machines; a finite ``max_time`` makes results depend on the machine's load.

File format (``save`` / ``load``): a NumPy ``.npz`` archive with ``format`` =
"directik-reachability-map", ``version`` = 1, ``shape`` (X, Y, Z, K) int64, ``reachable_bits``
uint8 = ``np.packbits(reachable.ravel())`` (C order, big bit order: 1 bit per pose),
``solved_bits`` = ``np.packbits(solved.ravel())``, ``origin`` (3,), ``resolution`` (),
``rotations`` (K, 3, 3) flange orientations, ``robot_name`` and ``solve_options`` (JSON text).
"""

from __future__ import annotations

import contextlib
import dataclasses
import json
import math
import os
import uuid
import zipfile
from typing import Any, Optional, Sequence

import numpy as np

from . import _core
from ._convert import real_array
from ._core import InvalidArgumentError, JointType
from .batch import progress_bar
from .solver import make_options, require_robot

__all__ = ["ReachabilityMap", "approach_directions", "orientation_frames", "reach_sphere", "reachability_map",
           "sampled_reachability_map"]

MAP_FORMAT = "directik-reachability-map"
MAP_VERSION = 1
#: Solve options of a map unless overridden: the peer protocol's tolerance, a bounded number of
#: restarts instead of a wall-clock budget (deterministic maps), a fixed restart seed.
MAP_SOLVE_OPTIONS = {"tolerance": 1e-5, "max_restarts": 10, "max_time": math.inf, "rng_seed": 0}


def _json_value(value: Any) -> Any:
    """An option value as JSON holds it: numpy scalars and arrays as numbers and lists, enums by
    name, non-finite floats as text ("inf"); TypeError for anything else JSON cannot hold."""
    if isinstance(value, (np.ndarray, np.generic)):
        value = value.tolist()
    if isinstance(value, (list, tuple)):
        return [_json_value(v) for v in value]
    if hasattr(value, "name") and not isinstance(value, (str, int, float)):
        return value.name
    if isinstance(value, float) and not math.isfinite(value):
        return str(value)
    if value is None or isinstance(value, (str, int, float, dict)):
        return value
    if isinstance(value, _core.Scene):  # recorded by its shapes' reprs (not rebuilt by load)
        return {"scene": [repr(shape) for shape in value]}
    if callable(value):  # a constraint or objective: recorded by name (not rebuilt by load)
        return f"<callable {getattr(value, '__module__', '?')}.{getattr(value, '__qualname__', repr(value))}>"
    raise TypeError(f"{value!r} ({type(value).__name__}) is not JSON serializable")


def approach_directions(count: int) -> np.ndarray:
    """`count` unit vectors evenly on the sphere (Fibonacci spiral), shape (count, 3)."""
    if int(count) != count or count < 1:
        raise InvalidArgumentError(f"orientations: expected an integer >= 1, got {count!r}")
    k = np.arange(int(count), dtype=float)
    z = 1.0 - (2.0 * k + 1.0) / count
    r = np.sqrt(np.maximum(0.0, 1.0 - z * z))
    phi = k * math.pi * (3.0 - math.sqrt(5.0))
    return np.stack([r * np.cos(phi), r * np.sin(phi), z], axis=1)


def orientation_frames(count: int) -> np.ndarray:
    """Flange orientations (count, 3, 3): z axis = approach direction k, x = normalise(world_z x z)."""
    d = approach_directions(count)
    x = np.cross(np.array([0.0, 0.0, 1.0]), d)
    x /= np.linalg.norm(x, axis=1, keepdims=True)
    y = np.cross(d, x)
    return np.stack([x, y, d], axis=2)


def reach_sphere(robot: _core.Robot) -> tuple:
    """(centre (3,), radius) of a sphere that contains every flange position of `robot`:
    `Robot.reach_center` and `Robot.reach_radius` (the solver's out-of-reach test). Raises
    InvalidArgumentError for an unlimited prismatic joint (an infinite radius)."""
    radius = robot.reach_radius
    if not math.isfinite(radius):
        i = next(i for i, t in enumerate(robot.joint_types)
                 if t == JointType.Prismatic and not math.isfinite(max(abs(robot.lower[i]), abs(robot.upper[i]))))
        raise InvalidArgumentError(
            f"reach of joint {i + 1}: expected finite prismatic limits, got [{robot.lower[i]}, {robot.upper[i]}];"
            " pass extent=")
    centre = np.asarray(robot.reach_center, dtype=float)
    return centre, radius


@dataclasses.dataclass(frozen=True, eq=False, repr=False)
class ReachabilityMap:
    """Outcome of `reachability_map` (see the module docstring for the layout and file format).

    Attributes
    ----------
    reachable : (X, Y, Z, K) bool array
    solved : (X, Y, Z) bool array
        Voxels that were solved (False: beyond the reach bound, unreachable without solving).
    origin : (3,) array
        Lower corner of the grid (m).
    resolution : float
        Voxel edge (m).
    rotations : (K, 3, 3) array
        Flange orientation of each of the K poses per voxel (z axis = approach direction).
    robot_name : str
    solve_options : dict
        The options every pose was solved with (non-default ones, JSON-able).
    """

    reachable: np.ndarray
    solved: np.ndarray
    origin: np.ndarray
    resolution: float
    rotations: np.ndarray
    robot_name: str = "robot"
    solve_options: dict = dataclasses.field(default_factory=dict)

    @property
    def shape(self) -> tuple:
        return self.reachable.shape

    def __repr__(self) -> str:
        X, Y, Z, K = self.shape
        solved = self.index[self.solved]
        mean = f", mean index of the solved voxels {solved.mean():.3f}" if solved.size else ""
        return (f"ReachabilityMap({self.robot_name!r}, {X}x{Y}x{Z} voxels of {100 * self.resolution:g} cm x {K} "
                f"orientations, {int(self.solved.sum())} voxels solved, {int(self.reachable.sum())} poses "
                f"reachable{mean})")

    @property
    def index(self) -> np.ndarray:
        """(X, Y, Z) reachability index: the fraction of the K orientations solved."""
        return self.reachable.mean(axis=-1)

    @property
    def axes(self) -> tuple:
        """Voxel-centre coordinates along x, y, z (three 1-D arrays, m)."""
        return tuple(self.origin[a] + (np.arange(n) + 0.5) * self.resolution for a, n in enumerate(self.shape[:3]))

    @property
    def centers(self) -> np.ndarray:
        """(X, Y, Z, 3) voxel centres (m)."""
        return np.stack(np.meshgrid(*self.axes, indexing="ij"), axis=-1)

    @property
    def directions(self) -> np.ndarray:
        """(K, 3) approach directions (the flange z axes)."""
        return self.rotations[:, :, 2]

    def save(self, path: Any) -> None:
        """Write the map as a compressed .npz, one bit per pose (format in the module docstring).

        A path (numpy appends ``.npz`` when it lacks it) is written atomically: to a temporary file
        in the same folder, then renamed over the target, so a failed save leaves any earlier file
        as it was. numpy scalars and arrays among `solve_options` are stored as JSON numbers and
        lists; another value that JSON cannot hold raises InvalidArgumentError before anything is
        written."""
        try:
            options = json.dumps(self.solve_options, sort_keys=True, default=_json_value)
        except TypeError as exc:
            raise InvalidArgumentError(f"solve_options: expected values JSON can hold, got {exc}") from exc
        arrays = dict(
            format=np.array(MAP_FORMAT), version=np.array(MAP_VERSION), shape=np.array(self.shape, dtype=np.int64),
            reachable_bits=np.packbits(self.reachable.ravel()), solved_bits=np.packbits(self.solved.ravel()),
            origin=np.asarray(self.origin, dtype=float), resolution=np.array(float(self.resolution)),
            rotations=np.asarray(self.rotations, dtype=float), robot_name=np.array(self.robot_name),
            solve_options=np.array(options))
        if not isinstance(path, (str, os.PathLike)):  # an open file: written in place
            np.savez_compressed(path, **arrays)
            return
        target = os.fspath(path)
        if not target.endswith(".npz"):
            target += ".npz"
        tmp = f"{target}.{uuid.uuid4().hex[:12]}.tmp"  # same folder (os.replace stays a rename), umask mode
        f = open(tmp, "xb")
        try:
            with f:
                np.savez_compressed(f, **arrays)
            os.replace(tmp, target)
        except BaseException:
            os.unlink(tmp)
            raise

    @classmethod
    def load(cls, path: Any) -> "ReachabilityMap":
        """Read a map written by `save`. InvalidArgumentError naming the file for another file or
        version, or a damaged one: unreadable, an entry missing, or arrays whose sizes disagree
        with the stored shape (a truncated bit array, K = 0)."""
        try:
            with contextlib.ExitStack() as stack:
                # opened here, so that a damaged archive does not leave numpy's file handle open
                source = stack.enter_context(open(path, "rb")) if isinstance(path, (str, os.PathLike)) else path
                f = stack.enter_context(np.load(source, allow_pickle=False))
                return cls._from_archive(f, path)
        except InvalidArgumentError:
            raise
        except (OSError, EOFError, KeyError, ValueError, TypeError, zipfile.BadZipFile) as exc:
            raise InvalidArgumentError(f"{path}: expected a {MAP_FORMAT} file, got one that cannot be read "
                                       f"({type(exc).__name__}: {exc})") from exc

    @classmethod
    def _from_archive(cls, f: Any, path: Any) -> "ReachabilityMap":
        fmt = str(f["format"]) if "format" in f.files else None
        if fmt != MAP_FORMAT:
            raise InvalidArgumentError(f"{path}: expected a {MAP_FORMAT} file, got format {fmt!r}")
        version = int(f["version"])
        if version != MAP_VERSION:
            raise InvalidArgumentError(f"{path}: expected map version {MAP_VERSION}, got {version}")
        stored = f["shape"]
        if stored.shape != (4,) or stored.dtype.kind not in "iu" or np.any(stored < 1):
            raise InvalidArgumentError(f"{path}: shape: expected 4 integers >= 1 (X, Y, Z, K), got {stored.tolist()}")
        shape = tuple(int(s) for s in stored)
        count = math.prod(shape)
        entries = {"reachable_bits": count, "solved_bits": count // shape[3]}
        bits = {}
        for name, poses in entries.items():
            bits[name] = f[name]
            expected = (poses + 7) // 8
            if bits[name].dtype != np.uint8 or bits[name].shape != (expected,):
                raise InvalidArgumentError(f"{path}: {name}: expected {expected} bytes (uint8) for shape {shape}, got "
                                           f"{bits[name].size} ({bits[name].dtype}, shape {bits[name].shape})")
        origin, rotations = f["origin"], f["rotations"]
        resolution = float(f["resolution"])
        if origin.shape != (3,) or rotations.shape != (shape[3], 3, 3) or not resolution > 0.0:
            raise InvalidArgumentError(f"{path}: expected origin (3,), rotations ({shape[3]}, 3, 3) and resolution "
                                       f"> 0, got {origin.shape}, {rotations.shape} and {resolution}")
        reachable = np.unpackbits(bits["reachable_bits"], count=count).astype(bool).reshape(shape)
        solved = np.unpackbits(bits["solved_bits"], count=count // shape[3]).astype(bool).reshape(shape[:3])
        return cls(reachable, solved, origin.copy(), resolution, rotations.copy(), str(f["robot_name"]),
                   json.loads(str(f["solve_options"])))

    def layer(self, z: Optional[float] = None) -> int:
        """Index of the voxel layer containing height z (m); None: the layer of largest mean index."""
        if z is None:
            return int(np.argmax(self.index.mean(axis=(0, 1))))
        k = int(math.floor((z - self.origin[2]) / self.resolution))
        if not 0 <= k < self.shape[2]:
            zs = self.axes[2]
            raise InvalidArgumentError(f"z: expected a height within [{zs[0] - self.resolution / 2:.4g}, "
                                       f"{zs[-1] + self.resolution / 2:.4g}] m, got {z}")
        return k

    def plot(self, path: Any, z: Optional[float] = None) -> float:
        """Write a PNG of the index in the horizontal slice through height z (None: the layer with
        the largest mean index); returns the slice's centre height (m). Needs matplotlib."""
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt

        k = self.layer(z)
        x, y, zs = self.axes
        h = self.resolution / 2
        fig, ax = plt.subplots(figsize=(5.6, 4.6))
        im = ax.imshow(self.index[:, :, k].T, origin="lower", extent=(x[0] - h, x[-1] + h, y[0] - h, y[-1] + h),
                       vmin=0.0, vmax=1.0, cmap="viridis", interpolation="nearest")
        fig.colorbar(im, ax=ax, label=f"reachability index (fraction of {self.shape[3]} orientations)")
        ax.set_xlabel("x (m)")
        ax.set_ylabel("y (m)")
        ax.set_title(f"{self.robot_name}: z = {zs[k]:.3f} m, {self.resolution * 100:.3g} cm voxels")
        fig.tight_layout()
        fig.savefig(path, dpi=110)
        plt.close(fig)
        return float(zs[k])


def _grid(robot: _core.Robot, resolution: float, extent: Optional[Sequence[Sequence[float]]]):
    centre, radius = reach_sphere(robot)
    if extent is None:
        n = max(1, math.ceil(2.0 * radius / resolution - 1e-9))
        origin = centre - 0.5 * n * resolution
        shape = (n, n, n)
    else:
        ext = real_array(extent, "extent", "((xmin, xmax), (ymin, ymax), (zmin, zmax)) in real numbers")
        if ext.shape != (3, 2) or not np.all(np.isfinite(ext)) or np.any(ext[:, 1] <= ext[:, 0]):
            raise InvalidArgumentError(
                f"extent: expected ((xmin, xmax), (ymin, ymax), (zmin, zmax)) with min < max, got {extent!r}")
        origin = ext[:, 0]
        shape = tuple(max(1, math.ceil((hi - lo) / resolution - 1e-9)) for lo, hi in ext)
    return origin, shape, centre, radius


def _solve_chunk(robot, centers, rotations, options, threads=1, progress=None):
    """Solve every (centre, orientation) pair of one chunk; returns the packed success bits
    (M * K poses, centre-major). Runs on a Dask worker as well as locally."""
    M, K = len(centers), len(rotations)
    T = np.zeros((M, K, 4, 4))
    T[:, :, :3, :3] = rotations[None]
    T[:, :, :3, 3] = centers[:, None, :]
    T[:, :, 3, 3] = 1.0
    r = _core.solve_batch(robot, options, T.reshape(-1, 4, 4), None, int(threads), progress)
    return np.packbits(r["success"])


def sampled_reachability_map(
    robot: _core.Robot,
    *,
    samples: int = 1_000_000,
    resolution: float = 0.05,
    orientations: int = 32,
    extent: Optional[Sequence[Sequence[float]]] = None,
    rng_seed: int = 0,
) -> ReachabilityMap:
    """A fast, approximate first pass by forward sampling: the flange poses of `samples`
    configurations drawn uniformly within the limits (unlimited revolute joints over
    (-pi, pi]) mark, each, the voxel containing the flange position and the orientation whose
    approach direction is nearest the flange z axis.

    No IK is solved (one FK per sample), so the map is approximate in two ways: a mark means
    *some* pose in that voxel with a similar approach direction and any roll is reached, not the
    voxel-centre pose of `reachability_map`; and uniform joint samples cover the workspace
    unevenly, so missing marks are not proof of unreachability. Use it to find where the
    workspace is, or to pick an `extent`; the grid and orientations are those of
    `reachability_map` for the same arguments.
    """
    require_robot(robot, "sampled_reachability_map")
    if int(samples) != samples or samples < 1:
        raise InvalidArgumentError(f"samples: expected an integer >= 1, got {samples!r}")
    res = float(resolution)
    if not (res > 0.0 and math.isfinite(res)):
        raise InvalidArgumentError(f"resolution: expected a finite value > 0 m, got {resolution!r}")
    rotations = orientation_frames(orientations)
    origin, shape, centre, radius = _grid(robot, res, extent)
    lo = np.where(np.isfinite(robot.lower), robot.lower, -math.pi)
    hi = np.where(np.isfinite(robot.upper), robot.upper, math.pi)
    reachable = np.zeros(tuple(shape) + (len(rotations),), dtype=bool)
    rng = np.random.default_rng(rng_seed)
    directions = rotations[:, :, 2]
    for start in range(0, int(samples), 100_000):
        n = min(100_000, int(samples) - start)
        T = robot.fk(rng.uniform(lo, hi, size=(n, robot.dof)))
        v = np.floor((T[:, :3, 3] - origin) / res).astype(np.int64)
        inside = np.all((v >= 0) & (v < np.array(shape)), axis=1)
        k = np.argmax(T[inside, :3, 2] @ directions.T, axis=1)
        v = v[inside]
        reachable[v[:, 0], v[:, 1], v[:, 2], k] = True
    axes = [origin[a] + (np.arange(n) + 0.5) * res for a, n in enumerate(shape)]
    centers = np.stack(np.meshgrid(*axes, indexing="ij"), axis=-1)
    solved = np.linalg.norm(centers - centre, axis=-1) <= radius + 1e-9
    return ReachabilityMap(reachable, solved, np.asarray(origin, float), res, rotations, robot.name,
                           {"method": "forward_sampling", "samples": int(samples), "rng_seed": int(rng_seed)})


def _cluster_task(centers, *, robot, rotations, options):
    """One Dask task: a chunk of voxel centres on one thread (the worker's own parallelism)."""
    return _solve_chunk(robot, centers, rotations, options, 1)


def reachability_map(
    robot: _core.Robot,
    *,
    resolution: float = 0.05,
    orientations: int = 32,
    extent: Optional[Sequence[Sequence[float]]] = None,
    client: Any = None,
    chunk_size: int = 4096,
    threads: Optional[int] = None,
    progress: bool = False,
    **solve_options: Any,
) -> ReachabilityMap:
    """Voxelise the workspace, solve IK for `orientations` approach directions at every voxel
    centre, and return the `ReachabilityMap`.

    Parameters
    ----------
    robot : Robot
    resolution : float
        Voxel edge (m), > 0.
    orientations : int
        Approach directions per voxel (evenly on the sphere, deterministic), >= 1.
    extent : ((xmin, xmax), (ymin, ymax), (zmin, zmax)), optional
        Box to voxelise (m, base/world frame); default the cube around `reach_sphere`.
    client : dask.distributed.Client, optional
        None: solve here on `solve_batch`'s thread pool. A client: the robot is scattered once to
        every worker and chunks are mapped over the cluster (one thread per task); the map is
        identical to the local one.
    chunk_size : int
        Poses per task (rounded down to whole voxels, at least one voxel).
    threads : int, optional
        Local threads (client=None); default all cores.
    progress : bool
        tqdm bar over the poses (if tqdm is installed).
    **solve_options
        Solver options overriding `MAP_SOLVE_OPTIONS` (tolerance 1e-5, max_restarts 10, no time limit).

    Raises
    ------
    InvalidArgumentError
        Bad resolution, orientations, extent, chunk_size or option.
    KeyboardInterrupt
        On Ctrl-C (local: within one solve per thread; cluster: pending tasks are cancelled).
    """
    require_robot(robot, "reachability_map")
    res = _check_map_arguments(resolution, chunk_size, threads)
    rotations = orientation_frames(orientations)
    K = len(rotations)
    options_used = dict(MAP_SOLVE_OPTIONS, **solve_options)
    opts = make_options(**options_used)
    _core.Solver(robot, opts)  # invalid option values fail here, before any work is sent out
    origin, shape, centre, radius = _grid(robot, res, extent)
    axes = [origin[a] + (np.arange(n) + 0.5) * res for a, n in enumerate(shape)]
    centers = np.stack(np.meshgrid(*axes, indexing="ij"), axis=-1).reshape(-1, 3)
    solved = np.linalg.norm(centers - centre, axis=1) <= radius + 1e-9
    todo = np.flatnonzero(solved)
    per_chunk = max(1, int(chunk_size) // K)
    chunks = [todo[i:i + per_chunk] for i in range(0, len(todo), per_chunk)]
    bar = progress_bar(len(todo) * K, "pose") if progress else None
    try:
        if client is None:
            update = None if bar is None else bar.update
            bits = [_solve_chunk(robot, centers[idx], rotations, opts, 0 if threads is None else threads, update)
                    for idx in chunks]
        else:
            bits = _map_on_cluster(client, robot, centers, rotations, opts, chunks, bar)
    finally:
        if bar is not None:
            bar.close()
    reachable = np.zeros((len(centers), K), dtype=bool)
    for idx, b in zip(chunks, bits):
        reachable[idx] = np.unpackbits(b, count=len(idx) * K).astype(bool).reshape(len(idx), K)
    # The values as the solver holds them (Python numbers, lists, enums), whatever the caller
    # passed (numpy scalars and arrays included): JSON-able, and exactly what was solved with.
    json_options = {k: _json_value(getattr(opts, k)) for k in options_used}
    return ReachabilityMap(reachable.reshape(tuple(shape) + (K,)), solved.reshape(shape), np.asarray(origin, float), res,
                           rotations, robot.name, json_options)


def _check_map_arguments(resolution: Any, chunk_size: Any, threads: Any) -> float:
    """The voxel edge as a float, after checking the arguments that are not solver options."""
    try:
        res = float(resolution)
    except (TypeError, ValueError) as exc:
        raise InvalidArgumentError(f"resolution: expected a number, got {resolution!r}") from exc
    if not (res > 0.0 and math.isfinite(res)):
        raise InvalidArgumentError(f"resolution: expected a finite value > 0 m, got {resolution!r}")
    if int(chunk_size) != chunk_size or chunk_size < 1:
        raise InvalidArgumentError(f"chunk_size: expected an integer >= 1, got {chunk_size!r}")
    if threads is not None and (int(threads) != threads or threads < 1):
        raise InvalidArgumentError(f"threads: expected an integer >= 1 or None, got {threads!r}")
    return res


def _map_on_cluster(client, robot, centers, rotations, opts, chunks, bar):
    from distributed import as_completed

    robot_f, rotations_f, options_f = client.scatter([robot, rotations, opts], broadcast=True)
    futures = client.map(_cluster_task, [centers[idx] for idx in chunks], robot=robot_f, rotations=rotations_f,
                         options=options_f, pure=False)
    position = {f.key: i for i, f in enumerate(futures)}
    bits = [None] * len(chunks)
    try:
        for f in as_completed(futures):
            i = position[f.key]
            bits[i] = f.result()
            if bar is not None:
                bar.update(len(chunks[i]) * len(rotations))
    except BaseException:
        client.cancel(futures)
        raise
    return bits
