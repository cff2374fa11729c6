"""Completeness of directik.solve_all on the PUMA 560 against its closed-form solution set.

    PYTHONPATH=build/dev/site python3 benchmarks/solve_all_completeness.py
        [--count 200] [--times 5,10,20,50,100] [--starts 16,32,64] [--out DIR] [key=value ...]

Targets: `count` joint vectors uniform within the limits (fixed seed) -> fk, so every target
is reachable. Reference: the independent analytic IK in tests/python/puma560_analytic.py
(up to 8 branches, each with every 2π twin within the limits). For each max_time (ms),
solve_all with default options (extra ``key=value`` arguments are passed to it, e.g.
``patience=200``) is compared with the reference: a returned row matches an analytic
solution when every joint agrees to 1e-5 rad.

Prints (and writes DIR/solve_all_completeness.md) per max_time, and per max_starts with
--starts (a 10 s budget, so those rows end by the start count or by patience and do not
depend on the machine): the fraction of all analytic solutions found, the fraction of targets
whose full set was found, spurious rows (returned but not analytic: should be 0), rows per
target, the median / p95 / max wall time of a call and its median CPU time. Wall time
depends on the machine and its load (printed); on a shared machine compare CPU times.
"""

from __future__ import annotations

import argparse
import os
import pathlib
import platform
import sys
import time

import numpy as np

import directik

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent.parent / "tests" / "python"))
from puma560_analytic import analytic_solutions, puma_table  # noqa: E402

MATCH = 1e-5
TARGET_SEED = 20261215


def _value(text: str):
    for kind in (int, float):
        try:
            return kind(text)
        except ValueError:
            pass
    return text


def run(count: int, times_ms: list[float], starts: tuple[int, ...] = (), **options) -> list[dict]:
    """One row per max_time (ms), then one per max_starts in `starts` (with a 10 s budget, so
    those end by the start count or patience: machine-independent)."""
    robot = directik.robots.load("puma560")
    table = puma_table()
    rng = np.random.default_rng(TARGET_SEED)
    q = rng.uniform(robot.lower, robot.upper, size=(count, robot.dof))
    targets = robot.fk(q)
    refs = [analytic_solutions(table, T) for T in targets]
    rows = []
    settings = [(f"{ms:g} ms", dict(max_time=ms * 1e-3)) for ms in times_ms]
    settings += [(f"{k} starts", dict(max_time=10.0, max_starts=k)) for k in starts]
    for label, budget in settings:
        found = total = full = spurious = returned = 0
        wall, cpu = [], []
        for T, ref in zip(targets, refs):
            t0, c0 = time.perf_counter(), time.process_time()
            S = directik.solve_all(robot, T, **budget, **options)
            wall.append(time.perf_counter() - t0)
            cpu.append(time.process_time() - c0)
            hit = [len(S) > 0 and float(np.min(np.max(np.abs(S - r), axis=1))) < MATCH for r in ref]
            found += sum(hit)
            total += len(ref)
            full += all(hit)
            returned += len(S)
            spurious += sum(float(np.min(np.max(np.abs(ref - s), axis=1))) >= MATCH for s in S)
        wall_ms = 1e3 * np.array(wall)
        rows.append(dict(budget=label, solutions_found=found / total, targets_complete=full / count,
                         spurious=spurious, rows_per_target=returned / count, analytic_per_target=total / count,
                         median_ms=float(np.median(wall_ms)), p95_ms=float(np.percentile(wall_ms, 95)),
                         max_ms=float(np.max(wall_ms)), cpu_median_ms=float(1e3 * np.median(cpu))))
    return rows


def table_markdown(rows: list[dict], count: int) -> str:
    lines = [
        f"solve_all on puma560, {count} random reachable targets, reference: closed-form IK "
        f"({rows[0]['analytic_per_target']:.2f} solutions per target within the limits, 2π twins included)",
        "",
        "| budget | analytic solutions found | targets with the full set | spurious rows | rows / target "
        "| wall median ms | wall p95 ms | wall max ms | CPU median ms |",
        "|---|---|---|---|---|---|---|---|---|",
    ]
    for r in rows:
        lines.append(f"| {r['budget']} | {100 * r['solutions_found']:.1f}% | {100 * r['targets_complete']:.1f}% "
                     f"| {r['spurious']} | {r['rows_per_target']:.2f} | {r['median_ms']:.1f} | {r['p95_ms']:.1f} "
                     f"| {r['max_ms']:.1f} | {r['cpu_median_ms']:.1f} |")
    load = ", load average %.1f" % os.getloadavg()[0] if hasattr(os, "getloadavg") else ""
    lines += ["", f"machine: {platform.processor() or platform.machine()}, {os.cpu_count()} CPUs{load}, "
                  f"Python {platform.python_version()}, numpy {np.__version__}"]
    return "\n".join(lines)


def main(argv: list[str]) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--count", type=int, default=200)
    parser.add_argument("--times", default="5,10,20,50,100", help="max_time values in ms, comma-separated")
    parser.add_argument("--starts", default="", help="max_starts values (10 s budget), comma-separated, e.g. 16,32,64")
    parser.add_argument("--out", type=pathlib.Path, default=None)
    parser.add_argument("options", nargs="*", help="key=value passed to solve_all")
    args = parser.parse_args(argv)
    options = dict((k, _value(v)) for k, v in (o.split("=", 1) for o in args.options))
    starts = tuple(int(k) for k in args.starts.split(",") if k)
    rows = run(args.count, [float(t) for t in args.times.split(",") if t], starts, **options)
    text = table_markdown(rows, args.count)
    print(text)
    if args.out is not None:
        args.out.mkdir(parents=True, exist_ok=True)
        (args.out / "solve_all_completeness.md").write_text(text + "\n", encoding="utf-8")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
