#pragma once
// One registration function per area; module.cpp calls them in order.

#include <pybind11/pybind11.h>

namespace directik::bindings {
void bind_model(pybind11::module_& m);
void bind_kinematics(pybind11::module_& m);
}  // namespace directik::bindings
