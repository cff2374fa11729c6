// Pickling (and copy/deepcopy) of the robot and solver types, added to the classes the other
// binding files declared: Link, Inertia, DHRow, Robot (so every Robot, whatever loader made
// it), SolverOptions and SolveResult. Round trips are exact: every double travels as itself,
// and a restored Robot rebuilds its cached link forms from the same links, so FK agrees to
// the last bit.

#include <pybind11/stl.h>

#include "bindings.hpp"
#include "convert.hpp"
#include "directik/dh.hpp"
#include "directik/robot.hpp"
#include "directik/search.hpp"
#include "pickle.hpp"
#include "shape_caster.hpp"
#include "robot/kinematics_kernels.hpp"

namespace directik::bindings {

namespace {

/// Version of the Robot state tuple; bump it when the layout changes.
constexpr int kModelStateVersion = 3;  // 2: the collision geometry; 3: the couplings (mimic joints)

/// The py::class_ that another binding file registered for T (to add methods to it).
template <typename T, typename... Options>
py::class_<T, Options...> registered_class() {
  return py::reinterpret_borrow<py::class_<T, Options...>>(py::type::of<T>());
}


py::tuple link_state(const Link& l) { return py::make_tuple(to_array(l.fixed), l.type, l.joint_name); }

Link link_from_state(const py::object& state) {
  py::tuple t = check_tuple(state, 3, "Link");
  return Link{to_transform(state_array(t[0], "Link.fixed", {4, 4}), "Link.fixed"), t[1].cast<JointType>(), state_string(t[2], "Link.joint_name")};
}

py::tuple inertia_state(const Inertia& I) {
  return py::make_tuple(I.mass, Eigen::Vector3d(I.com), Eigen::Matrix3d(I.inertia_com));
}

Inertia inertia_from_state(const py::object& state) {
  py::tuple t = check_tuple(state, 3, "Inertia");
  Inertia I;
  I.mass = t[0].cast<double>();
  I.com = Eigen::Map<const Vector3>(state_array(t[1], "Inertia.com", {3}).data());
  I.inertia_com = Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(
      state_array(t[2], "Inertia.inertia_com", {3, 3}).data());
  return I;
}

/// The collision geometry as (body_names, shapes per body, disabled pairs, problems per body).
py::tuple geometry_state(const CollisionGeometry& g) {
  py::list disabled;
  for (const auto& [i, j] : g.disabled) disabled.append(py::make_tuple(i, j));
  return py::make_tuple(g.body_names, g.shapes, disabled, g.problems);
}

/// The geometry of a state; its sizes are checked by Robot::with_collision_geometry.
CollisionGeometry geometry_from_state(const py::object& state) {
  py::tuple t = check_tuple(state, 4, "Robot collision geometry");
  CollisionGeometry g;
  g.body_names = state_strings(t[0], "Robot collision geometry body_names");
  g.shapes = t[1].cast<std::vector<std::vector<Shape>>>();
  for (py::handle p : t[2].cast<py::list>()) {
    py::tuple pair = check_tuple(py::reinterpret_borrow<py::object>(p), 2, "Robot disabled collision pair");
    g.disabled.emplace_back(pair[0].cast<int>(), pair[1].cast<int>());
  }
  g.problems = state_strings(t[3], "Robot collision geometry problems");
  return g;
}

// Couplings (mimic joints): None for an uncoupled robot, else ([(coordinate, multiplier, offset)
// per link], [name per coordinate]).
py::object couplings_state(const Robot& mo) {
  if (!mo.coupled()) return py::none();
  py::list per_link;
  for (const Coupling& k : mo.couplings()) per_link.append(py::make_tuple(k.coordinate, k.multiplier, k.offset));
  return py::make_tuple(per_link, mo.coordinate_names());
}

/// The couplings and coordinate names of a state (empty for None), checked against the link count.
std::pair<std::vector<Coupling>, std::vector<std::string>> couplings_from_state(const py::object& state,
                                                                                std::size_t links) {
  if (state.is_none()) return {};
  py::tuple t = check_tuple(state, 2, "Robot couplings");
  std::vector<Coupling> couplings;
  for (py::handle h : t[0].cast<py::list>()) {
    py::tuple k = check_tuple(py::reinterpret_borrow<py::object>(h), 3, "Robot coupling");
    couplings.push_back(Coupling{k[0].cast<int>(), k[1].cast<double>(), k[2].cast<double>()});
  }
  if (couplings.size() != links) {
    throw InvalidArgument("Robot pickle state: expected " + std::to_string(links) + " couplings (one per link), got " +
                          std::to_string(couplings.size()));
  }
  return {std::move(couplings), state_strings(t[1], "Robot coordinate names")};
}

}  // namespace

namespace {

/// Pickle protocols 0 and 1 reduce an object through copyreg._reduce_ex, which constructs the
/// object's first non-Python base (pybind11's own base type) directly: pybind11 refuses that with
/// a C++ exception no Python frame catches, and the process aborts. Every class of the module that
/// pickles (__getstate__ / __setstate__) gets a __reduce_ex__ that, below protocol 2, reduces to
/// _restore(cls, state), what protocol 2 does through __newobj__; from protocol 2 on the default
/// reduction is used unchanged.
void pickle_below_protocol_2(py::module_& m) {
  const py::object object_reduce_ex = py::module_::import("builtins").attr("object").attr("__reduce_ex__");
  m.def(
      "_restore",
      [](const py::type& cls, const py::object& state) {
        py::object obj = cls.attr("__new__")(cls);
        obj.attr("__setstate__")(state);
        return obj;
      },
      "Unpickling below protocol 2: cls.__new__(cls), then __setstate__(state).");
  const py::object restore = m.attr("_restore");
  const py::object is_type = py::module_::import("inspect").attr("isclass");
  std::vector<py::object> classes;
  for (const py::handle name : m.attr("__dict__").attr("keys")()) {
    const py::object value = m.attr(name);
    if (is_type(value).cast<bool>()) classes.push_back(value);
    if (is_type(value).cast<bool>()) {  // nested classes (Task.Kind is an enum: not pickled here)
      for (const py::handle inner : value.attr("__dict__").attr("values")()) {
        if (is_type(inner).cast<bool>()) classes.push_back(py::reinterpret_borrow<py::object>(inner));
      }
    }
  }
  for (const py::object& cls : classes) {
    if (!py::hasattr(cls, "__getstate__") || !py::hasattr(cls, "__setstate__")) continue;
    if (py::isinstance(cls, py::module_::import("enum").attr("EnumMeta"))) continue;
    if (!PyObject_IsSubclass(cls.ptr(), reinterpret_cast<PyObject*>(py::detail::get_internals().instance_base))) continue;
    cls.attr("__reduce_ex__") = py::cpp_function(
        [object_reduce_ex, restore](const py::object& self, int protocol) -> py::object {
          if (protocol >= 2) return object_reduce_ex(self, protocol);
          return py::make_tuple(restore, py::make_tuple(py::type::of(self), self.attr("__getstate__")()));
        },
        py::is_method(cls), py::arg("protocol"));
  }
}

}  // namespace

void bind_pickle(py::module_& m) {
  registered_class<Link>().def(py::pickle([](const Link& l) { return link_state(l); },
                                          typed_state("Link", [](const py::object& t) { return link_from_state(t); })));
  registered_class<Inertia>().def(py::pickle([](const Inertia& I) { return inertia_state(I); },
                                             typed_state("Inertia", [](const py::object& t) { return inertia_from_state(t); })));
  registered_class<DHRow>().def(py::pickle(
      [](const DHRow& r) { return py::make_tuple(r.a, r.alpha, r.d, r.theta_offset, r.type); },
      typed_state("DHRow", [](const py::object& state) {
        py::tuple t = check_tuple(state, 5, "DHRow");
        return DHRow{t[0].cast<double>(), t[1].cast<double>(), t[2].cast<double>(), t[3].cast<double>(),
                     t[4].cast<JointType>()};
      })));

  // State: (version, (links, lower, upper, base, tool, gravity, inertias or None, name), collision
  // geometry (geometry_state), __dict__, couplings or None).
  // The instance dict carries attributes of Python subclasses (directik.Robot and users' own).
  registered_class<Robot, std::shared_ptr<Robot>>().def(py::pickle(
      [](const py::object& self) {
        const Robot& mo = self.cast<const Robot&>();
        py::list links;
        for (const Link& l : mo.links()) links.append(link_state(l));
        // The inertias as given, unusable ones included: the restored robot re-derives the same
        // inertia_problem() (and, like any robot built from them, has no dynamics).
        py::object inertias = py::none();
        if (const auto& given = detail::RobotAccess::given_inertias(mo)) {
          py::list list;
          for (const Inertia& I : *given) list.append(inertia_state(I));
          inertias = list;
        }
        py::tuple core = py::make_tuple(links, Eigen::VectorXd(mo.lower()), Eigen::VectorXd(mo.upper()),
                                        to_array(mo.base()), to_array(mo.tool()), Eigen::Vector3d(mo.gravity()),
                                        inertias, mo.name());
        py::dict extra;
        if (py::hasattr(self, "__dict__")) extra = self.attr("__dict__");
        return py::make_tuple(kModelStateVersion, core, geometry_state(mo.collision_geometry()), extra, couplings_state(mo));
      },
      typed_state("Robot", [](const py::object& state) {
        py::tuple t = check_tuple(state, 5, "Robot");
        const int version = t[0].cast<int>();
        if (version != kModelStateVersion) {
          throw InvalidArgument("Robot pickle state: expected version " + std::to_string(kModelStateVersion) +
                                ", got " + std::to_string(version));
        }
        py::tuple c = check_tuple(t[1], 8, "Robot core");
        std::vector<Link> links;
        for (py::handle l : c[0].cast<py::list>()) links.push_back(link_from_state(py::reinterpret_borrow<py::object>(l)));
        std::optional<std::vector<Inertia>> inertias;
        if (!c[6].is_none()) {
          inertias.emplace();
          for (py::handle I : c[6].cast<py::list>()) {
            inertias->push_back(inertia_from_state(py::reinterpret_borrow<py::object>(I)));
          }
        }
        auto [couplings, names] = couplings_from_state(t[4], links.size());
        const auto n = static_cast<py::ssize_t>(couplings.empty() ? links.size() : names.size());
        const DoubleArray lower = state_array(c[1], "Robot.lower", {n}), upper = state_array(c[2], "Robot.upper", {n});
        const Robot bare(std::move(links), std::move(couplings), std::move(names),
                         Eigen::Map<const Eigen::VectorXd>(lower.data(), n),
                                             Eigen::Map<const Eigen::VectorXd>(upper.data(), n),
                                             to_transform(state_array(c[3], "Robot.base", {4, 4}), "Robot.base"),
                                             to_transform(state_array(c[4], "Robot.tool", {4, 4}), "Robot.tool"),
                                             to_vector(state_array(c[5], "Robot.gravity", {3}), 3, "Robot.gravity"),
                                             std::move(inertias),
                                             state_string(c[7], "Robot.name"));
        auto robot = std::make_shared<Robot>(bare.with_collision_geometry(geometry_from_state(t[2])));
        return std::make_pair(std::move(robot), t[3].cast<py::dict>());
      })));

  // Every def_readwrite field, whatever bind_search.cpp binds now or later.
  registered_class<SolverOptions>().def(readwrite_pickle<SolverOptions>("SolverOptions"));

  // SolveResult is bound read-only: the state holds every bound property (generic) and each
  // needs its setter in this table; one missing raises on unpickling (tests/python/test_pickle.py).
  registered_class<SolveResult>().def(readonly_pickle<SolveResult>(
      "SolveResult",
      {field_setter("q", &SolveResult::q), field_setter("success", &SolveResult::success),
       field_setter("status", &SolveResult::status), field_setter("position_error", &SolveResult::position_error),
       field_setter("orientation_error", &SolveResult::orientation_error), field_setter("error", &SolveResult::error),
       field_setter("iterations", &SolveResult::iterations), field_setter("evaluations", &SolveResult::evaluations),
       field_setter("link_products", &SolveResult::link_products), field_setter("restarts", &SolveResult::restarts),
       field_setter("model_steps", &SolveResult::model_steps),
       field_setter("objective_value", &SolveResult::objective_value),
       field_setter("clearance", &SolveResult::clearance),
       field_setter("constraint_value", &SolveResult::constraint_value),
       field_setter("elapsed", &SolveResult::elapsed), field_setter("step", &SolveResult::step)}));
  pickle_below_protocol_2(m);
}

}  // namespace directik::bindings
