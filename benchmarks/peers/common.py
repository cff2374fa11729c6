"""What every peer adapter shares: `Unavailable`, the robot's DH table and the FK check.

Every peer is built from the robot's Craig modified-DH table (dh_chain) and must give
`directik.Robot.fk`'s flange pose to 1e-10 (check_fk) before it is timed."""

from __future__ import annotations

import dataclasses
import pathlib
from typing import Callable

import numpy as np

import directik
from directik.model_file import read_model_file

from protocol import finite_limits

ROOT = pathlib.Path(__file__).resolve().parents[2]
FK_CHECK_TOL = 1e-10

Solve = Callable[[np.ndarray, np.ndarray], "tuple[np.ndarray, float]"]


@dataclasses.dataclass(frozen=True)
class Unavailable:
    """A peer that cannot run here, and why (use as a pytest skip reason)."""

    reason: str

    def __bool__(self) -> bool:
        return False


# --------------------------------------------------------------------------- DH tables
@dataclasses.dataclass(frozen=True)
class DHChain:
    """A robot's Craig modified-DH table, as every peer is built from it."""

    name: str
    rows: tuple  # (a_{i-1}, alpha_{i-1}, d_i, theta_offset_i, "R"|"P")
    lower: np.ndarray
    upper: np.ndarray
    base: np.ndarray
    tool: np.ndarray

    @property
    def dof(self) -> int:
        return len(self.rows)


def dh_chain(robot) -> DHChain:
    """The modified-DH table of a bundled robot (read from its model file)."""
    convention, spec = read_model_file(directik.robots.path(robot.name))
    if convention != "modified":
        raise ValueError(f"peers: expected a modified-DH model for {robot.name!r}, got {convention!r}")
    rows = tuple((float(a), float(al), float(d), float(th), str(t).upper()[0]) for a, al, d, th, t in spec["rows"])
    n = len(rows)
    lower = np.full(n, -np.inf) if spec["lower"] is None else np.asarray(spec["lower"], float)
    upper = np.full(n, np.inf) if spec["upper"] is None else np.asarray(spec["upper"], float)
    base = np.eye(4) if spec["base"] is None else np.asarray(spec["base"], float)
    tool = np.eye(4) if spec["tool"] is None else np.asarray(spec["tool"], float)
    return DHChain(robot.name, rows, lower, upper, base, tool)


def craig_transform(a: float, alpha: float, d: float, theta: float) -> np.ndarray:
    """RotX(alpha) TransX(a) RotZ(theta) TransZ(d) (Craig's modified DH link transform)."""
    ca, sa, ct, st = np.cos(alpha), np.sin(alpha), np.cos(theta), np.sin(theta)
    return np.array([
        [ct, -st, 0.0, a],
        [st * ca, ct * ca, -sa, -sa * d],
        [st * sa, ct * sa, ca, ca * d],
        [0.0, 0.0, 0.0, 1.0],
    ])


# --------------------------------------------------------------------------- FK check
def check_fk(name: str, fk: Callable[[np.ndarray], np.ndarray], robot, qs: np.ndarray) -> float:
    """Largest |peer FK - directik FK| over qs; raises AssertionError above 1e-10."""
    worst = max(float(np.max(np.abs(np.asarray(fk(q)) - robot.fk(q)))) for q in qs)
    assert worst < FK_CHECK_TOL, f"{name}: FK differs from directik by {worst:.3g} on {robot.name}"
    return worst


def check_configurations(robot, count: int = 20, seed: int = 7) -> np.ndarray:
    """`count` joint vectors uniform within the (finite) limits, fixed seed: the inputs of
    the FK checks and FK timings."""
    rng = np.random.default_rng(seed)
    lo, hi = finite_limits(robot)
    return rng.uniform(lo, hi, size=(count, robot.dof))
