"""Peer IK/FK solvers for the peer protocol (directik.protocol), on the same chains as directik.

Every adapter has the protocol's shape `solve(T, seed) -> (q, elapsed_s)` (elapsed
measured around one solve, single thread); the protocol, not the peer, decides success.
Each peer is built from the robot's own modified-DH table and checked against
`directik.Robot.fk` to 1e-10 before it is timed. A peer that is not installed gives
`Unavailable(reason)` instead of an adapter, so callers can skip with that reason.

- KDL (Debian liborocos-kdl-dev), kdl.py: ChainFkSolverPos_recursive, ChainIkSolverPos_NR_JL
  and ChainIkSolverPos_LMA through the C++ program kdl_bench in benchmarks/native (built
  here on demand by native.py, never part of the installed package), each from the seed
  only and with random restarts (TRAC-IK's "KDL" / "KDL-RR"). The program times each solve
  itself; Python replays its (q, elapsed) per target.
- Pinocchio (PyPI pin), pinocchio.py: the damped-Newton IK loop of Pinocchio's
  inverse-kinematics example (log6 error, damped pseudo-inverse, joint-limit clamp), in
  Python; FK per call from Python and, when its headers are there, from a C++ loop
  (pin_fk_bench).
- robotics-toolbox (PyPI roboticstoolbox-python), rtb.py: `ETS.ik_LM`, its C++ LM solver.

All peers get the protocol's 5 ms budget. Pinocchio's loop and the KDL *_rr rows restart
from a random configuration within limits while time remains (ik_LM does so itself
through `slimit`, directik through its `restarts` option).

Modules: common.py (Unavailable, the DH table, the FK check), native.py (building and
running the programs in benchmarks/native), kdl.py, pinocchio.py, rtb.py (one per peer),
registry.py (directik's adapter and every solver by name). Everything is re-exported here,
so scripts and tests use `import peers` / `from peers import X`.
"""

from .common import (FK_CHECK_TOL, ROOT, DHChain, Solve, Unavailable, check_configurations, check_fk,
                     craig_transform, dh_chain)
from .native import (NATIVE_BUILD, NATIVE_SOURCE, Replay, build_program, cpp_fk_ns, parse_output, run_program,
                     write_bench_input)
from .kdl import KDL_SOLVERS, KdlRun, run_kdl
from .pinocchio import PinModel, pin_fk_call, pin_fk_ns_cpp, pin_ik_solver, pin_model
from .rtb import rtb_ets, rtb_ik_solver
from .registry import directik_solver, protocol_solvers

__all__ = [
    "FK_CHECK_TOL", "ROOT", "DHChain", "Solve", "Unavailable", "check_configurations", "check_fk",
    "craig_transform", "dh_chain",
    "NATIVE_BUILD", "NATIVE_SOURCE", "Replay", "build_program", "cpp_fk_ns", "parse_output", "run_program",
    "write_bench_input",
    "KDL_SOLVERS", "KdlRun", "run_kdl",
    "PinModel", "pin_fk_call", "pin_fk_ns_cpp", "pin_ik_solver", "pin_model",
    "rtb_ets", "rtb_ik_solver",
    "directik_solver", "protocol_solvers",
]
