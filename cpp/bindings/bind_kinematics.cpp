// Forward kinematics, link frames, Jacobian and J̇q̇ as methods of Robot.

#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

#include "bindings.hpp"
#include "convert.hpp"
#include "gil.hpp"
#include "directik/kinematics.hpp"

namespace directik::bindings {

namespace {

Shaped<shape::PoseOrPoses> fk(const Robot& robot, const DoubleArg& q) {
  const long n = robot.dof();
  if (q.ndim() == 1) {
    Eigen::Map<const Eigen::VectorXd> qv = to_vector(q, n, "q");
    py::array_t<double> out = new_array({4, 4});
    write_matrix(robot.fk(qv), out.mutable_data());
    check_result("fk", out.data(), 16, q.data(), n);
    return out;
  }
  check_shape("q", q, {-1, static_cast<py::ssize_t>(n)});
  const py::ssize_t N = q.shape(0);
  detail::check_finite("q", q.data(), static_cast<long>(N * n));
  py::array_t<double> out = new_array({N, 4, 4});
  double* dst = out.mutable_data();
  const double* src = q.data();
  {
    ReleasedGil release;
    for (py::ssize_t k = 0; k < N; ++k) {
      Eigen::Map<const Eigen::VectorXd> qk(src + k * n, n);
      write_matrix(robot.fk(qk), dst + 16 * k);
    }
  }
  check_result("fk", dst, static_cast<long>(16 * N), q.data(), static_cast<long>(N * n));
  return out;
}

}  // namespace

void bind_kinematics(py::module_& m) {
  auto cls = py::reinterpret_borrow<py::class_<Robot, std::shared_ptr<Robot>>>(m.attr("Robot"));
  cls.def("fk", &fk, py::arg("q"),
          "Flange pose T_base_flange(q).\n\nParameters\n----------\nq : (n,) or (N, n) array\n"
          "    Joint values (rad / m).\n\nReturns\n-------\n(4, 4) or (N, 4, 4) array\n\n"
          "Raises\n------\nInvalidArgumentError\n    Wrong shape or non-finite values.");
  cls.def(
      "link_frames",
      [](const Robot& robot, const DoubleArg& q) -> Shaped<shape::Frames> {
        Eigen::Map<const Eigen::VectorXd> qv = to_vector(q, robot.dof(), "q");
        const std::size_t count = robot.links().size() + 2;  // one frame per link (links >= dof with couplings)
        // Frames on the stack for common chain lengths; longer chains take the heap.
        std::array<Transform, 34> local;
        std::vector<Transform> heap(count > local.size() ? count : 0);
        Transform* frames = count > local.size() ? heap.data() : local.data();
        robot.link_frames(qv, frames);
        check_result("link_frames", frames[count - 1].p.data(), 3, qv.data(), robot.dof());
        py::array_t<double> out = new_array({static_cast<py::ssize_t>(count), 4, 4});
        double* dst = out.mutable_data();
        for (std::size_t k = 0; k < count; ++k) write_matrix(frames[k], dst + 16 * k);
        return out;
      },
      py::arg("q"),
      "All frames in the world frame, one per link.\n\nReturns\n-------\n(L + 2, 4, 4) array\n"
      "    L = len(robot.links) (= n unless joints are coupled). [0] the base frame, [i] the frame of link i\n"
      "    after joint i (z = joint axis i; for modified DH this is Craig's frame i), [L + 1] the flange.");
  cls.def(
      "jacobian",
      [](const Robot& robot, const DoubleArg& q) {
        Eigen::Map<const Eigen::VectorXd> qv = to_vector(q, robot.dof(), "q");
        // Fortran order, as the Eigen caster returned the column-major 6 x n matrix before.
        py::array_t<double> out = new_array({6, robot.dof()}, true);
        Eigen::Map<Matrix6Xd> J(out.mutable_data(), 6, robot.dof());
        robot.jacobian(qv, J);
        check_result("jacobian", J.data(), J.size(), qv.data(), robot.dof());
        return ArrayAs<Matrix6Xd>{std::move(out)};
      },
      py::arg("q"),
      "Geometric Jacobian of the flange origin, world frame, rows [v; omega].\n\n"
      "Returns\n-------\n(6, n) array");
  cls.def(
      "jdot_qd",
      [](const Robot& robot, const DoubleArg& q, const DoubleArg& qd) {
        Eigen::Map<const Eigen::VectorXd> qv = to_vector(q, robot.dof(), "q");
        Eigen::Map<const Eigen::VectorXd> qdv = to_vector(qd, robot.dof(), "qd");
        const Vector6 a = robot.jdot_qd(qv, qdv);
        check_result("jdot_qd", a.data(), 6, qdv.data(), robot.dof());
        py::array_t<double> out = new_array({6});
        Eigen::Map<Vector6>(out.mutable_data()) = a;
        return ArrayAs<Vector6>{std::move(out)};
      },
      py::arg("q"), py::arg("qd"),
      "J̇(q, q̇)·q̇: classical linear acceleration of the flange origin and angular acceleration\n"
      "at q̈ = 0, world frame, rows [a; alpha].\n\nReturns\n-------\n(6,) array");

  // Pose input: the acceptance rule every pose argument goes through, and the repair helpers.
  m.attr("ROTATION_TOLERANCE") = kRotationTolerance;
  m.def(
      "checked_pose", [](const DoubleArg& T, const std::string& what) -> Shaped<shape::Pose> {
        return to_array(to_transform(T, what.c_str()));
      },
      py::arg("T"), py::arg("what") = "pose",
      "The (4, 4) pose as every function taking a pose accepts it: a rotation block within\n"
      "ROTATION_TOLERANCE of orthonormal projected onto SO(3), anything else refused.\n\n"
      "Raises\n------\nInvalidArgumentError\n    Not finite, last row not [0 0 0 1], defect above the tolerance, det < 0.");
  m.def(
      "orthonormalize",
      [](const DoubleArg& T) -> Shaped<shape::Pose> {
        check_shape("T", T, {4, 4});
        return to_array(orthonormalize(Eigen::Map<const Eigen::Matrix<double, 4, 4, Eigen::RowMajor>>(T.data()), "T"));
      },
      py::arg("T"),
      "Nearest rigid transform to a (4, 4) matrix: the rotation block replaced by its nearest\n"
      "rotation (polar decomposition), the translation kept.\n\n"
      "Raises\n------\nInvalidArgumentError\n    Not finite, last row not [0 0 0 1], det of the rotation block <= 0.");
  m.def(
      "nearest_rotation",
      [](const DoubleArg& R) -> Shaped<shape::Rotation> {
        check_shape("R", R, {3, 3});
        const Matrix3 out = nearest_rotation(Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(R.data()), "R");
        py::array_t<double> a = new_array({3, 3});
        Eigen::Map<Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(a.mutable_data()) = out;
        return a;
      },
      py::arg("R"),
      "Nearest rotation matrix to a (3, 3) matrix (Frobenius norm): U V^T of its SVD.\n\n"
      "Raises\n------\nInvalidArgumentError\n    Not finite, or det <= 0 (a reflection or singular).");
}

}  // namespace directik::bindings
