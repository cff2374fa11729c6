"""Ctrl-C latency during one long solve, for every entry point that solves.

Each run starts a child process that calls one entry point on targets that keep a single solve
busy for the whole budget (a UR5 target inside the reach bound but beyond what the arm reaches,
with unlimited restarts); DELAY s after the call began the parent sends SIGINT, and the child
reports when KeyboardInterrupt reached it. The latency is that time minus the time of the signal
(CLOCK_MONOTONIC, shared by both processes on Linux). A run whose call ends by itself is
reported as "not interrupted".

Run:  PYTHONPATH=build/dev/site python3 benchmarks/sigint_latency.py [--runs 5] [--budget 30]
      [--only solve,batch1] [--json out.json]
"""

from __future__ import annotations

import argparse
import json
import os
import signal
import statistics
import subprocess
import sys
import textwrap
import time

DELAY = 0.5  # s after the call began; every call is inside a solve by then

CHILD = textwrap.dedent(
    """
    import signal, sys, time
    import numpy as np
    import directik

    # A shell's background job starts with SIGINT ignored, and Python then installs no handler.
    signal.signal(signal.SIGINT, signal.default_int_handler)

    kind, budget = sys.argv[1], float(sys.argv[2])
    robot = directik.robots.load("ur5")
    # 0.99 m from joint 2's shoulder height: inside the reach bound (1.009 m), beyond the arm's
    # reach (0.95 m over 1e5 sampled configurations), so a solve runs until its budget.
    T = np.eye(4)
    T[:3, 3] = [0.99, 0.0, 0.089159]
    targets = np.repeat(T[None], 4, axis=0)
    long = dict(max_time=budget, max_restarts=10**9)
    calls = {
        "solve": lambda: directik.solve(robot, T, **long),
        "Solver.solve": lambda: directik.Solver(robot, **long).solve(T),
        "solve_batch threads=1": lambda: directik.solve_batch(robot, targets, threads=1, **long),
        "solve_batch threads=2": lambda: directik.solve_batch(robot, targets, threads=2, **long),
        "solve_path": lambda: directik.solve_path(robot, targets, robot.mid_configuration(), **long),
        # solve_all's own per-start budget is max_iterations (500 by default); lift it.
        "solve_all": lambda: directik.solve_all(robot, T, max_time=budget, max_restarts=10**9, max_iterations=10**15),
        "reachability_map": lambda: directik.reachability_map(
            robot, resolution=0.01, orientations=1, threads=2, max_restarts=10**9,
            extent=[(0.985, 0.995), (-0.005, 0.005), (0.084, 0.094)]),
    }
    call = calls[kind]
    print("READY", time.monotonic(), flush=True)
    try:
        call()
        print("FINISHED", time.monotonic(), flush=True)
    except KeyboardInterrupt:
        print("INTERRUPTED", time.monotonic(), flush=True)
    """
)

KINDS = ["solve", "Solver.solve", "solve_batch threads=1", "solve_batch threads=2", "solve_path", "solve_all",
         "reachability_map"]


def one_run(kind: str, budget: float) -> float | None:
    """Latency (s) of one interrupted call, or None when the call ended by itself."""
    child = subprocess.Popen([sys.executable, "-c", CHILD, kind, str(budget)], stdout=subprocess.PIPE, text=True)
    try:
        line = child.stdout.readline().split()
        assert line and line[0] == "READY", line
        time.sleep(max(0.0, float(line[1]) + DELAY - time.monotonic()))
        sent = time.monotonic()
        child.send_signal(signal.SIGINT)
        out, _ = child.communicate(timeout=budget * 8 + 60)
    finally:
        if child.poll() is None:
            child.kill()
            child.wait()
    word, when = out.split()[-2:]
    return float(when) - sent if word == "INTERRUPTED" else None


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--runs", type=int, default=5)
    parser.add_argument("--budget", type=float, default=30.0, help="max_time of each solve (s)")
    parser.add_argument("--only", default="", help="comma-separated entry points (default all)")
    parser.add_argument("--json", default="", help="also write the figures to this file")
    args = parser.parse_args()
    kinds = [k for k in KINDS if not args.only or k in args.only.split(",")]
    import directik  # the build under test, for the header

    print(f"directik {directik.__file__}; budget {args.budget:g} s per solve; {args.runs} runs; signal {DELAY} s in")
    print(f"{'entry point':<24} {'median (ms)':>12} {'max (ms)':>10}  not interrupted")
    figures = {}
    for kind in kinds:
        latencies = [one_run(kind, args.budget) for _ in range(args.runs)]
        got = [x for x in latencies if x is not None]
        med = statistics.median(got) * 1e3 if got else float("nan")
        top = max(got) * 1e3 if got else float("nan")
        figures[kind] = dict(median_ms=med, max_ms=top, not_interrupted=len(latencies) - len(got))
        print(f"{kind:<24} {med:>12.1f} {top:>10.1f}  {len(latencies) - len(got)}", flush=True)
    if args.json:
        with open(args.json, "w") as f:
            json.dump(dict(budget_s=args.budget, runs=args.runs, figures=figures), f, indent=1)


if __name__ == "__main__":
    if os.name != "posix":
        sys.exit("sigint_latency: needs POSIX signals")
    main()
