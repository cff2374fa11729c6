"""The `directik` command-line tool.

    directik robots                 list the bundled robot models
    directik fk ROBOT q1 ... qn     print the flange pose for a joint vector
    directik solve ROBOT [--count N] [--seed S] [--target x y z qx qy qz qw | --q q1 ... qn]
                                    solve random reachable targets (or one target) by direct search

Each subcommand is one `_cmd_*` function registered in `_parser()`.
"""

from __future__ import annotations

import argparse
import sys
from typing import Optional, Sequence

import numpy as np

from . import robots
from ._core import InvalidArgumentError


def _format_pose(T: np.ndarray) -> str:
    return "\n".join("  ".join(f"{v: .6f}" for v in row) for row in T)


def _cmd_robots(args: argparse.Namespace) -> int:
    print(f"{'name':<14} {'dof':>3}  joints   dynamics")
    for name in robots.names():
        r = robots.load(name)
        kinds = "".join("R" if t.name == "Revolute" else "P" for t in r.joint_types)
        print(f"{name:<14} {r.dof:>3}  {kinds:<8} {'yes' if r.has_inertias else 'no'}")
    return 0


def _cmd_fk(args: argparse.Namespace) -> int:
    robot = robots.load(args.robot)
    q = np.array(args.q, dtype=float)
    if q.shape != (robot.dof,):
        raise InvalidArgumentError(f"q: expected {robot.dof} joint values for {args.robot}, got {q.size}")
    print(f"T_base_flange of {args.robot} at q = {np.array2string(q, precision=6)}:")
    print(_format_pose(robot.fk(q)))
    return 0


def _pose_from_xyz_quat_xyzw(values: Sequence[float]) -> np.ndarray:
    x, y, z, qx, qy, qz, qw = values
    norm = np.sqrt(qx * qx + qy * qy + qz * qz + qw * qw)
    if not np.isfinite(norm) or norm < 1e-12:
        raise InvalidArgumentError(f"--target: expected a non-zero quaternion (qx qy qz qw), got {values[3:]}")
    qx, qy, qz, qw = (v / norm for v in (qx, qy, qz, qw))
    T = np.eye(4)
    T[:3, :3] = [
        [1 - 2 * (qy * qy + qz * qz), 2 * (qx * qy - qz * qw), 2 * (qx * qz + qy * qw)],
        [2 * (qx * qy + qz * qw), 1 - 2 * (qx * qx + qz * qz), 2 * (qy * qz - qx * qw)],
        [2 * (qx * qz - qy * qw), 2 * (qy * qz + qx * qw), 1 - 2 * (qx * qx + qy * qy)],
    ]
    T[:3, 3] = (x, y, z)
    return T


def _cmd_solve(args: argparse.Namespace) -> int:
    from .solver import Solver

    robot = robots.load(args.robot)
    if args.target is not None:
        targets = [_pose_from_xyz_quat_xyzw(args.target)]
    elif args.q is not None:
        q = np.array(args.q, dtype=float)
        if q.shape != (robot.dof,):
            raise InvalidArgumentError(f"--q: expected {robot.dof} joint values for {args.robot}, got {q.size}")
        targets = [robot.fk(q)]
    else:
        if args.count < 1:
            raise InvalidArgumentError(f"--count: expected >= 1, got {args.count}")
        rng = np.random.default_rng(args.seed)
        lo = np.where(np.isfinite(robot.lower), robot.lower, -np.pi)
        hi = np.where(np.isfinite(robot.upper), robot.upper, np.pi)
        targets = list(robot.fk(rng.uniform(lo, hi, size=(args.count, robot.dof))))
    solver = Solver(robot, tolerance=args.tolerance, max_time=args.max_time, rng_seed=args.seed)
    print(f"{args.robot}: direct search (pattern {solver.options.pattern.name}, decision "
          f"{solver.options.decision.name}, c = {solver.orientation_scale:.3f} m), seed = mid-point of the limits")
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


def _parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(prog="directik", description="Direct-search inverse kinematics for serial robots.")
    sub = p.add_subparsers(dest="command", required=True)
    s = sub.add_parser("robots", help="list bundled robot models")
    s.set_defaults(func=_cmd_robots)
    s = sub.add_parser("fk", help="forward kinematics: print the flange pose")
    s.add_argument("robot", help="bundled robot name (see `directik robots`)")
    s.add_argument("q", nargs="+", type=float, help="joint values (rad / m)")
    s.set_defaults(func=_cmd_fk)
    s = sub.add_parser("solve", help="inverse kinematics by direct search on random reachable targets or one target")
    s.add_argument("robot", help="bundled robot name (see `directik robots`)")
    s.add_argument("--count", type=int, default=10, help="number of random reachable targets (default 10)")
    s.add_argument("--seed", type=int, default=0, help="seed of the random targets and of the restarts (default 0)")
    g = s.add_mutually_exclusive_group()
    g.add_argument("--target", nargs=7, type=float, metavar=("X", "Y", "Z", "QX", "QY", "QZ", "QW"),
                   help="one target: position (m) and quaternion in xyzw order")
    g.add_argument("--q", nargs="+", type=float, help="one target: the flange pose at these joint values")
    s.add_argument("--tolerance", type=float, default=1e-6, help="m and rad (default 1e-6)")
    s.add_argument("--max-time", type=float, default=0.02, help="seconds per target (default 0.02)")
    s.set_defaults(func=_cmd_solve)
    return p


def main(argv: Optional[Sequence[str]] = None) -> int:
    args = _parser().parse_args(argv)
    try:
        return args.func(args)
    except (InvalidArgumentError, ValueError) as exc:
        print(f"directik: error: {exc}", file=sys.stderr)
        return 2


if __name__ == "__main__":
    sys.exit(main())
