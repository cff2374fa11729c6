"""Every solver of the peer protocol by name: directik's own adapter and each peer's."""

from __future__ import annotations

import numpy as np

import directik.protocol

from .kdl import KDL_SOLVERS, run_kdl
from .pinocchio import pin_ik_solver
from .rtb import rtb_ik_solver

#: directik's default solver under the protocol (tolerance 1e-5, 5 ms; `options` override):
#: the package's own protocol adapter, so `directik bench` and the suite time the same thing.
directik_solver = directik.protocol.directik_solve


def protocol_solvers(robot, targets: np.ndarray, seeds: np.ndarray, kdl_run=None) -> dict:
    """name -> protocol `solve` or Unavailable, for directik and every peer.

    KDL runs once here on (targets, seeds) (its solves are timed in C++); pass the result
    of an earlier run_kdl as kdl_run to reuse it."""
    out = {"directik": directik_solver(robot)}
    kdl = kdl_run if kdl_run is not None else run_kdl(robot, targets, seeds)
    for name in (f"kdl_{k}" for k in KDL_SOLVERS):
        out[name] = kdl.solve(name, targets) if kdl else kdl
    out["pin_dnewton_py"] = pin_ik_solver(robot)
    out["rtb_ik_LM"] = rtb_ik_solver(robot)
    return out
