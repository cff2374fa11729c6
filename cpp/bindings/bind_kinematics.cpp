// Forward kinematics, link frames, Jacobian and J̇q̇ as methods of Model.

#include <algorithm>
#include <cmath>
#include <vector>

#include "bindings.hpp"
#include "convert.hpp"
#include "directik/kinematics.hpp"

namespace directik::bindings {

namespace {

// Finite inputs can still overflow (prismatic joints near 1e308, qd near 1e154): refuse to
// hand back inf/nan rather than return it silently.
void check_result(const char* what, const double* data, long count, const double* input, long n) {
  for (long i = 0; i < count; ++i) {
    if (!std::isfinite(data[i])) {
      double largest = 0.0;
      for (long k = 0; k < n; ++k) largest = std::max(largest, std::abs(input[k]));
      throw InvalidArgument(std::string(what) + ": expected a finite result, got an overflow (largest |input| = " +
                            std::to_string(largest) + ")");
    }
  }
}

py::array_t<double> fk(const Model& model, const DoubleArray& q) {
  const long n = model.dof();
  if (q.ndim() == 1) {
    Eigen::Map<const Eigen::VectorXd> qv = to_vector(q, n, "q");
    py::array_t<double> out({4, 4});
    write_matrix(forward_kinematics(model, qv), out.mutable_data());
    check_result("fk", out.data(), 16, q.data(), n);
    return out;
  }
  check_shape("q", q, {-1, static_cast<py::ssize_t>(n)});
  const py::ssize_t N = q.shape(0);
  detail::check_finite("q", q.data(), static_cast<long>(N * n));
  py::array_t<double> out({N, py::ssize_t{4}, py::ssize_t{4}});
  double* dst = out.mutable_data();
  const double* src = q.data();
  {
    py::gil_scoped_release release;
    for (py::ssize_t k = 0; k < N; ++k) {
      Eigen::Map<const Eigen::VectorXd> qk(src + k * n, n);
      write_matrix(forward_kinematics(model, qk), dst + 16 * k);
    }
  }
  check_result("fk", dst, static_cast<long>(16 * N), q.data(), static_cast<long>(N * n));
  return out;
}

}  // namespace

void bind_kinematics(py::module_& m) {
  auto cls = py::reinterpret_borrow<py::class_<Model, std::shared_ptr<Model>>>(m.attr("Model"));
  cls.def("fk", &fk, py::arg("q"),
          "Flange pose T_base_flange(q).\n\nParameters\n----------\nq : (n,) or (N, n) array\n"
          "    Joint values (rad / m).\n\nReturns\n-------\n(4, 4) or (N, 4, 4) array\n\n"
          "Raises\n------\nInvalidArgumentError\n    Wrong shape or non-finite values.");
  cls.def(
      "link_frames",
      [](const Model& model, const DoubleArray& q) {
        Eigen::Map<const Eigen::VectorXd> qv = to_vector(q, model.dof(), "q");
        std::vector<Transform> frames(static_cast<std::size_t>(model.dof()) + 2);
        link_frames(model, qv, frames.data());
        check_result("link_frames", frames.back().p.data(), 3, qv.data(), model.dof());
        const py::ssize_t count = static_cast<py::ssize_t>(frames.size());
        py::array_t<double> out({count, py::ssize_t{4}, py::ssize_t{4}});
        for (py::ssize_t k = 0; k < count; ++k) write_matrix(frames[static_cast<std::size_t>(k)], out.mutable_data() + 16 * k);
        return out;
      },
      py::arg("q"),
      "All frames in the world frame.\n\nReturns\n-------\n(n + 2, 4, 4) array\n"
      "    [0] the base frame, [i] the frame of link i after joint i (z = joint axis i; for modified DH\n"
      "    this is Craig's frame i), [n + 1] the flange.");
  cls.def(
      "jacobian",
      [](const Model& model, const DoubleArray& q) {
        Eigen::Map<const Eigen::VectorXd> qv = to_vector(q, model.dof(), "q");
        Matrix6Xd J(6, model.dof());
        jacobian(model, qv, J);
        check_result("jacobian", J.data(), J.size(), qv.data(), model.dof());
        return J;
      },
      py::arg("q"),
      "Geometric Jacobian of the flange origin, world frame, rows [v; omega].\n\n"
      "Returns\n-------\n(6, n) array");
  cls.def(
      "jdot_qd",
      [](const Model& model, const DoubleArray& q, const DoubleArray& qd) {
        Eigen::Map<const Eigen::VectorXd> qv = to_vector(q, model.dof(), "q");
        Eigen::Map<const Eigen::VectorXd> qdv = to_vector(qd, model.dof(), "qd");
        const Vector6 a = jdot_qd(model, qv, qdv);
        check_result("jdot_qd", a.data(), 6, qdv.data(), model.dof());
        return a;
      },
      py::arg("q"), py::arg("qd"),
      "J̇(q, q̇)·q̇: classical linear acceleration of the flange origin and angular acceleration\n"
      "at q̈ = 0, world frame, rows [a; alpha].\n\nReturns\n-------\n(6,) array");
}

}  // namespace directik::bindings
