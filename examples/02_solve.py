"""Inverse kinematics by direct search: one target, a reusable solver, a batch and a path."""

import numpy as np

import directik

robot = directik.robots.load("ur5")
q_true = np.array([0.4, -1.1, 1.3, -1.6, -1.2, 0.5])
target = robot.fk(q_true)

res = directik.solve(robot, target)  # seed: the mid-point of the limits
print(res.status, f"pos {res.position_error:.1e} m, ori {res.orientation_error:.1e} rad, {res.elapsed * 1e6:.0f} us")
assert res.success and np.allclose(robot.fk(res.q), target, atol=1e-5)

solver = directik.Solver(robot, tolerance=1e-8)  # reuse for many targets without re-allocation
res = solver.solve(target, seed=q_true + 0.1)
print("warm start:", res.status, res.iterations, "iterations")

rng = np.random.default_rng(0)
targets = robot.fk(rng.uniform(robot.lower / 2, robot.upper / 2, size=(200, 6)))
batch = directik.solve_batch(robot, targets)  # all cores, one workspace per thread
print(f"batch: {batch.solve_rate:.1%} solved on {batch.threads} threads")

line = np.repeat(target[None], 50, axis=0)
line[:, :3, 3] += np.linspace(0, 0.15, 50)[:, None] * np.array([1.0, 0.0, 0.0])
path = directik.solve_path(robot, line, seed=q_true, max_joint_step=0.2)
print(f"path: {path.success.sum()}/50 solved, {path.jump.sum()} jumps, {path.total_time * 1e3:.1f} ms")
