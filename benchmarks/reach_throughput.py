"""Reachability-map throughput (poses/s): local threads vs a dask.distributed LocalCluster.

Local 1 thread, local 2 threads and a LocalCluster of 2 worker processes x 1 thread, on the
same map, checking that all three maps are identical.

    python benchmarks/reach_throughput.py [--robot ur5] [--resolution 0.1] [--orientations 32]
                                          [--repeat 1] [--chunk-size 4096]

Prints a Markdown table: poses solved, seconds, poses/s, and the cluster's overhead against
local 2 threads (cluster start-up excluded: the cluster is started before the clock runs,
as a user's long-lived cluster would be). Best of --repeat runs.
"""

from __future__ import annotations

import argparse
import time

import numpy as np

import directik


def _timed(fn, repeat):
    best, out = float("inf"), None
    for _ in range(repeat):
        t0 = time.perf_counter()
        out = fn()
        best = min(best, time.perf_counter() - t0)
    return best, out


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--robot", default="ur5")
    p.add_argument("--resolution", type=float, default=0.1)
    p.add_argument("--orientations", type=int, default=32)
    p.add_argument("--repeat", type=int, default=1)
    p.add_argument("--chunk-size", type=int, default=4096)
    args = p.parse_args()
    robot = directik.robots.load(args.robot)
    kw = dict(resolution=args.resolution, orientations=args.orientations, chunk_size=args.chunk_size)
    rows = []
    t1, m1 = _timed(lambda: directik.reachability_map(robot, threads=1, **kw), args.repeat)
    poses = int(m1.solved.sum()) * m1.shape[3]
    rows.append(("local, 1 thread", t1))
    t2, m2 = _timed(lambda: directik.reachability_map(robot, threads=2, **kw), args.repeat)
    rows.append(("local, 2 threads", t2))
    same = [np.array_equal(m1.reachable, m2.reachable)]
    try:
        import distributed
    except ImportError:
        distributed = None
    if distributed is not None:
        with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                                      dashboard_address=None) as cluster, distributed.Client(cluster) as client:
            client.wait_for_workers(2)
            tc, mc = _timed(lambda: directik.reachability_map(robot, client=client, **kw), args.repeat)
        rows.append(("LocalCluster, 2 processes x 1 thread", tc))
        same.append(np.array_equal(m1.reachable, mc.reachable))
    print(f"{args.robot}: {'x'.join(map(str, m1.shape[:3]))} voxels of {args.resolution * 100:g} cm x "
          f"{m1.shape[3]} orientations, {poses} poses solved (of {m1.reachable.size}), "
          f"{int(m1.reachable.sum())} reachable; chunk_size {args.chunk_size}; maps identical: {all(same)}")
    print("| configuration | s | poses/s | us per pose per core |")
    print("|---|---|---|---|")
    for (name, t), cores in zip(rows, (1, 2, 2)):
        print(f"| {name} | {t:.2f} | {poses / t:.0f} | {1e6 * t * cores / poses:.0f} |")
    if len(rows) == 3:
        print(f"cluster overhead vs local 2 threads: {100 * (rows[2][1] / rows[1][1] - 1):+.1f}%")


if __name__ == "__main__":
    main()
