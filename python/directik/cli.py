"""The `directik` command-line tool.

    directik robots                 list the bundled robot models
    directik fk ROBOT q1 ... qn     print the flange pose for a joint vector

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


def _parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(prog="directik", description="Direct-search inverse kinematics for serial robots.")
    sub = p.add_subparsers(dest="command", required=True)
    s = sub.add_parser("robots", help="list bundled robot models")
    s.set_defaults(func=_cmd_robots)
    s = sub.add_parser("fk", help="forward kinematics: print the flange pose")
    s.add_argument("robot", help="bundled robot name (see `directik robots`)")
    s.add_argument("q", nargs="+", type=float, help="joint values (rad / m)")
    s.set_defaults(func=_cmd_fk)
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
