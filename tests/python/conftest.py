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


@pytest.fixture(params=ROBOT_NAMES)
def robot(request):
    """Each bundled robot in turn."""
    return directik.robots.load(request.param)


@pytest.fixture(scope="session")
def data_dir() -> pathlib.Path:
    return DATA
