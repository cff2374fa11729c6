// A robot's collision geometry (body_names, collision_shapes, disabled pairs, with_*), its
// distance queries (distance, in_collision) and bounding_shape: added to the Robot class of
// bind_robot.cpp.

#include <pybind11/stl.h>

#include <algorithm>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "bindings.hpp"
#include "convert.hpp"
#include "shape_caster.hpp"
#include "directik/collision.hpp"
#include "directik/robot.hpp"

namespace directik::bindings {

namespace {

using RobotClass = py::class_<Robot, std::shared_ptr<Robot>>;

/// A body given as its index (0..L) or its name.
int body_of(const Robot& robot, const py::handle& body, const char* what) {
  if (py::isinstance<py::str>(body)) return robot.body_index(body.cast<std::string>());
  if (py::isinstance<py::int_>(body) && !py::isinstance<py::bool_>(body)) {
    const long long i = body.cast<long long>();
    if (i < 0 || i >= robot.body_count()) {
      throw InvalidArgument(std::string(what) + ": expected a body index in [0, " +
                            std::to_string(robot.body_count() - 1) + "] or a name, got " + std::to_string(i));
    }
    return static_cast<int>(i);
  }
  throw py::type_error(std::string(what) + ": expected a body index (int) or name (str), got " +
                       std::string(py::str(py::type::handle_of(body).attr("__name__"))));
}

/// The shapes of a sequence (TypeError naming the entry for anything but a shape).
std::vector<Shape> shapes_of(const py::handle& shapes, const char* what) {
  if (!py::isinstance<py::sequence>(shapes) || py::isinstance<py::str>(shapes)) {
    throw py::type_error(std::string(what) + ": expected a sequence of shapes, got " +
                         std::string(py::str(py::type::handle_of(shapes).attr("__name__"))));
  }
  std::vector<Shape> out;
  std::size_t i = 0;
  for (py::handle s : py::reinterpret_borrow<py::sequence>(shapes)) {
    py::detail::make_caster<Shape> caster;
    if (!caster.load(s, false)) {
      throw py::type_error(std::string(what) + "[" + std::to_string(i) +
                           "]: expected a Sphere, Capsule, Cylinder or Box, got " +
                           std::string(py::str(py::type::handle_of(s).attr("__name__"))));
    }
    out.push_back(py::detail::cast_op<Shape>(caster));
    ++i;
  }
  return out;
}

const Scene* scene_of(const py::handle& scene) {
  if (scene.is_none()) return nullptr;
  if (!py::isinstance<Scene>(scene)) {
    throw py::type_error("scene: expected a directik.Scene or None, got " +
                         std::string(py::str(py::type::handle_of(scene).attr("__name__"))));
  }
  return &scene.cast<const Scene&>();
}

/// This thread's workspace, rebuilt when the robot's geometry has other sizes (the workspace holds
/// buffers only, so any robot with the same sizes can use it).
CollisionWorkspace& workspace_for(const Robot& robot) {
  thread_local std::unique_ptr<CollisionWorkspace> ws;
  std::size_t shapes = 0;
  for (const auto& body : robot.collision_geometry().shapes) shapes += body.size();
  std::size_t most = 0;
  const auto& g = robot.collision_geometry().shapes;
  for (std::size_t i = 0; i < g.size(); ++i) {
    most = std::max(most, g[i].size());
    for (std::size_t j = i + 1; j < g.size(); ++j) most = std::max(most, g[i].size() * g[j].size());
  }
  if (!ws || ws->frames.size() != robot.links().size() + 2 || ws->shapes.size() != shapes ||
      ws->body_bounds.size() != static_cast<std::size_t>(robot.body_count()) ||
      ws->pair_order.size() < robot.self_collision_pairs().size() || ws->shape_order.size() < most) {
    ws = std::make_unique<CollisionWorkspace>(robot);
  }
  return *ws;
}

py::list name_pairs(const Robot& robot, const std::vector<std::pair<int, int>>& pairs) {
  const auto& names = robot.collision_geometry().body_names;
  py::list out;
  for (const auto& [i, j] : pairs) {
    out.append(py::make_tuple(names[static_cast<std::size_t>(i)], names[static_cast<std::size_t>(j)]));
  }
  return out;
}

void def_geometry(RobotClass& cls) {
  cls.def_property_readonly(
      "body_names", [](const Robot& r) { return r.collision_geometry().body_names; },
      "Names of the bodies (links + 1): body 0 is the base (frame link_frames(q)[0]), body i moves with\n"
      "link i (frame link_frames(q)[i]); the tool belongs to the last body. URDF: the link each moving\n"
      "joint moves (the base link for body 0); other robots: 'base', 'link1', ...");
  cls.def_property_readonly(
      "collision_shapes",
      [](const Robot& r) {
        py::dict out;
        const CollisionGeometry& g = r.collision_geometry();
        for (std::size_t b = 0; b < g.body_names.size(); ++b) out[py::str(g.body_names[b])] = py::cast(g.shapes[b]);
        return out;
      },
      "dict body name -> list of shapes in that body's frame, in body order (a copy).");
  cls.def_property_readonly(
      "disabled_collisions", [](const Robot& r) { return name_pairs(r, r.collision_geometry().disabled); },
      "Body pairs (names) excluded from self-collision besides the adjacent ones (SRDF, or set).");
  cls.def_property_readonly(
      "self_collision_pairs", [](const Robot& r) { return name_pairs(r, r.self_collision_pairs()); },
      "The body pairs self-collision checks: both have shapes, not adjacent, not disabled.");
  cls.def_property_readonly(
      "collision_problem", &Robot::collision_problem,
      "Why the geometry is incomplete (a URDF mesh that is not STL or was not found), '' when complete;\n"
      "distance and in_collision raise MissingDataError with it.");
  cls.def(
      "with_collision_shapes",
      [](const Robot& r, const py::handle& body, const py::handle& shapes) {
        return std::make_shared<Robot>(r.with_collision_shapes(body_of(r, body, "body"), shapes_of(shapes, "shapes")));
      },
      py::arg("body"), py::arg("shapes"),
      "A copy of the robot whose body `body` has these shapes (this robot is unchanged: a Robot is\n"
      "immutable, so a Solver or thread using it keeps what it had).\n\n"
      "Parameters\n----------\nbody : int or str\n    Body index (0 = base, i = moved by link i) or name.\n"
      "shapes : sequence of Sphere, Capsule, Cylinder or Box\n    In that body's frame (link_frames(q)[body]).\n\n"
      "Raises\n------\nInvalidArgumentError\n    Unknown body, or a HalfSpace (an obstacle, not robot geometry).\n"
      "TypeError\n    Something other than a shape.");
  cls.def(
      "with_disabled_collisions",
      [](const Robot& r, const py::iterable& pairs) {
        std::vector<std::pair<int, int>> out;
        for (py::handle p : pairs) {
          if (!py::isinstance<py::sequence>(p) || py::isinstance<py::str>(p) || py::len(p) != 2) {
            throw InvalidArgument("disabled collision pair: expected (body, body), got " + std::string(py::repr(p)));
          }
          py::sequence pair = py::reinterpret_borrow<py::sequence>(p);
          out.emplace_back(body_of(r, pair[0], "disabled collision pair"), body_of(r, pair[1], "disabled collision pair"));
        }
        return std::make_shared<Robot>(r.with_disabled_collisions(std::move(out)));
      },
      py::arg("pairs"),
      "A copy of the robot with these body pairs (indices or names) excluded from self-collision\n"
      "(replacing the disabled pairs it had; adjacent bodies are never checked).");
}

void def_queries(RobotClass& cls) {
  cls.def(
      "distance",
      [](const Robot& r, const DoubleArg& q, const py::handle& scene, bool self_collision) {
        const Scene* s = scene_of(scene);
        return r.distance(to_vector(q, r.dof(), "q"), s, self_collision, workspace_for(r));
      },
      py::arg("q"), py::arg("scene") = py::none(), py::arg("self_collision") = true,
      "Signed minimum distance (m, negative when penetrating) at q over the self-collision pairs\n"
      "(self_collision_pairs, when self_collision) and every robot shape against every obstacle of\n"
      "scene (world frame, as fk); inf when nothing is checked (no scene and no pairs: a robot\n"
      "without geometry gives inf, not an error). C++: Robot::distance.\n\n"
      "Parameters\n----------\nq : (n,) array\nscene : Scene or None\nself_collision : bool\n\n"
      "Raises\n------\nInvalidArgumentError\n    Wrong size or non-finite q.\nTypeError\n    scene is not a Scene or None.\n"
      "MissingDataError\n    The geometry is incomplete (collision_problem).");
  cls.def(
      "in_collision",
      [](const Robot& r, const DoubleArg& q, const py::handle& scene, bool self_collision, double clearance) {
        const Scene* s = scene_of(scene);
        return r.in_collision(to_vector(q, r.dof(), "q"), s, self_collision, clearance, workspace_for(r));
      },
      py::arg("q"), py::arg("scene") = py::none(), py::arg("self_collision") = true, py::arg("clearance") = 0.0,
      "True when distance(q, scene, self_collision) < clearance (m). Exact pair distances whose bounding\n"
      "spheres are already clearance apart are skipped.\n\n"
      "Raises\n------\nAs distance, and InvalidArgumentError for a non-finite clearance.");
}

}  // namespace

void bind_robot_collision(py::module_& m) {
  auto cls = py::reinterpret_borrow<RobotClass>(m.attr("Robot"));
  def_geometry(cls);
  def_queries(cls);
  m.def(
      "bounding_shape",
      [](const DoubleArg& points) {
        check_shape("points", points, {-1, 3});
        std::vector<Vector3> v;
        for (py::ssize_t i = 0; i < points.shape(0); ++i) {
          v.emplace_back(points.data()[3 * i], points.data()[3 * i + 1], points.data()[3 * i + 2]);
        }
        return bounding_shape(v);
      },
      py::arg("points"),
      "A bounded shape containing every point (so their convex hull, e.g. a mesh given by its vertices):\n"
      "the smallest by volume of a sphere, the box along the principal axes and a capsule along the\n"
      "major axis, grown by 1e-9 of the extent. What Robot.from_urdf makes of an STL mesh.\n\n"
      "Parameters\n----------\npoints : (N, 3) array\n\nReturns\n-------\nSphere, Box or Capsule\n\n"
      "Raises\n------\nInvalidArgumentError\n    No points, a wrong shape or a non-finite value.");
}

}  // namespace directik::bindings
