"""Signed distance per shape pair: time per call of directik.shape_distance beside coal.distance,
on the same random placements.

Run:  PYTHONPATH=build/<dir>/site python3 -m pytest benchmarks/test_bench_collision.py \
          --benchmark-min-rounds=5 -q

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
