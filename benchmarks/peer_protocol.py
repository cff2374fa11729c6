"""directik vs the peers (KDL, Pinocchio, robotics-toolbox) on the peer protocol, plus FK timings.

    PYTHONPATH=build/dev/site python3 benchmarks/peer_protocol.py [--full] [--robots puma560,ur5]
        [--out DIR] [--count N] [--no-random] [--no-plot]

Same targets and seeds for every solver (benchmarks/protocol.py: fixed-seed targets,
mid-point seed, then a second run with random seeds), success decided by
protocol.is_success only, single thread, 5 ms budget. Prints and writes (DIR/peer_protocol.md)
the table robot x solver -> solve rate, mean µs, median µs, and FK ns per call:
directik in a C++ loop (benchmarks/native/directik_fk_bench), through its batch call (per
configuration) and per call from Python; KDL's ChainFkSolverPos_recursive and Pinocchio's
forwardKinematics in C++ loops by the same harness (benchmarks/native); Pinocchio per call
from Python. Saves DIR/peer_protocol.png: the
exploration cost (evaluations per exploration) vs n for the simple / factorial /
exhaustive patterns beside the source's 2n / 2^n / 3^n - 1 claim, and the solve-time
distributions per solver.

Short mode (100 targets) by default; --full (or DIRECTIK_BENCH_FULL=1) runs 1000.
Peers that are not installed are listed with the reason and left out.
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

import peers
from protocol import COUNT, ROBOTS, TIME_LIMIT_S, make_targets, random_seeds, run_protocol

SOLVER_LABELS = {
    "directik": "directik (default)",
    "kdl_nr_jl": "KDL NR_JL",
    "kdl_lma": "KDL LMA",
    "kdl_nr_jl_rr": "KDL NR_JL + random restarts",
    "kdl_lma_rr": "KDL LMA + random restarts",
    "pin_dnewton_py": "Pinocchio damped Newton (Py loop)",
    "rtb_ik_LM": "robotics-toolbox ik_LM (C++)",
}
PATTERNS = ("simple", "factorial", "exhaustive")
PATTERN_CLAIM = {"simple": lambda n: 2 * n, "factorial": lambda n: 2 ** n, "exhaustive": lambda n: 3 ** n - 1}


# --------------------------------------------------------------------------- FK timing
def _best_per_call(fn, args_list, repeats: int = 20, loops: int = 2) -> float:
    """Best-of-`repeats` seconds per call of fn over args_list (cycled `loops` times per
    block). Short blocks, best taken, as in the C++ loops (bench_input.hpp)."""
    best = np.inf
    for _ in range(repeats):
        t0 = time.perf_counter()
        for _ in range(loops):
            for a in args_list:
                fn(a)
        best = min(best, (time.perf_counter() - t0) / (loops * len(args_list)))
    return best


def fk_figures(robot, rounds: int = 5) -> dict:
    """FK ns per call/configuration for directik and the peers on this robot.

    The implementations are timed back to back, `rounds` times, keeping each one's best:
    on a shared box the load changes between measurements, and interleaving keeps the
    ratios honest. Every figure is the best of short blocks (~1-5 ms) of calls."""
    qs = peers.check_configurations(robot, 1000, seed=3)
    q_list = list(qs)
    Q = np.ascontiguousarray(np.tile(qs, (5, 1)))
    pm = peers.pin_model(robot)
    pin_fk = peers.pin_fk_call(pm) if pm else None
    best = {}

    def keep(key, value):
        if value is not None and not isinstance(value, peers.Unavailable) and np.isfinite(value):
            best[key] = min(best.get(key, np.inf), float(value))

    for _ in range(rounds):
        t = np.inf
        for _ in range(10):
            t0 = time.perf_counter()
            robot.fk(Q)
            t = min(t, time.perf_counter() - t0)
        keep("directik_batch", t / len(Q) * 1e9)
        keep("directik_py", _best_per_call(robot.fk, q_list) * 1e9)
        if pin_fk is not None:
            keep("pin_py", _best_per_call(pin_fk, q_list) * 1e9)
        kdl = peers.run_kdl(robot, robot.fk(qs[:5]), qs[:5], solvers=(), fk_calls=200_000)
        keep("kdl_cpp", kdl.fk_ns if kdl else None)
        keep("pin_cpp", peers.pin_fk_ns_cpp(robot))
        keep("directik_cpp", peers.cpp_fk_ns("directik_fk_bench", robot))
    return {"dof": robot.dof, **best}


# --------------------------------------------------------------------------- exploration cost
def chain_with(n: int):
    """A generic n-joint revolute arm (alternating twists, unit-ish links) for the cost panel."""
    rows = [(0.0 if i == 0 else 0.3, 0.0 if i == 0 else (np.pi / 2 if i % 2 else -np.pi / 2), 0.2, 0.0, "R")
            for i in range(n)]
    return directik.Robot.from_modified_dh(rows, [-np.pi] * n, [np.pi] * n, name=f"arm{n}")


def exploration_cost(ns=range(2, 9)):
    """{pattern: (ns, evaluations per exploration, link products per exploration)}, or None
    when directik does not expose the counts. One exploration = the difference between a
    steepest-descent solve capped at 2 iterations and one capped at 1."""
    if not hasattr(directik, "Solver"):
        return None
    probe = directik.solve(chain_with(2), np.eye(4), max_iterations=1)
    if not hasattr(probe, "evaluations"):
        return None
    out = {}
    for pattern in PATTERNS:
        evals, prods = [], []
        for n in ns:
            robot = chain_with(n)
            rng = np.random.default_rng(n)
            target = robot.fk(rng.uniform(-2, 2, n))
            r = [directik.solve(robot, target, pattern=pattern, decision="steepest_descent",
                                max_iterations=k, max_restarts=0, tolerance=1e-12) for k in (1, 2)]
            evals.append(r[1].evaluations - r[0].evaluations)
            prods.append(getattr(r[1], "link_products", np.nan) - getattr(r[0], "link_products", np.nan))
        out[pattern] = (list(ns), evals, prods)
    return out


# --------------------------------------------------------------------------- run
def run_robot(name: str, count: int, seed_rules, log=print, solvers=None):
    """Protocol results (mid-point seed, then random seeds) of every solver on one robot."""
    robot = directik.robots.load(name)
    _, targets = make_targets(robot, count)
    seed_sets = {"mid": np.tile(robot.mid_configuration(), (count, 1))}
    if "random" in seed_rules:
        seed_sets["random"] = random_seeds(robot, count)
    results, skipped = [], {}
    for rule, seeds in seed_sets.items():
        kdl = peers.run_kdl(robot, targets, seeds, fk_calls=0)
        for solver, solve in peers.protocol_solvers(robot, targets, seeds, kdl_run=kdl).items():
            if solvers is not None and solver not in solvers:
                continue
            if not solve:
                skipped[solver] = solve.reason
                continue
            res = run_protocol(solver, robot, solve, targets, seeds)
            res.seed_rule = rule
            results.append(res)
            log(f"{name:<12} {rule:<6} {SOLVER_LABELS[solver]:<36} {100 * res.rate:6.1f}% "
                f"{res.mean_us:9.1f} {res.median_us:9.1f} {res.p99_us:9.1f}")
    return results, skipped


def markdown(results, skipped, fk, count, machine) -> str:
    robots = list(dict.fromkeys(r.robot for r in results)) or list(fk)
    solvers = list(dict.fromkeys(r.solver for r in results))
    lines = [f"Peer protocol, {count} targets per robot, 5 ms budget, success = every pose-error component",
             "< 1e-5 and within limits (benchmarks/protocol.py). Cell: solve rate / mean µs / median µs / p99 µs.",
             f"Machine: {machine}.", ""]
    for rule in ("mid", "random"):
        rows = [r for r in results if r.seed_rule == rule]
        if not rows:
            continue
        lines.append(f"**Seed: {'mid-point of the limits' if rule == 'mid' else 'random within limits'}**")
        lines.append("")
        lines.append("| solver | " + " | ".join(robots) + " |")
        lines.append("|---|" + "---|" * len(robots))
        for s in solvers:
            cells = []
            for rb in robots:
                hit = [r for r in rows if r.solver == s and r.robot == rb]
                cells.append(f"{100 * hit[0].rate:.1f}% / {hit[0].mean_us:.0f} / {hit[0].median_us:.0f} / "
                             f"{hit[0].p99_us:.0f}" if hit else "–")
            lines.append(f"| {SOLVER_LABELS.get(s, s)} | " + " | ".join(cells) + " |")
        ratios = []
        for rb in robots:
            ours = [r for r in rows if r.solver == "directik" and r.robot == rb]
            peer = [r for r in rows if r.solver == "rtb_ik_LM" and r.robot == rb]
            ratios.append(f"{ours[0].median_us / peer[0].median_us:.2f} / {ours[0].p99_us / peer[0].p99_us:.2f}"
                          if ours and peer else "–")
        if any(r != "–" for r in ratios):
            lines.append("| directik / ik_LM (median / p99, same run) | " + " | ".join(ratios) + " |")
        lines.append("")
    if fk:
        lines.append("**Forward kinematics, ns per call** (best short block of calls over 5 interleaved rounds; "
                     "Pinocchio's Python API has no batch FK, so it is per call)")
        lines.append("")
        lines.append("| robot | n | directik C++ loop | directik batch (per config) | directik per call (Python) | "
                     "Pinocchio C++ | Pinocchio per call (Python) | KDL C++ | directik C++ / Pinocchio C++ | "
                     "directik C++ / KDL C++ | batch / C++ loop | per call − C++ loop |")
        lines.append("|---|---|---|---|---|---|---|---|---|---|---|---|")
        for rb, f in fk.items():
            g = {k: f.get(k, np.nan) for k in ("directik_cpp", "directik_batch", "directik_py", "pin_cpp", "pin_py",
                                               "kdl_cpp")}  # nan: not measured (peer not installed)
            lines.append(f"| {rb} | {f['dof']} | {g['directik_cpp']:.0f} | {g['directik_batch']:.0f} | "
                         f"{g['directik_py']:.0f} | {g['pin_cpp']:.0f} | {g['pin_py']:.0f} | {g['kdl_cpp']:.0f} | "
                         f"{g['directik_cpp'] / g['pin_cpp']:.2f} | {g['directik_cpp'] / g['kdl_cpp']:.2f} | "
                         f"{g['directik_batch'] / g['directik_cpp']:.2f} | {g['directik_py'] - g['directik_cpp']:.0f} ns |")
    if skipped:
        lines.append("")
        lines.append("Skipped: " + "; ".join(f"{k}: {v}" for k, v in skipped.items()))
    return "\n".join(lines) + "\n"


def plot(path, results, cost):
    try:
        import matplotlib
    except ImportError:
        return "matplotlib not installed (pip install matplotlib): no figure"
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(12, 4.8))
    if cost is None:
        ax1.text(0.5, 0.5, "directik exposes no evaluation count:\nexploration-cost panel skipped",
                 ha="center", va="center", transform=ax1.transAxes)
        ax1.set_axis_off()
    else:
        for color, pattern in zip(("C0", "C1", "C2"), PATTERNS):
            ns, evals, prods = cost[pattern]
            ax1.semilogy(ns, evals, "o-", color=color, label=f"{pattern}: evaluations")
            ax1.semilogy(ns, prods, "s:", color=color, alpha=0.7, label=f"{pattern}: link products")
            ax1.semilogy(ns, [PATTERN_CLAIM[pattern](n) for n in ns], "--", color="gray", lw=0.8)
        ax1.plot([], [], "--", color="gray", lw=0.8, label="source: 2n, 2^n, 3^n - 1")
        ax1.set_xlabel("joints n")
        ax1.set_ylabel("per exploration (measured)")
        ax1.set_title("Exploration cost vs n")
        ax1.legend(fontsize=7)
        ax1.grid(True, which="both", alpha=0.3)
    mids = [r for r in results if r.seed_rule == "mid"]
    for i, solver in enumerate(dict.fromkeys(r.solver for r in mids)):
        rows = [r for r in mids if r.solver == solver]
        t = np.concatenate([np.where(r.success, r.times_s, np.inf) for r in rows]) * 1e6
        t_sorted = np.sort(t)
        frac = np.arange(1, len(t_sorted) + 1) / len(t_sorted)
        ok = np.isfinite(t_sorted)
        ax2.step(t_sorted[ok], frac[ok], where="post", color=f"C{i}", label=SOLVER_LABELS.get(solver, solver))
    ax2.axvline(TIME_LIMIT_S * 1e6, color="k", lw=0.8, ls="--")
    ax2.set_xscale("log")
    ax2.set_xlabel("solve time (µs)")
    ax2.set_ylabel("fraction of targets solved within t")
    robots = ", ".join(dict.fromkeys(r.robot for r in mids))
    ax2.set_title(f"Solve-time distribution (mid-point seed; {robots})", fontsize=9)
    ax2.legend(fontsize=7, loc="upper left")
    ax2.grid(True, which="both", alpha=0.3)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)
    return None


def machine_note() -> str:
    return f"{platform.machine()} {platform.processor() or ''}, {os.cpu_count()} CPUs, {platform.system()} " \
           f"{platform.release()}, Python {platform.python_version()}".replace("  ", " ")


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--full", action="store_true", help="1000 targets per robot (default: protocol.COUNT)")
    p.add_argument("--count", type=int, default=None, help="targets per robot (overrides --full)")
    p.add_argument("--robots", default=",".join(ROBOTS))
    p.add_argument("--out", default=str(peers.ROOT / "build" / "peer_protocol"), help="output folder")
    p.add_argument("--no-random", action="store_true", help="skip the random-seed run")
    p.add_argument("--no-plot", action="store_true")
    p.add_argument("--solvers", default=None,
                   help="only these solvers, comma-separated (directik, kdl_nr_jl, kdl_lma, ..., pin_dnewton_py, "
                        "rtb_ik_LM); default: all")
    p.add_argument("--no-fk", action="store_true", help="skip the forward-kinematics timings")
    args = p.parse_args(argv)
    solvers = None if args.solvers is None else set(args.solvers.split(","))
    count = args.count or (1000 if args.full else COUNT)
    out = pathlib.Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    seed_rules = ("mid",) if args.no_random else ("mid", "random")

    print(f"{'robot':<12} {'seed':<6} {'solver':<36} {'rate':>7} {'mean µs':>9} {'median µs':>9} {'p99 µs':>9}",
          flush=True)
    results, skipped, fk = [], {}, {}
    for name in args.robots.split(","):
        r, s = run_robot(name, count, seed_rules, log=lambda line: print(line, flush=True), solvers=solvers)
        results += r
        skipped.update(s)
    if not args.no_fk:
        print("timing forward kinematics ...", flush=True)
        for name in args.robots.split(","):
            fk[name] = fk_figures(directik.robots.load(name))
    machine = machine_note()
    md = markdown(results, skipped, fk, count, machine)
    print()
    print(md)
    (out / "peer_protocol.md").write_text(md, encoding="utf-8")
    if not args.no_plot:
        cost = exploration_cost()
        if cost is None:
            print("exploration-cost panel skipped: directik exposes no evaluation count")
        else:
            for pattern in PATTERNS:
                ns, evals, prods = cost[pattern]
                print(f"{pattern:<10} evaluations/exploration {evals}  link products/exploration {prods}")
        note = plot(out / "peer_protocol.png", results, cost)
        print(note or f"figure: {out / 'peer_protocol.png'}")
    print(f"table: {out / 'peer_protocol.md'}")
    if skipped and os.environ.get("DIRECTIK_REQUIRE_PEERS") == "1":
        print("peers required (DIRECTIK_REQUIRE_PEERS=1) but skipped: " + "; ".join(skipped), file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
