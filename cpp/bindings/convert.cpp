#include "convert.hpp"

namespace directik::bindings {

std::string shape_string(py::ssize_t ndim, const py::ssize_t* dims) {
  std::string s = "(";
  for (py::ssize_t i = 0; i < ndim; ++i) {
    if (i) s += ", ";
    s += std::to_string(dims[i]);
  }
  if (ndim == 1) s += ",";
  return s + ")";
}

void check_shape(const char* what, py::ssize_t ndim, const py::ssize_t* dims, std::initializer_list<py::ssize_t> shape) {
  bool ok = ndim == static_cast<py::ssize_t>(shape.size());
  py::ssize_t i = 0;
  for (py::ssize_t extent : shape) {
    if (!ok) break;
    if (extent >= 0 && dims[i] != extent) ok = false;
    ++i;
  }
  if (ok) return;
  std::string expected = "(";
  i = 0;
  for (py::ssize_t extent : shape) {
    if (i++) expected += ", ";
    expected += extent < 0 ? std::string("N") : std::to_string(extent);
  }
  if (shape.size() == 1) expected += ",";
  expected += ")";
  throw InvalidArgument(std::string(what) + ": expected shape " + expected + ", got " + shape_string(ndim, dims));
}

bool DoubleArg::load(py::handle src, bool convert) {
  auto& api = py::detail::npy_api::get();
  PyObject* obj = src.ptr();
  py::object array;
  if (Py_TYPE(obj) == api.PyArray_Type_) {
    const auto* proxy = py::detail::array_proxy(obj);
    const auto* descr = py::detail::array_descriptor_proxy(proxy->descr);
    constexpr int layout = py::detail::npy_api::NPY_ARRAY_C_CONTIGUOUS_ | py::detail::npy_api::NPY_ARRAY_ALIGNED_;
    if (descr->type_num == py::detail::npy_api::NPY_DOUBLE_ && descr->byteorder == '=' &&
        (proxy->flags & layout) == layout) {
      array = py::reinterpret_borrow<py::object>(src);
    }
  }
  if (!array) {
    if (!convert && !DoubleArray::check_(src)) return false;
    // Only real numbers convert: bool, complex (numpy would drop the imaginary part), string,
    // object and date arrays are refused (TypeError) rather than cast.
    py::array any = py::array::ensure(src);
    if (!any) return false;
    const char kind = any.dtype().kind();
    if (kind != 'f' && kind != 'i' && kind != 'u') return false;
    array = DoubleArray::ensure(any);
    if (!array) return false;
  }
  const auto* proxy = py::detail::array_proxy(array.ptr());
  data_ = reinterpret_cast<const double*>(proxy->data);
  ndim_ = proxy->nd;
  dims_ = proxy->dimensions;
  owner_ = std::move(array);
  return true;
}

DoubleArray to_double_array(py::handle obj, const char* what, const char* expected) {
  // py::array::ensure and DoubleArray::ensure return an empty handle (and clear the Python error)
  // when numpy cannot convert obj.
  py::array any = py::array::ensure(obj);
  if (any) {
    const char kind = any.dtype().kind();
    if (kind == 'f' || kind == 'i' || kind == 'u') {
      DoubleArray a = DoubleArray::ensure(any);
      if (a) return a;
    }
  }
  std::string got = py::str(py::type::handle_of(obj).attr("__name__"));
  if (any) got += " (numpy dtype " + std::string(py::str(any.dtype())) + ")";
  throw InvalidArgument(std::string(what) + ": expected " + expected + " of real numbers, got " + got);
}

py::array_t<double> new_array(std::initializer_list<py::ssize_t> dims, bool fortran) {
  auto& api = py::detail::npy_api::get();
  Py_intptr_t shape[3] = {0, 0, 0};
  int nd = 0;
  for (py::ssize_t d : dims) shape[nd++] = d;
  PyObject* descr = api.PyArray_DescrFromType_(py::detail::npy_api::NPY_DOUBLE_);
  PyObject* out = api.PyArray_NewFromDescr_(api.PyArray_Type_, descr, nd, shape, nullptr, nullptr, fortran ? 1 : 0,
                                            nullptr);
  if (!out) throw py::error_already_set();
  return py::reinterpret_steal<py::array_t<double>>(out);
}

Transform to_transform(const DoubleArray& a, const char* what) {
  check_shape(what, a, {4, 4});
  Eigen::Map<const Eigen::Matrix<double, 4, 4, Eigen::RowMajor>> M(a.data());
  return Transform::from_matrix(M, what);
}

py::array_t<double> to_array(const Transform& T) {
  py::array_t<double> out = new_array({4, 4});
  write_matrix(T, out.mutable_data());
  return out;
}

Eigen::Map<const Eigen::VectorXd> to_vector(const DoubleArray& a, long n, const char* what) {
  check_shape(what, a, {static_cast<py::ssize_t>(n)});
  detail::check_finite(what, a.data(), n);
  return Eigen::Map<const Eigen::VectorXd>(a.data(), n);
}

Eigen::Map<const Eigen::VectorXd> to_vector(const DoubleArg& a, long n, const char* what) {
  check_shape(what, a, {static_cast<py::ssize_t>(n)});
  detail::check_finite(what, a.data(), n);
  return Eigen::Map<const Eigen::VectorXd>(a.data(), n);
}

}  // namespace directik::bindings
