// Rate-level solutions (eqs. 3.18, 3.27, 3.37, corrected 3.46). The public, documented API is
// python/directik/rates.py; these are its thin compiled entry points.
//
// Thread safety: each Python thread uses its own thread_local RateWorkspace.

#include <cstdio>
#include <string>

#include "bindings.hpp"
#include "convert.hpp"
#include "directik/rates.hpp"

namespace directik::bindings {

namespace {

RateWorkspace& workspace(const Robot& robot) {
  thread_local RateWorkspace ws;
  ws.resize(robot);
  return ws;
}

Eigen::Map<const Eigen::VectorXd> task_vector(const DoubleArg& a, const char* what) {
  if (a.ndim() != 1 || (a.shape(0) != 3 && a.shape(0) != 6)) {
    throw InvalidArgument(std::string(what) + ": expected shape (3,) or (6,), got " + shape_string(a));
  }
  return to_vector(a, static_cast<long>(a.shape(0)), what);
}

void raise_if_singular(const RateInfo& info, const char* function) {
  if (info.status != RateStatus::SingularJacobian) return;
  char buffer[320];
  std::snprintf(buffer, sizeof buffer,
                "%s: singular task Jacobian: rank %d of %d, smallest singular value %.3g (largest %.3g, rank "
                "tolerance %.0e x largest); pass damping > 0 for the damped least-squares solution",
                function, info.rank, info.task_dim, info.sigma_min, info.sigma_max, kRankTolerance);
  throw SingularJacobianError(buffer);
}

using VelocityRate = RateInfo (*)(const Robot&, RateWorkspace&, const Eigen::Ref<const Eigen::VectorXd>&,
                                  const Eigen::Ref<const Eigen::VectorXd>&, double, Eigen::Ref<Eigen::VectorXd>);

/// The velocity-level solutions (eqs. 3.18, 3.27) share one signature: q, xd -> qd.
template <VelocityRate solution>
py::array_t<double> velocity_rate_py(const char* name, const Robot& robot, const DoubleArg& q, const DoubleArg& xd,
                                     double damping) {
  const long n = robot.dof();
  auto qv = to_vector(q, n, "q");
  auto xv = task_vector(xd, "xd");
  py::array_t<double> out = new_array({n});
  Eigen::Map<Eigen::VectorXd> qd(out.mutable_data(), n);
  raise_if_singular(solution(robot, workspace(robot), qv, xv, damping, qd), name);
  check_result(name, qd.data(), n, {qv, xv});
  return out;
}

Shaped<shape::Joints> min_joint_speed_py(const Robot& robot, const DoubleArg& q, const DoubleArg& xd, double damping) {
  return velocity_rate_py<&min_joint_speed>("min_joint_speed", robot, q, xd, damping);
}

Shaped<shape::Joints> min_kinetic_energy_py(const Robot& robot, const DoubleArg& q, const DoubleArg& xd,
                                          double damping) {
  return velocity_rate_py<&min_kinetic_energy>("min_kinetic_energy", robot, q, xd, damping);
}

Shaped<shape::Joints> min_joint_acceleration_py(const Robot& robot, const DoubleArg& q, const DoubleArg& qd,
                                              const DoubleArg& xdd, double damping) {
  const long n = robot.dof();
  auto qv = to_vector(q, n, "q");
  auto qdv = to_vector(qd, n, "qd");
  auto xv = task_vector(xdd, "xdd");
  py::array_t<double> out = new_array({n});
  Eigen::Map<Eigen::VectorXd> qdd(out.mutable_data(), n);
  raise_if_singular(min_joint_acceleration(robot, workspace(robot), qv, qdv, xv, damping, qdd),
                    "min_joint_acceleration");
  check_result("min_joint_acceleration", qdd.data(), n, {qv, qdv, xv});
  return out;
}

py::tuple min_joint_torque_py(const Robot& robot, const DoubleArg& q, const DoubleArg& qd, const DoubleArg& xdd,
                              double damping) {
  const long n = robot.dof();
  auto qv = to_vector(q, n, "q");
  auto qdv = to_vector(qd, n, "qd");
  auto xv = task_vector(xdd, "xdd");
  py::array_t<double> tau_out = new_array({n}), qdd_out = new_array({n});
  Eigen::Map<Eigen::VectorXd> tau(tau_out.mutable_data(), n), qdd(qdd_out.mutable_data(), n);
  raise_if_singular(min_joint_torque(robot, workspace(robot), qv, qdv, xv, damping, tau, qdd), "min_joint_torque");
  check_result("min_joint_torque", tau.data(), n, {qv, qdv, xv});
  check_result("min_joint_torque", qdd.data(), n, {qv, qdv, xv});
  return py::make_tuple(tau_out, qdd_out);
}

constexpr const char* kSee = "Compiled entry point of directik.rates.%s; see that function's documentation.";

std::string see(const char* name) {
  char buffer[160];
  std::snprintf(buffer, sizeof buffer, kSee, name);
  return buffer;
}

}  // namespace

void bind_rates(py::module_& m) {
  m.attr("RATE_RANK_TOLERANCE") = kRankTolerance;
  m.def("min_joint_speed", &min_joint_speed_py, py::arg("robot"), py::arg("q"), py::arg("xd"), py::kw_only(),
        py::arg("damping") = 0.0, see("min_joint_speed").c_str());
  m.def("min_kinetic_energy", &min_kinetic_energy_py, py::arg("robot"), py::arg("q"), py::arg("xd"), py::kw_only(),
        py::arg("damping") = 0.0, see("min_kinetic_energy").c_str());
  m.def("min_joint_acceleration", &min_joint_acceleration_py, py::arg("robot"), py::arg("q"), py::arg("qd"),
        py::arg("xdd"), py::kw_only(), py::arg("damping") = 0.0, see("min_joint_acceleration").c_str());
  m.def("min_joint_torque", &min_joint_torque_py, py::arg("robot"), py::arg("q"), py::arg("qd"), py::arg("xdd"),
        py::kw_only(), py::arg("damping") = 0.0, see("min_joint_torque").c_str());
}

}  // namespace directik::bindings
