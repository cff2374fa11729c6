"""Partial tasks and objectives: position only, pointing, a pose with free yaw; the solution
closest to the current configuration; and the self-motion of a 7-joint arm (the solutions
solve_all finds for one pose), plotted with the distance and manipulability along it.

    python examples/04_tasks.py [--plot docs/images/self_motion.png]
"""

import argparse

import numpy as np

import directik
from directik import Task

p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
p.add_argument("--plot", help="write the self-motion figure (PNG, needs matplotlib)")
args = p.parse_args()

robot = directik.robots.load("kuka_iiwa14")
q_true = np.array([0.3, -0.6, 0.4, -1.9, 0.2, 1.4, 0.5])
q_now = np.array([0.2, -0.4, 0.2, -1.6, 0.0, 1.2, 0.3])
T = robot.fk(q_true)

for name, task in [("position", Task.position(T[:3, 3])),
                   ("pointing", Task.pointing(T[:3, 3], T[:3, 2])),
                   ("pose, free yaw", Task.pose(T, bounds=[0, 0, 0, 0, 0, np.inf]))]:
    r = directik.solve(robot, task, q_now, tolerance=1e-8)
    print(f"{name:15s} success {r.success}, position error {r.position_error:.1e} m, "
          f"orientation error {r.orientation_error:.1e} rad")
    assert r.success

# Bounded by evaluations, not the clock, so that the result is the same on a loaded machine.
r = directik.solve(robot, T, q_now, objective="distance", tolerance=1e-8, max_time=float("inf"),
                   max_evaluations=1_000_000)
print(f"closest to q_now: {r.objective_value:.3f} rad away (the generating configuration: "
      f"{np.linalg.norm(q_true - q_now):.3f} rad)")
assert r.success and r.objective_value <= np.linalg.norm(q_true - q_now) + 1e-9


def manipulability(q):
    J = robot.jacobian(q)
    return np.sqrt(max(0.0, np.linalg.det(J @ J.T)))


Q = directik.solve_all(robot, T, q_now, max_time=0.2, rng_seed=1)
distance = np.linalg.norm(Q - q_now, axis=1)
manip = np.array([manipulability(q) for q in Q])
best = directik.solve(robot, T, q_now, objective="manipulability", tolerance=1e-8, max_time=0.02)
print(f"solve_all: {len(Q)} solutions; distance {distance.min():.3f}..{distance.max():.3f} rad, "
      f"manipulability {manip.min():.4f}..{manip.max():.4f}; objective='manipulability' found {best.objective_value:.4f}")

if args.plot:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    # The self-motion is a family of curves (one per branch of the wrist and elbow); q3
    # parametrises each of them here.
    fig, (ax, ax2) = plt.subplots(1, 2, figsize=(9, 3.4))
    ax.scatter(Q[:, 2], distance, s=6)
    ax.scatter([r.q[2]], [r.objective_value], s=40, marker="*", color="k", label="objective='distance'")
    ax.set_xlabel("q3 of the solution (rad)")
    ax.set_ylabel("distance to q_now (rad)")
    ax.legend(fontsize=8)
    ax2.scatter(Q[:, 2], manip, s=6, color="tab:red")
    ax2.scatter([best.q[2]], [best.objective_value], s=40, marker="*", color="k", label="objective='manipulability'")
    ax2.set_xlabel("q3 of the solution (rad)")
    ax2.set_ylabel("sqrt(det J J^T)")
    ax2.legend(fontsize=8)
    fig.suptitle(f"iiwa 14: {len(Q)} solutions of one pose found by solve_all (the self-motion)", fontsize=10)
    fig.tight_layout()
    fig.savefig(args.plot, dpi=110)
    print("wrote", args.plot)
