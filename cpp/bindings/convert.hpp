#pragma once
// Conversions between numpy arrays and core types, shared by the binding files.
// Every conversion validates shape and finiteness and throws directik::InvalidArgument.

#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <string>

#include "directik/error.hpp"
#include "directik/transform.hpp"

namespace directik::bindings {

namespace py = pybind11;

/// C-contiguous float64 array; lists and integer arrays are converted, anything else raises TypeError.
using DoubleArray = py::array_t<double, py::array::c_style | py::array::forcecast>;

/// "(4, 4)" style shape string for messages.
std::string shape_string(const py::array& a);

/// Throws InvalidArgument unless a has exactly the given shape (-1 = any extent).
void check_shape(const char* what, const py::array& a, std::initializer_list<py::ssize_t> shape);

/// A 4x4 homogeneous matrix -> Transform (validated: finite, last row, orthonormal, det +1).
Transform to_transform(const DoubleArray& a, const char* what);

/// Transform -> new (4, 4) float64 array.
py::array_t<double> to_array(const Transform& T);

/// Writes T as a row-major 4x4 block at out (16 doubles).
inline void write_matrix(const Transform& T, double* out) {
  for (int r = 0; r < 3; ++r) {
    out[4 * r + 0] = T.R(r, 0);
    out[4 * r + 1] = T.R(r, 1);
    out[4 * r + 2] = T.R(r, 2);
    out[4 * r + 3] = T.p(r);
  }
  out[12] = 0.0;
  out[13] = 0.0;
  out[14] = 0.0;
  out[15] = 1.0;
}

/// 1-D array of length n as an Eigen map (no copy), validated for size and finiteness.
Eigen::Map<const Eigen::VectorXd> to_vector(const DoubleArray& a, long n, const char* what);

}  // namespace directik::bindings
