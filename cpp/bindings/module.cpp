// The directik._core extension module: registers exceptions, then each area's bindings.

#include <pybind11/pybind11.h>

#include <string>

#include "bindings.hpp"
#include "gil.hpp"
#include "directik/error.hpp"

namespace py = pybind11;

namespace {
// Native enums keep each member's doc on the member; the class doc lists them too (help(),
// IDEs and the generated stubs read the class doc).
void list_members_in_doc(const py::handle& enum_class) {
  std::string doc = py::str(enum_class.attr("__doc__"));
  doc += "\n\nMembers\n-------\n";
  for (py::handle item : enum_class.attr("__members__").attr("items")()) {
    const py::tuple pair = py::reinterpret_borrow<py::tuple>(item);
    const py::object member_doc = pair[1].attr("__doc__");
    doc += std::string(py::str(pair[0])) + "\n";
    if (!member_doc.is_none()) doc += "    " + std::string(py::str(member_doc)) + "\n";
  }
  enum_class.attr("__doc__") = doc;
}
}  // namespace

PYBIND11_MODULE(_core, m) {
  m.doc() = "directik compiled core: robot, kinematics, direct-search IK, dynamics and rate-level solutions.";
  py::register_exception<directik::InvalidArgument>(m, "InvalidArgumentError", PyExc_ValueError);
  py::register_exception<directik::MissingData>(m, "MissingDataError", PyExc_RuntimeError);
  py::register_exception<directik::bindings::SingularJacobianError>(m, "SingularJacobianError", PyExc_ArithmeticError);
  directik::bindings::bind_robot(m);
  directik::bindings::bind_loaders(m);
  directik::bindings::bind_kinematics(m);
  directik::bindings::bind_search(m);
  directik::bindings::bind_dynamics(m);
  directik::bindings::bind_rates(m);
  directik::bindings::bind_batch(m);
  directik::bindings::bind_solve_all(m);
  directik::bindings::bind_collision(m);
  directik::bindings::bind_robot_collision(m);
  directik::bindings::bind_pickle(m);
  directik::bindings::register_exit_gate(m);
  for (const char* name : {"JointType", "DHConvention", "Pattern", "Decision", "ErrorFunction", "SearchStep", "Strategy",
                           "Objective", "JointScaling", "Status"}) {
    list_members_in_doc(m.attr(name));
  }
  list_members_in_doc(m.attr("Task").attr("Kind"));
}
