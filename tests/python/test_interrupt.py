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

CHILD = textwrap.dedent(
    """
    import json, os, sys, time
    import numpy as np
    import directik

    def tasks():
        return len(os.listdir("/proc/self/task"))

    robot = directik.robots.load("puma560")
    far = np.repeat(np.eye(4)[None], 4000, axis=0)
    far[:, 0, 3] = 10.0                        # unreachable: each solve runs to max_time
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


def _interrupt_child(kind):
    env = dict(os.environ)
    child = subprocess.Popen([sys.executable, "-c", CHILD, kind], stdout=subprocess.PIPE, text=True, env=env)
    try:
        assert child.stdout.readline().strip() == "READY"
        time.sleep(0.5)  # inside the long call by now
        sent = time.monotonic()  # CLOCK_MONOTONIC: the same clock in both processes on Linux
        child.send_signal(signal.SIGINT)
        out, _ = child.communicate(timeout=60)
    finally:
        if child.poll() is None:
            child.kill()
            child.wait()
    assert child.returncode == 0, out
    report = json.loads(out.strip().splitlines()[-1])
    report["latency"] = report["caught"] - sent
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
    robot = directik.robots.load("puma560")
    far = np.repeat(np.eye(4)[None], 400, axis=0)
    far[:, 0, 3] = 10.0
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
