"""Completeness and time of directik.solve_all against closed-form solution sets: EAIK on
6-joint arms (the default table) and the PUMA 560's own analytic IK (--analytic).

    PYTHONPATH=build/dev/site python3 benchmarks/solve_all_completeness.py
        [--count 200] [--arms puma560,ur5,irb140] [--out DIR] [key=value ...]
    PYTHONPATH=build/dev/site python3 benchmarks/solve_all_completeness.py --analytic
        [--count 200] [--times 5,10,20,50,100] [--starts 16,32,64] [--out DIR] [key=value ...]

EAIK table (benchmarks/peers/eaik.py builds EAIK's robot from directik's and checks its FK):
per arm `count` joint vectors uniform within the limits (fixed seed) -> fk, so every target is
reachable; per target one EAIK call and one solve_all call (default options; ``key=value``
arguments go to solve_all), interleaved, each timed around the call alone after a warm-up
call (which builds solve_all's per-robot structure). EAIK's rows are verified by directik's FK
(tolerance 1e-6, solve_all's default) and kept when within the limits modulo 2π, one per class;
a target is complete when every such class has a solve_all row equal to it modulo 2π within
solve_all's separation (1e-3 rad) on every joint. Prints per arm: median and p99 µs of each
(wall clock, and this thread's CPU time, steadier on a shared machine), the ratios of the medians, the targets complete, EAIK classes per target, EAIK rows returned as
exact that failed the FK check, solve_all rows per target and those in no EAIK class (near a
singular configuration these are points of a continuum, true solutions that EAIK reduces to one).

Analytic table (--analytic):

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

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent))
sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent.parent / "tests" / "python"))
from puma560_analytic import analytic_solutions, puma_table  # noqa: E402
from peers.eaik import eaik_solver, irb140, wrap  # noqa: E402

MATCH = 1e-5
TARGET_SEED = 20261215
ARMS = ("puma560", "ur5", "irb140")
SEPARATION = 1e-3  # solve_all's default: the match of an EAIK class


def load_arm(name: str):
    return irb140() if name == "irb140" else directik.robots.load(name)


def run_eaik(name: str, count: int, **options) -> dict:
    """One arm's row of the EAIK table (module docstring); raises RuntimeError when EAIK is
    unavailable."""
    robot = load_arm(name)
    eaik = eaik_solver(robot)
    if not eaik:
        raise RuntimeError(eaik.reason)
    rng = np.random.default_rng(TARGET_SEED)
    targets = robot.fk(rng.uniform(robot.lower, robot.upper, size=(count, robot.dof)))
    directik.solve_all(robot, targets[0], **options)  # warm-up: the per-robot structure
    eaik.solve_all(targets[0])
    t_eaik, t_all, complete, classes, unverified, rows, extra = [], [], 0, 0, 0, 0, 0
    for T in targets:
        ref, bad, elapsed = eaik.solutions(T)
        t_eaik.append(elapsed)
        t0, c0 = time.perf_counter(), time.thread_time()
        S = directik.solve_all(robot, T, **options)
        t_all.append((time.perf_counter() - t0, time.thread_time() - c0))
        hit = [len(S) > 0 and float(np.min(np.max(np.abs(wrap(S - r)), axis=1))) <= SEPARATION for r in ref]
        complete += all(hit)
        classes += len(ref)
        unverified += bad
        rows += len(S)
        extra += sum(len(ref) == 0 or float(np.min(np.max(np.abs(wrap(ref - s)), axis=1))) > SEPARATION for s in S)
    us_e, us_a = 1e6 * np.array(t_eaik), 1e6 * np.array(t_all)  # (count, 2): wall, CPU
    med_e, med_a = np.median(us_e, axis=0), np.median(us_a, axis=0)
    return dict(arm=name, family=eaik.family, count=count, eaik_median_us=float(med_e[0]),
                eaik_p99_us=float(np.percentile(us_e[:, 0], 99)), all_median_us=float(med_a[0]),
                all_p99_us=float(np.percentile(us_a[:, 0], 99)), ratio=float(med_a[0] / med_e[0]),
                eaik_cpu_median_us=float(med_e[1]), all_cpu_median_us=float(med_a[1]),
                all_cpu_p99_us=float(np.percentile(us_a[:, 1], 99)), cpu_ratio=float(med_a[1] / med_e[1]),
                complete=complete / count, eaik_classes=classes / count, eaik_unverified=unverified,
                all_rows=rows / count, all_extra=extra)


def eaik_markdown(rows: list[dict]) -> str:
    lines = [
        f"solve_all against EAIK, {rows[0]['count']} random reachable targets per arm (same targets, same run)",
        "",
        "| arm (EAIK family) | EAIK median µs | EAIK p99 µs | solve_all median µs | solve_all p99 µs | ratio of medians "
        "| CPU: EAIK median µs | CPU: solve_all median / p99 µs | CPU ratio "
        "| targets complete | EAIK classes / target | EAIK rows failing FK | solve_all rows / target | rows in no EAIK class |",
        "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|",
    ]
    for r in rows:
        lines.append(f"| {r['arm']} ({r['family']}) | {r['eaik_median_us']:.1f} | {r['eaik_p99_us']:.1f} "
                     f"| {r['all_median_us']:.0f} | {r['all_p99_us']:.0f} | {r['ratio']:.1f}x "
                     f"| {r['eaik_cpu_median_us']:.1f} | {r['all_cpu_median_us']:.0f} / {r['all_cpu_p99_us']:.0f} "
                     f"| {r['cpu_ratio']:.1f}x | {100 * r['complete']:.1f}% "
                     f"| {r['eaik_classes']:.2f} | {r['eaik_unverified']} | {r['all_rows']:.2f} | {r['all_extra']} |")
    return "\n".join(lines + ["", _machine()])


def _machine() -> str:
    load = ", load average %.1f" % os.getloadavg()[0] if hasattr(os, "getloadavg") else ""
    return (f"machine: {platform.processor() or platform.machine()}, {os.cpu_count()} CPUs{load}, "
            f"Python {platform.python_version()}, numpy {np.__version__}")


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
    lines += ["", _machine()]
    return "\n".join(lines)


def main(argv: list[str]) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--count", type=int, default=200)
    parser.add_argument("--times", default="5,10,20,50,100", help="max_time values in ms, comma-separated")
    parser.add_argument("--starts", default="", help="max_starts values (10 s budget), comma-separated, e.g. 16,32,64")
    parser.add_argument("--out", type=pathlib.Path, default=None)
    parser.add_argument("--analytic", action="store_true", help="the PUMA 560 analytic table (budgets) instead of EAIK's")
    parser.add_argument("--arms", default=",".join(ARMS), help="EAIK table: arms, comma-separated")
    parser.add_argument("options", nargs="*", help="key=value passed to solve_all")
    args = parser.parse_args(argv)
    options = dict((k, _value(v)) for k, v in (o.split("=", 1) for o in args.options))
    if args.analytic:
        starts = tuple(int(k) for k in args.starts.split(",") if k)
        rows = run(args.count, [float(t) for t in args.times.split(",") if t], starts, **options)
        text, name = table_markdown(rows, args.count), "solve_all_completeness.md"
    else:
        try:
            rows = [run_eaik(a, args.count, **options) for a in args.arms.split(",") if a]
        except RuntimeError as exc:
            print(f"EAIK table skipped: {exc}", file=sys.stderr)
            return 1 if os.environ.get("DIRECTIK_REQUIRE_PEERS") == "1" else 0
        text, name = eaik_markdown(rows), "solve_all_vs_eaik.md"
    print(text)
    if args.out is not None:
        args.out.mkdir(parents=True, exist_ok=True)
        (args.out / name).write_text(text + "\n", encoding="utf-8")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
