"""Collision-free IK: a UR5 (one capsule per link) reaching past a sphere. The default solve
returns the branch whose forearm passes through the sphere; with ``scene=`` and ``clearance=``
the solver keeps searching until it finds a branch that keeps 2 cm away. A user's constraint
(keep the elbow above 0.3 m) and a user's objective work the same way, from their values alone.

    python examples/05_collisions.py [--plot docs/images/collisions.png]
"""

import argparse

import numpy as np

import directik

p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
p.add_argument("--plot", help="write the figure (PNG, needs matplotlib): both solutions beside the obstacle")
args = p.parse_args()

robot = directik.robots.load("ur5")
# Link geometry for a robot loaded from a DH table: a capsule from each frame's origin to the next.
robot = directik.collision.capsule_links(robot, 0.04)

q_goal = np.array([0.4, -2.2, -1.6, -0.9, 1.2, 0.3])  # the configuration the target comes from
T = robot.fk(q_goal)
first = directik.solve(robot, T)  # from the mid-point of the limits
elbow = robot.link_frames(first.q)[3][:3, 3]  # frame 3: the elbow of the first solution
obstacle = directik.Sphere(elbow, 0.08)
scene = directik.Scene([obstacle])
print(f"default solve: {first.status.name}, clearance from the sphere "
      f"{robot.distance(first.q, scene=scene, self_collision=False):+.3f} m")

clear = directik.solve(robot, T, scene=scene, clearance=0.02)
print(f"with scene=, clearance=0.02: {clear.status.name}, clearance {clear.clearance:+.3f} m, "
      f"{clear.restarts} restarts, {clear.elapsed * 1e6:.0f} us")
assert clear.success and clear.clearance >= 0.02
assert robot.distance(clear.q, scene=scene, self_collision=False) >= 0.02


def elbow_up(q):
    """A user's constraint: the elbow at least 0.3 m above the base (feasible when >= 0)."""
    return float(robot.link_frames(q)[3][2, 3] - 0.3)


held = directik.solve(robot, T, scene=scene, clearance=0.02, constraints=[elbow_up])
print(f"and elbow_up(q) >= 0: {held.status.name}, elbow_up = {held.constraint_value:+.3f} m")

if args.plot:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig = plt.figure(figsize=(6.5, 5.5))
    ax = fig.add_subplot(projection="3d")
    for q, color, label in ((first.q, "tab:red", "default solve (collides)"),
                            (clear.q, "tab:green", "scene=, clearance=0.02")):
        pts = [F[:3, 3] for F in robot.link_frames(q)]
        xyz = np.array(pts)
        ax.plot(*xyz.T, "-o", color=color, lw=6, alpha=0.6, label=label, solid_capstyle="round")
    u, v = np.mgrid[0:2 * np.pi:24j, 0:np.pi:12j]
    c, r = obstacle.center, obstacle.radius
    ax.plot_surface(c[0] + r * np.cos(u) * np.sin(v), c[1] + r * np.sin(u) * np.sin(v), c[2] + r * np.cos(v),
                    color="tab:gray", alpha=0.5)
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.set_zlabel("z (m)")
    every = np.vstack([np.array([F[:3, 3] for F in robot.link_frames(q)]) for q in (first.q, clear.q)] +
                      [c - r, c + r])
    middle, half = 0.5 * (every.max(0) + every.min(0)), 0.5 * np.max(every.max(0) - every.min(0)) + 0.05
    ax.set_xlim(middle[0] - half, middle[0] + half)
    ax.set_ylim(middle[1] - half, middle[1] + half)
    ax.set_zlim(middle[2] - half, middle[2] + half)
    ax.set_box_aspect((1, 1, 1))  # equal axes: the sphere looks round
    ax.legend(loc="upper left")
    ax.set_title("UR5: one target, two solutions; capsules of 4 cm radius")
    fig.tight_layout()
    fig.savefig(args.plot, dpi=110)
    print(f"wrote {args.plot}")
