"""Collision-free IK: the scene and self-collision protocols of docs/benchmarks.md.

    PYTHONPATH=build/dev/site python3 benchmarks/collision_protocol.py [--count N] [--robots ur5,kuka_iiwa14]
        [--self-count N] [--budget 0.005] [--repeats 6]

**Scene** (6- and 7-joint arms, each link a capsule from its frame's origin to the next one's,
radius 4 cm): per target, a configuration q_gen uniform within the limits gives T = fk(q_gen);
the free solve (mid-point seed) returns q_free. Targets where q_free is another branch than q_gen
are kept, and a sphere obstacle is placed on q_free's elbow or forearm (the centre on the link
elbow or forearm point of q_free farthest from q_gen's links), its radius the largest up to 10 cm that keeps q_gen at
least 5 cm clear. The collision-aware solve (`scene=`, `clearance=0.02`, the same seed, `budget`
s) must return a q that meets the task (pose error components below 1e-5) and is at least 2 cm
from the sphere. Both are checked here, from q: the pose by FK, and the clearance by a numpy
point-to-segment distance. Reported: solved %, the median and p99 time of `Solver.solve` (each
Solver built before the clock starts, the free one too, so the times compare the searches, not
the construction), the ratio of the median to the free solve's median on the same targets, and
the evaluations of each target's first scene solve (median / mean / p99: counts, the same on any
machine). A second run puts the same sphere 10 m
away ("far"), so it is never active; its median against the free solve's is the cost of an
inactive scene. Per target the three solves (free, scene, far) run back to back `--repeats`
times (default 6; a fresh Solver each time), the order rotated each time so that each kind runs
first, second and third equally often. The times are per-target medians of those; the medians and
the scene p99 are taken over them, and "far / free" is the median over targets of the per-target
ratio. Solved counts the first scene solve of each target. (A solve that follows another kind of
solve runs colder: with one timing each in a fixed order, far always after the scene solve read
1.04-1.17x, far always right after free 0.87-0.97x, on the same build.)

**Self-collision** (Panda from example-robot-data's panda_collision.urdf + panda.srdf, chain
panda_link0 -> panda_link8): targets from uniform configurations that are free of
self-collision (robot.in_collision). Reported: how often the default solve returns a
self-colliding configuration, and the solved % with `self_collision=True` within `budget`.
"""

from __future__ import annotations

import argparse
import os
import site
import sys
import time

import numpy as np

import directik

TOL = 1e-5
RADIUS = 0.04  # link capsule radius (m)
CLEARANCE = 0.02


def capsule_robot(name: str) -> directik.Robot:
    """A bundled robot with one capsule per link: from frame i's origin to frame i+1's (radius 4 cm)."""
    return directik.collision.capsule_links(directik.robots.load(name), RADIUS)


def segments(robot, q):
    """(a, b) pairs: each link capsule's axis in the base frame (what capsule_robot made)."""
    frames = robot.link_frames(q)
    out = []
    for i in range(robot.dof):
        nxt = robot.links[i + 1].fixed[:3, 3] if i + 1 < robot.dof else robot.tool[:3, 3]
        if np.linalg.norm(nxt) > 1e-6:
            F = frames[i + 1]
            out.append((F[:3, 3], F[:3, :3] @ nxt + F[:3, 3]))
    return out


def point_segment(p, a, b):
    ab = b - a
    t = np.clip(np.dot(p - a, ab) / max(np.dot(ab, ab), 1e-300), 0.0, 1.0)
    return float(np.linalg.norm(p - (a + t * ab)))


def sphere_clearance(robot, q, center, radius):
    """Independent clearance (m) of the capsule robot from a sphere: numpy, not directik."""
    return min(point_segment(center, a, b) for a, b in segments(robot, q)) - RADIUS - radius


def pose_ok(robot, T, q):
    return bool(np.all(np.abs(directik.protocol.pose_error(T, robot.fk(q))) < TOL)) and robot.within_limits(q)


def scene_cases(robot, count, rng, max_time=0.005):
    """Targets whose free solution hits an obstacle on its elbow/forearm while q_gen is clear.
    The free solves that choose them have `max_time` s each: math.inf makes the choice independent
    of the machine's speed (under valgrind, 5 ms cuts some of them off)."""
    cases = []
    lo = np.where(np.isfinite(robot.lower), robot.lower, -np.pi)
    hi = np.where(np.isfinite(robot.upper), robot.upper, np.pi)
    tries = 0
    while len(cases) < count and tries < 50 * count:
        tries += 1
        q_gen = rng.uniform(lo, hi)
        T = robot.fk(q_gen)
        free = directik.solve(robot, T, tolerance=TOL, max_time=max_time)
        if not free.success or np.max(np.abs(free.q - q_gen)) < 1e-3:
            continue
        # On the elbow or forearm of q_free (the segments between the first and the last), the
        # point farthest from q_gen's links.
        segs = segments(robot, free.q)
        inner = segs[1:-1] if len(segs) > 2 else segs
        points = [a + t * (b - a) for a, b in inner for t in np.linspace(0.0, 1.0, 11)]
        rooms = [sphere_clearance(robot, q_gen, p, 0.0) for p in points]
        center = points[int(np.argmax(rooms))]
        room = max(rooms) - 0.05
        radius = min(0.10, room)
        if radius < 0.02:
            continue
        cases.append((T, center, radius))
    return cases


def timed_solve(robot, T, budget, kw):
    solver = directik.Solver(robot, tolerance=TOL, max_time=budget, **kw)  # built outside the clock
    t0 = time.perf_counter()
    r = solver.solve(T)
    return r, time.perf_counter() - t0


def run_scene(name, count, budget, rng, repeats=6):
    robot = capsule_robot(name)
    cases = scene_cases(robot, count, rng)
    t_free, t_scene, t_far, paired, ok, evaluations = [], [], [], [], 0, []
    for T, center, radius in cases:
        scene = directik.Scene([directik.Sphere(center, radius)])
        far = directik.Scene([directik.Sphere(center + np.array([10.0, 0, 0]), radius)])
        # The three solves of a target back to back, `repeats` times, the order rotated each time
        # (a fresh Solver each time): a solve that follows another kind of solve runs colder, and
        # one timing per target leaves the far/free ratio within +-5% noise.
        kinds = [("free", {}), ("far", dict(scene=far, clearance=CLEARANCE)), ("scene", dict(scene=scene, clearance=CLEARANCE))]
        times = {label: [] for label, _ in kinds}
        for rep in range(repeats):
            for label, kw in kinds[rep % 3:] + kinds[:rep % 3]:
                r, dt = timed_solve(robot, T, budget, kw)
                times[label].append(dt)
                if label == "scene" and rep == 0:
                    clear = sphere_clearance(robot, r.q, center, radius)
                    ok += pose_ok(robot, T, r.q) and clear >= CLEARANCE - 1e-9 and dt <= budget
                    evaluations.append(r.evaluations)
        t_free.append(float(np.median(times["free"])))
        t_far.append(float(np.median(times["far"])))
        t_scene.append(float(np.median(times["scene"])))
        paired.append(t_far[-1] / t_free[-1])
    us = lambda t: 1e6 * np.asarray(t)
    m_free, m_scene, m_far = (float(np.median(us(t))) for t in (t_free, t_scene, t_far))
    print(f"| {name} (scene) | {len(cases)} | {100.0 * ok / max(1, len(cases)):.1f}% | {m_free:.0f} | {m_scene:.0f} | "
          f"{np.percentile(us(t_scene), 99):.0f} | {m_scene / m_free:.2f}x | {m_far:.0f} | {np.median(paired):.3f}x | "
          f"{np.median(evaluations):.0f} / {np.mean(evaluations):.0f} / {np.percentile(evaluations, 99):.0f} |")


def panda_collision_robot():
    share = None
    for sp in site.getsitepackages():
        cand = os.path.join(sp, "cmeel.prefix/share/example-robot-data/robots/panda_description")
        if os.path.isdir(cand):
            share = cand
    if share is None:
        return None
    urdf = os.path.join(share, "urdf", "panda_collision.urdf")
    srdf = os.path.join(share, "srdf", "panda.srdf")
    return directik.Robot.from_urdf(urdf, "panda_link0", "panda_link8", srdf=srdf)


def run_self(count, budget, rng):
    robot = panda_collision_robot()
    if robot is None:
        print("self-collision: example-robot-data not installed; skipped")
        return
    lo, hi = robot.lower, robot.upper
    qs = []
    while len(qs) < count:
        q = rng.uniform(lo, hi)
        if not robot.in_collision(q, self_collision=True):
            qs.append(q)
    default_colliding, solved, times = 0, 0, []
    for q in qs:
        T = robot.fk(q)
        r0 = directik.solve(robot, T, tolerance=TOL, max_time=budget)
        default_colliding += r0.success and robot.in_collision(r0.q, self_collision=True)
        t0 = time.perf_counter()
        r = directik.solve(robot, T, tolerance=TOL, max_time=budget, self_collision=True)
        dt = time.perf_counter() - t0
        times.append(dt)
        solved += pose_ok(robot, T, r.q) and not robot.in_collision(r.q, self_collision=True) and dt <= budget
    print(f"self-collision, Panda, {count} targets from collision-free configurations: "
          f"default solve returns a self-colliding q on {100.0 * default_colliding / count:.1f}%; "
          f"self_collision=True solved collision-free within {budget * 1e3:g} ms on {100.0 * solved / count:.1f}% "
          f"(median {1e6 * np.median(times):.0f} us, p99 {1e6 * np.percentile(times, 99):.0f} us)")


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--count", type=int, default=100)
    ap.add_argument("--self-count", type=int, default=300)
    ap.add_argument("--robots", default="ur5,puma560,kuka_iiwa14,panda")
    ap.add_argument("--budget", type=float, default=0.005)
    ap.add_argument("--no-self", action="store_true")
    ap.add_argument("--repeats", type=int, default=6, help="timings of each solve per target (the order rotated)")
    args = ap.parse_args(argv)
    rng = np.random.default_rng(7)
    print("| robot | targets | solved clear | free median µs | scene median µs | scene p99 µs | scene / free | "
          "far median µs | far / free | scene evaluations median / mean / p99 |")
    print("|---|---|---|---|---|---|---|---|---|---|")
    for name in args.robots.split(","):
        run_scene(name, args.count, args.budget, rng, args.repeats)
    if not args.no_self and args.self_count > 0:
        run_self(args.self_count, args.budget, rng)
    return 0


if __name__ == "__main__":
    sys.exit(main())
