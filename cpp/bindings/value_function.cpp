// Python callables as ValueFunction (value_function.hpp).
#include "value_function.hpp"

#include <pybind11/numpy.h>

#include <algorithm>
#include <memory>

#include "gil.hpp"
#include "directik/error.hpp"

namespace directik::bindings {

namespace py = pybind11;

namespace {

/// The callable, shared by every copy of the ValueFunction (copies of SolverOptions, one per
/// thread of a batch) and released with the GIL held, whichever thread drops the last copy.
struct PyValueFunction {
  std::shared_ptr<py::object> fn;
  std::string what;

  double operator()(const Eigen::Ref<const Eigen::VectorXd>& q) const {
    double value = 0.0;
    const bool ran = with_gil([&] {
      py::array_t<double> arg(q.size());
      std::copy(q.data(), q.data() + q.size(), arg.mutable_data());
      const py::object result = (*fn)(arg);
      if (PyBool_Check(result.ptr()) || PyComplex_Check(result.ptr()) || !PyNumber_Check(result.ptr())) {
        throw py::type_error(what + ": expected the function to return a real number, got " +
                             py::repr(result).cast<std::string>());
      }
      value = py::float_(result).cast<double>();
    });
    // The interpreter is exiting: the solve cannot go on.
    if (!ran) throw InvalidArgument(what + ": the interpreter is exiting");
    return value;
  }
};

}  // namespace

ValueFunction to_value_function(const py::handle& fn, const std::string& what) {
  if (!PyCallable_Check(fn.ptr())) {
    throw py::type_error(what + ": expected a callable f(q) -> float, got " +
                         py::str(py::type::of(fn).attr("__name__")).cast<std::string>());
  }
  auto holder = std::shared_ptr<py::object>(new py::object(py::reinterpret_borrow<py::object>(fn)), [](py::object* p) {
    if (Py_IsInitialized() == 0) return;  // nothing left to release it to
    py::gil_scoped_acquire gil;
    delete p;
  });
  return PyValueFunction{std::move(holder), what};
}

py::object python_callable(const ValueFunction& f) {
  if (!f) return py::none();
  if (const auto* p = f.target<PyValueFunction>()) return *p->fn;
  return py::cpp_function([f](const Eigen::VectorXd& q) { return f(q); });
}

}  // namespace directik::bindings
