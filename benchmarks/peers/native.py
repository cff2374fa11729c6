"""Building and running the C++ timing programs in benchmarks/native.

Each program is built on demand (build_program), fed the plain-text input of
bench_input.hpp (write_bench_input), and its output parsed (parse_output); its timed solves
are replayed into the protocol (Replay).

Programs: kdl_bench (KDL FK and IK, see kdl.py), pin_fk_bench (Pinocchio's C++ FK, where
its headers exist) and directik_fk_bench (directik's C++ FK, built from this source tree).
None is part of the installed package.
"""

from __future__ import annotations

import importlib.util
import os
import pathlib
import shutil
import subprocess
import tempfile
from typing import Optional

import numpy as np

from protocol import TIME_LIMIT_S, TOLERANCE

from .common import FK_CHECK_TOL, ROOT, DHChain, Unavailable, check_configurations, dh_chain

NATIVE_SOURCE = ROOT / "benchmarks" / "native"
NATIVE_BUILD = ROOT / "build" / "native_bench"


class Replay:
    """A protocol `solve` that hands out precomputed (q, elapsed) in target order.

    For peers timed out of process (the KDL program): run_protocol calls it with the same
    targets in the same order; a mismatch raises instead of pairing results wrongly.
    """

    def __init__(self, targets: np.ndarray, q: np.ndarray, elapsed_s: np.ndarray):
        self.targets, self.q, self.elapsed_s = targets, q, elapsed_s
        self.k = 0

    def __call__(self, T: np.ndarray, seed: np.ndarray):
        k = self.k
        if k >= len(self.targets) or not np.array_equal(T, self.targets[k]):
            raise AssertionError(f"Replay: call {k} does not match the targets the peer was run on")
        self.k += 1
        return self.q[k], float(self.elapsed_s[k])


# --------------------------------------------------------------------------- build
def _pin_prefix() -> Optional[pathlib.Path]:
    """The cmeel prefix of the PyPI pin wheel (holds Pinocchio's headers), if installed."""
    try:
        spec = importlib.util.find_spec("pinocchio")
    except (ImportError, ValueError):
        return None
    if spec is None or spec.origin is None:
        return None
    for parent in pathlib.Path(spec.origin).resolve().parents:
        if (parent / "include" / "pinocchio" / "multibody.hpp").is_file():
            return parent
    return None


_CONFIGURED: dict = {}
_PROGRAMS: dict = {}


def _configure(build: pathlib.Path):
    """Configure benchmarks/native into `build` once per process (cmake --build re-runs it
    when CMakeLists.txt changes); returns None or Unavailable."""
    if build in _CONFIGURED:
        return _CONFIGURED[build]
    cmake = shutil.which("cmake")
    result = None
    if cmake is None:
        result = Unavailable("cmake not found: cannot build the programs in benchmarks/native")
    elif not (build / "CMakeCache.txt").is_file():
        args = [cmake, "-S", str(NATIVE_SOURCE), "-B", str(build), "-DCMAKE_BUILD_TYPE=Release"]
        if shutil.which("ninja"):
            args += ["-G", "Ninja"]
        prefix = _pin_prefix()
        if prefix is not None:
            args.append(f"-DPEER_BENCH_PIN_PREFIX={prefix}")
        proc = subprocess.run(args, capture_output=True, text=True)
        if proc.returncode != 0:
            tail = (proc.stdout + proc.stderr).strip().splitlines()[-6:]
            result = Unavailable("configuring benchmarks/native failed: " + " | ".join(tail))
    _CONFIGURED[build] = result
    return result


def _skip_reason(build: pathlib.Path, program: str) -> Optional[str]:
    """The reason CMake gave for not defining `program` (peer_bench_status.txt), if any."""
    status = build / "peer_bench_status.txt"
    if status.is_file():
        for line in status.read_text().splitlines():
            name, _, reason = line.partition(": ")
            if name == program and reason != "ok":
                return reason
    return None


def build_program(program: str = "kdl_bench", build_dir: Optional[os.PathLike] = None, jobs: int = 2):
    """Build one program of benchmarks/native (`kdl_bench`, `directik_fk_bench`, or
    `pin_fk_bench` where Pinocchio's headers exist) on demand, once per process; returns its
    path or Unavailable(reason).

    The build directory is build/native_bench (or $DIRECTIK_NATIVE_BENCH_BUILD, or
    build_dir); never more than `jobs` compile jobs (the shared 2-core boxes)."""
    build = pathlib.Path(build_dir or os.environ.get("DIRECTIK_NATIVE_BENCH_BUILD") or NATIVE_BUILD)
    key = (build, program)
    if key in _PROGRAMS:
        return _PROGRAMS[key]
    conf = _configure(build)
    if conf is not None:
        _PROGRAMS[key] = conf
        return conf
    exe = build / program
    # Always ask the build tool: a no-op when current, and directik_fk_bench also depends on
    # directik's own sources, which no timestamp check here could see.
    proc = subprocess.run([shutil.which("cmake"), "--build", str(build), "--target", program, "-j", str(jobs)],
                          capture_output=True, text=True)
    if proc.returncode != 0 or not exe.is_file():
        reason = _skip_reason(build, program)
        if reason is None:
            tail = (proc.stdout + proc.stderr).strip().splitlines()[-6:]
            reason = f"building {program} failed: " + " | ".join(tail)
        _PROGRAMS[key] = Unavailable(reason)
        return _PROGRAMS[key]
    _PROGRAMS[key] = exe
    return exe


# --------------------------------------------------------------------------- input / output
def _fmt(values) -> str:
    return " ".join(repr(float(v)) for v in np.ravel(values))


def write_bench_input(path, chain: DHChain, targets: np.ndarray, seeds: np.ndarray, fk_calls: int,
                      tolerance: float = TOLERANCE) -> None:
    """The plain-text input of the programs (format in benchmarks/native/bench_input.hpp)."""
    lines = ["directik-peer-bench 1", f"dof {chain.dof}", f"base {_fmt(chain.base)}", f"tool {_fmt(chain.tool)}", "dh"]
    lines += [f"{_fmt(r[:4])} {r[4]}" for r in chain.rows]
    lines += [
        f"lower {_fmt(chain.lower)}",
        f"upper {_fmt(chain.upper)}",
        f"tolerance {float(tolerance)!r}",
        f"time_limit {TIME_LIMIT_S!r}",
        f"fk_calls {int(fk_calls)}",
        f"targets {len(targets)}",
    ]
    lines += [f"{_fmt(T)} {_fmt(s)}" for T, s in zip(targets, seeds)]
    pathlib.Path(path).write_text("\n".join(lines) + "\n", encoding="ascii")


def parse_output(text: str, robot, seeds: np.ndarray):
    """A program's output -> (fk_ns, fk_max_error against directik at the seeds,
    {solver: q (K, n)}, {solver: elapsed_s (K,)}, {solver: starts (K,)})."""
    tok = text.split()
    pos = 0
    fk = None
    fk_ns = float("nan")
    q, el, st = {}, {}, {}
    while pos < len(tok):
        key = tok[pos]
        if key == "fk_check":
            k = int(tok[pos + 1])
            fk = np.array(tok[pos + 2: pos + 2 + 16 * k], float).reshape(k, 4, 4)
            pos += 2 + 16 * k
        elif key == "fk_ns":
            fk_ns = float(tok[pos + 1])
            pos += 2
        elif key == "solver":
            name, k = tok[pos + 1], int(tok[pos + 2])
            width = 3 + robot.dof
            rows = np.array(tok[pos + 3: pos + 3 + width * k], float).reshape(k, width)
            el[name], st[name], q[name] = rows[:, 0], rows[:, 2].astype(int), rows[:, 3:]
            pos += 3 + width * k
        else:
            raise ValueError(f"peer bench output: unexpected token {key!r}")
    if fk is None:
        raise ValueError("peer bench output: no fk_check block")
    err = float(np.max(np.abs(fk - robot.fk(seeds)))) if len(seeds) else 0.0
    return fk_ns, err, q, el, st


# --------------------------------------------------------------------------- run
def run_program(program: str, robot, targets: np.ndarray, seeds: np.ndarray, fk_calls: int,
                tolerance: float = TOLERANCE, args=()):
    """Build `program` if needed and run it once on the robot's DH chain with these
    targets/seeds (plus command-line `args`); returns parse_output's tuple or Unavailable.
    Raises RuntimeError when the program exits with an error."""
    exe = build_program(program)
    if not exe:
        return exe
    chain = dh_chain(robot)
    with tempfile.TemporaryDirectory(prefix=f"{program}_") as tmp:
        inp, out = pathlib.Path(tmp, "input.txt"), pathlib.Path(tmp, "output.txt")
        write_bench_input(inp, chain, targets, seeds, fk_calls, tolerance)
        proc = subprocess.run([str(exe), str(inp), str(out), *args], capture_output=True, text=True)
        if proc.returncode != 0:
            raise RuntimeError(f"{program} failed ({proc.returncode}): {proc.stderr.strip()}")
        return parse_output(out.read_text(), robot, seeds)


def cpp_fk_ns(program: str, robot, fk_calls: int = 200_000):
    """ns per FK call of a C++ loop in benchmarks/native, on the same chain and inputs:
    `pin_fk_bench` (Pinocchio forwardKinematics + flange) or `directik_fk_bench`
    (directik::forward_kinematics). Returns Unavailable when the program cannot be built;
    raises AssertionError when its FK differs from directik's Python FK by > 1e-10."""
    seeds = check_configurations(robot)
    run = run_program(program, robot, robot.fk(seeds), seeds, fk_calls)
    if not run:
        return run
    fk_ns, err, _, _, _ = run
    assert err < FK_CHECK_TOL, f"{program}: FK differs from directik by {err:.3g} on {robot.name}"
    return fk_ns
