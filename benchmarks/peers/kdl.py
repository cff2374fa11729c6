"""The KDL peer (Debian liborocos-kdl-dev), through kdl_bench in benchmarks/native.

ChainFkSolverPos_recursive, ChainIkSolverPos_NR_JL and ChainIkSolverPos_LMA, each from the
seed only and with random restarts (TRAC-IK's "KDL" / "KDL-RR"). The program times each
solve itself; Python replays its (q, elapsed) per target (native.Replay).
"""

from __future__ import annotations

import dataclasses
from typing import Sequence

import numpy as np

from protocol import TOLERANCE

from .common import FK_CHECK_TOL
from .native import Replay, run_program

KDL_SOLVERS = ("nr_jl", "lma", "nr_jl_rr", "lma_rr")


@dataclasses.dataclass
class KdlRun:
    """One kdl_bench run: FK ns per call and per-solver results in target order."""

    fk_ns: float
    fk_max_error: float
    q: dict  # solver name -> (K, n)
    elapsed_s: dict  # solver name -> (K,)
    starts: dict  # solver name -> (K,) number of starts (1 + restarts)

    def solve(self, name: str, targets: np.ndarray) -> Replay:
        return Replay(targets, self.q[name], self.elapsed_s[name])


def run_kdl(robot, targets: np.ndarray, seeds: np.ndarray, solvers: Sequence[str] = KDL_SOLVERS,
            fk_calls: int = 200_000, tolerance: float = TOLERANCE):
    """Run kdl_bench on these targets/seeds (each pose component below `tolerance`); returns KdlRun (results named kdl_<solver>) or
    Unavailable. Solvers: nr_jl / lma from the seed only (TRAC-IK's "KDL" reading),
    nr_jl_rr / lma_rr with random restarts within the time limit ("KDL-RR").

    Raises AssertionError when KDL's FK of the chain differs from directik's by > 1e-10."""
    run = run_program("kdl_bench", robot, targets, seeds, fk_calls, tolerance,
                      args=("--solvers", ",".join(solvers) or "none"))
    if not run:
        return run
    fk_ns, err, q, el, st = run
    assert err < FK_CHECK_TOL, f"KDL: FK differs from directik by {err:.3g} on {robot.name}"
    return KdlRun(fk_ns, err, q, el, st)
