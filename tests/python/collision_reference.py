"""Random shape pairs and their signed distance from Pinocchio's coal, the independent reference
for directik.shape_distance (tests/python/test_collision.py and docs/collision.md).

Run as a script for the accuracy table of docs/collision.md:
    PYTHONPATH=build/dev/site python3 tests/python/collision_reference.py
"""

import numpy as np

import directik

KINDS = ("sphere", "capsule", "cylinder", "box", "halfspace")
PAIRS = [(a, b) for i, a in enumerate(KINDS) for b in KINDS[i:] if (a, b) != ("halfspace", "halfspace")]
# Pairs coal itself solves in closed form (its ShapeShapeDistance specialisations); the others it
# answers with GJK (apart) and EPA (overlapping).
COAL_EXACT = {("sphere", "sphere"), ("sphere", "capsule"), ("sphere", "cylinder"), ("sphere", "box"),
              ("capsule", "capsule")} | {(k, "halfspace") for k in KINDS}


def random_rotation(rng):
    q = rng.normal(size=4)
    q /= np.linalg.norm(q)
    w, x, y, z = q
    return np.array([[1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
                     [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
                     [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)]])


def random_pose(rng, spread):
    T = np.eye(4)
    T[:3, :3] = random_rotation(rng)
    T[:3, 3] = rng.uniform(-spread, spread, 3)
    return T


def random_shape(kind, rng, spread):
    """(directik shape, coal geometry, coal placement as a 4x4 pose) of a random shape."""
    import coal
    if kind == "sphere":
        c, r = rng.uniform(-spread, spread, 3), rng.uniform(0.05, 0.5)
        T = np.eye(4)
        T[:3, 3] = c
        return directik.Sphere(c, r), coal.Sphere(r), T
    if kind == "capsule":
        T = random_pose(rng, spread)
        r, h = rng.uniform(0.05, 0.4), rng.uniform(0.05, 0.6)  # h: half length
        a, b = T[:3, 3] - h * T[:3, 2], T[:3, 3] + h * T[:3, 2]
        return directik.Capsule(a, b, r), coal.Capsule(r, 2 * h), T
    if kind == "cylinder":
        T = random_pose(rng, spread)
        r, length = rng.uniform(0.05, 0.5), rng.uniform(0.1, 1.2)
        return directik.Cylinder(T, r, length), coal.Cylinder(r, length), T
    if kind == "box":
        T = random_pose(rng, spread)
        e = rng.uniform(0.05, 0.5, 3)
        return directik.Box(T, e), coal.Box(*(2 * e)), T
    n = rng.normal(size=3)
    n /= np.linalg.norm(n)
    offset = rng.uniform(-spread, spread)
    return directik.HalfSpace(n, offset), coal.Halfspace(n, offset), np.eye(4)


def coal_distance(g1, T1, g2, T2):
    """coal's signed distance: its GJK to a duality gap of 1e-12 for separated pairs; for
    overlapping pairs its EPA at tolerance 1e-8 (tighter EPA tolerances make it fail more often,
    returning -DBL_MAX, and loosen its answers: measured in docs/collision.md)."""
    import coal

    def run(gjk_tolerance, epa_tolerance):
        req = coal.DistanceRequest()
        req.enable_signed_distance = True
        req.gjk_tolerance = gjk_tolerance
        req.gjk_max_iterations = 1000
        req.epa_tolerance = epa_tolerance
        req.epa_max_iterations = 1000
        t1, t2 = coal.Transform3s(T1[:3, :3], T1[:3, 3]), coal.Transform3s(T2[:3, :3], T2[:3, 3])
        return coal.distance(g1, t1, g2, t2, req, coal.DistanceResult())

    d = run(1e-12, 1e-12)
    return d if d > 0 else run(1e-8, 1e-8)


COAL_FAILED = -1e300  # coal's EPA answers -DBL_MAX when it fails


def support(shape, U):
    """Support function h(u) = max over the shape of u . x, for the rows u of U."""
    if isinstance(shape, directik.Sphere):
        return U @ shape.center + shape.radius
    if isinstance(shape, directik.Capsule):
        return np.maximum(U @ shape.a, U @ shape.b) + shape.radius
    T = shape.pose
    if isinstance(shape, directik.Cylinder):
        z = U @ T[:3, 2]
        # |u_perp| directly: sqrt(1 - z^2) loses 1e-9 to cancellation for u near the axis.
        radial = np.linalg.norm(U - z[:, None] * T[:3, 2], axis=1)
        return U @ T[:3, 3] + 0.5 * shape.length * np.abs(z) + shape.radius * radial
    return U @ T[:3, 3] + np.abs(U @ T[:3, :3]) @ shape.half_extents


def support_distance(a, b, directions=20000):
    """Signed distance from the support functions alone: -min over unit u of h_a(u) + h_b(-u)
    (the Minkowski difference a - b holds the origin iff that minimum is >= 0; its value is the
    gap or the depth). Dense directions, then Nelder-Mead from the best few: accurate to about
    1e-10 m, independent of GJK, EPA and coal."""
    from scipy.optimize import minimize
    i = np.arange(directions) + 0.5
    phi, theta = np.arccos(1 - 2 * i / directions), np.pi * (1 + 5 ** 0.5) * i
    U = np.stack([np.cos(theta) * np.sin(phi), np.sin(theta) * np.sin(phi), np.cos(phi)], 1)
    values = support(a, U) + support(b, -U)

    def f(u):
        u = (u / np.linalg.norm(u))[None, :]
        return float(support(a, u)[0] + support(b, -u)[0])

    best = values.min()
    for k in np.argsort(values)[:8]:
        r = minimize(f, U[k], method="Nelder-Mead", options=dict(xatol=1e-12, fatol=1e-14, maxiter=4000))
        best = min(best, r.fun)
    return -best


def samples(a, b, count, seed):
    """count random (shape_a, shape_b, coal distance) for the pair, spread so that about half
    overlap."""
    rng = np.random.default_rng(seed)
    out = []
    for i in range(count):
        spread = 0.6 if i % 2 else 1.2
        sa, ga, Ta = random_shape(a, rng, spread)
        sb, gb, Tb = random_shape(b, rng, spread)
        out.append((sa, sb, coal_distance(ga, Ta, gb, Tb)))
    return out


def table(count=400, seed=1):
    rows = []
    for a, b in PAIRS:
        sep, pen, failed = [], [], 0
        for sa, sb, ref in samples(a, b, count, seed):
            if ref < COAL_FAILED:
                failed += 1
                continue
            err = abs(directik.shape_distance(sa, sb) - ref)
            (sep if ref > 0 else pen).append(err)
        rows.append((f"{a}-{b}", "closed form" if (a, b) in COAL_EXACT else "GJK/EPA", len(sep), max(sep, default=0.0),
                     len(pen), max(pen, default=0.0), float(np.median(pen)) if pen else 0.0, failed))
    return rows


if __name__ == "__main__":
    print("| pair | coal | apart | max diff apart (m) | overlapping | max diff depth (m) | median | coal EPA failed |")
    print("|---|---|---|---|---|---|---|---|")
    for name, kind, ns, es, npn, ep, mp, failed in table():
        print(f"| {name} | {kind} | {ns} | {es:.1e} | {npn} | {ep:.1e} | {mp:.1e} | {failed} |")
