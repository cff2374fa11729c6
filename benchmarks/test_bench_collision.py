"""Signed distance per shape pair: time per call of directik.shape_distance beside coal.distance,
on the same random placements.

Run:  PYTHONPATH=build/<dir>/site python3 -m pytest benchmarks/test_bench_collision.py \
          --benchmark-min-rounds=5 -q

The second half times Robot.distance / in_collision on the Panda beside Pinocchio (see below).

Each round evaluates 200 placements of the pair (half of them overlapping), so ns per call is
the reported mean / 200. Both sides are called from Python, so each includes the same order of
call overhead (about 0.1-0.3 us); the C++ cost alone is smaller. coal rows use its default
DistanceRequest with signed distances on (GJK/EPA tolerances 1e-6 and 1e-6) and are skipped when
coal (PyPI ``pin``) is not installed.
"""

import pathlib
import sys

import numpy as np
import pytest

import directik

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parents[1] / "tests" / "python"))
import collision_reference as ref  # noqa: E402

try:
    import coal
except ImportError:  # pragma: no cover - depends on the environment
    coal = None

COUNT = 200
PAIRS = [f"{a}-{b}" for a, b in ref.PAIRS]


def placements(pair):
    a, b = pair.split("-")
    rng = np.random.default_rng(3)
    out = []
    for i in range(COUNT):
        spread = 0.6 if i % 2 else 1.2
        out.append(ref.random_shape(a, rng, spread) + ref.random_shape(b, rng, spread))
    return out


@pytest.mark.parametrize("pair", PAIRS)
def test_directik(benchmark, pair):
    benchmark.group = f"distance {pair}"
    shapes = [(p[0], p[3]) for p in placements(pair)]
    distance = directik.shape_distance

    def run():
        for a, b in shapes:
            distance(a, b)

    benchmark(run)


@pytest.mark.parametrize("pair", PAIRS)
def test_coal(benchmark, pair):
    if coal is None:
        pytest.skip("coal (PyPI pin) is not installed")
    benchmark.group = f"distance {pair}"
    req = coal.DistanceRequest()
    req.enable_signed_distance = True
    res = coal.DistanceResult()
    cases = [(g1, coal.Transform3s(T1[:3, :3], T1[:3, 3]), g2, coal.Transform3s(T2[:3, :3], T2[:3, 3]))
             for _, g1, T1, _, g2, T2 in placements(pair)]
    distance = coal.distance

    def run():
        for g1, t1, g2, t2 in cases:
            distance(g1, t1, g2, t2, req, res)

    benchmark(run)


# ---------------------------------------------------------------------------------------------
# Robot.distance on the Panda (example-robot-data's panda_collision.urdf + panda.srdf: 33 spheres
# and cylinders on 8 bodies, 9 body pairs checked), beside Pinocchio's computeDistances /
# computeCollisions on the same configurations and pairs (benchmarks/collision_agreement.py).
# Each round runs 200 random configurations, so us per call is the mean / 200. "call overhead" is
# robot.distance on the same robot with nothing to check (q validated, workspace found, inf
# returned): the part of each figure that is the Python call, not the query.

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent))
import collision_agreement as agreement  # noqa: E402


def _panda():
    try:
        urdf, srdf = agreement.panda_files()
    except Exception as e:  # pragma: no cover - depends on the environment
        pytest.skip(f"example-robot-data's Panda: {e}")
    robot = agreement.load_directik(urdf, srdf)
    return urdf, srdf, robot, agreement.configurations(robot, 200, 9)


def _scene5():
    # A table top, a wall, a shelf, a post and a ball, all within the Panda's reach (no floor: its
    # distance to the base, a few cm at every q, would bound every query and prune nearly all pairs).
    T = np.eye(4)
    T[:3, 3] = [0.5, 0.0, 0.2]
    W = np.eye(4)
    W[:3, 3] = [0.0, -0.6, 0.5]
    P = np.eye(4)
    P[:3, 3] = [-0.4, 0.3, 0.4]
    S = np.eye(4)
    S[:3, 3] = [0.3, 0.5, 0.8]
    return directik.Scene([directik.Box(T, [0.3, 0.4, 0.02]), directik.Box(W, [0.6, 0.02, 0.5]),
                           directik.Cylinder(P, 0.05, 0.8), directik.Sphere([0.4, 0.4, 0.6], 0.1),
                           directik.Box(S, [0.15, 0.1, 0.02])])


@pytest.mark.parametrize("case", ["call overhead", "self", "self + 5-shape scene", "5-shape scene"])
def test_robot_distance_panda(benchmark, case):
    benchmark.group = "robot.distance Panda (200 configurations)"
    _, _, robot, Q = _panda()
    scene = _scene5() if "scene" in case else None
    self_collision = case.startswith("self")
    if case == "call overhead":
        robot = directik.Robot.from_modified_dh([(0, 0, 0, 0)] * 7)
    distance = robot.distance

    def run():
        for q in Q:
            distance(q, scene, self_collision)

    benchmark(run)


def test_robot_in_collision_panda(benchmark):
    benchmark.group = "robot.in_collision Panda (200 configurations)"
    _, _, robot, Q = _panda()
    in_collision = robot.in_collision

    def run():
        for q in Q:
            in_collision(q)

    benchmark(run)


@pytest.mark.parametrize("query", ["computeDistances", "computeCollisions"])
def test_pinocchio_panda(benchmark, query):
    pytest.importorskip("pinocchio")
    urdf, srdf, robot, Q = _panda()
    ref = agreement.PinocchioPanda(urdf, srdf, robot.joint_names)
    benchmark.group = ("robot.distance" if query == "computeDistances" else "robot.in_collision") + \
        " Panda (200 configurations)"
    import pinocchio as pin
    f = getattr(pin, query)
    full = [ref.q(q) for q in Q]
    args = (ref.model, ref.data, ref.geom, ref.gdata)

    def run():
        for q in full:
            if query == "computeDistances":
                f(*args, q)
            else:
                f(*args, q, True)

    benchmark(run)
