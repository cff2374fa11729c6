"""Shared fixtures: bundled robots and the reference data copied into tests/data."""

import json
import pathlib

import numpy as np
import pytest

import directik

DATA = pathlib.Path(__file__).resolve().parent.parent / "data"
ROBOT_NAMES = directik.robots.names()


def reference(name: str) -> dict:
    """tests/data/reference/<name>_dynamics.json (see tests/data/README.md)."""
    with open(DATA / "reference" / f"{name}_dynamics.json", encoding="utf-8") as f:
        return json.load(f)


def random_configurations(robot, count: int, seed: int = 0) -> np.ndarray:
    """Uniform joint vectors within limits (unlimited joints drawn in [-pi, pi])."""
    rng = np.random.default_rng(seed)
    lo = np.where(np.isfinite(robot.lower), robot.lower, -np.pi)
    hi = np.where(np.isfinite(robot.upper), robot.upper, np.pi)
    return rng.uniform(lo, hi, size=(count, robot.dof))


def pose_error_components(T_target: np.ndarray, T: np.ndarray) -> np.ndarray:
    """The six components the solver's tolerance bounds, computed here independently: the
    position difference (m) and the rotation vector of R_target^T R (rad), by scipy-free numpy."""
    dp = T[:3, 3] - T_target[:3, 3]
    R = T_target[:3, :3].T @ T[:3, :3]
    w = np.array([R[2, 1] - R[1, 2], R[0, 2] - R[2, 0], R[1, 0] - R[0, 1]])
    s, c = 0.5 * np.linalg.norm(w), 0.5 * (np.trace(R) - 1.0)
    angle = np.arctan2(s, c)
    return np.concatenate([dp, w * (0.5 * angle / s) if s > 1e-12 else 0.5 * w])


def within_tolerance(robot, T_target: np.ndarray, q: np.ndarray, tolerance: float) -> bool:
    """Every pose-error component of fk(q) strictly below tolerance (the solver's success rule)."""
    return bool(np.all(np.abs(pose_error_components(T_target, robot.fk(q))) < tolerance))


@pytest.fixture(params=ROBOT_NAMES)
def robot(request):
    """Each bundled robot in turn."""
    return directik.robots.load(request.param)


@pytest.fixture(scope="session")
def puma():
    """The bundled PUMA 560 (robots are immutable: one per session)."""
    return directik.robots.load("puma560")


@pytest.fixture(scope="session")
def ur5():
    """The bundled UR5."""
    return directik.robots.load("ur5")


@pytest.fixture(scope="session")
def data_dir() -> pathlib.Path:
    return DATA
