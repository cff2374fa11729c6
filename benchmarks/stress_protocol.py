"""Stress protocol: near-singular, singular and tight-tolerance targets, directik vs ik_LM and KDL.

    PYTHONPATH=build/dev/site python3 benchmarks/stress_protocol.py [--uniform 300] [--singular 100]
        [--samples 3000] [--eps 1e-5,1e-9,1e-12] [--seeds mid,random] [--robots puma560,ur5,...]
        [--solvers directik,rtb_ik_LM,kdl_lma] [--out build/stress_protocol] [key=value ...]

Per robot: (a) `--uniform` targets from joint vectors uniform within limits and (b) the
`--singular` targets with the smallest sigma_min(J) out of `--samples` uniform samples
("near-singular": wrist nearly aligned, elbow nearly stretched), plus (c) the exactly singular
configurations of the tests (tests/python/singular_cases.py) on the robots that have one.
For every eps and seed (mid-point of the limits, or a random configuration within limits):
success = every pose-error component below eps (position in m, rotation vector in rad),
solution within limits, solve within 5 ms -- decided here from the returned q. Reports solve
rate, median, p99 and max µs (failures included) for directik (tolerance = eps, max_time =
5 ms, other options default or as given by key=value) and, on the same targets in the same
run, robotics-toolbox `ik_LM` (its residual tol = eps^2 / 2) and KDL's LMA (eps per
component). Prints a Markdown table and writes table.md and stress.png (rate and median per
robot and set) under --out.
"""

from __future__ import annotations

import argparse
import pathlib
import sys
import time

import numpy as np

import directik

HERE = pathlib.Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))
sys.path.insert(0, str(HERE.parent / "tests" / "python"))

from protocol import (ROBOTS, TARGET_SEED, TIME_LIMIT_S, finite_limits, make_targets, parse_options,  # noqa: E402
                      pose_error, random_seeds)
import peers  # noqa: E402
from singular_cases import SINGULAR  # noqa: E402

EPS = (1e-5, 1e-9, 1e-12)
SOLVERS = ("directik", "rtb_ik_LM", "kdl_lma")


def uniform_targets(robot, count: int):
    """The peer protocol's targets: (q, fk(q)) for joint vectors uniform within limits."""
    return make_targets(robot, count)


def near_singular_targets(robot, count: int, samples: int, seed: int = TARGET_SEED + 7):
    """The `count` configurations with the smallest sigma_min(J) out of `samples` uniform ones."""
    rng = np.random.default_rng(seed)
    lo, hi = finite_limits(robot)
    q = rng.uniform(lo, hi, size=(samples, robot.dof))
    smin = np.array([np.linalg.svd(robot.jacobian(x), compute_uv=False)[-1] for x in q])
    pick = np.argsort(smin)[:count]
    return q[pick], robot.fk(q[pick]), smin[pick]


def singular_targets(robot):
    qs = [make() for name, make in SINGULAR.values() if name == robot.name]
    if not qs:
        return np.zeros((0, robot.dof)), np.zeros((0, 4, 4))
    q = np.array(qs)
    return q, robot.fk(q)


def seeds_for(robot, kind: str, count: int) -> np.ndarray:
    """The protocol's seeds: the mid-point of the limits ("mid") or random within limits."""
    if kind == "mid":
        return np.repeat(robot.mid_configuration()[None, :], count, axis=0)
    return random_seeds(robot, count)


def success(robot, T, q, elapsed, eps) -> bool:
    if q is None or not np.all(np.isfinite(q)) or elapsed > TIME_LIMIT_S:
        return False
    if not robot.within_limits(q, 1e-12):
        return False
    return bool(np.all(np.abs(pose_error(T, robot.fk(q))) < eps))


def run_solver(name: str, robot, targets, seeds, eps: float, overrides: dict):
    """(q (K, n), elapsed (K,)) or None when the peer is unavailable (reason printed)."""
    K = len(targets)
    if name == "kdl_lma":
        run = peers.run_kdl(robot, targets, seeds, solvers=("lma",), fk_calls=1, tolerance=eps)
        if not run:
            print(f"# {name} skipped: {run.reason}", file=sys.stderr)
            return None
        return run.q["kdl_lma"], run.elapsed_s["kdl_lma"]
    if name == "directik":
        solver = directik.Solver(robot, **{"tolerance": eps, "max_time": TIME_LIMIT_S, **overrides})

        def solve(T, q0):
            t0 = time.perf_counter()
            r = solver.solve(T, q0)
            return r.q, time.perf_counter() - t0
    elif name == "rtb_ik_LM":
        solve = peers.rtb_ik_solver(robot, tol=0.5 * eps * eps)
        if not solve:
            print(f"# {name} skipped: {solve.reason}", file=sys.stderr)
            return None
    else:
        raise ValueError(f"unknown solver {name!r}; expected one of {', '.join(SOLVERS)}")
    q = np.empty((K, robot.dof))
    el = np.empty(K)
    for k in range(K):
        q[k], el[k] = solve(targets[k], seeds[k])
    return q, el


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--uniform", type=int, default=300)
    p.add_argument("--singular", type=int, default=100)
    p.add_argument("--samples", type=int, default=3000)
    p.add_argument("--eps", default=",".join(f"{e:g}" for e in EPS))
    p.add_argument("--seeds", default="mid,random")
    p.add_argument("--robots", default=",".join(ROBOTS))
    p.add_argument("--solvers", default=",".join(SOLVERS))
    p.add_argument("--out", default=str(HERE.parent / "build" / "stress_protocol"))
    p.add_argument("overrides", nargs="*", help="key=value directik solver options")
    args = p.parse_args(argv)
    overrides = parse_options(args.overrides)
    eps_list = [float(e) for e in args.eps.split(",")]
    solvers = args.solvers.split(",")
    rows = []
    header = "| robot | set | eps | seed | solver | rate | median µs | p99 µs | max µs |"
    print(header)
    print("|---|---|---|---|---|---|---|---|---|", flush=True)
    for robot_name in args.robots.split(","):
        robot = directik.robots.load(robot_name)
        sets = {}
        if args.uniform:
            sets["uniform"] = uniform_targets(robot, args.uniform)[1]
        if args.singular:
            sets["near-singular"] = near_singular_targets(robot, args.singular, args.samples)[1]
        q_sing, T_sing = singular_targets(robot)
        if len(T_sing):
            sets["singular"] = T_sing
        for set_name, targets in sets.items():
            for eps in eps_list:
                for seed_kind in args.seeds.split(","):
                    seeds = seeds_for(robot, seed_kind, len(targets))
                    for solver_name in solvers:
                        out = run_solver(solver_name, robot, targets, seeds, eps, overrides)
                        if out is None:
                            continue
                        q, el = out
                        ok = np.array([success(robot, T, x, e, eps) for T, x, e in zip(targets, q, el)])
                        us = el * 1e6
                        row = dict(robot=robot_name, set=set_name, eps=eps, seed=seed_kind, solver=solver_name,
                                   rate=100 * ok.mean(), median=np.median(us), p99=np.percentile(us, 99), max=us.max(),
                                   count=len(targets))
                        rows.append(row)
                        print(f"| {robot_name} | {set_name} ({len(targets)}) | {eps:g} | {seed_kind} | {solver_name} | "
                              f"{row['rate']:.1f}% | {row['median']:.1f} | {row['p99']:.1f} | {row['max']:.1f} |",
                              flush=True)
    out = pathlib.Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    lines = [header, "|---|---|---|---|---|---|---|---|---|"]
    lines += [f"| {r['robot']} | {r['set']} ({r['count']}) | {r['eps']:g} | {r['seed']} | {r['solver']} | {r['rate']:.1f}% | "
              f"{r['median']:.1f} | {r['p99']:.1f} | {r['max']:.1f} |" for r in rows]
    (out / "table.md").write_text("\n".join(lines) + "\n", encoding="utf-8")
    plot(rows, out / "stress.png")
    print(f"# wrote {out / 'table.md'} and {out / 'stress.png'}")
    return 0


def plot(rows, path) -> None:
    try:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        print("# matplotlib not installed: no figure", file=sys.stderr)
        return
    if not rows:
        return
    keys = sorted({(r["robot"], r["set"], r["eps"], r["seed"]) for r in rows}, key=lambda k: (k[0], k[1], k[2], k[3]))
    solvers = list(dict.fromkeys(r["solver"] for r in rows))
    fig, (ax_rate, ax_med) = plt.subplots(2, 1, figsize=(max(8, 0.45 * len(keys)), 7), sharex=True)
    width = 0.8 / len(solvers)
    x = np.arange(len(keys))
    for j, s in enumerate(solvers):
        by = {(r["robot"], r["set"], r["eps"], r["seed"]): r for r in rows if r["solver"] == s}
        rate = [by[k]["rate"] if k in by else np.nan for k in keys]
        med = [by[k]["median"] if k in by else np.nan for k in keys]
        ax_rate.bar(x + j * width, rate, width, label=s)
        ax_med.bar(x + j * width, med, width, label=s)
    ax_rate.set_ylabel("solve rate (%)")
    ax_rate.set_ylim(min(50, np.nanmin([r["rate"] for r in rows]) - 5), 101)
    ax_med.set_ylabel("median µs (log)")
    ax_med.set_yscale("log")
    ax_med.set_xticks(x + 0.4 - width / 2)
    ax_med.set_xticklabels([f"{k[0]}\n{k[1]}\n{k[2]:g} {k[3]}" for k in keys], fontsize=6, rotation=90)
    ax_rate.legend(fontsize=8)
    ax_rate.set_title("Stress protocol: 5 ms budget, success = every pose-error component < eps")
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


if __name__ == "__main__":
    sys.exit(main())
