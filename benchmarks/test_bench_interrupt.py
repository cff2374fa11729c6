"""Ctrl-C latency of a long solve_batch / solve_path / solve: SIGINT is sent to this process
while a batch of unreachable targets runs (each solve lasts max_time = 20 ms), or while one
solve of an unreachable target with a 60 s budget runs; the time from the signal to the
KeyboardInterrupt reaching Python is recorded (target: < 0.2 s).

Run:  PYTHONPATH=build/<dir>/site python3 -m pytest benchmarks/test_bench_interrupt.py -q
The benchmarked time is DELAY (the signal is sent DELAY s after the call starts) plus the
latency; extra_info holds the latencies themselves (latency_max_s, latency_median_s).
"""

from __future__ import annotations

import os
import signal
import threading
import time

import numpy as np
import pytest

import directik

DELAY = 0.1
LATENCIES: dict = {}


def _interrupted_call(robot, kind, latencies):
    far = np.repeat(np.eye(4)[None], 4000, axis=0)
    far[:, :3, 3] = [0.99, 0.0, 0.089159]  # UR5: unreachable but inside the reach bound (not OutOfReach)
    sent = []

    def fire():
        time.sleep(DELAY)
        sent.append(time.perf_counter())
        os.kill(os.getpid(), signal.SIGINT)

    timer = threading.Thread(target=fire)
    timer.start()
    try:
        if kind == "batch":
            directik.solve_batch(robot, far, threads=2, max_time=0.02)
        elif kind == "path":
            directik.solve_path(robot, far, robot.mid_configuration(), max_time=0.02)
        else:
            directik.solve(robot, far[0], max_time=60.0, max_restarts=10**9)
    except KeyboardInterrupt:
        latencies.append(time.perf_counter() - sent[0])
    finally:
        timer.join()


@pytest.mark.skipif(os.name != "posix", reason="SIGINT to self")
@pytest.mark.parametrize("kind", ["batch", "path", "solve"])
def test_interrupt_latency(benchmark, kind):
    robot = directik.robots.load("ur5")
    latencies: list = []
    benchmark.group = "interrupt-latency"
    benchmark.pedantic(_interrupted_call, args=(robot, kind, latencies), rounds=5, iterations=1)
    assert len(latencies) == 5  # every round was interrupted, none ran to the end
    benchmark.extra_info.update(latency_max_s=max(latencies), latency_median_s=float(np.median(latencies)))
