"""Robot collision geometry and the distance queries: the Panda against Pinocchio + coal
(benchmarks/collision_agreement.py, shorter), STL meshes against their own vertices (parsed here
independently), URDF geometry rules (folding, capsule, SRDF, errors naming the link), the
immutable with_* setters, pickling and the model file, and distances against hand-computed ones."""

import json
import math
import pathlib
import pickle
import struct
import sys
import warnings

import numpy as np
import pytest

import directik
from directik import Box, Capsule, Cylinder, HalfSpace, InvalidArgumentError, MissingDataError, ModelWarning, Scene, Sphere
from directik import shape_distance

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parents[2] / "benchmarks"))
import collision_agreement as agreement  # noqa: E402


def _panda_files():
    pytest.importorskip("pinocchio")
    try:
        return agreement.panda_files()
    except Exception as e:  # pragma: no cover - depends on the environment
        pytest.skip(f"example-robot-data's Panda: {e}")


# ---------------------------------------------------------------------------------------------
# The Panda against Pinocchio.


def test_in_collision_agrees_with_pinocchio_on_500_panda_configurations():
    _panda_files()
    counts, disagree, pairs = agreement.agreement(count=500, seed=5)
    assert pairs > 100
    # All shapes of panda_collision.urdf are exact primitives: no conservative disagreement either.
    assert counts["pinocchio_only"] == 0 and counts["directik_only"] == 0, disagree[:3]
    assert counts["both"] >= 20 and counts["neither"] >= 300, counts  # both outcomes occur


def test_distance_agrees_with_pinocchio_compute_distances():
    _panda_files()
    apart, overlapping, arbitrated = agreement.distance_differences(count=300, seed=6, arbitrate=3)
    assert len(apart) >= 200 and len(overlapping) >= 10
    assert apart.max() <= 1e-9
    # Overlapping: where coal's depth differs (its EPA against cylinders; docs/collision.md), the
    # shapes Pinocchio placed give directik's value, and the support-function reference sides with
    # directik on coal's deepest pair.
    for own, support in arbitrated:
        assert own <= 1e-12 and support <= 1e-8


def test_the_pinocchio_comparison_can_fail():
    # Negative control: with every pair disabled, directik misses the collisions Pinocchio finds.
    urdf, srdf = _panda_files()
    robot = agreement.load_directik(urdf, srdf)
    blind = robot.with_disabled_collisions([(i, j) for i in range(8) for j in range(i + 1, 8)])
    assert blind.self_collision_pairs == []
    ref = agreement.PinocchioPanda(urdf, srdf, robot.joint_names)
    Q = agreement.configurations(robot, 300, 5)
    assert any(ref.in_collision(q) and not blind.in_collision(q) for q in Q)
    assert all(robot.in_collision(q) == ref.in_collision(q) for q in Q[:100])


def test_panda_bodies_pairs_and_srdf():
    urdf, srdf = _panda_files()
    robot = agreement.load_directik(urdf, srdf)
    assert robot.body_names == [f"panda_link{i}" for i in range(8)]
    shapes = robot.collision_shapes
    assert [len(v) for v in shapes.values()] == [3, 3, 3, 3, 3, 6, 3, 9]  # the hand's 3 folded into link 7
    assert ("panda_link3", "panda_link5") in robot.disabled_collisions
    assert robot.self_collision_pairs == [(f"panda_link{i}", f"panda_link{j}") for i in range(3) for j in (5, 6, 7)]
    no_srdf = directik.Robot.from_urdf(urdf, "panda_link0", "panda_hand")
    pairs = no_srdf.self_collision_pairs
    assert len(pairs) == 8 * 7 // 2 - 7  # every non-adjacent pair
    assert all(abs(robot.body_names.index(a) - robot.body_names.index(b)) > 1 for a, b in pairs)


# ---------------------------------------------------------------------------------------------
# STL meshes.


def _stl_vertices(path):
    """Vertices of an STL file by a parser written here (numpy), not directik's."""
    data = pathlib.Path(path).read_bytes()
    n = struct.unpack_from("<I", data, 80)[0] if len(data) >= 84 else -1
    if len(data) == 84 + 50 * n:
        tri = np.frombuffer(data, dtype=np.dtype([("n", "<f4", 3), ("v", "<f4", (3, 3)), ("a", "<u2")]), offset=84)
        return tri["v"].reshape(-1, 3).astype(float)
    return np.array([[float(x) for x in line.split()[1:4]] for line in data.decode().splitlines()
                     if line.strip().startswith("vertex")])


def _inside(shape, points):
    """Largest signed distance of the points to the shape (<= 0: all inside)."""
    return max(shape_distance(Sphere(p, 0.0), shape) for p in points)


def _panda_stl_robot():
    urdf, srdf = _panda_files()
    with pytest.warns(ModelWarning, match="STL collision meshes of links 'panda_link0'.*bounding shape"):
        robot = directik.Robot.from_urdf(urdf.parent / "panda.urdf", "panda_link0", "panda_link7", srdf=srdf)
    return robot, urdf.parents[1] / "meshes" / "collision"


def test_stl_meshes_become_bounding_shapes_that_hold_every_vertex():
    robot, meshes = _panda_stl_robot()
    assert robot.collision_problem == ""
    # panda_link1..7 ride on their own joint's frame (z axes, no fixed origin); body 7 also holds the
    # hand, which fixed joints attach to link 7 beside the chain (tip panda_link7).
    assert [len(v) for v in robot.collision_shapes.values()] == [1] * 7 + [2]
    for i in range(1, 8):
        shape = robot.collision_shapes[f"panda_link{i}"][0]
        vertices = _stl_vertices(meshes / f"link{i}.stl")
        assert len(vertices) > 100
        assert _inside(shape, vertices) <= 0.0, i
        # Tight: some vertex lies within 1e-6 m of the surface.
        assert _inside(shape, vertices) >= -1e-6, i


def test_bounding_shape_is_never_smaller_and_its_check_can_fail():
    robot, meshes = _panda_stl_robot()
    vertices = _stl_vertices(meshes / "link3.stl")
    shape = directik.bounding_shape(vertices)
    assert _inside(shape, vertices) <= 0.0
    # Negative control: the same shape shrunk by 1% leaves vertices outside.
    if isinstance(shape, Capsule):
        smaller = Capsule(shape.a, shape.b, 0.99 * shape.radius)
    elif isinstance(shape, Box):
        smaller = Box(shape.pose, 0.99 * shape.half_extents)
    else:
        smaller = Sphere(shape.center, 0.99 * shape.radius)
    assert _inside(smaller, vertices) > 0.0
    # The smallest of the three candidates: never bigger than the centred sphere.
    lo, hi = vertices.min(0), vertices.max(0)
    r_sphere = np.linalg.norm(vertices - 0.5 * (lo + hi), axis=1).max()
    assert _volume(shape) <= 4 / 3 * math.pi * r_sphere ** 3 * (1 + 1e-6)


def _volume(s):
    if isinstance(s, Sphere):
        return 4 / 3 * math.pi * s.radius ** 3
    if isinstance(s, Box):
        return 8 * np.prod(s.half_extents)
    return math.pi * s.radius ** 2 * np.linalg.norm(s.b - s.a) + 4 / 3 * math.pi * s.radius ** 3


@pytest.mark.parametrize("points", [np.zeros((1, 3)), np.array([[0, 0, 0], [1, 0, 0.0]]),
                                    np.random.default_rng(2).normal(size=(500, 3)) * [3, 1, 0.1]])
def test_bounding_shape_of_degenerate_and_random_points(points):
    shape = directik.bounding_shape(points)
    assert _inside(shape, points) <= 0.0


def test_ascii_stl_with_scale_and_origin(tmp_path):
    rng = np.random.default_rng(4)
    tris = rng.normal(size=(40, 3, 3))
    lines = ["solid test"]
    for t in tris:
        lines += ["facet normal 0 0 1", "outer loop"] + [f"vertex {float(x)!r} {float(y)!r} {float(z)!r}" for x, y, z in t] + ["endloop", "endfacet"]
    (tmp_path / "part.stl").write_text("\n".join(lines + ["endsolid test"]))
    urdf = _one_joint_urdf('<origin xyz="0.1 0.2 0.3" rpy="0.3 0.2 0.1"/><geometry><mesh filename="part.stl" '
                           'scale="2 1 0.5"/></geometry>')
    (tmp_path / "r.urdf").write_text(urdf)
    with pytest.warns(ModelWarning, match="'b'"):
        robot = directik.Robot.from_urdf(tmp_path / "r.urdf")
    (shape,) = robot.collision_shapes["b"]
    T = _pose([0.1, 0.2, 0.3], [0.3, 0.2, 0.1])
    points = (tris.reshape(-1, 3) * [2, 1, 0.5]) @ T[:3, :3].T + T[:3, 3]
    assert _inside(shape, points) <= 0.0
    assert _inside(shape, points) >= -1e-6


def test_meshes_that_cannot_be_used_are_reported_at_query_time(tmp_path):
    for mesh, expect in (('<mesh filename="part.dae"/>', "expected an STL mesh (.stl), got '.dae'"),
                         ('<mesh filename="missing.stl"/>', "not found"),
                         ('<mesh filename="package://nowhere_pkg/part.stl"/>', "package 'nowhere_pkg' not found")):
        (tmp_path / "r.urdf").write_text(_one_joint_urdf(f"<geometry>{mesh}</geometry>"))
        robot = directik.Robot.from_urdf(tmp_path / "r.urdf")  # loads for kinematics and IK
        assert "link 'b'" in robot.collision_problem and expect in robot.collision_problem
        assert "convert the mesh to STL" in robot.collision_problem
        with pytest.raises(MissingDataError, match="link 'b'"):
            robot.distance([0.1])
        fixed = robot.with_collision_shapes("b", [Sphere([0, 0, 0], 0.1)])
        assert fixed.collision_problem == "" and fixed.distance([0.1]) == math.inf


def test_a_mesh_filename_that_is_not_utf8_leaves_a_readable_problem(tmp_path):
    # The problem quotes the filename; a byte that is not UTF-8 (found by scripts/fuzz.py) made
    # collision_problem and the robot's pickle raise UnicodeDecodeError. It reads '?' instead.
    text = _one_joint_urdf('<geometry><mesh filename="missing.\u00dfstl"/></geometry>')
    (tmp_path / "r.urdf").write_bytes(text.encode("latin-1"))  # sharp s as the single byte DF
    robot = directik.Robot.from_urdf(tmp_path / "r.urdf")
    assert "missing.?stl" in robot.collision_problem
    copy = pickle.loads(pickle.dumps(robot))
    assert copy.collision_problem == robot.collision_problem
    with pytest.raises(MissingDataError, match=r"missing\.\?stl"):
        copy.distance([0.1])
    # negative control: the same name saved as UTF-8 is quoted as it is
    (tmp_path / "r.urdf").write_bytes(text.encode("utf-8"))
    assert "missing.\u00dfstl" in directik.Robot.from_urdf(tmp_path / "r.urdf").collision_problem


def test_package_urls_are_found_upwards(tmp_path):
    pkg = tmp_path / "share" / "my_robot"
    (pkg / "meshes").mkdir(parents=True)
    (pkg / "urdf").mkdir()
    (pkg / "meshes" / "m.stl").write_bytes(_binary_stl(np.eye(3)[None]))
    (pkg / "urdf" / "r.urdf").write_text(_one_joint_urdf('<geometry><mesh filename="package://my_robot/meshes/m.stl"/></geometry>'))
    with pytest.warns(ModelWarning):
        robot = directik.Robot.from_urdf(pkg / "urdf" / "r.urdf")
    assert robot.collision_problem == "" and len(robot.collision_shapes["b"]) == 1


def _binary_stl(tris):
    out = b"\0" * 80 + struct.pack("<I", len(tris))
    for t in tris:
        out += struct.pack("<3f", 0, 0, 1) + struct.pack("<9f", *np.asarray(t, float).ravel()) + b"\0\0"
    return out


# ---------------------------------------------------------------------------------------------
# URDF geometry rules.


def _pose(xyz, rpy):
    r, p, y = rpy
    Rx = np.array([[1, 0, 0], [0, math.cos(r), -math.sin(r)], [0, math.sin(r), math.cos(r)]])
    Ry = np.array([[math.cos(p), 0, math.sin(p)], [0, 1, 0], [-math.sin(p), 0, math.cos(p)]])
    Rz = np.array([[math.cos(y), -math.sin(y), 0], [math.sin(y), math.cos(y), 0], [0, 0, 1]])
    T = np.eye(4)
    T[:3, :3] = Rz @ Ry @ Rx
    T[:3, 3] = xyz
    return T


def _one_joint_urdf(collision_b, collision_a="", extra=""):
    # Joint axis z: body 1's frame is link b's frame (for other axes it is turned onto z).
    return f"""<robot name="t">
  <link name="a">{f"<collision>{collision_a}</collision>" if collision_a else ""}</link>
  <link name="b"><collision>{collision_b}</collision></link>
  <joint name="j" type="revolute"><parent link="a"/><child link="b"/><origin xyz="0 0 0.5"/>
    <axis xyz="0 0 1"/><limit lower="-2" upper="2"/></joint>{extra}
</robot>"""


def test_primitives_and_folded_links_land_where_the_urdf_puts_them():
    # a -> j (revolute about y, at z = 0.5) -> b -> fixed f (xyz 0 0 0.3, yaw 0.4) -> c -> fixed g -> d,
    # and a fixed side link e on b (not on the chain a -> d). World positions by hand: the joint
    # turns about y at (0, 0, 0.5).
    urdf = """<robot name="t">
  <link name="a"><collision><origin xyz="0.1 0 0"/><geometry><sphere radius="0.05"/></geometry></collision></link>
  <link name="b"><collision><origin xyz="0 0 0.1" rpy="0 0 0.2"/><geometry><box size="0.1 0.2 0.3"/></geometry></collision></link>
  <link name="c"><collision><origin xyz="0.2 0 0"/><geometry><capsule radius="0.02" length="0.4"/></geometry></collision></link>
  <link name="d"><collision><geometry><cylinder radius="0.03" length="0.1"/></geometry></collision></link>
  <link name="e"><collision><origin xyz="0 0.3 0"/><geometry><sphere radius="0.01"/></geometry></collision></link>
  <joint name="j" type="revolute"><parent link="a"/><child link="b"/><origin xyz="0 0 0.5"/>
    <axis xyz="0 1 0"/><limit lower="-2" upper="2"/></joint>
  <joint name="f" type="fixed"><parent link="b"/><child link="c"/><origin xyz="0 0 0.3" rpy="0 0 0.4"/></joint>
  <joint name="g" type="fixed"><parent link="c"/><child link="d"/><origin xyz="0 0 0.2"/></joint>
  <joint name="h" type="fixed"><parent link="b"/><child link="e"/><origin xyz="0.1 0 0"/></joint>
</robot>"""
    robot = directik.Robot.from_urdf(urdf, "a", "d")
    assert robot.body_names == ["a", "b"]
    shapes = robot.collision_shapes
    assert len(shapes["a"]) == 1 and len(shapes["b"]) == 4
    q = 0.7
    F = robot.link_frames([q])
    Ry = np.array([[math.cos(q), 0, math.sin(q)], [0, 1, 0], [-math.sin(q), 0, math.cos(q)]])
    T_b = np.eye(4)
    T_b[:3, :3], T_b[:3, 3] = Ry, [0, 0, 0.5]  # URDF link b in the world, by hand

    def world(body, shape):
        return shape.transformed(F[body])

    sphere_a = world(0, shapes["a"][0])
    assert np.allclose(sphere_a.center, [0.1, 0, 0], atol=1e-15) and sphere_a.radius == 0.05
    # b's own shapes, then those of the links fixed to it beside the chain (e), then the chain's (c, d).
    box, side, capsule, cylinder = (world(1, s) for s in shapes["b"])
    assert np.allclose(box.pose, T_b @ _pose([0, 0, 0.1], [0, 0, 0.2]), atol=1e-14)
    assert np.allclose(box.half_extents, [0.05, 0.1, 0.15])
    T_c = T_b @ _pose([0, 0, 0.3], [0, 0, 0.4])
    ends = [T_c @ [0.2, 0, z, 1] for z in (-0.2, 0.2)]
    assert np.allclose(capsule.a, ends[0][:3], atol=1e-14) and np.allclose(capsule.b, ends[1][:3], atol=1e-14)
    assert capsule.radius == 0.02
    assert np.allclose(cylinder.pose, T_c @ _pose([0, 0, 0.2], [0, 0, 0]), atol=1e-14)
    assert cylinder.radius == 0.03 and cylinder.length == pytest.approx(0.1)
    assert np.allclose(side.center, (T_b @ [0.1, 0.3, 0, 1])[:3], atol=1e-14)  # the side link e


@pytest.mark.parametrize("geometry, message", [
    ('<sphere radius="-0.1"/>', "link 'b' <collision> <sphere> radius: expected a finite value >= 0, got -0.1"),
    ('<sphere radius="nan"/>', "link 'b' <collision> <sphere> radius: expected 1 finite numbers"),
    ('<cylinder radius="0.1"/>', "link 'b' <collision> <cylinder>: expected attribute length"),
    ('<box size="1 2"/>', "link 'b' <collision> <box> size: expected 3 finite numbers"),
    ('<capsule radius="0.1" length="-1"/>', "link 'b' <collision> <capsule> length: expected a finite value >= 0"),
    ('<mesh filename="m.stl" scale="1 0 1"/>', "link 'b' <collision> mesh scale: expected non-zero factors"),
    ('<cone radius="1"/>', "link 'b' <collision>: expected geometry sphere, box, cylinder, capsule or mesh, got <cone>"),
    ('', "link 'b' <collision>: expected a <geometry> with one shape, got none"),
])
def test_bad_geometry_is_refused_naming_the_link(geometry, message):
    body = f"<geometry>{geometry}</geometry>" if geometry else ""
    with pytest.raises(InvalidArgumentError, match=message.replace("(", r"\(").replace(")", r"\)")):
        directik.Robot.from_urdf(_one_joint_urdf(body))


def test_srdf_as_text_adjacent_pairs_and_unknown_links():
    urdf = """<robot name="t">""" + "".join(
        f'<link name="l{i}"><collision><geometry><sphere radius="0.01"/></geometry></collision></link>' for i in range(5)) + "".join(
        f'<joint name="j{i}" type="revolute"><parent link="l{i - 1}"/><child link="l{i}"/><origin xyz="0 0 0.3"/>'
        f'<axis xyz="0 1 0"/><limit lower="-2" upper="2"/></joint>' for i in range(1, 5)) + "</robot>"
    every = directik.Robot.from_urdf(urdf)
    assert every.self_collision_pairs == [("l0", "l2"), ("l0", "l3"), ("l0", "l4"), ("l1", "l3"), ("l1", "l4"), ("l2", "l4")]
    srdf = ('<robot name="t"><disable_collisions link1="l3" link2="l0" reason="Never"/>'
            '<disable_collisions link1="l1" link2="finger" reason="not on the robot"/></robot>')
    robot = directik.Robot.from_urdf(urdf, srdf=srdf)
    assert robot.disabled_collisions == [("l3", "l0")]
    assert ("l0", "l3") not in robot.self_collision_pairs and len(robot.self_collision_pairs) == 5
    with pytest.raises(InvalidArgumentError, match="SRDF text: expected <disable_collisions> with link1 and link2"):
        directik.Robot.from_urdf(urdf, srdf='<robot><disable_collisions link1="l0"/></robot>')
    with pytest.raises(InvalidArgumentError, match="SRDF: expected a readable file"):
        directik.Robot.from_urdf(urdf, srdf="/nonexistent.srdf")
    with pytest.raises(TypeError, match="SRDF"):
        directik.Robot.from_urdf(urdf, srdf=3)


# ---------------------------------------------------------------------------------------------
# Robots without URDF geometry, the queries and their errors.


def _planar(n=3):
    return directik.Robot.from_modified_dh([(0.0 if i == 0 else 0.4, 0.0, 0.0, 0.0) for i in range(n)],
                                           [-3.0] * n, [3.0] * n, tool=np.array(
                                               [[1, 0, 0, 0.4], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1.0]]))


def test_a_robot_without_geometry_checks_nothing():
    robot = _planar()
    assert robot.body_names == ["base", "link1", "link2", "link3"]
    assert all(v == [] for v in robot.collision_shapes.values()) and robot.self_collision_pairs == []
    assert robot.distance([0.1, 0.2, 0.3]) == math.inf
    assert robot.distance([0.1, 0.2, 0.3], Scene([Sphere([0, 0, 0], 1.0)])) == math.inf
    assert not robot.in_collision([0.1, 0.2, 0.3], clearance=1.0)


def test_distances_against_hand_computed_ones():
    # Planar 3R, links 0.4 m along x: a sphere at each link's end (frame i+1's origin is link i's end).
    robot = _planar()
    r = 0.05
    for body in (1, 2, 3):
        robot = robot.with_collision_shapes(body, [Sphere([0.4, 0, 0], r)])
    original = _planar()
    assert original.collision_shapes["link1"] == []  # with_* left the original as it was
    rng = np.random.default_rng(3)
    obstacle = Sphere([0.3, 0.5, 0.0], 0.1)
    floor = HalfSpace([0, 0, 1], -0.2)
    scene = Scene([obstacle, floor])
    for q in rng.uniform(-3, 3, size=(200, 3)):
        angles = np.cumsum(q)
        ends = np.cumsum(0.4 * np.stack([np.cos(angles), np.sin(angles), np.zeros(3)], 1), 0)
        self_expected = np.linalg.norm(ends[0] - ends[2]) - 2 * r  # bodies 1 and 3: the one non-adjacent pair
        scene_expected = min(min(np.linalg.norm(e - obstacle.center) - r - 0.1 for e in ends), 0.2 - r)
        assert robot.distance(q, self_collision=True) == pytest.approx(self_expected, abs=1e-12)
        assert robot.distance(q, scene, self_collision=False) == pytest.approx(scene_expected, abs=1e-12)
        assert robot.distance(q, scene) == pytest.approx(min(self_expected, scene_expected), abs=1e-12)
        for clearance in (0.0, 0.05, 0.3):
            assert robot.in_collision(q, scene, clearance=clearance) == (min(self_expected, scene_expected) < clearance)
    assert robot.self_collision_pairs == [("link1", "link3")]


def test_query_errors():
    robot = _planar().with_collision_shapes("link2", [Sphere([0, 0, 0], 0.1)])
    with pytest.raises(InvalidArgumentError, match=r"q: expected shape \(3,\), got \(2,\)"):
        robot.distance([0.1, 0.2])
    with pytest.raises(InvalidArgumentError, match="q"):
        robot.distance([0.1, math.nan, 0.2])
    with pytest.raises(TypeError, match="scene: expected a directik.Scene or None, got list"):
        robot.distance([0, 0, 0], [Sphere([0, 0, 0], 1)])
    with pytest.raises(InvalidArgumentError, match="clearance: expected a finite distance"):
        robot.in_collision([0, 0, 0], clearance=math.inf)
    with pytest.raises(InvalidArgumentError, match=r"body: expected one of \['base', 'link1', 'link2', 'link3'\], got 'arm'"):
        robot.with_collision_shapes("arm", [])
    with pytest.raises(InvalidArgumentError, match=r"expected a body index in \[0, 3\]"):
        robot.with_collision_shapes(4, [])
    with pytest.raises(InvalidArgumentError, match="got a HalfSpace"):
        robot.with_collision_shapes(1, [HalfSpace([0, 0, 1], 0)])
    with pytest.raises(TypeError, match=r"shapes\[1\]: expected a Sphere"):
        robot.with_collision_shapes(1, [Sphere([0, 0, 0], 1), "ball"])
    with pytest.raises(InvalidArgumentError, match="disabled collision pair"):
        robot.with_disabled_collisions([(0, 9)])
    assert isinstance(robot.with_disabled_collisions([("base", 2)]), directik.Robot)


def test_pickle_keeps_geometry_and_checks_the_state():
    urdf, srdf = _panda_files()
    robot = agreement.load_directik(urdf, srdf)
    copy = pickle.loads(pickle.dumps(robot))
    assert type(copy) is directik.Robot
    assert copy.body_names == robot.body_names and copy.disabled_collisions == robot.disabled_collisions
    assert repr(copy.collision_shapes) == repr(robot.collision_shapes)
    for q in agreement.configurations(robot, 20, 1):
        assert copy.distance(q) == robot.distance(q)
    version, core, geometry, extra, couplings = robot.__getstate__()
    names, shapes, disabled, problems = geometry
    bad = directik.Robot.__new__(directik.Robot)
    with pytest.raises(InvalidArgumentError, match="collision geometry shapes: expected 8 entries, got 7"):
        bad.__setstate__((version, core, (names, shapes[:7], disabled, problems), extra, couplings))
    with pytest.raises(InvalidArgumentError, match="Robot collision geometry pickle state: expected 4 entries"):
        bad.__setstate__((version, core, (names, shapes), extra, couplings))


@pytest.mark.parametrize("convention", ["modified", "standard"])
def test_model_file_collision(tmp_path, convention):
    # One joint: a = 0.3, alpha = 0.5. Standard DH: shapes are in the distal frame (after
    # TransX(a) RotX(alpha)); modified DH: in Craig's frame 1 (after the joint). By hand below.
    data = {"convention": convention, "dh": [{"a": 0.3, "alpha": 0.5, "d": 0.1, "theta_offset": 0.0}],
            "collision": {"shapes": {"base": [{"type": "box", "pose": np.eye(4).tolist(), "half_extents": [0.1, 0.1, 0.1]}],
                                     "link1": [{"type": "sphere", "center": [0.0, 0.2, 0.0], "radius": 0.05},
                                               {"type": "cylinder", "pose": np.eye(4).tolist(), "radius": 0.01, "length": 0.2},
                                               {"type": "capsule", "a": [0, 0, 0], "b": [0, 0, 0.1], "radius": 0.02}]},
                          "disabled": [["base", "link1"]]}}
    path = tmp_path / "r.json"
    path.write_text(json.dumps(data))
    robot = directik.Robot.from_file(path)
    assert robot.disabled_collisions == [("base", "link1")]
    q = 0.8
    c, s = math.cos(q), math.sin(q)
    if convention == "standard":  # RotZ(q) TransZ(d) TransX(a) RotX(alpha) applied to (0, 0.2, 0)
        ca, sa = math.cos(0.5), math.sin(0.5)
        local = np.array([0.3, 0.2 * ca, 0.1 + 0.2 * sa])
        expected = np.array([c * local[0] - s * local[1], s * local[0] + c * local[1], local[2]])
    else:  # RotX(alpha) TransX(a) RotZ(q) TransZ(d) applied to (0, 0.2, 0)
        x, y = 0.3 - 0.2 * s, 0.2 * c
        expected = np.array([x, math.cos(0.5) * y - math.sin(0.5) * 0.1, math.sin(0.5) * y + math.cos(0.5) * 0.1])
    sphere = robot.collision_shapes["link1"][0].transformed(robot.link_frames([q])[1])
    assert np.allclose(sphere.center, expected, atol=1e-14)
    for bad, message in (({"shapes": {"arm": []}}, "body: expected one of"),
                         ({"shapes": {"link1": [{"type": "cone"}]}}, r"shapes\['link1'\]\[0\] 'type': expected one of"),
                         ({"shapes": {"link1": [{"type": "sphere", "center": [0, 0, 0], "radius": -1}]}},
                          r"shapes\['link1'\]\[0\]: Sphere radius: expected a finite value >= 0"),
                         ({"disabled": [["base"]]}, "'disabled': expected pairs of body names")):
        path.write_text(json.dumps(dict(data, collision=bad)))
        with pytest.raises(InvalidArgumentError, match=message):
            directik.Robot.from_file(path)


def test_a_collision_aware_solver_refuses_incomplete_geometry(tmp_path):
    # The guard in the Solver's option checks (search.cpp, check_value_goals): a mesh that could not
    # be read makes scene / self_collision solves raise MissingDataError at construction.
    (tmp_path / "r.urdf").write_text(_one_joint_urdf('<geometry><mesh filename="part.dae"/></geometry>'))
    robot = directik.Robot.from_urdf(tmp_path / "r.urdf")
    with pytest.raises(MissingDataError, match="link 'b'"):
        directik.Solver(robot, self_collision=True)
    with pytest.raises(MissingDataError, match="link 'b'"):
        directik.Solver(robot, scene=directik.Scene([Sphere([1, 0, 0], 0.1)]))
    directik.Solver(robot)  # control: without collision checks the robot solves
    fixed = robot.with_collision_shapes("b", [Sphere([0, 0, 0], 0.1)])
    directik.Solver(fixed, self_collision=True)  # and with the geometry completed, so does the check
