"""Ctrl-C during long batches, paths and single solves: a child process running a long
solve_batch / solve_path / solve gets SIGINT and raises KeyboardInterrupt promptly, with its worker threads gone and
the process still usable; progress=True drives a tqdm bar. (The latency itself is measured in
benchmarks/test_bench_interrupt.py.)"""

import json
import os
import signal
import subprocess
import sys
import textwrap
import time

import numpy as np
import pytest

import directik
from conftest import random_configurations

pytestmark = pytest.mark.skipif(sys.platform != "linux", reason="counts threads in /proc/self/task")

#: A UR5 target 0.99 m from its shoulder: inside the reach bound (Robot.reach_radius, 1.009 m), so
#: the solver searches, but beyond the arm's reach (0.95 m at most over 1e5 sampled
#: configurations), so every solve runs until its budget. (A target beyond the bound would end at
#: once, Status.OutOfReach.)
FAR = [0.99, 0.0, 0.089159]

CHILD = textwrap.dedent(
    """
    import json, os, signal, sys, time
    import numpy as np
    import directik

    FAR = [0.99, 0.0, 0.089159]

    def tasks():
        return len(os.listdir("/proc/self/task"))

    signal.signal(signal.SIGINT, signal.default_int_handler)  # also when started with SIGINT ignored
    robot = directik.robots.load("ur5")
    far = np.repeat(np.eye(4)[None], 4000, axis=0)
    far[:, :3, 3] = FAR                        # unreachable, within the reach bound: each solve runs to max_time
    before = tasks()
    kind = sys.argv[1]
    print("READY", flush=True)
    started = time.monotonic()
    try:
        if kind == "batch":
            directik.solve_batch(robot, far, threads=2, max_time=0.02)   # ~40 s if never stopped
        elif kind == "path":
            directik.solve_path(robot, far, robot.mid_configuration(), max_time=0.02)  # ~80 s
        else:
            directik.solve(robot, far[0], max_time=60.0, max_restarts=10**9)  # one solve of 60 s
        outcome = "finished"
    except KeyboardInterrupt:
        outcome = "KeyboardInterrupt"
    caught = time.monotonic()
    after = tasks()
    # Still usable: a small batch gives what one-by-one solves give.
    q = np.full(6, 0.3)
    res = directik.solve_batch(robot, robot.fk(q)[None], threads=2, max_time=2.0)
    print(json.dumps(dict(outcome=outcome, caught=caught, ran=caught - started, before=before, after=after,
                          usable=bool(res.success[0]))), flush=True)
    """
)


def _signal_child(script, kind, timeout):
    """Runs `script` for `kind`, sends SIGINT half a second after it prints READY (inside the long
    call by now); returns its last line as a dict, with "sent" the monotonic time of the signal
    (CLOCK_MONOTONIC: the same clock in both processes on Linux)."""
    child = subprocess.Popen([sys.executable, "-c", script, kind], stdout=subprocess.PIPE, text=True,
                             env=dict(os.environ))
    try:
        assert child.stdout.readline().strip() == "READY"
        time.sleep(0.5)
        sent = time.monotonic()
        child.send_signal(signal.SIGINT)
        out, _ = child.communicate(timeout=timeout)
    finally:
        if child.poll() is None:
            child.kill()
            child.wait()
    assert child.returncode == 0, out
    report = json.loads(out.strip().splitlines()[-1])
    report["sent"] = sent
    return report


def _interrupt_child(kind):
    report = _signal_child(CHILD, kind, 60)
    report["latency"] = report["caught"] - report["sent"]
    return report


@pytest.mark.parametrize("kind", ["batch", "path", "solve"])
def test_sigint_interrupts_a_long_call_promptly_and_leaves_no_thread(kind):
    report = _interrupt_child(kind)
    assert report["outcome"] == "KeyboardInterrupt"
    assert report["ran"] < 20.0  # far less than the uninterrupted call (40-80 s)
    assert report["latency"] < 5.0, report  # generous: the 0.2 s target is a benchmark figure
    assert report["after"] == report["before"], report  # every worker thread joined
    assert report["usable"]


def test_exception_from_progress_callback_stops_the_batch():
    robot = directik.robots.load("ur5")
    far = np.repeat(np.eye(4)[None], 400, axis=0)
    far[:, :3, 3] = FAR
    calls = []

    def progress(k):
        calls.append(k)
        raise RuntimeError("stop here")

    opts = directik.solver.make_options(max_time=0.01)
    with pytest.raises(RuntimeError, match="stop here"):
        directik._core.solve_batch(robot, opts, far, None, 2, progress)
    assert len(calls) == 1 and 1 <= calls[0] < 400


class _FakeBar:
    def __init__(self, total, unit):
        self.total, self.n, self.closed = total, 0, False

    def update(self, k):
        self.n += k

    def close(self):
        self.closed = True


def test_progress_bar_counts_every_target(monkeypatch):
    bars = []
    monkeypatch.setattr(directik.batch, "progress_bar", lambda total, unit: bars.append(_FakeBar(total, unit)) or bars[-1])
    robot = directik.robots.load("ur5")
    targets = robot.fk(random_configurations(robot, 30, seed=2))
    plain = directik.solve_batch(robot, targets, threads=2, max_time=2.0)
    shown = directik.solve_batch(robot, targets, threads=2, max_time=2.0, progress=True, chunk_size=7)
    np.testing.assert_array_equal(plain.q, shown.q)
    path = directik.solve_path(robot, targets[:5], robot.mid_configuration(), progress=True)
    assert len(path.q) == 5
    assert [(b.total, b.n, b.closed) for b in bars] == [(30, 30, True), (5, 5, True)]


def test_progress_true_uses_tqdm_when_installed(capsys):
    pytest.importorskip("tqdm")
    robot = directik.robots.load("ur5")
    directik.solve_batch(robot, robot.fk(random_configurations(robot, 5, seed=3)), progress=True)
    assert "5/5" in capsys.readouterr().err


# --- One long solve: every entry point stops mid-solve ------------------------------------------

LONG_SOLVE_CHILD = textwrap.dedent(
    """
    import json, signal, sys, time
    import numpy as np
    import directik

    signal.signal(signal.SIGINT, signal.default_int_handler)
    robot = directik.robots.load("ur5")
    T = np.eye(4)
    T[:3, 3] = [0.99, 0.0, 0.089159]           # FAR of the test module
    targets = np.repeat(T[None], 3, axis=0)
    long = dict(max_time=30.0, max_restarts=10**9)  # one solve alone would run 30 s
    calls = {
        "solve": lambda: directik.solve(robot, T, **long),
        "Solver.solve": lambda: directik.Solver(robot, **long).solve(T),
        "solve_batch-1": lambda: directik.solve_batch(robot, targets, threads=1, **long),
        "solve_batch-2": lambda: directik.solve_batch(robot, targets, threads=2, **long),
        "solve_path": lambda: directik.solve_path(robot, targets, robot.mid_configuration(), **long),
        "solve_all": lambda: directik.solve_all(robot, T, max_time=30.0, max_restarts=10**9, max_iterations=10**15),
        "reachability_map": lambda: directik.reachability_map(
            robot, resolution=0.01, orientations=1, threads=2, max_restarts=10**9,
            extent=[(0.985, 0.995), (-0.005, 0.005), (0.084, 0.094)]),
    }
    print("READY", flush=True)
    started = time.monotonic()
    try:
        calls[sys.argv[1]]()
        outcome = "finished"
    except KeyboardInterrupt:
        outcome = "KeyboardInterrupt"
    print(json.dumps(dict(outcome=outcome, ran=time.monotonic() - started)), flush=True)
    """
)


@pytest.mark.parametrize("kind", ["solve", "Solver.solve", "solve_batch-1", "solve_batch-2", "solve_path", "solve_all",
                                  "reachability_map"])
def test_sigint_interrupts_one_long_solve(kind):
    """Each call is one solve (per thread) of 30 s; Ctrl-C half a second in ends it mid-solve.
    Before, solve_batch, solve_path and reachability_map looked at signals only between solves."""
    report = _signal_child(LONG_SOLVE_CHILD, kind, 120)
    assert report["outcome"] == "KeyboardInterrupt", report
    assert report["ran"] < 10.0, report  # generous; uninterrupted, the solve runs 30 s


BUSY_CHILD = textwrap.dedent(
    """
    import json, os, signal, threading, time
    import numpy as np
    import directik

    signal.signal(signal.SIGINT, signal.default_int_handler)
    robot = directik.robots.load("ur5")
    T = np.eye(4)
    T[:3, 3] = [0.99, 0.0, 0.089159]           # FAR of the test module
    solver = directik.Solver(robot, max_time=30.0, max_restarts=10**9)
    rounds = []
    for _ in range(int(os.environ["ROUNDS"])):
        rejected = []

        def intruder():
            # Calls the same Solver from the moment the main thread's solve starts, with a seed
            # outside the limits (so a call that gets the Solver first fails at once, and holds
            # it only briefly); every call made while the solve runs is refused as busy. Then
            # Ctrl-C must still end the running solve.
            while len(rejected) < 20:
                try:
                    solver.solve(T, np.full(6, 100.0))
                except directik.InvalidArgumentError as exc:
                    if "one thread at a time" in str(exc):
                        rejected.append(str(exc))
            os.kill(os.getpid(), signal.SIGINT)

        thread = threading.Thread(target=intruder)
        started = time.monotonic()
        thread.start()
        outcome = "finished"
        try:
            while outcome == "finished":
                try:
                    solver.solve(T)
                except directik.InvalidArgumentError:  # the intruder held it for an instant: again
                    continue
                outcome = "finished-by-itself"
        except KeyboardInterrupt:
            outcome = "KeyboardInterrupt"
        rounds.append(dict(outcome=outcome, ran=time.monotonic() - started))
        thread.join()
    print(json.dumps(rounds), flush=True)
    """
)


def test_rejected_concurrent_solve_leaves_the_running_one_interruptible():
    """A second thread's calls on a busy Solver are refused; they must not take the running
    solve's stop flag or Ctrl-C check with them (before, each call installed its own on the shared
    Solver and removed them on the way out, and a round in about 20 ran on without its Ctrl-C check).
    Many rounds: the second thread starts with the solve, where the old race was."""
    env = dict(os.environ, ROUNDS="60")
    out = subprocess.run([sys.executable, "-c", BUSY_CHILD], capture_output=True, text=True, env=env, timeout=900)
    assert out.returncode == 0, out.stderr
    rounds = json.loads(out.stdout.strip().splitlines()[-1])
    assert len(rounds) == 60
    for r in rounds:
        assert r["outcome"] == "KeyboardInterrupt", rounds
        assert r["ran"] < 10.0, rounds  # generous; uninterrupted, the solve runs 30 s
