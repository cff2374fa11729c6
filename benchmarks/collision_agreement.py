"""Robot.in_collision and Robot.distance against Pinocchio + coal on the Panda (example-robot-data's
panda_collision.urdf, spheres and cylinders, with panda.srdf): random configurations within the
limits, self-collision over the arm's links (panda_link0 .. panda_link7 and the hand folded into
link 7; the fingers ride on joints outside the chain and are left out on both sides).

    PYTHONPATH=build/dev/site python3 benchmarks/collision_agreement.py [--count 10000] [--seed 1]

Prints how often the two agree, the configurations where only directik reports a collision (its
shapes are conservative: none on this URDF, whose shapes are all exact primitives), those where only
Pinocchio does (must be 0), and the largest difference between robot.distance and the minimum of
Pinocchio's computeDistances over the same pairs. tests/python/test_robot_collision.py runs a shorter
version.
"""

from __future__ import annotations

import argparse
import pathlib
import sys
import time

import numpy as np

import directik

ARM = [f"panda_link{i}" for i in range(9)] + ["panda_hand"]


def panda_files() -> tuple[pathlib.Path, pathlib.Path]:
    """(panda_collision.urdf, panda.srdf) of the installed example-robot-data."""
    from importlib import metadata

    dist = metadata.distribution("example-robot-data")
    for f in dist.files or []:
        if str(f).endswith("panda_description/urdf/panda_collision.urdf"):
            urdf = pathlib.Path(dist.locate_file(f))
            return urdf, urdf.parents[1] / "srdf" / "panda.srdf"
    raise FileNotFoundError("example-robot-data has no panda_description/urdf/panda_collision.urdf")


def load_directik(urdf, srdf) -> directik.Robot:
    return directik.Robot.from_urdf(urdf, "panda_link0", "panda_hand", srdf=srdf)


class PinocchioPanda:
    """Pinocchio's model and collision geometry, with the SRDF's pairs removed and every pair that
    involves a geometry off the arm (the fingers) removed."""

    def __init__(self, urdf, srdf, joint_names):
        import pinocchio as pin

        self.pin = pin
        self.model = pin.buildModelFromUrdf(str(urdf))
        self.geom = pin.buildGeomFromUrdf(self.model, str(urdf), pin.GeometryType.COLLISION)
        self.geom.addAllCollisionPairs()
        pin.removeCollisionPairs(self.model, self.geom, str(srdf))
        on_arm = [self.model.frames[g.parentFrame].name in ARM for g in self.geom.geometryObjects]
        # Copied out first: the pairs are views into a vector that removal shifts.
        for a, b in [(p.first, p.second) for p in self.geom.collisionPairs]:
            if not (on_arm[a] and on_arm[b]):
                self.geom.removeCollisionPair(pin.CollisionPair(a, b))
        self.data = self.model.createData()
        self.gdata = pin.GeometryData(self.geom)
        # coal's GJK to a duality gap of 1e-12 (its default 1e-6 leaves cylinder pairs up to 7e-7 m off).
        for req in self.gdata.distanceRequests:
            req.gjk_tolerance = 1e-12
            req.gjk_max_iterations = 1000
        self.index = [self.model.joints[self.model.getJointId(n)].idx_q for n in joint_names]

    def q(self, q_arm):
        full = np.zeros(self.model.nq)
        full[self.index] = q_arm
        return full

    def in_collision(self, q_arm) -> bool:
        return bool(self.pin.computeCollisions(self.model, self.data, self.geom, self.gdata, self.q(q_arm), False))

    def distance(self, q_arm) -> float:
        self.pin.computeDistances(self.model, self.data, self.geom, self.gdata, self.q(q_arm))
        return min(r.min_distance for r in self.gdata.distanceResults)


    def pair_shapes(self, q_arm):
        """Every checked pair as directik shapes built from Pinocchio's placements (spheres and
        cylinders), with coal's distance: (coal distance, shape a, shape b, names)."""
        import coal

        pin = self.pin
        pin.computeDistances(self.model, self.data, self.geom, self.gdata, self.q(q_arm))

        def shape(k):
            g, M = self.geom.geometryObjects[k].geometry, self.gdata.oMg[k]
            T = np.eye(4)
            T[:3, :3], T[:3, 3] = M.rotation, M.translation
            if isinstance(g, coal.Sphere):
                return directik.Sphere(T[:3, 3], g.radius)
            return directik.Cylinder(T, g.radius, 2 * g.halfLength)

        return [(res.min_distance, shape(p.first), shape(p.second),
                 (self.geom.geometryObjects[p.first].name, self.geom.geometryObjects[p.second].name))
                for p, res in zip(self.geom.collisionPairs, self.gdata.distanceResults)]


def configurations(robot, count, seed):
    rng = np.random.default_rng(seed)
    return rng.uniform(robot.lower, robot.upper, size=(count, robot.dof))


def agreement(count=10000, seed=1):
    """Counts of (both colliding, both free, directik only, Pinocchio only) and the configurations of
    the last two kinds."""
    urdf, srdf = panda_files()
    robot = load_directik(urdf, srdf)
    ref = PinocchioPanda(urdf, srdf, robot.joint_names)
    counts = dict(both=0, neither=0, directik_only=0, pinocchio_only=0)
    disagree = []
    for q in configurations(robot, count, seed):
        mine, theirs = robot.in_collision(q), ref.in_collision(q)
        key = "both" if mine and theirs else "neither" if not (mine or theirs) else (
            "directik_only" if mine else "pinocchio_only")
        counts[key] += 1
        if mine != theirs:
            disagree.append((q, robot.distance(q), ref.distance(q)))
    return counts, disagree, len(list(ref.geom.collisionPairs))


def distance_differences(count=2000, seed=2, arbitrate=0):
    """|robot.distance - min of Pinocchio's distances| over random configurations, split by sign;
    and, for up to `arbitrate` overlapping configurations where the two differ by more than 1e-9,
    (|robot.distance - min of shape_distance over Pinocchio's placed shapes|, |shape_distance -
    support-function reference| on the pair coal puts deepest), which decides who is wrong."""
    sys.path.insert(0, str(pathlib.Path(__file__).resolve().parents[1] / "tests" / "python"))
    import collision_reference

    urdf, srdf = panda_files()
    robot = load_directik(urdf, srdf)
    ref = PinocchioPanda(urdf, srdf, robot.joint_names)
    apart, overlapping, arbitrated = [], [], []
    for q in configurations(robot, count, seed):
        d, e = robot.distance(q), ref.distance(q)
        (apart if e > 0 else overlapping).append(abs(d - e))
        if e <= 0 and abs(d - e) > 1e-9 and len(arbitrated) < arbitrate:
            pairs = ref.pair_shapes(q)
            own = min(directik.shape_distance(a, b) for _, a, b, _ in pairs)
            _, a, b, _ = min(pairs, key=lambda p: p[0])
            arbitrated.append((abs(d - own), abs(directik.shape_distance(a, b) - collision_reference.support_distance(a, b))))
    return np.array(apart), np.array(overlapping), arbitrated


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--count", type=int, default=10000)
    parser.add_argument("--seed", type=int, default=1)
    args = parser.parse_args()
    t0 = time.perf_counter()
    counts, disagree, pairs = agreement(args.count, args.seed)
    print(f"{args.count} random Panda configurations (seed {args.seed}), {pairs} Pinocchio geometry pairs on the arm")
    for key, value in counts.items():
        print(f"  {key:15s} {value:6d} ({100.0 * value / args.count:.2f}%)")
    for q, d, e in disagree[:10]:
        print(f"  disagreement: directik distance {d:.3e}, Pinocchio {e:.3e} at q = {np.array2string(q, precision=4)}")
    apart, overlapping, arbitrated = distance_differences(min(args.count, 2000), args.seed + 1, arbitrate=20)
    print(f"robot.distance vs min of Pinocchio computeDistances: apart {len(apart)} configs, max |diff| "
          f"{apart.max(initial=0):.1e} m (median {np.median(apart) if len(apart) else 0:.1e}); overlapping "
          f"{len(overlapping)} configs, max |diff| {overlapping.max(initial=0):.1e} m, "
          f"{int((overlapping > 1e-9).sum())} above 1e-9")
    if arbitrated:
        own, sup = zip(*arbitrated)
        print(f"  {len(arbitrated)} of those arbitrated: robot.distance vs min of shape_distance on Pinocchio's placed "
              f"shapes max {max(own):.1e} m; on coal's deepest pair, shape_distance vs the support-function "
              f"reference max {max(sup):.1e} m (coal's depth is the outlier)")
    print(f"({time.perf_counter() - t0:.1f} s)")


if __name__ == "__main__":
    main()
