// The directik._core extension module: registers exceptions, then each area's bindings.

#include <pybind11/pybind11.h>

#include "bindings.hpp"
#include "directik/error.hpp"

namespace py = pybind11;

PYBIND11_MODULE(_core, m) {
  m.doc() = "directik compiled core: model, kinematics, direct-search IK, dynamics and rate-level solutions.";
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
  directik::bindings::bind_pickle(m);
}
