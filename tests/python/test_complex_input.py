"""Complex input is refused wherever the API takes an array of real numbers, never truncated to
its real part (numpy's ``np.asarray(z, dtype=float)`` drops the imaginary part with only a
ComplexWarning). Every entry point that takes an array is swept, one argument at a time; each
case's negative control is the same call with the real array, which must succeed."""

import warnings

import numpy as np
import pytest

import directik
from directik import InvalidArgumentError, Task, rates
from directik.pose import orthonormalize, pose, quat_xyzw
from directik.reach import reachability_map, sampled_reachability_map

PUMA = directik.robots.load("puma560")
Q = np.array([0.3, -0.5, 0.4, 0.2, 0.6, -0.1])
T = PUMA.fk(Q)
P, D, AXIS = T[:3, 3].copy(), T[:3, 2].copy(), np.array([0.0, 0.0, 1.0])
EYE4, EYE3, SIX, G = np.eye(4), np.eye(3), np.full(6, 0.1), np.array([0.0, 0.0, -9.81])
ROW = np.array([0.0, 0.0, 0.3, 0.0])
EXTENT = np.array([[0.3, 0.35], [0.0, 0.05], [0.3, 0.35]])
SOLVER = directik.Solver(PUMA)
FAST = dict(max_time=0.02)

# name -> call(c), c applied to the one array argument the case sweeps
CASES = {
    "fk q": lambda c: PUMA.fk(c(Q)),
    "fk (N, n) q": lambda c: PUMA.fk(c(Q[None])),
    "link_frames q": lambda c: PUMA.link_frames(c(Q)),
    "jacobian q": lambda c: PUMA.jacobian(c(Q)),
    "jdot_qd q": lambda c: PUMA.jdot_qd(c(Q), SIX),
    "jdot_qd qd": lambda c: PUMA.jdot_qd(Q, c(SIX)),
    "within_limits q": lambda c: PUMA.within_limits(c(Q)),
    "mass_matrix q": lambda c: PUMA.mass_matrix(c(Q)),
    "inverse_dynamics q": lambda c: PUMA.inverse_dynamics(c(Q), SIX, SIX),
    "inverse_dynamics qd": lambda c: PUMA.inverse_dynamics(Q, c(SIX), SIX),
    "inverse_dynamics qdd": lambda c: PUMA.inverse_dynamics(Q, SIX, c(SIX)),
    "bias qd": lambda c: PUMA.bias(Q, c(SIX)),
    "gravity_torque q": lambda c: PUMA.gravity_torque(c(Q)),
    "nonlinear_effects qd": lambda c: PUMA.nonlinear_effects(Q, c(SIX)),
    "forward_dynamics tau": lambda c: PUMA.forward_dynamics(Q, SIX, c(SIX)),
    "min_joint_speed xd": lambda c: rates.min_joint_speed(PUMA, Q, c(SIX)),
    "min_kinetic_energy q": lambda c: rates.min_kinetic_energy(PUMA, c(Q), SIX),
    "min_joint_acceleration qd": lambda c: rates.min_joint_acceleration(PUMA, Q, c(SIX), SIX),
    "min_joint_torque xdd": lambda c: rates.min_joint_torque(PUMA, Q, SIX, c(SIX)),
    "Robot lower": lambda c: directik.Robot.from_modified_dh([(0, 0, 0.3, 0, "R")], lower=c(np.array([-1.0]))),
    "Robot upper": lambda c: directik.Robot.from_modified_dh([(0, 0, 0.3, 0, "R")], upper=c(np.array([1.0]))),
    "Robot base": lambda c: directik.Robot.from_modified_dh([(0, 0, 0.3, 0, "R")], base=c(EYE4)),
    "Robot tool": lambda c: directik.Robot.from_modified_dh([(0, 0, 0.3, 0, "R")], tool=c(EYE4)),
    "Robot gravity": lambda c: directik.Robot.from_modified_dh([(0, 0, 0.3, 0, "R")], gravity=c(G)),
    "DH row": lambda c: directik.Robot.from_standard_dh([tuple(c(ROW)) + ("R",)]),
    "Link fixed": lambda c: directik.Link(c(EYE4)),
    "Inertia com": lambda c: directik.Inertia(1.0, c(np.zeros(3)), EYE3),
    "Inertia inertia_com": lambda c: directik.Inertia(1.0, np.zeros(3), c(EYE3)),
    "Task.pose T": lambda c: Task.pose(c(T)),
    "Task.pose bounds": lambda c: Task.pose(T, c(np.zeros(6))),
    "Task.position p": lambda c: Task.position(c(P)),
    "Task.pointing p": lambda c: Task.pointing(c(P), D),
    "Task.pointing direction": lambda c: Task.pointing(P, c(D)),
    "Task.pointing axis": lambda c: Task.pointing(P, D, c(AXIS)),
    "Task.satisfied T": lambda c: Task.pose(T).satisfied(c(T), 1e-6),
    "Solver.solve target": lambda c: SOLVER.solve(c(T)),
    "Solver.solve seed": lambda c: SOLVER.solve(T, c(Q)),
    "Solver.error_at target": lambda c: SOLVER.error_at(c(T), Q),
    "Solver.error_at q": lambda c: SOLVER.error_at(T, c(Q)),
    "solve seed": lambda c: directik.solve(PUMA, T, c(Q), **FAST),
    "solve_batch targets": lambda c: directik.solve_batch(PUMA, c(T[None]), **FAST),
    "solve_batch seeds": lambda c: directik.solve_batch(PUMA, T[None], c(Q[None]), **FAST),
    "solve_path targets": lambda c: directik.solve_path(PUMA, c(T[None]), Q, **FAST),
    "solve_path seed": lambda c: directik.solve_path(PUMA, T[None], c(Q), **FAST),
    "solve_all target": lambda c: directik.solve_all(PUMA, c(T), max_time=0.05),
    "solve_all seed": lambda c: directik.solve_all(PUMA, T, c(Q), max_time=0.05),
    "pose position": lambda c: pose(c(P), rpy=[0, 0, 0]),
    "pose quat_xyzw": lambda c: pose(P, quat_xyzw=c(np.array([0.0, 0.0, 0.0, 1.0]))),
    "pose rpy": lambda c: pose(P, rpy=c(np.zeros(3))),
    "pose rotation": lambda c: pose(P, rotation=c(EYE3)),
    "quat_xyzw (3, 3)": lambda c: quat_xyzw(c(EYE3)),
    "quat_xyzw (4, 4)": lambda c: quat_xyzw(c(EYE4)),
    "orthonormalize": lambda c: orthonormalize(c(EYE4)),
    "sampled_reachability_map extent": lambda c: sampled_reachability_map(PUMA, samples=10, extent=c(EXTENT)),
    "reachability_map extent": lambda c: reachability_map(PUMA, orientations=1, extent=c(EXTENT)),
}


def as_complex(a):
    return np.asarray(a, dtype=float) + 0j  # zero imaginary part: a complex dtype is refused as such


@pytest.mark.parametrize("name", sorted(CASES))
def test_complex_arrays_are_refused_not_truncated(name):
    call = CASES[name]
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")  # a ComplexWarning must not even appear (it means a truncation ran)
        with pytest.raises((TypeError, InvalidArgumentError)):
            call(as_complex)
        with pytest.raises((TypeError, InvalidArgumentError)):
            call(lambda a: np.asarray(a, dtype=float) + 1e-3j)  # a genuine imaginary part
    assert not [w for w in caught if issubclass(w.category, np.exceptions.ComplexWarning)]
    call(lambda a: np.asarray(a, dtype=float))  # negative control: the real array is taken
