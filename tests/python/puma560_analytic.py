"""Independent closed-form inverse kinematics of the bundled PUMA 560, the reference for
directik.solve_all (tests/python/test_solve_all.py, benchmarks/solve_all_completeness.py).

Written from the bundled model file's modified-DH table (Craig's convention, read from the
JSON, not from the compiled robot): wrist centre -> shoulder (q1, two branches), elbow (q3,
two), q2, then the spherical wrist as a ZYZ Euler triple (two) -- Craig's "Introduction to
Robotics" PUMA 560 solution (§4.7) re-derived for this table's twist signs (alpha1 = +90 deg,
rtb's zero pose) and parameters (a2 = 0.4318, a3 = 0.0203, d3 = 0.15005, d4 = 0.4318, the
pedestal d1 = 0.67183). Each of the 8 solutions (mod 2π) is then expanded to every q + 2πk
within the limits: joint 6 (±266°) spans more than a turn, so many targets have 2π twins.
"""

import itertools
import json
import math

import numpy as np

import directik

TWO_PI = 2.0 * math.pi


def _rx(a):
    c, s = math.cos(a), math.sin(a)
    return np.array([[1.0, 0, 0], [0, c, -s], [0, s, c]])


def _rz(a):
    c, s = math.cos(a), math.sin(a)
    return np.array([[c, -s, 0], [s, c, 0], [0, 0, 1.0]])


def puma_table():
    """a, alpha, d, theta_offset and the limits, straight from the bundled JSON model file."""
    with open(directik.robots.path("puma560"), encoding="utf-8") as f:
        data = json.load(f)
    assert data["convention"] == "craig_modified_dh"
    rows = data["dh"]
    tab = {k: np.array([r[k] for r in rows], dtype=float) for k in ("a", "alpha", "d", "theta_offset")}
    tab["lower"] = np.array(data["joint_limits"]["lower"], dtype=float)
    tab["upper"] = np.array(data["joint_limits"]["upper"], dtype=float)
    tab["base"] = np.array(data["base_transform"], dtype=float)
    tab["tool"] = np.array(data["tool_transform"], dtype=float)
    return tab


def _require_structure(tab):
    """The closed form below holds for exactly this shape of table."""
    h = math.pi / 2
    np.testing.assert_allclose(tab["alpha"], [0, h, 0, -h, h, -h], atol=1e-15)
    np.testing.assert_array_equal(tab["a"][[0, 1, 4, 5]], 0.0)
    np.testing.assert_array_equal(tab["d"][[1, 4, 5]], 0.0)
    np.testing.assert_array_equal(tab["base"], np.eye(4))
    np.testing.assert_array_equal(tab["tool"], np.eye(4))


def wrap(x):
    return (np.asarray(x) + math.pi) % TWO_PI - math.pi


def analytic_branches(tab, T):
    """The (up to 8) joint vectors mod 2π, in (-π, π], reaching pose T."""
    _require_structure(tab)
    d1, a2, d3, a3, d4 = tab["d"][0], tab["a"][2], tab["d"][2], tab["a"][3], tab["d"][3]
    R, p = T[:3, :3], T[:3, 3]
    # Wrist centre = flange origin (a4 = a5 = d5 = d6 = 0, identity tool). In frame 0:
    #   (X, Y) = Rz(q1) (u, -d3),  Z = d1 + v,  (u, v) = R(q2) (x, y),
    #   x = a2 + a3 c3 - d4 s3,  y = a3 s3 + d4 c3.
    X, Y, Z = p[0], p[1], p[2] - d1
    r2 = X * X + Y * Y - d3 * d3
    out = []
    if r2 < 0:
        return out
    for u in (math.sqrt(r2), -math.sqrt(r2)):
        q1 = math.atan2(Y, X) - math.atan2(-d3, u)
        v = Z
        # u^2 + v^2 = a2^2 + a3^2 + d4^2 + 2 a2 (a3 c3 - d4 s3);  a3 c3 - d4 s3 = rho cos(q3 + phi)
        K = (u * u + v * v - a2 * a2 - a3 * a3 - d4 * d4) / (2 * a2)
        rho, phi = math.hypot(a3, d4), math.atan2(d4, a3)
        if abs(K) > rho:
            continue
        for elbow in (1.0, -1.0):
            q3 = -phi + elbow * math.acos(K / rho)
            x = a2 + a3 * math.cos(q3) - d4 * math.sin(q3)
            y = a3 * math.sin(q3) + d4 * math.cos(q3)
            q2 = math.atan2(v, u) - math.atan2(y, x)
            R03 = _rz(q1) @ _rx(math.pi / 2) @ _rz(q2) @ _rz(q3)
            # R36 = Rx(-pi/2) Rz(q4) Rx(pi/2) Rz(q5) Rx(-pi/2) Rz(q6) = Rx(-pi/2) Rz(q4) Ry(-q5) Rz(q6)
            M = _rx(math.pi / 2) @ R03.T @ R
            sb = math.hypot(M[0, 2], M[1, 2])
            for flip in (1.0, -1.0):
                b = math.atan2(flip * sb, M[2, 2])
                s = math.sin(b)
                q4 = math.atan2(M[1, 2] / s, M[0, 2] / s)
                q6 = math.atan2(M[2, 1] / s, -M[2, 0] / s)
                theta = np.array([q1, q2, q3, q4, -b, q6])
                out.append(wrap(theta - tab["theta_offset"]))
    return out


def analytic_solutions(tab, T):
    """Every analytic solution within the limits, 2π twins included: (k, 6)."""
    lo, hi = tab["lower"], tab["upper"]
    sols = []
    for q in analytic_branches(tab, T):
        values = []
        for j in range(6):
            k0 = math.ceil((lo[j] - q[j]) / TWO_PI)
            k1 = math.floor((hi[j] - q[j]) / TWO_PI)
            values.append([q[j] + TWO_PI * k for k in range(k0, k1 + 1)])
        sols.extend(np.array(c) for c in itertools.product(*values))
    return np.array(sols, dtype=float).reshape(-1, 6)
