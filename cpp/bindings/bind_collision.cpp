// Collision shapes (Sphere, Capsule, Cylinder, Box, HalfSpace), Scene and shape_distance.
// Shapes are immutable values: read-only properties, pickled as tuples of their constructor
// arguments (Cylinder: its full length, as Python constructs it).

#include <pybind11/stl.h>

#include <cstdio>
#include <string>
#include <vector>

#include "bindings.hpp"
#include "convert.hpp"
#include "pickle.hpp"
#include "shape_caster.hpp"
#include "directik/collision.hpp"
#include "directik/solver_options.hpp"


namespace directik::bindings {

namespace {

Vector3 to_vector3(const DoubleArg& a, const char* what) {
  check_shape(what, a, {3});
  return Vector3(a.data()[0], a.data()[1], a.data()[2]);
}

Vector3 to_vector3(const py::handle& obj, const char* what) {
  const DoubleArray a = to_double_array(obj, what, "a (3,) array");
  check_shape(what, a, {3});
  return Vector3(a.data()[0], a.data()[1], a.data()[2]);
}

Transform pose_from(const py::handle& obj, const char* what) {
  const DoubleArray a = to_double_array(obj, what, "a (4, 4) array");
  return to_transform(a, what);
}

std::string vec(const Vector3& v) {
  char buf[96];
  std::snprintf(buf, sizeof buf, "[%.6g, %.6g, %.6g]", v.x(), v.y(), v.z());
  return buf;
}

std::string num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

std::string pose_repr(const Transform& T) { return "pose(p=" + vec(T.p) + ", z=" + vec(T.R.col(2)) + ")"; }

std::string shape_repr(const Shape& shape) {
  return std::visit(
      [](const auto& s) -> std::string {
        using S = std::decay_t<decltype(s)>;
        if constexpr (std::is_same_v<S, Sphere>) {
          return "Sphere(center=" + vec(s.center()) + ", radius=" + num(s.radius()) + ")";
        } else if constexpr (std::is_same_v<S, Capsule>) {
          return "Capsule(a=" + vec(s.a()) + ", b=" + vec(s.b()) + ", radius=" + num(s.radius()) + ")";
        } else if constexpr (std::is_same_v<S, Cylinder>) {
          return "Cylinder(" + pose_repr(s.pose()) + ", radius=" + num(s.radius()) +
                 ", length=" + num(2.0 * s.half_length()) + ")";
        } else if constexpr (std::is_same_v<S, Box>) {
          return "Box(" + pose_repr(s.pose()) + ", half_extents=" + vec(s.half_extents()) + ")";
        } else {
          return "HalfSpace(normal=" + vec(s.normal()) + ", offset=" + num(s.offset()) + ")";
        }
      },
      shape);
}

constexpr const char* kTransformedDoc =
    "The shape moved by T: given in frame F, with T the pose of F in frame G, it comes back in G\n"
    "(link frame -> base frame: T is the link's pose).\n\nParameters\n----------\nT : (4, 4) array\n\n"
    "Raises\n------\nInvalidArgumentError\n    T is not a rigid transform.";

template <typename S>
void def_common(py::class_<S>& cls) {
  cls.def("__repr__", [](const S& s) { return shape_repr(Shape(s)); });
  cls.def(
      "transformed", [](const S& s, const DoubleArg& T) { return std::get<S>(transformed(to_transform(T, "T"), s)); },
      py::arg("T"), kTransformedDoc);
  cls.def("__copy__", [](const S& s) { return s; });
  cls.def("__deepcopy__", [](const S& s, const py::object&) { return s; }, py::arg("memo"));
}

}  // namespace

void bind_collision(py::module_& m) {
  py::class_<Sphere> sphere(m, "Sphere",
                            "A ball: the points within radius of center (m). Immutable.\n\n"
                            "As link geometry it is given in the link frame, as an obstacle in the base frame.");
  sphere.def(py::init([](const DoubleArg& center, double radius) {
               return Sphere(to_vector3(center, "Sphere center"), radius);
             }),
             py::arg("center"), py::arg("radius"),
             "Parameters\n----------\ncenter : (3,) array\n    Centre (m).\nradius : float\n    Radius (m), >= 0.\n\n"
             "Raises\n------\nInvalidArgumentError\n    Non-finite center, negative / NaN / infinite radius.");
  sphere.def_property_readonly("center", [](const Sphere& s) { return Eigen::Vector3d(s.center()); }, "Centre (m).");
  sphere.def_property_readonly("radius", &Sphere::radius, "Radius (m).");
  sphere.def(py::pickle([](const Sphere& s) { return py::make_tuple(Eigen::Vector3d(s.center()), s.radius()); },
                        [](const py::object& state) {
                          py::tuple t = check_tuple(state, 2, "Sphere");
                          return Sphere(to_vector3(t[0], "Sphere center"), t[1].cast<double>());
                        }));
  def_common(sphere);

  py::class_<Capsule> capsule(m, "Capsule",
                              "A capsule: the segment a-b swept by a ball of the given radius (m). Immutable.");
  capsule.def(py::init([](const DoubleArg& a, const DoubleArg& b, double radius) {
                return Capsule(to_vector3(a, "Capsule a"), to_vector3(b, "Capsule b"), radius);
              }),
              py::arg("a"), py::arg("b"), py::arg("radius"),
              "Parameters\n----------\na : (3,) array\n    One end point of the segment (m).\nb : (3,) array\n    The other end point (m); b == a gives a sphere.\n"
              "radius : float\n    Radius (m), >= 0.\n\nRaises\n------\nInvalidArgumentError\n"
              "    Non-finite end points, negative / NaN / infinite radius.");
  capsule.def_property_readonly("a", [](const Capsule& s) { return Eigen::Vector3d(s.a()); }, "First end point (m).");
  capsule.def_property_readonly("b", [](const Capsule& s) { return Eigen::Vector3d(s.b()); }, "Second end point (m).");
  capsule.def_property_readonly("radius", &Capsule::radius, "Radius (m).");
  capsule.def(py::pickle(
      [](const Capsule& s) { return py::make_tuple(Eigen::Vector3d(s.a()), Eigen::Vector3d(s.b()), s.radius()); },
      [](const py::object& state) {
        py::tuple t = check_tuple(state, 3, "Capsule");
        return Capsule(to_vector3(t[0], "Capsule a"), to_vector3(t[1], "Capsule b"), t[2].cast<double>());
      }));
  def_common(capsule);

  py::class_<Cylinder> cylinder(m, "Cylinder",
                                "A solid circular cylinder along the z axis of pose, centred at its origin (URDF's\n"
                                "<cylinder>: length along z). Immutable.");
  cylinder.def(py::init([](const DoubleArg& pose, double radius, double length) {
                 if (!(length >= 0.0) || !std::isfinite(length)) {
                   throw InvalidArgument("Cylinder length: expected a finite value >= 0, got " +
                                         detail::format_number(length, detail::NumberFormat::Exact));
                 }
                 return Cylinder(to_transform(pose, "Cylinder pose"), radius, 0.5 * length);
               }),
               py::arg("pose"), py::arg("radius"), py::arg("length"),
               "Parameters\n----------\npose : (4, 4) array\n    The cylinder's frame; its z axis is the axis.\n"
               "radius : float\n    Radius (m), >= 0.\nlength : float\n    Full length along z (m), >= 0.\n\n"
               "Raises\n------\nInvalidArgumentError\n    pose is not a rigid transform; negative / NaN / infinite "
               "radius or length.");
  cylinder.def_property_readonly("pose", [](const Cylinder& s) { return to_array(s.pose()); }, "Frame (4, 4).");
  cylinder.def_property_readonly("radius", &Cylinder::radius, "Radius (m).");
  cylinder.def_property_readonly(
      "length", [](const Cylinder& s) { return 2.0 * s.half_length(); }, "Full length along z (m).");
  cylinder.def(py::pickle(
      [](const Cylinder& s) { return py::make_tuple(to_array(s.pose()), s.radius(), 2.0 * s.half_length()); },
      [](const py::object& state) {
        py::tuple t = check_tuple(state, 3, "Cylinder");
        return Cylinder(pose_from(t[0], "Cylinder pose"), t[1].cast<double>(), 0.5 * t[2].cast<double>());
      }));
  def_common(cylinder);

  py::class_<Box> box(m, "Box",
                      "A solid box centred at pose's origin, edges along pose's axes (half extents in m). Immutable.");
  box.def(py::init([](const DoubleArg& pose, const DoubleArg& half_extents) {
            return Box(to_transform(pose, "Box pose"), to_vector3(half_extents, "Box half_extents"));
          }),
          py::arg("pose"), py::arg("half_extents"),
          "Parameters\n----------\npose : (4, 4) array\n    The box's frame.\nhalf_extents : (3,) array\n"
          "    Half the edge lengths along pose's x, y, z (m), each >= 0 (URDF's <box size> is twice this).\n\n"
          "Raises\n------\nInvalidArgumentError\n    pose is not a rigid transform; a negative / NaN / infinite half "
          "extent.");
  box.def_property_readonly("pose", [](const Box& s) { return to_array(s.pose()); }, "Frame (4, 4).");
  box.def_property_readonly(
      "half_extents", [](const Box& s) { return Eigen::Vector3d(s.half_extents()); }, "Half edge lengths (m).");
  box.def(py::pickle([](const Box& s) { return py::make_tuple(to_array(s.pose()), Eigen::Vector3d(s.half_extents())); },
                     [](const py::object& state) {
                       py::tuple t = check_tuple(state, 2, "Box");
                       return Box(pose_from(t[0], "Box pose"), to_vector3(t[1], "Box half_extents"));
                     }));
  def_common(box);

  py::class_<HalfSpace> half_space(m, "HalfSpace",
                                   "A half-space obstacle {x : normal . x < offset}: normal (0, 0, 1), offset 0 is\n"
                                   "everything below z = 0. Immutable; the normal is stored normalised (and the offset\n"
                                   "divided by its length, so the set is the one given).");
  half_space.def(py::init([](const DoubleArg& normal, double offset) {
                   return HalfSpace(to_vector3(normal, "HalfSpace normal"), offset);
                 }),
                 py::arg("normal"), py::arg("offset"),
                 "Parameters\n----------\nnormal : (3,) array\n    Points out of the obstacle; any non-zero length.\n"
                 "offset : float\n    m (for a unit normal).\n\nRaises\n------\nInvalidArgumentError\n"
                 "    Non-finite values or |normal| < 1e-12.");
  half_space.def_property_readonly(
      "normal", [](const HalfSpace& s) { return Eigen::Vector3d(s.normal()); }, "Unit normal (out of the obstacle).");
  half_space.def_property_readonly("offset", &HalfSpace::offset, "Offset (m) for the unit normal.");
  half_space.def(
      py::pickle([](const HalfSpace& s) { return py::make_tuple(Eigen::Vector3d(s.normal()), s.offset()); },
                 [](const py::object& state) {
                   py::tuple t = check_tuple(state, 2, "HalfSpace");
                   return HalfSpace(to_vector3(t[0], "HalfSpace normal"), t[1].cast<double>());
                 }));
  def_common(half_space);

  m.def("shape_distance", static_cast<double (*)(const Shape&, const Shape&) noexcept>(&signed_distance), py::arg("a"), py::arg("b"),
        "Signed distance between two shapes (m): the gap when apart, minus the penetration depth (the\n"
        "shortest translation that separates them) when they overlap, 0 when touching.\n\n"
        "Closed forms for sphere / capsule pairs, half-space against any shape, sphere-box and\n"
        "sphere-cylinder; GJK (apart) and EPA or, for two boxes, the separating axes (overlapping) for the\n"
        "others. Two half-spaces: -(offset_a + offset_b) when their normals are opposite, else -inf.\n\n"
        "Parameters\n----------\na : Sphere, Capsule, Cylinder, Box or HalfSpace\nb : Sphere, Capsule, Cylinder, Box or HalfSpace\n\nReturns\n-------\nfloat");

  py::class_<Scene> scene(m, "Scene", "Obstacles in the robot's base frame: a fixed sequence of shapes.");
  scene.def(py::init([](const std::vector<Shape>& shapes) { return Scene(shapes); }), py::arg("shapes"),
            "Parameters\n----------\nshapes : sequence of Sphere, Capsule, Cylinder, Box or HalfSpace\n"
            "    The obstacles, in the base frame.");
  scene.def("__len__", &Scene::size);
  scene.def("__getitem__", [](const Scene& s, py::ssize_t i) {
    const auto n = static_cast<py::ssize_t>(s.size());
    const py::ssize_t k = i < 0 ? i + n : i;
    if (k < 0 || k >= n) {
      throw py::index_error("Scene index: expected -" + std::to_string(n) + " <= i < " + std::to_string(n) +
                            ", got " + std::to_string(i));
    }
    return s[static_cast<std::size_t>(k)];
  }, py::arg("i"));
  scene.def("__iter__", [](const Scene& s) { return py::iter(py::cast(s.shapes())); });
  scene.def_property_readonly("shapes", [](const Scene& s) { return s.shapes(); }, "The obstacles (a list copy).");
  scene.def("distance", &Scene::distance, py::arg("shape"),
            "Smallest signed distance (m) from shape (base frame) to an obstacle; inf for an empty scene.");
  scene.def("__repr__", [](const Scene& s) {
    std::string out = "Scene([";
    for (std::size_t i = 0; i < s.size(); ++i) out += (i ? ", " : "") + shape_repr(s[i]);
    return out + "])";
  });
  scene.def(py::pickle([](const Scene& s) { return py::make_tuple(s.shapes()); },
                       [](const py::object& state) {
                         py::tuple t = check_tuple(state, 1, "Scene");
                         return Scene(t[0].cast<std::vector<Shape>>());
                       }));

  // The solver's scene option (SolverOptions is bound in bind_search.cpp; the Scene caster lives here).
  py::reinterpret_borrow<py::class_<SolverOptions>>(py::type::of<SolverOptions>())
      .def_property(
          "scene", [](const SolverOptions& o) { return o.scene ? py::cast(Scene(*o.scene)) : py::none(); },
          [](SolverOptions& o, const py::object& scene) {
            if (scene.is_none()) {
              o.scene.reset();
            } else if (py::isinstance<Scene>(scene)) {
              o.scene = std::make_shared<const Scene>(scene.cast<const Scene&>());
            } else {
              throw py::type_error("scene: expected a directik.Scene or None, got " +
                                   py::str(py::type::of(scene).attr("__name__")).cast<std::string>());
            }
          },
          "obstacles (directik.Scene, base frame) the returned q must keep clearance from; None: none");
}

}  // namespace directik::bindings
