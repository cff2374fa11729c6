// Robot-file loaders (URDF, model files) and ModelWarning: the one C++ implementation that
// Robot.from_urdf / Robot.from_file call.

#include <pybind11/stl.h>

#include <optional>

#include "bindings.hpp"
#include "convert.hpp"
#include "shape_caster.hpp"
#include "directik/model_file.hpp"
#include "directik/robot.hpp"

namespace directik::bindings {

namespace {
PyObject* model_warning = nullptr;  // directik._core.ModelWarning, created by bind_loaders
}  // namespace

void warn_model(const std::string& message) {
  PyObject* category = model_warning ? model_warning : PyExc_UserWarning;
  if (PyErr_WarnEx(category, message.c_str(), 2) != 0) throw py::error_already_set();  // warnings as errors
}

void warn_if_unusable_inertias(const Robot& robot) {
  if (!robot.inertia_problem().empty()) {
    warn_model("robot '" + robot.name() + "': " + robot.inertia_problem() +
               "; the robot loads for kinematics and IK, and its dynamics raise MissingDataError");
  }
}

void bind_loaders(py::module_& m) {
  model_warning = PyErr_NewExceptionWithDoc(
      "directik._core.ModelWarning",
      "A robot loaded, but part of its data is unusable, approximate or suspicious: link inertias unusable for "
      "dynamics (kinematics and IK are unaffected; dynamics raise MissingDataError naming the link), STL collision "
      "meshes replaced by conservative bounding shapes, or a joint whose lower and upper limits are equal.",
      PyExc_UserWarning, nullptr);
  if (!model_warning) throw py::error_already_set();
  m.add_object("ModelWarning", py::handle(model_warning));

  // The loaders are static methods of _core.Robot, as in C++ (Robot::from_urdf, Robot::from_file);
  // Python's Robot.from_urdf / Robot.from_file wrap what they return.
  auto robot_class = py::reinterpret_borrow<py::class_<Robot, std::shared_ptr<Robot>>>(m.attr("Robot"));
  robot_class.def_static(
      "from_urdf",
      [](const std::string& path_or_xml, const std::optional<std::string>& base_link,
         const std::optional<std::string>& tip_link, const std::optional<std::string>& srdf) {
        std::vector<std::string> warnings;
        auto robot = std::make_shared<Robot>(Robot::from_urdf(path_or_xml, base_link.value_or(""),
                                                              tip_link.value_or(""), &warnings, srdf.value_or("")));
        for (const std::string& w : warnings) warn_model(w);
        return robot;
      },
      py::arg("path_or_xml"), py::arg("base_link") = py::none(), py::arg("tip_link") = py::none(),
      py::arg("srdf") = py::none(),
      "The serial chain base_link -> tip_link of a URDF (a file path, or the XML text itself). base_link "
      "defaults to the root link, tip_link to the one leaf below the base (an error lists the roots and "
      "leaves when that is ambiguous).\n\n"
      "Collision geometry from <collision> (STL meshes as bounding shapes), srdf (a path or the XML text) for\n"
      "the disabled pairs (Robot.from_urdf documents the rules).\n\n"
      "<mimic> joints couple: a mimic joint moves by multiplier * q_master + offset, and the master is the "
      "robot's coordinate (on the chain or not; see Robot::from_urdf).\n\n"
      "Warns (ModelWarning) for joints with lower == upper, coupled coordinates held at one value by their "
      "joints' limits, link inertias unusable for dynamics and STL meshes replaced by bounding shapes.\n\n"
      "Raises\n------\nInvalidArgumentError\n    Malformed or unsafe XML (entity declarations, external DTD), "
      "xacro input, a missing link, no serial chain, an unsupported joint, a <mimic> joint whose master is "
      "missing, itself a mimic or followed with multiplier 0, a malformed number.");
  robot_class.def_static(
      "from_file",
      [](const std::string& path) {
        auto robot = std::make_shared<Robot>(Robot::from_file(path));
        warn_if_unusable_inertias(*robot);
        return robot;
      },
      py::arg("path"),
      "The Robot a model file describes.\n\nRaises\n------\nInvalidArgumentError\n"
      "    Unreadable file, malformed JSON, a schema violation or an invalid robot.");

  py::class_<ModelFile>(m, "ModelFile", "A validated directik model file (JSON), before it becomes a Robot.")
      .def_readonly("convention", &ModelFile::convention, "DH convention of the rows.")
      .def_readonly("rows", &ModelFile::rows, "The DH rows.")
      .def_readonly("lower", &ModelFile::lower, "(n,) lower joint limits, or None (unlimited).")
      .def_readonly("upper", &ModelFile::upper, "(n,) upper joint limits, or None (unlimited).")
      .def_readonly("base", &ModelFile::base, "(4, 4) base_transform as written, or None.")
      .def_readonly("tool", &ModelFile::tool, "(4, 4) tool_transform as written, or None.")
      .def_readonly("gravity", &ModelFile::gravity, "(3,) gravity, or None (default).")
      .def_readonly("inertias", &ModelFile::inertias, "Link inertias in the convention's frames, or None.")
      .def_readonly("name", &ModelFile::name, "Display name ('key', else 'name', else 'robot').")
      .def_readonly("collision_shapes", &ModelFile::collision_shapes,
                    "'collision' 'shapes': (body name, shapes in the convention's frame) pairs in file order.")
      .def_readonly("disabled_collisions", &ModelFile::disabled_collisions,
                    "'collision' 'disabled': (body name, body name) pairs.")
      .def_property_readonly("couplings", [](const ModelFile& f) -> py::object {
        if (f.couplings.empty()) return py::none();
        std::vector<std::tuple<int, double, double>> t;
        for (const Coupling& k : f.couplings) t.emplace_back(k.coordinate, k.multiplier, k.offset);
        return py::cast(t);
      }, "Per row (coordinate, multiplier, offset) of coupled (mimic) joints, or None.")
      .def_readonly("joint_names", &ModelFile::joint_names, "Coordinate names given with couplings (may be empty).")
      .def(
          "robot",
          [](const ModelFile& f) {
            auto robot = std::make_shared<Robot>(f.robot());
            warn_if_unusable_inertias(*robot);
            return robot;
          },
          "The Robot the file describes (a bare directik._core.Robot; Robot.from_file wraps it).");

  m.def("read_model_file", &read_model_file, py::arg("path"),
        "Read and validate a model file (JSON).\n\nRaises\n------\nInvalidArgumentError\n"
        "    Unreadable file, malformed JSON or a schema violation (the message names the key).");
}

}  // namespace directik::bindings
