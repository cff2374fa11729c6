"""directik's solver configurations compared on the peer protocol's targets (no peers).

    PYTHONPATH=build/dev/site python3 benchmarks/config_protocol.py [--count N] [--random-seed]
        [--robots puma560,ur5] [--config default] [--all-combinations] [key=value ...]

The targets, seeds and success rule of benchmarks/peer_protocol.py (benchmarks/protocol.py),
run only for directik, once per configuration: the named ones in CONFIGS (--config,
repeatable) or every pattern x decision (--all-combinations). Prints solve rate, mean and
median µs (failures included, 5 ms budget) per robot and configuration. Extra key=value
pairs are solver options applied to every configuration (e.g. orientation_scale=0.2
stall_iterations=6). The pytest-benchmark counterpart is benchmarks/test_bench_solver.py.
"""

from __future__ import annotations

import argparse
import itertools
import sys
import time

import directik

try:
    from protocol import COUNT, ROBOTS, TIME_LIMIT_S, make_targets, parse_options, random_seeds, run_protocol
except ImportError:  # imported as benchmarks.config_protocol
    from benchmarks.protocol import (COUNT, ROBOTS, TIME_LIMIT_S, make_targets, parse_options, random_seeds,
                                     run_protocol)

#: The protocol checks each pose component < 1e-5; a norm tolerance of 1e-5 implies that.
PROTOCOL_OPTIONS = {"tolerance": 1e-5, "max_time": TIME_LIMIT_S}

CONFIGS = {
    "default": {},
    "exact/steepest": {"decision": "steepest_descent"},
    "exact/opportunistic": {"decision": "opportunistic"},
    "simple/pattern_move": {"pattern": "simple", "decision": "pattern_move"},
    "simple/pattern_move/sum9": {"pattern": "simple", "decision": "pattern_move", "error_function": "sum_rotation_elements"},
    "simple/pattern_move/xyz": {"pattern": "simple", "decision": "pattern_move", "error_function": "sum_xyz_angles"},
}


def all_combinations() -> dict:
    out = {}
    for pattern, decision in itertools.product(("simple", "factorial", "exhaustive", "exact_coordinate"),
                                               ("steepest_descent", "opportunistic", "pattern_move")):
        out[f"{pattern}/{decision}"] = {"pattern": pattern, "decision": decision}
    return out


def run(robot_name: str, options: dict, count: int, random_seed: bool):
    robot = directik.robots.load(robot_name)
    _, targets = make_targets(robot, count)
    seeds = random_seeds(robot, count) if random_seed else [robot.mid_configuration()] * count
    solver = directik.Solver(robot, **{**PROTOCOL_OPTIONS, **options})

    def solve(T, seed):
        t0 = time.perf_counter()
        r = solver.solve(T, seed)
        return r.q, time.perf_counter() - t0

    return run_protocol(str(options) if options else "default", robot, solve, targets, seeds)


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--count", type=int, default=COUNT)
    p.add_argument("--random-seed", action="store_true", help="second run: random seeds instead of mid-limits")
    p.add_argument("--robots", default=",".join(ROBOTS))
    p.add_argument("--config", action="append", help=f"one of {', '.join(CONFIGS)} (repeatable)")
    p.add_argument("--all-combinations", action="store_true", help="every pattern x decision")
    p.add_argument("overrides", nargs="*", help="key=value solver options")
    args = p.parse_args(argv)
    overrides = parse_options(args.overrides)
    configs = all_combinations() if args.all_combinations else {k: CONFIGS[k] for k in (args.config or ["default"])}
    print(f"{'robot':<12} {'configuration':<34} {'rate':>7} {'mean µs':>9} {'median µs':>9}")
    for name, options in configs.items():
        for robot_name in args.robots.split(","):
            res = run(robot_name, {**options, **overrides}, args.count, args.random_seed)
            print(f"{robot_name:<12} {name:<34} {100 * res.rate:6.1f}% {res.mean_us:9.1f} {res.median_us:9.1f}",
                  flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
