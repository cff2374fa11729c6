// Rigid-body dynamics (RNEA, CRBA, bias, gravity, forward dynamics) as methods of Robot.
//
// Thread safety: each Python thread gets its own thread_local DynamicsWorkspace, so a Robot
// (Robot) may be shared between threads and calls stay allocation-free after the first.

#include "bindings.hpp"
#include "convert.hpp"
#include "directik/dynamics.hpp"

namespace directik::bindings {

namespace {

DynamicsWorkspace& workspace(const Robot& robot) {
  thread_local DynamicsWorkspace ws;
  ws.resize(robot);
  return ws;
}

// Fresh (n,) array and a writable Eigen view of it.
struct OutVector {
  explicit OutVector(long n) : array(new_array({n})), view(array.mutable_data(), n) {}
  py::array_t<double> array;
  Eigen::Map<Eigen::VectorXd> view;
};

Shaped<shape::Joints> inverse_dynamics_py(const Robot& robot, const DoubleArg& q, const DoubleArg& qd,
                                        const DoubleArg& qdd) {
  const long n = robot.dof();
  auto qv = to_vector(q, n, "q");
  auto qdv = to_vector(qd, n, "qd");
  auto qddv = to_vector(qdd, n, "qdd");
  OutVector out(n);
  robot.inverse_dynamics(workspace(robot), qv, qdv, qddv, out.view);
  check_result("inverse_dynamics", out.view.data(), n, {qv, qdv, qddv});
  return out.array;
}

Shaped<shape::JointMatrix> mass_matrix_py(const Robot& robot, const DoubleArg& q) {
  const long n = robot.dof();
  auto qv = to_vector(q, n, "q");
  py::array_t<double> out = new_array({n, n});
  // M is symmetric, so its column-major image is also the row-major (C-order) array.
  Eigen::Map<Eigen::MatrixXd> M(out.mutable_data(), n, n);
  robot.mass_matrix(workspace(robot), qv, M);
  check_result("mass_matrix", M.data(), n * n, {qv});
  return out;
}

Shaped<shape::Joints> bias_py(const Robot& robot, const DoubleArg& q, const DoubleArg& qd) {
  const long n = robot.dof();
  auto qv = to_vector(q, n, "q");
  auto qdv = to_vector(qd, n, "qd");
  OutVector out(n);
  robot.bias(workspace(robot), qv, qdv, out.view);
  check_result("bias", out.view.data(), n, {qv, qdv});
  return out.array;
}

Shaped<shape::Joints> gravity_torque_py(const Robot& robot, const DoubleArg& q) {
  const long n = robot.dof();
  auto qv = to_vector(q, n, "q");
  OutVector out(n);
  robot.gravity_torque(workspace(robot), qv, out.view);
  check_result("gravity_torque", out.view.data(), n, {qv});
  return out.array;
}

Shaped<shape::Joints> nonlinear_effects_py(const Robot& robot, const DoubleArg& q, const DoubleArg& qd) {
  const long n = robot.dof();
  auto qv = to_vector(q, n, "q");
  auto qdv = to_vector(qd, n, "qd");
  OutVector out(n);
  robot.nonlinear_effects(workspace(robot), qv, qdv, out.view);
  check_result("nonlinear_effects", out.view.data(), n, {qv, qdv});
  return out.array;
}

Shaped<shape::Joints> forward_dynamics_py(const Robot& robot, const DoubleArg& q, const DoubleArg& qd,
                                        const DoubleArg& tau) {
  const long n = robot.dof();
  auto qv = to_vector(q, n, "q");
  auto qdv = to_vector(qd, n, "qd");
  auto tauv = to_vector(tau, n, "tau");
  OutVector out(n);
  if (!robot.forward_dynamics(workspace(robot), qv, qdv, tauv, out.view)) {
    throw InvalidArgument("forward_dynamics: expected a positive definite mass matrix M(q), got a non-positive "
                          "Cholesky pivot (a joint moves no inertia)");
  }
  check_result("forward_dynamics", out.view.data(), n, {qv, qdv, tauv});
  return out.array;
}

constexpr const char* kRaisesDynamics =
    "\n\nRaises\n------\nInvalidArgumentError\n    Wrong shape or non-finite values, or a result that overflows.\n"
    "MissingDataError\n    The robot has no link inertias.";

}  // namespace

void bind_dynamics(py::module_& m) {
  auto cls = py::reinterpret_borrow<py::class_<Robot, std::shared_ptr<Robot>>>(m.attr("Robot"));
  cls.def("inverse_dynamics", &inverse_dynamics_py, py::arg("q"), py::arg("qd"), py::arg("qdd"),
          (std::string("Inverse dynamics by recursive Newton-Euler: tau = M(q) qdd + C(q, qd) qd + g(q) (eq. 3.39).\n\n"
                       "Parameters\n----------\nq, qd, qdd : (n,) arrays\n"
                       "    Joint positions (rad | m), velocities and accelerations.\n\n"
                       "Returns\n-------\n(n,) array\n    Joint torques / forces (N m | N), rigid body only "
                       "(no friction, no motor inertia).") +
           kRaisesDynamics)
              .c_str());
  cls.def("mass_matrix", &mass_matrix_py, py::arg("q"),
          (std::string("Joint-space inertia matrix M(q) (the source's I*) by the composite-rigid-body algorithm.\n\n"
                       "Parameters\n----------\nq : (n,) array\n\n"
                       "Returns\n-------\n(n, n) array\n    Symmetric positive definite (kg m^2 | kg).") +
           kRaisesDynamics)
              .c_str());
  cls.def("bias", &bias_py, py::arg("q"), py::arg("qd"),
          (std::string("Bias torque C(q, qd) qd: Coriolis and centripetal terms, no gravity.\n\n"
                       "Parameters\n----------\nq, qd : (n,) arrays\n\nReturns\n-------\n(n,) array") +
           kRaisesDynamics)
              .c_str());
  cls.def("gravity_torque", &gravity_torque_py, py::arg("q"),
          (std::string("Gravity torque g(q): the torque that holds the arm still against the robot's gravity.\n\n"
                       "Parameters\n----------\nq : (n,) array\n\nReturns\n-------\n(n,) array") +
           kRaisesDynamics)
              .c_str());
  cls.def("nonlinear_effects", &nonlinear_effects_py, py::arg("q"), py::arg("qd"),
          (std::string("C(q, qd) qd + g(q) in one Newton-Euler pass.\n\n"
                       "Parameters\n----------\nq, qd : (n,) arrays\n\nReturns\n-------\n(n,) array") +
           kRaisesDynamics)
              .c_str());
  cls.def("forward_dynamics", &forward_dynamics_py, py::arg("q"), py::arg("qd"), py::arg("tau"),
          (std::string("Forward dynamics qdd = M(q)^-1 (tau - C(q, qd) qd - g(q)) (eq. 3.40), through a Cholesky\n"
                       "factorisation of M (never an explicit inverse).\n\n"
                       "Parameters\n----------\nq, qd, tau : (n,) arrays\n\nReturns\n-------\n(n,) array\n"
                       "    Joint accelerations.") +
           kRaisesDynamics + "\n    Also raised (InvalidArgumentError) when M(q) is not positive definite.")
              .c_str());
}

}  // namespace directik::bindings
