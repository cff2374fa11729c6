"""Forward kinematics and the Jacobian of a bundled robot and of one loaded from a DH table."""

import numpy as np

import directik

robot = directik.robots.load("puma560")
q = np.array([0.1, 0.5, -1.2, 0.3, 0.8, -0.4])
print(robot)
print("T_base_flange =\n", np.round(robot.fk(q), 6))
print("J (rows v; omega) =\n", np.round(robot.jacobian(q), 4))

# The same chain from its modified-DH table gives the same pose.
h = np.pi / 2
rows = [(0, 0, 0.67183, 0, "R"), (0, h, 0, 0, "R"), (0.4318, 0, 0.15005, 0, "R"),
        (0.0203, -h, 0.4318, 0, "R"), (0, h, 0, 0, "R"), (0, -h, 0, 0, "R")]
table = directik.Robot.from_modified_dh(rows, robot.lower, robot.upper, name="puma_from_table")
assert np.allclose(table.fk(q), robot.fk(q), atol=1e-12)
print("modified-DH table reproduces the bundled robot")
