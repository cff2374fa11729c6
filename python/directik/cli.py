"""The `directik` command-line tool.

    directik --version
    directik robots                 list the bundled robots
    directik fk ROBOT q1 ... qn     print the flange pose for a joint vector as x y z qx qy qz qw
                                    (the format of solve --target; --matrix: the 4x4 matrix)
    directik solve ROBOT [--count N] [--rng-seed S] [--target x y z qx qy qz qw | --q q1 ... qn |
                          --position x y z | --pointing x y z dx dy dz [--axis ax ay az]]
                                    solve random reachable targets (or one target) by direct search
    directik bench [--robots a,b] [--count N]
                                    a short run of the peer protocol (directik alone): solve rate,
                                    mean and median time per robot
    directik reach ROBOT [--resolution R] [--orientations K] [--out map.npz] [--plot map.png]
                     [--z Z] [--threads T] [--scheduler ADDRESS] [--progress]
                                    reachability map (locally, or on a Dask cluster's workers)

ROBOT is a bundled robot's name (`directik robots`), a URDF file (with --base LINK --tip LINK:
the chain between them) or a directik model file (.json). So that
`directik solve ROBOT --target $(directik fk ROBOT q1 ... qn)` round-trips, fk prints the
numbers alone, at full precision.

Each subcommand is one `_cmd_*` function registered in `_parser()`.
"""

from __future__ import annotations

import argparse
import os
import sys
from typing import Optional, Sequence

import numpy as np

from . import robots
from ._core import InvalidArgumentError
from .pose import pose, quat_xyzw


def _format_pose(T: np.ndarray) -> str:
    return "\n".join("  ".join(f"{v: .6f}" for v in row) for row in T)


def _cmd_robots(args: argparse.Namespace) -> int:
    print(f"{'name':<14} {'dof':>3}  joints   dynamics")
    for name in robots.names():
        r = robots.load(name)
        kinds = "".join("R" if t.name == "Revolute" else "P" for t in r.joint_types)
        print(f"{name:<14} {r.dof:>3}  {kinds:<8} {'yes' if r.has_inertias else 'no'}")
    return 0


URDF_SUFFIXES = (".urdf", ".xml")


def load_robot(spec: str, base: Optional[str] = None, tip: Optional[str] = None):
    """The robot a command names: a URDF file (chain base -> tip), a model file (.json), or a
    bundled robot's name. Raises InvalidArgumentError saying which of the three was expected."""
    from .robot import Robot

    if spec.lower().endswith(".xacro"):
        raise InvalidArgumentError(
            f"ROBOT: {spec!r} is a xacro file; expand it to a URDF first (ROS: `xacro {spec} > robot.urdf`, "
            "or `pip install xacro`), then pass the .urdf")
    is_urdf = spec.lower().endswith(URDF_SUFFIXES)
    if (base is not None or tip is not None) and not is_urdf:
        raise InvalidArgumentError(f"--base/--tip: only for a URDF file (.urdf), got ROBOT {spec!r}")
    if is_urdf:
        if not os.path.isfile(spec):
            raise InvalidArgumentError(f"ROBOT: expected an existing URDF file, got {spec!r} (no such file)")
        # Without --base / --tip the loader takes the root link and the one leaf below it, or says
        # which roots and leaves there are to choose from.
        return Robot.from_urdf(spec, base, tip)
    if spec.lower().endswith(".json"):
        if not os.path.isfile(spec):
            raise InvalidArgumentError(f"ROBOT: expected an existing model file, got {spec!r} (no such file)")
        return Robot.from_file(spec)
    if spec not in robots.names():
        raise InvalidArgumentError(
            f"ROBOT: expected a bundled robot (one of {robots.names()}), a .urdf file or a .json model file, "
            f"got {spec!r}"
        )
    return robots.load(spec)


def _robot(args: argparse.Namespace):
    return load_robot(args.robot, args.base, args.tip)


def _cmd_fk(args: argparse.Namespace) -> int:
    robot = _robot(args)
    q = np.array(args.q, dtype=float)
    if q.shape != (robot.dof,):
        raise InvalidArgumentError(f"q: expected {robot.dof} joint values for {args.robot}, got {q.size}")
    T = robot.fk(q)
    if args.matrix:
        print(_format_pose(T))
    else:
        print(" ".join(repr(float(v)) for v in (*T[:3, 3], *quat_xyzw(T[:3, :3]))))
    return 0


def _pose_from_xyz_quat_xyzw(values: Sequence[float]) -> np.ndarray:
    # Typed quaternions are rounded (0.7071 0 0 0.7071): normalised here, any non-zero one.
    q = np.asarray(values[3:], dtype=float)
    norm = float(np.linalg.norm(q))
    if not np.isfinite(norm) or norm < 1e-12:
        raise InvalidArgumentError(f"--target: expected a non-zero quaternion (qx qy qz qw), got {list(values[3:])}")
    return pose(values[:3], quat_xyzw=q / norm)


def _cmd_solve(args: argparse.Namespace) -> int:
    from .solver import Solver

    from ._core import Task

    robot = _robot(args)
    if args.axis is not None and args.pointing is None:
        raise InvalidArgumentError("--axis: only with --pointing")
    if args.target is not None:
        targets = [_pose_from_xyz_quat_xyzw(args.target)]
    elif args.position is not None:
        targets = [Task.position(np.array(args.position))]
    elif args.pointing is not None:
        axis = np.array(args.axis if args.axis is not None else (0.0, 0.0, 1.0))
        targets = [Task.pointing(np.array(args.pointing[:3]), np.array(args.pointing[3:]), axis)]
    elif args.q is not None:
        q = np.array(args.q, dtype=float)
        if q.shape != (robot.dof,):
            raise InvalidArgumentError(f"--q: expected {robot.dof} joint values for {args.robot}, got {q.size}")
        targets = [robot.fk(q)]
    else:
        if args.count < 1:
            raise InvalidArgumentError(f"--count: expected >= 1, got {args.count}")
        rng = np.random.default_rng(args.rng_seed)
        lo = np.where(np.isfinite(robot.lower), robot.lower, -np.pi)
        hi = np.where(np.isfinite(robot.upper), robot.upper, np.pi)
        targets = list(robot.fk(rng.uniform(lo, hi, size=(args.count, robot.dof))))
    solver = Solver(robot, tolerance=args.tolerance, max_time=args.max_time, rng_seed=args.rng_seed)
    print(f"{robot.name or args.robot}: {robot.dof} joints ({', '.join(robot.joint_names)}); direct search "
          f"(pattern {solver.options.pattern.name}, decision {solver.options.decision.name}, "
          f"c = {solver.orientation_scale:.3f} m), tolerance {solver.options.tolerance:g}, "
          f"{1e3 * solver.options.max_time:g} ms per target, seed = mid-point of the limits")
    print(f"{'#':>4}  {'status':<14} {'pos err (m)':>11} {'ori err (rad)':>13} {'time (us)':>10} {'restarts':>8}")
    times, ok = [], 0
    for k, T in enumerate(targets):
        res = solver.solve(T)
        times.append(res.elapsed)
        ok += res.success
        print(f"{k:>4}  {res.status.name:<14} {res.position_error:11.2e} {res.orientation_error:13.2e} "
              f"{1e6 * res.elapsed:10.1f} {res.restarts:8d}")
        if len(targets) == 1:
            print("q =", np.array2string(res.q, precision=6))
    print(f"solved {ok}/{len(targets)} ({100.0 * ok / len(targets):.1f}%), median {1e6 * np.median(times):.1f} us, "
          f"mean {1e6 * np.mean(times):.1f} us")
    return 0 if ok == len(targets) else 1


def _cmd_bench(args: argparse.Namespace) -> int:
    from . import protocol

    names = [n for n in args.robots.split(",") if n] if args.robots else list(protocol.ROBOTS)
    if args.count < 1:
        raise InvalidArgumentError(f"--count: expected >= 1, got {args.count}")
    loaded = [load_robot(n) for n in names]  # every name checked before the first solve
    print(f"peer protocol, directik default (tolerance {protocol.TOLERANCE:g}, {1e3 * protocol.TIME_LIMIT_S:g} ms "
          f"budget), {args.count} targets per robot, seed = {'random' if args.random_seeds else 'mid-point'}")
    print(f"{'robot':<14} {'solved':>7} {'mean (us)':>10} {'median (us)':>12}")
    for name, robot in zip(names, loaded):
        _, targets = protocol.make_targets(robot, args.count)
        if args.random_seeds:
            seeds = protocol.random_seeds(robot, args.count)
        else:
            seeds = np.tile(robot.mid_configuration(), (args.count, 1))
        r = protocol.run_protocol("directik", robot, protocol.directik_solve(robot), targets, seeds)
        print(f"{name:<14} {100 * r.rate:6.1f}% {r.mean_us:10.1f} {r.median_us:12.1f}")
    print("(times are single-thread wall clock on this machine; success is decided from q, as in benchmarks/)")
    return 0


def require_module(module: str, option: str, extra: str) -> None:
    """InvalidArgumentError naming the pip extra when an optional dependency is missing."""
    import importlib

    try:
        importlib.import_module(module)
    except ImportError as exc:
        raise InvalidArgumentError(f"{option}: needs {module}, which is not installed (pip install {module}, "
                                   f'or pip install ".[{extra}]" from the directik source tree)') from exc


def _cmd_reach(args: argparse.Namespace) -> int:
    import time

    from .reach import reachability_map

    robot = _robot(args)
    # Optional dependencies are checked before the map is computed, not after (which would lose it).
    if args.plot:
        require_module("matplotlib", "--plot", "plot")
    if args.progress:
        require_module("tqdm", "--progress", "progress")
    client = None
    if args.scheduler:
        try:
            from distributed import Client
        except ImportError as exc:
            raise InvalidArgumentError('--scheduler: needs dask.distributed (pip install ".[distributed]" '
                                       "from the directik source tree)") from exc
        client = Client(args.scheduler)
    t0 = time.perf_counter()
    try:
        m = reachability_map(robot, resolution=args.resolution, orientations=args.orientations, client=client,
                             threads=args.threads, progress=args.progress)
    finally:
        if client is not None:
            client.close()
    seconds = time.perf_counter() - t0
    solved = int(m.solved.sum()) * m.shape[3]
    print(f"{robot.name}: {'x'.join(map(str, m.shape[:3]))} voxels of {100 * m.resolution:g} cm x {m.shape[3]} "
          f"orientations; {solved} poses solved in {seconds:.1f} s ({solved / max(seconds, 1e-9):.0f} poses/s"
          f"{', on ' + args.scheduler if args.scheduler else ''}); {int(m.reachable.sum())} reachable, "
          f"mean index of the solved voxels {m.index[m.solved].mean():.3f}")
    if args.out:
        m.save(args.out)
        print(f"wrote {args.out}")
    if args.plot:
        z = m.plot(args.plot, z=args.z)
        print(f"wrote {args.plot} (slice z = {z:.3f} m)")
    return 0


def _add_robot_argument(s: argparse.ArgumentParser) -> None:
    s.add_argument("robot", metavar="ROBOT",
                   help="bundled robot name (see `directik robots`), a URDF file or a .json model file")
    s.add_argument("--base", help="URDF only: the chain's base link (world frame; default: the root link)")
    s.add_argument("--tip", help="URDF only: the chain's tip link (flange; default: the one leaf below the base)")


def _version() -> str:
    from . import __version__

    return f"directik {__version__}"


def _parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(prog="directik", description="Direct-search inverse kinematics for serial robots.")
    p.add_argument("--version", action="version", version=_version())
    sub = p.add_subparsers(dest="command", required=True)
    s = sub.add_parser("robots", help="list bundled robots")
    s.set_defaults(func=_cmd_robots)
    s = sub.add_parser("fk", help="forward kinematics: print the flange pose as x y z qx qy qz qw")
    _add_robot_argument(s)
    s.add_argument("q", nargs="+", type=float, help="joint values (rad / m)")
    s.add_argument("--matrix", action="store_true", help="print the 4x4 matrix T_base_flange instead")
    s.set_defaults(func=_cmd_fk)
    s = sub.add_parser("solve", help="inverse kinematics by direct search on random reachable targets or one target")
    _add_robot_argument(s)
    s.add_argument("--count", type=int, default=10, help="number of random reachable targets (default 10)")
    s.add_argument("--rng-seed", type=int, default=0,
                   help="seed of the random targets and of the solver's restarts (default 0; the start "
                        "configuration is the mid-point of the limits)")
    g = s.add_mutually_exclusive_group()
    g.add_argument("--target", nargs=7, type=float, metavar=("X", "Y", "Z", "QX", "QY", "QZ", "QW"),
                   help="one target: position (m) and quaternion in xyzw order")
    g.add_argument("--q", nargs="+", type=float, help="one target: the flange pose at these joint values")
    g.add_argument("--position", nargs=3, type=float, metavar=("X", "Y", "Z"),
                   help="one task: the flange origin at this point (m), orientation free")
    g.add_argument("--pointing", nargs=6, type=float, metavar=("X", "Y", "Z", "DX", "DY", "DZ"),
                   help="one task: the flange origin at X Y Z and its --axis along DX DY DZ (base frame)")
    s.add_argument("--axis", nargs=3, type=float, metavar=("AX", "AY", "AZ"),
                   help="with --pointing: the flange-frame axis to point (default 0 0 1)")
    s.add_argument("--tolerance", type=float, default=1e-6, help="m and rad (default 1e-6)")
    s.add_argument("--max-time", type=float, default=0.02, help="seconds per target (default 0.02)")
    s.set_defaults(func=_cmd_solve)
    s = sub.add_parser("bench", help="short peer-protocol run of directik: solve rate and time per robot")
    s.add_argument("--robots", help=f"comma-separated robots (default {','.join(('puma560', 'ur5', 'panda', 'kuka_iiwa14'))})")
    s.add_argument("--count", type=int, default=20, help="targets per robot (default 20)")
    s.add_argument("--random-seeds", action="store_true", help="start from random configurations, not the mid-point")
    s.set_defaults(func=_cmd_bench)
    s = sub.add_parser("reach", help="reachability map: IK at every voxel centre for K approach directions")
    _add_robot_argument(s)
    s.add_argument("--resolution", type=float, default=0.05, help="voxel edge in m (default 0.05)")
    s.add_argument("--orientations", type=int, default=32, help="approach directions per voxel (default 32)")
    s.add_argument("--out", help="write the map (.npz, one bit per pose)")
    s.add_argument("--plot", help="write a PNG of the index in one horizontal slice (needs matplotlib: the 'plot' extra)")
    s.add_argument("--z", type=float, help="height of the plotted slice in m (default: the best-reached layer)")
    s.add_argument("--threads", type=int, help="local threads (default all cores)")
    s.add_argument("--scheduler", metavar="ADDRESS", help="Dask scheduler address (tcp://host:8786): map over its workers")
    s.add_argument("--progress", action="store_true", help="show a progress bar (needs tqdm: the 'progress' extra)")
    s.set_defaults(func=_cmd_reach)
    return p


def main(argv: Optional[Sequence[str]] = None) -> int:
    args = _parser().parse_args(argv)
    try:
        return args.func(args)
    except (InvalidArgumentError, ValueError) as exc:
        print(f"directik: error: {exc}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print("directik: interrupted", file=sys.stderr)
        return 130  # 128 + SIGINT, as a shell reports a command stopped by Ctrl-C


if __name__ == "__main__":
    sys.exit(main())
