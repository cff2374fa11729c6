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

/// C-contiguous float64 array, converting whatever numpy can cast (see DoubleArg for what the
/// bindings accept).
using DoubleArray = py::array_t<double, py::array::c_style | py::array::forcecast>;

/// A float64 array argument with the conversions of DoubleArray and a fast path for the common
/// case. An exact numpy.ndarray that is already float64, native-endian, C-contiguous and aligned is
/// held as is (one reference); other real-number input (lists, integer or float32 arrays,
/// strided views, subclasses) is converted to float64; bool, complex, string and object input is
/// refused (pybind11 raises TypeError). The signature shows as for DoubleArray. Two costs of a DoubleArray parameter are avoided: numpy's PyArray_FromAny on an
/// array that needs no conversion, and the empty placeholder array pybind11 default-constructs in
/// every argument caster before loading it (DoubleArg's default state owns nothing).
class DoubleArg {
 public:
  DoubleArg() = default;
  /// Loads src; false (pybind11 then tries the next overload / raises TypeError) when src cannot
  /// be converted to a float64 array, or needs a conversion and convert is false.
  bool load(py::handle src, bool convert);

  const double* data() const { return data_; }
  py::ssize_t ndim() const { return ndim_; }
  py::ssize_t shape(py::ssize_t i) const { return dims_[i]; }
  const py::ssize_t* dims() const { return dims_; }
  py::ssize_t size() const {
    py::ssize_t count = 1;
    for (py::ssize_t i = 0; i < ndim_; ++i) count *= dims_[i];
    return count;
  }

 private:
  py::object owner_;  // the array data_ points into (the argument itself or its converted copy)
  const double* data_ = nullptr;
  const py::ssize_t* dims_ = nullptr;
  py::ssize_t ndim_ = 0;
};

/// obj as a C-contiguous float64 array, for arguments taken as py::object (optional ones, pickle
/// states): real numbers only, as DoubleArg takes them (int, unsigned or float arrays, and lists of
/// such numbers). Throws InvalidArgument "<what>: expected <expected>, got <type>" for anything
/// else (strings, objects, bool, complex, ragged lists); never returns an empty handle.
DoubleArray to_double_array(py::handle obj, const char* what, const char* expected);

/// "(4, 4)" style shape string for messages.
std::string shape_string(py::ssize_t ndim, const py::ssize_t* dims);
inline std::string shape_string(const py::array& a) { return shape_string(a.ndim(), a.shape()); }
inline std::string shape_string(const DoubleArg& a) { return shape_string(a.ndim(), a.dims()); }

/// Throws InvalidArgument unless the array has exactly the given shape (-1 = any extent).
/// Builds no string unless it throws.
void check_shape(const char* what, py::ssize_t ndim, const py::ssize_t* dims, std::initializer_list<py::ssize_t> shape);
inline void check_shape(const char* what, const py::array& a, std::initializer_list<py::ssize_t> shape) {
  check_shape(what, a.ndim(), a.shape(), shape);
}
inline void check_shape(const char* what, const DoubleArg& a, std::initializer_list<py::ssize_t> shape) {
  check_shape(what, a.ndim(), a.dims(), shape);
}

/// Uninitialised float64 array of shape dims (1 to 3 entries), C order, or Fortran order when
/// fortran is true, made directly through numpy's C API: pybind11's shape-vector constructor
/// costs about a tenth of a small call.
py::array_t<double> new_array(std::initializer_list<py::ssize_t> dims, bool fortran = false);

/// A result array filled in place, returned under the signature pybind11 gives the Eigen type E
/// (e.g. "[6, n]"), so replacing a by-value Eigen return keeps the generated stubs unchanged.
template <typename E>
struct ArrayAs {
  py::array_t<double> array;
};

/// A result array returned under an annotated signature (its shape, in the stubs and in help()):
/// Shaped<shape::Pose> reads typing.Annotated[numpy.typing.NDArray[numpy.float64], "[4, 4]"].
template <typename Shape>
struct Shaped {
  Shaped(py::array_t<double> a) : array(std::move(a)) {}  // NOLINT: implicit, so `return out;` works
  py::array_t<double> array;
};

namespace shape {
#define DIRECTIK_SHAPE(tag, text)                                                                                 \
  struct tag {                                                                                                    \
    static constexpr auto name = py::detail::const_name("typing.Annotated[numpy.typing.NDArray[numpy.float64], \"" \
                                                        text "\"]");                                            \
  }
DIRECTIK_SHAPE(Pose, "[4, 4]");
DIRECTIK_SHAPE(PoseOrPoses, "[4, 4] or [N, 4, 4]");
DIRECTIK_SHAPE(Frames, "[len(links) + 2, 4, 4]");
DIRECTIK_SHAPE(Rotation, "[3, 3]");
DIRECTIK_SHAPE(Joints, "[n]");
DIRECTIK_SHAPE(JointMatrix, "[n, n]");
#undef DIRECTIK_SHAPE
}  // namespace shape

/// A 4x4 homogeneous matrix -> Transform (validated: finite, last row, orthonormal, det +1).
Transform to_transform(const DoubleArray& a, const char* what);
Transform to_transform(const DoubleArg& a, const char* what);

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
Eigen::Map<const Eigen::VectorXd> to_vector(const DoubleArg& a, long n, const char* what);

/// Finite inputs can still overflow (prismatic joints near 1e308, qd near 1e154, a torque near
/// 1e308): throws InvalidArgument "<what>: expected a finite result, got an overflow (largest
/// |input| = x)" unless the count values at data are finite, rather than hand back inf or NaN.
/// inputs are the arrays the result was computed from (read only for the message).
void check_result(const char* what, const double* data, long count,
                  std::initializer_list<Eigen::Map<const Eigen::VectorXd>> inputs);
inline void check_result(const char* what, const double* data, long count, const double* input, long n) {
  check_result(what, data, count, {Eigen::Map<const Eigen::VectorXd>(input, n)});
}

}  // namespace directik::bindings

namespace pybind11::detail {
/// DoubleArg converts like DoubleArray and keeps its signature text.
template <>
struct type_caster<directik::bindings::DoubleArg> {
  PYBIND11_TYPE_CASTER(directik::bindings::DoubleArg, make_caster<directik::bindings::DoubleArray>::name);
  bool load(handle src, bool convert) { return value.load(src, convert); }
};

/// ArrayAs<E> hands its array to Python under E's signature text.
template <typename E>
struct type_caster<directik::bindings::ArrayAs<E>> {
  PYBIND11_TYPE_CASTER(directik::bindings::ArrayAs<E>, make_caster<E>::name);
  bool load(handle, bool) { return false; }
  static handle cast(const directik::bindings::ArrayAs<E>& src, return_value_policy, handle) {
    return src.array.inc_ref();
  }
};
/// Shaped<S> hands its array to Python under S's signature text.
template <typename S>
struct type_caster<directik::bindings::Shaped<S>> {
  using Value = directik::bindings::Shaped<S>;
  static constexpr auto name = S::name;
  bool load(handle, bool) { return false; }
  static handle cast(const Value& src, return_value_policy, handle) { return src.array.inc_ref(); }
  template <typename T>
  using cast_op_type = Value;
};
}  // namespace pybind11::detail
