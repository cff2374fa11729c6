#include "convert.hpp"

namespace directik::bindings {

std::string shape_string(const py::array& a) {
  std::string s = "(";
  for (py::ssize_t i = 0; i < a.ndim(); ++i) {
    if (i) s += ", ";
    s += std::to_string(a.shape(i));
  }
  if (a.ndim() == 1) s += ",";
  return s + ")";
}

void check_shape(const char* what, const py::array& a, std::initializer_list<py::ssize_t> shape) {
  bool ok = a.ndim() == static_cast<py::ssize_t>(shape.size());
  std::string expected = "(";
  py::ssize_t i = 0;
  for (py::ssize_t extent : shape) {
    if (i) expected += ", ";
    expected += extent < 0 ? std::string("N") : std::to_string(extent);
    if (ok && extent >= 0 && a.shape(i) != extent) ok = false;
    ++i;
  }
  if (shape.size() == 1) expected += ",";
  expected += ")";
  if (!ok) {
    throw InvalidArgument(std::string(what) + ": expected shape " + expected + ", got " + shape_string(a));
  }
}

Transform to_transform(const DoubleArray& a, const char* what) {
  check_shape(what, a, {4, 4});
  Eigen::Map<const Eigen::Matrix<double, 4, 4, Eigen::RowMajor>> M(a.data());
  return Transform::from_matrix(M, what);
}

py::array_t<double> to_array(const Transform& T) {
  py::array_t<double> out({4, 4});
  write_matrix(T, out.mutable_data());
  return out;
}

Eigen::Map<const Eigen::VectorXd> to_vector(const DoubleArray& a, long n, const char* what) {
  check_shape(what, a, {static_cast<py::ssize_t>(n)});
  detail::check_finite(what, a.data(), n);
  return Eigen::Map<const Eigen::VectorXd>(a.data(), n);
}

}  // namespace directik::bindings
