"""Rigid-body dynamics and the analytic rate-level solutions (source §3.1)."""

import numpy as np

import directik
from directik import rates

robot = directik.robots.load("panda")  # 7 joints: redundant for a 6-D task
q = np.array([0.1, -0.4, 0.2, -2.0, 0.1, 1.8, 0.6])
qd = np.full(7, 0.2)
xd = np.array([0.1, 0.0, -0.05, 0.0, 0.2, 0.0])  # [v; omega], base frame

qd_speed = rates.min_joint_speed(robot, q, xd)        # eq. 3.18
qd_energy = rates.min_kinetic_energy(robot, q, xd)    # eq. 3.27
J = robot.jacobian(q)
assert np.allclose(J @ qd_speed, xd) and np.allclose(J @ qd_energy, xd)
print("min |qd|:", np.round(qd_speed, 4), "  min kinetic energy:", np.round(qd_energy, 4))

xdd = np.array([0.0, 0.3, 0.0, 0.1, 0.0, 0.0])
tau, qdd = rates.min_joint_torque(robot, q, qd, xdd)  # eq. 3.46, sign of (c + g) corrected
# Feed the torques through forward dynamics: the flange gets the commanded acceleration.
qdd_fd = robot.forward_dynamics(q, qd, tau)
assert np.allclose(J @ qdd_fd + robot.jdot_qd(q, qd), xdd, atol=1e-9)
print("min |tau|:", np.round(tau, 3))

singular = np.array([0.3, -0.5, 0.4, 0.2, 0.0, 0.1])  # PUMA wrist q5 = 0
try:
    rates.min_joint_speed(directik.robots.load("puma560"), singular, xd)
except directik.SingularJacobianError as exc:
    print("singular:", exc)
print("damped:", np.round(rates.min_joint_speed(directik.robots.load("puma560"), singular, xd, damping=1e-3), 3))
