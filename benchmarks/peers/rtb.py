"""The robotics-toolbox peer (PyPI roboticstoolbox-python): `ETS.ik_LM` on an ETS of the chain.

An rtb ETS of the DH chain (checked against directik's FK) and `ETS.ik_LM`, its C++
Levenberg-Marquardt solver, as a protocol `solve`."""

from __future__ import annotations

import time
import warnings

import numpy as np

from .common import Unavailable, check_configurations, check_fk, dh_chain


def _import_rtb():
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            import roboticstoolbox as rtb
            from spatialmath import SE3
    except ImportError as exc:
        return Unavailable(f"robotics-toolbox not installed (pip install roboticstoolbox-python): {exc}")
    return rtb, SE3


def rtb_ets(robot):
    """An rtb ETS of the DH chain (rtb.DHRobot of RevoluteMDH/PrismaticMDH links, base,
    tool), checked against directik's FK; or Unavailable."""
    mods = _import_rtb()
    if not mods:
        return mods
    rtb, SE3 = mods
    chain = dh_chain(robot)
    links = []
    for i, (a, alpha, d, offset, kind) in enumerate(chain.rows):
        qlim = [chain.lower[i], chain.upper[i]] if np.isfinite(chain.lower[i]) and np.isfinite(chain.upper[i]) else None
        if kind == "P":
            links.append(rtb.PrismaticMDH(a=a, alpha=alpha, theta=offset, offset=d, qlim=qlim))
        else:
            links.append(rtb.RevoluteMDH(a=a, alpha=alpha, d=d, offset=offset, qlim=qlim))
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        dh = rtb.DHRobot(links, base=SE3(chain.base, check=False), tool=SE3(chain.tool, check=False), name=robot.name)
        ets = dh.ets()
    check_fk("robotics-toolbox", lambda q: ets.fkine(q).A, robot, check_configurations(robot))
    return ets


def rtb_ik_solver(robot, tol: float = 5e-11, ilimit: int = 30, slimit: int = 100):
    """robotics-toolbox `ETS.ik_LM` (C++, Chan's damping) as a protocol `solve`, or Unavailable.

    tol bounds rtb's residual E = 0.5 e^T e (e: position and angle-axis error), so
    tol = 5e-11 means every component below 1e-5. `joint_limits=True` makes ik_LM reject
    solutions outside the limits and restart from a random configuration (up to
    `slimit` searches of `ilimit` iterations; it has no wall-clock limit of its own).
    """
    ets = rtb_ets(robot)
    if not ets:
        return ets

    def solve(T, q0):
        t0 = time.perf_counter()
        sol = ets.ik_LM(T, q0=q0, ilimit=ilimit, slimit=slimit, tol=tol, joint_limits=True)
        return np.asarray(sol.q, dtype=float), time.perf_counter() - t0

    solve.ets = ets
    return solve
