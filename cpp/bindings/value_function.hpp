#pragma once
// Python callables as the core's value-only goals (SolverOptions::objective_function and
// ::constraints): each call takes the GIL, passes q as a new float64 array and reads back a real
// number; a Python exception it raises ends the solve and reaches the caller unchanged.

#include <pybind11/pybind11.h>

#include <string>

#include "directik/solver_options.hpp"

namespace directik::bindings {

/// A ValueFunction calling `fn` (a Python callable; TypeError when it is not callable). `what`
/// names it in errors ("objective", "constraints[1]").
ValueFunction to_value_function(const pybind11::handle& fn, const std::string& what);
/// The Python callable behind f (None for an empty f); a C++ function not made by
/// to_value_function comes back as an opaque callable.
pybind11::object python_callable(const ValueFunction& f);

}  // namespace directik::bindings
