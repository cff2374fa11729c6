"""directik.shape_distance against Pinocchio's coal for every pair of shape types (hundreds of
random apart and overlapping placements each), with the support-function reference of
collision_reference.py deciding where coal's own GJK/EPA is the inexact one; then properties
(symmetry, rigid-motion invariance, sign = overlap by dense sampling), validation, pickling and
Scene."""

import copy
import pickle

import numpy as np
import pytest

import directik
from directik import Box, Capsule, Cylinder, HalfSpace, InvalidArgumentError, Scene, Sphere, shape_distance

import collision_reference as ref

coal = pytest.importorskip("coal")

CURVED_GJK = {("capsule", "cylinder"), ("cylinder", "cylinder"), ("cylinder", "box")}


def tolerances(pair):
    """(apart, overlapping) agreement with coal, m. Closed forms on both sides agree to round-off;
    box-box and capsule-box are polytope pairs, on which GJK and the separating axes are exact.
    Against a cylinder coal's GJK stops up to 2.5e-8 m short (directik's gap is 1e-13 and agrees
    with the support-function reference to 1e-10 there) and coal's EPA is run at 1e-8."""
    if pair in CURVED_GJK:
        return 1e-7, 1e-7
    return 1e-9, 1e-9


@pytest.mark.parametrize("pair", ref.PAIRS, ids=lambda p: f"{p[0]}-{p[1]}")
def test_signed_distance_agrees_with_coal(pair):
    tol_apart, tol_overlap = tolerances(pair)
    cases = ref.samples(*pair, count=300, seed=7)
    apart = overlapping = arbitrated = 0
    for a, b, expected in cases:
        d = shape_distance(a, b)
        tol = tol_apart if expected > 0 else tol_overlap
        if expected > ref.COAL_FAILED and abs(d - expected) <= tol:
            apart += expected > 0
            overlapping += expected <= 0
            continue
        # coal failed (-DBL_MAX) or disagrees: the support functions decide, and must side with
        # directik (coal's EPA overestimates some depths against cylinders).
        independent = ref.support_distance(a, b)
        assert abs(d - independent) <= 1e-8, (a, b, d, expected, independent)
        arbitrated += 1
    assert apart >= 60 and overlapping >= 40, (apart, overlapping)
    assert arbitrated <= 0.05 * len(cases), arbitrated


@pytest.mark.parametrize("pair", sorted(CURVED_GJK), ids=lambda p: f"{p[0]}-{p[1]}")
def test_curved_pairs_agree_with_the_support_function_reference_to_1e_9(pair):
    # Where coal's GJK is approximate, the separated distance is checked to 1e-9 against the
    # support-function reference instead (its accuracy is about 1e-10 m on separated pairs).
    checked = 0
    for a, b, expected in ref.samples(*pair, count=30, seed=11):
        if expected > 0:
            assert shape_distance(a, b) == pytest.approx(ref.support_distance(a, b), abs=1e-9)
            checked += 1
    assert checked >= 8


def test_the_reference_is_not_vacuous():
    # Negative control: a box moved 1e-6 m (away from the other) disagrees with coal's answer
    # for the unmoved pair beyond the 1e-9 tolerance, and so does the support-function reference.
    a, b, expected = next(c for c in ref.samples("box", "box", 20, seed=3) if c[2] > 0)
    T = b.pose.copy()
    away = T[:3, 3] - a.pose[:3, 3]
    T[:3, 3] += 1e-6 * away / np.linalg.norm(away)
    moved = Box(T, b.half_extents)
    assert abs(shape_distance(a, b) - expected) <= 1e-9
    assert abs(shape_distance(a, moved) - expected) > 1e-8
    assert abs(ref.support_distance(a, moved) - expected) > 1e-8


@pytest.mark.parametrize("pair", ref.PAIRS, ids=lambda p: f"{p[0]}-{p[1]}")
def test_symmetric_and_invariant_under_a_rigid_motion(pair):
    rng = np.random.default_rng(5)
    for a, b, _ in ref.samples(*pair, count=40, seed=13):
        M = ref.random_pose(rng, 2.0)
        d = shape_distance(a, b)
        assert shape_distance(b, a) == pytest.approx(d, abs=1e-9)
        assert shape_distance(a.transformed(M), b.transformed(M)) == pytest.approx(d, abs=1e-8)


def inside(shape, X):
    """Which rows of X lie in the shape (half-space: the obstacle side)."""
    if isinstance(shape, Sphere):
        return np.linalg.norm(X - shape.center, axis=1) <= shape.radius
    if isinstance(shape, HalfSpace):
        return X @ shape.normal < shape.offset
    if isinstance(shape, Capsule):
        d = shape.b - shape.a
        t = np.clip((X - shape.a) @ d / (d @ d), 0, 1)
        return np.linalg.norm(shape.a + t[:, None] * d - X, axis=1) <= shape.radius
    L = (X - shape.pose[:3, 3]) @ shape.pose[:3, :3]
    if isinstance(shape, Box):
        return np.all(np.abs(L) <= shape.half_extents, axis=1)
    return (np.hypot(L[:, 0], L[:, 1]) <= shape.radius) & (np.abs(L[:, 2]) <= shape.length / 2)


@pytest.mark.parametrize("pair", [("box", "cylinder"), ("cylinder", "cylinder"), ("capsule", "box")],
                         ids=lambda p: f"{p[0]}-{p[1]}")
def test_the_sign_says_whether_they_overlap(pair):
    # Dense samples of space: a common point exists where the distance is < 0 (beyond the
    # sampling resolution), none where it is > 0.
    rng = np.random.default_rng(17)
    seen = {True: 0, False: 0}
    for a, b, _ in ref.samples(*pair, count=60, seed=19):
        d = shape_distance(a, b)
        if abs(d) < 0.02:
            continue
        X = rng.uniform(-2.5, 2.5, size=(200_000, 3))
        X = X[inside(a, X)]
        common = inside(b, X).any()
        if d > 0 or common:  # a deep overlap is found for sure; a shallow one may be missed
            assert common == (d < 0), (a, b, d)
        seen[d < 0] += 1
    assert seen[True] >= 5 and seen[False] >= 5


def test_two_half_spaces():
    assert shape_distance(HalfSpace([0, 0, 1], 1), HalfSpace([0, 0, -1], -3)) == pytest.approx(2)
    assert shape_distance(HalfSpace([0, 0, 1], 1), HalfSpace([1, 0, 0], 0)) == -np.inf


@pytest.mark.parametrize("make, match", [
    (lambda: Sphere([0, 0, 0], -0.1), "Sphere radius: expected a finite value >= 0, got -0.1"),
    (lambda: Sphere([0, 0], 0.1), r"Sphere center: expected shape \(3,\), got \(2,\)"),
    (lambda: Sphere([0, np.nan, 0], 0.1), "Sphere center"),
    (lambda: Capsule([0, 0, 0], [1, 0, 0], np.nan), "Capsule radius: expected a finite value >= 0, got nan"),
    (lambda: Cylinder(np.eye(4), 0.1, -2), "Cylinder length: expected a finite value >= 0, got -2"),
    (lambda: Cylinder(np.diag([1, 1, 2, 1.0]), 0.1, 1), "Cylinder pose: expected an orthonormal"),
    (lambda: Box(np.eye(4), [1, np.inf, 1]), r"Box half_extents\[1\]: expected a finite value >= 0, got inf"),
    (lambda: HalfSpace([0, 0, 0], 1), "HalfSpace normal: expected a vector of length >= 1e-12, got length 0"),
])
def test_bad_shapes_are_refused(make, match):
    with pytest.raises(InvalidArgumentError, match=match):
        make()


def test_good_limits_are_accepted_and_the_normal_is_normalised():
    h = HalfSpace([0, 0, 2], 1)
    np.testing.assert_array_equal(h.normal, [0, 0, 1])
    assert h.offset == 0.5
    assert Cylinder(np.eye(4), 0.2, 1.0).length == 1.0  # URDF's full length
    assert shape_distance(Sphere([0, 0, 0], 0), Capsule([1, 1, 1], [1, 1, 1], 0)) == pytest.approx(3 ** 0.5)


SHAPES = [Sphere([0.1, 0.2, 0.3], 0.4), Capsule([0, 0, 0], [0.1, 0.5, 0.2], 0.05),
          Cylinder(ref.random_pose(np.random.default_rng(1), 1.0), 0.2, 0.7),
          Box(ref.random_pose(np.random.default_rng(2), 1.0), [0.1, 0.2, 0.3]), HalfSpace([0.3, 0.2, 1], 0.1)]


@pytest.mark.parametrize("shape", SHAPES, ids=lambda s: type(s).__name__)
def test_shapes_pickle_and_copy_exactly(shape):
    for other in (pickle.loads(pickle.dumps(shape)), copy.deepcopy(shape)):
        assert type(other) is type(shape) and repr(other) == repr(shape)
        for probe in SHAPES[:4]:
            assert shape_distance(other, probe) == shape_distance(shape, probe)
    state = shape.__getstate__()
    fresh = type(shape).__new__(type(shape))
    with pytest.raises(InvalidArgumentError, match="pickle state: expected"):
        fresh.__setstate__(state + (1.0,))
    with pytest.raises(TypeError, match="not initialised"):
        shape_distance(type(shape).__new__(type(shape)), shape)


def test_scene():
    scene = Scene(SHAPES[:4])
    assert len(scene) == 4 and [type(s) for s in scene] == [type(s) for s in SHAPES[:4]]
    assert type(scene[-1]) is Box
    with pytest.raises(IndexError):
        scene[4]
    probe = Sphere([3, 0, 0], 0.1)
    assert scene.distance(probe) == min(shape_distance(probe, s) for s in SHAPES[:4])
    assert Scene([]).distance(probe) == np.inf
    assert repr(pickle.loads(pickle.dumps(scene))) == repr(scene)
    with pytest.raises(TypeError):
        Scene([1.0])
    assert "Sphere" in directik.__all__ and "shape_distance" in directik.__all__
