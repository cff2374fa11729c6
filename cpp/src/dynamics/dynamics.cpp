#include "directik/dynamics.hpp"
#include "dynamics/dynamics_kernels.hpp"
#include "robot/checks.hpp"
#include "robot/kinematics_kernels.hpp"

#include <limits>
#include <string>

#include "directik/error.hpp"
#include "directik/kinematics.hpp"

namespace directik {

void DynamicsWorkspace::resize(const Robot& robot) {
  resize(robot.dof(), robot.coupled() ? static_cast<int>(robot.links().size()) : -1);
}

void DynamicsWorkspace::resize(int dof, int links) {
  const int L = links < 0 ? dof : links;
  const int coupled = links < 0 ? 0 : links;  // link-space buffers: coupled robots only
  if (dof == n && static_cast<int>(X.size()) == L && theta.size() == coupled) return;
  n = dof;
  X.assign(static_cast<std::size_t>(L), Transform::identity());
  omega.setZero(3, L);
  omega_dot.setZero(3, L);
  acc.setZero(3, L);
  force.setZero(3, L);
  moment.setZero(3, L);
  mass.assign(static_cast<std::size_t>(L), 0.0);
  inertia_o.assign(static_cast<std::size_t>(L), Matrix3::Zero());
  theta.setZero(coupled);
  theta_d.setZero(coupled);
  theta_dd.setZero(coupled);
  tau_links.setZero(coupled);
  M_links.setZero(coupled, coupled);
  tau.setZero(n);
  rhs.setZero(n);
  M.setZero(n, n);
  // Factorising the identity sizes the factor's storage and sets its status (LLT(n) leaves
  // the status uninitialised, which a later copy or move would read).
  llt.compute(Eigen::MatrixXd::Identity(n, n));
}

namespace detail {

void check_dynamics(const Robot& robot, const DynamicsWorkspace& ws) {
  if (!robot.has_inertias()) throw_missing_inertias(robot);
  const long L = static_cast<long>(robot.links().size());
  const long coupled = robot.coupled() ? L : 0;
  if (ws.n != robot.dof() || static_cast<long>(ws.X.size()) != L || ws.theta.size() != coupled ||
      ws.M_links.rows() != coupled) {
    throw InvalidArgument("dynamics workspace: expected " + std::to_string(robot.dof()) + " joints and " +
                          std::to_string(L) + " links, got " + std::to_string(ws.n) + " and " +
                          std::to_string(ws.X.size()) + " (build it from the robot: DynamicsWorkspace(robot))");
  }
}

namespace {

// X[i] = fixed_i · Motion(q_i): frame i expressed in frame i−1.
void joint_transforms(const Robot& robot, DynamicsWorkspace& ws, const Eigen::Ref<const Eigen::VectorXd>& q) {
  const auto& links = robot.links();
  const auto& forms = detail::link_forms(robot);
  for (int i = 0; i < static_cast<int>(ws.X.size()); ++i) {
    const std::size_t k = static_cast<std::size_t>(i);
    link_transform(ws.X[k], links[k], forms[k], q[i]);
  }
}


// The link-space cores: q, qd, qdd, tau and M are per link (theta), X per link.
void rnea_links(const Robot& robot, DynamicsWorkspace& ws, const Eigen::Ref<const Eigen::VectorXd>& q,
                const double* qd, const double* qdd, bool with_gravity, Eigen::Ref<Eigen::VectorXd> tau) {
  const auto& links = robot.links();
  const auto& inertias = robot.inertias();
  const int n = static_cast<int>(ws.X.size());
  joint_transforms(robot, ws, q);

  // Forward pass (Craig, Introduction to Robotics, eqs. 6.45–6.53, with a general fixed
  // transform per link). Gravity is a fictitious upward acceleration of the base.
  Vector3 w = Vector3::Zero(), wd = Vector3::Zero();
  Vector3 a = Vector3::Zero();
  if (with_gravity) a.noalias() = -(robot.base().R.transpose() * robot.gravity());
  for (int i = 0; i < n; ++i) {
    const std::size_t k = static_cast<std::size_t>(i);
    const Transform& X = ws.X[k];
    const Vector3 wp = w.cross(X.p);
    const Vector3 a_parent = a + wd.cross(X.p) + w.cross(wp);
    a.noalias() = X.R.transpose() * a_parent;
    const Vector3 w_in = X.R.transpose() * w;
    wd = X.R.transpose() * wd;
    w = w_in;
    const double v = qd ? qd[i] : 0.0;
    const double acc_q = qdd ? qdd[i] : 0.0;
    if (links[k].type == JointType::Revolute) {
      // ω̇_i += ω_in × (q̇ z) + q̈ z, ω_i += q̇ z, with z = (0, 0, 1).
      wd += Vector3(w_in.y() * v, -w_in.x() * v, acc_q);
      w.z() += v;
    } else {
      a += Vector3(2.0 * w.y() * v, -2.0 * w.x() * v, acc_q);
    }
    const Inertia& I = inertias[k];
    const Vector3 wc = w.cross(I.com);
    const Vector3 a_com = a + wd.cross(I.com) + w.cross(wc);
    ws.force.col(i) = I.mass * a_com;
    const Vector3 Iw = I.inertia_com * w;
    ws.moment.col(i).noalias() = I.inertia_com * wd;
    ws.moment.col(i) += w.cross(Iw);
  }

  // Backward pass: f_i = F_i + R_{i+1} f_{i+1}, n_i = N_i + c_i × F_i + R_{i+1} n_{i+1} + p_{i+1} × R_{i+1} f_{i+1}.
  Vector3 f = Vector3::Zero(), nm = Vector3::Zero();
  for (int i = n - 1; i >= 0; --i) {
    const std::size_t k = static_cast<std::size_t>(i);
    const Vector3 F = ws.force.col(i);
    nm += inertias[k].com.cross(F) + ws.moment.col(i);
    f += F;
    tau[i] = links[k].type == JointType::Revolute ? nm.z() : f.z();
    if (i > 0) {
      const Transform& X = ws.X[k];
      const Vector3 f_parent = X.R * f;
      nm = X.R * nm;
      nm += X.p.cross(f_parent);
      f = f_parent;
    }
  }
}

void crba_links(const Robot& robot, DynamicsWorkspace& ws, const Eigen::Ref<const Eigen::VectorXd>& q,
                Eigen::Ref<Eigen::MatrixXd> M) {
  const auto& links = robot.links();
  const auto& inertias = robot.inertias();
  const int n = static_cast<int>(ws.X.size());
  joint_transforms(robot, ws, q);

  // Composite bodies, from the tip: mass m, first moment h = m·c and rotational inertia I_o
  // about the frame origin, all in frame i. Moving a body by (R, p) into the parent frame:
  // h' = m p + R h, I_o' = R I_o Rᵀ − m [p]×[p]× − [p]×[Rh]× − [Rh]×[p]×.
  for (int i = n - 1; i >= 0; --i) {
    const std::size_t k = static_cast<std::size_t>(i);
    const Inertia& body = inertias[k];
    double m = body.mass;
    Vector3 h = body.mass * body.com;
    Matrix3 Io = body.inertia_com;
    Io.diagonal().array() += body.mass * body.com.squaredNorm();
    Io.noalias() -= body.mass * body.com * body.com.transpose();
    if (i + 1 < n) {
      // Only the upper triangle is formed (the matrix is symmetric), then mirrored.
      const Transform& X = ws.X[k + 1];
      const double mc = ws.mass[k + 1];
      const Vector3 hc = X.R * ws.force.col(i + 1);
      Matrix3 IRt;
      IRt.noalias() = ws.inertia_o[k + 1] * X.R.transpose();
      const Vector3& p = X.p;
      const Vector3 u = mc * p + hc;  // −m[p]×[p]× − [p]×[hc]× − [hc]×[p]× = (p·u + p·hc) 1 − p uᵀ − hc pᵀ
      const double diag = p.dot(u) + p.dot(hc);
      for (int a = 0; a < 3; ++a) {
        for (int b = a; b < 3; ++b) {
          Io(a, b) += X.R.row(a).dot(IRt.col(b)) - p[a] * u[b] - hc[a] * p[b];
        }
        Io(a, a) += diag;
      }
      Io(1, 0) = Io(0, 1);
      Io(2, 0) = Io(0, 2);
      Io(2, 1) = Io(1, 2);
      m += mc;
      h += u;
    }
    ws.mass[k] = m;
    ws.force.col(i) = h;
    ws.inertia_o[k] = Io;
  }

  // Column i: the spatial force that a unit rate of joint i needs on composite body i,
  // carried down to each ancestor frame j and projected on joint j's axis.
  for (int i = 0; i < n; ++i) {
    const std::size_t k = static_cast<std::size_t>(i);
    const Vector3 h = ws.force.col(i);
    Vector3 F, N;
    if (links[k].type == JointType::Revolute) {
      F = Vector3(-h.y(), h.x(), 0.0);  // z × h
      N = ws.inertia_o[k].col(2);
      M(i, i) = N.z();
    } else {
      F = Vector3(0.0, 0.0, ws.mass[k]);
      N = Vector3(h.y(), -h.x(), 0.0);  // h × z
      M(i, i) = F.z();
    }
    for (int j = i; j > 0; --j) {
      const Transform& X = ws.X[static_cast<std::size_t>(j)];
      const Vector3 Fp = X.R * F;
      N = X.R * N;
      N += X.p.cross(Fp);
      F = Fp;
      const double value = links[static_cast<std::size_t>(j - 1)].type == JointType::Revolute ? N.z() : F.z();
      M(j - 1, i) = value;
      M(i, j - 1) = value;
    }
  }
}

}  // namespace

// Coordinate space. Uncoupled: the link cores as they are. Coupled (theta = A q + b, A constant):
// theta_dot = A qd, theta_ddot = A qdd, tau_q = A^T tau_theta (virtual work), M_q = A^T M_theta A.
void rnea(const Robot& robot, DynamicsWorkspace& ws, const Eigen::Ref<const Eigen::VectorXd>& q, const double* qd,
          const double* qdd, bool with_gravity, Eigen::Ref<Eigen::VectorXd> tau) {
  if (!robot.coupled()) {
    rnea_links(robot, ws, q, qd, qdd, with_gravity, tau);
    return;
  }
  const Eigen::Index n = robot.dof();
  robot.link_values(q, ws.theta);
  if (qd) robot.link_rates(Eigen::Map<const Eigen::VectorXd>(qd, n), ws.theta_d);
  if (qdd) robot.link_rates(Eigen::Map<const Eigen::VectorXd>(qdd, n), ws.theta_dd);
  rnea_links(robot, ws, ws.theta, qd ? ws.theta_d.data() : nullptr, qdd ? ws.theta_dd.data() : nullptr, with_gravity,
             ws.tau_links);
  robot.fold_link_forces(ws.tau_links, tau);
}

void crba(const Robot& robot, DynamicsWorkspace& ws, const Eigen::Ref<const Eigen::VectorXd>& q,
          Eigen::Ref<Eigen::MatrixXd> M) {
  if (!robot.coupled()) {
    crba_links(robot, ws, q, M);
    return;
  }
  robot.link_values(q, ws.theta);
  crba_links(robot, ws, ws.theta, ws.M_links);
  const std::vector<Coupling>& k = RobotAccess::link_couplings(robot);
  M.setZero();
  for (std::size_t i = 0; i < k.size(); ++i) {
    for (std::size_t j = 0; j < k.size(); ++j) {
      M(k[i].coordinate, k[j].coordinate) += k[i].multiplier * k[j].multiplier *
                                             ws.M_links(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j));
    }
  }
}

}  // namespace detail

void Robot::inverse_dynamics(DynamicsWorkspace& ws, const Eigen::Ref<const Eigen::VectorXd>& q,
                      const Eigen::Ref<const Eigen::VectorXd>& qd, const Eigen::Ref<const Eigen::VectorXd>& qdd,
                      Eigen::Ref<Eigen::VectorXd> tau) const {
  const Robot& robot = *this;
  detail::check_dynamics(robot, ws);
  robot.check_configuration(q, "q");
  robot.check_configuration(qd, "qd");
  robot.check_configuration(qdd, "qdd");
  detail::check_size("tau", robot.dof(), static_cast<long>(tau.size()));
  detail::rnea(robot, ws, q, qd.data(), qdd.data(), true, tau);
}

void Robot::bias(DynamicsWorkspace& ws, const Eigen::Ref<const Eigen::VectorXd>& q,
          const Eigen::Ref<const Eigen::VectorXd>& qd, Eigen::Ref<Eigen::VectorXd> c) const {
  const Robot& robot = *this;
  detail::check_dynamics(robot, ws);
  robot.check_configuration(q, "q");
  robot.check_configuration(qd, "qd");
  detail::check_size("bias", robot.dof(), static_cast<long>(c.size()));
  detail::rnea(robot, ws, q, qd.data(), nullptr, false, c);
}

void Robot::gravity_torque(DynamicsWorkspace& ws, const Eigen::Ref<const Eigen::VectorXd>& q,
                    Eigen::Ref<Eigen::VectorXd> g) const {
  const Robot& robot = *this;
  detail::check_dynamics(robot, ws);
  robot.check_configuration(q, "q");
  detail::check_size("gravity torque", robot.dof(), static_cast<long>(g.size()));
  detail::rnea(robot, ws, q, nullptr, nullptr, true, g);
}

void Robot::nonlinear_effects(DynamicsWorkspace& ws, const Eigen::Ref<const Eigen::VectorXd>& q,
                       const Eigen::Ref<const Eigen::VectorXd>& qd, Eigen::Ref<Eigen::VectorXd> h) const {
  const Robot& robot = *this;
  detail::check_dynamics(robot, ws);
  robot.check_configuration(q, "q");
  robot.check_configuration(qd, "qd");
  detail::check_size("nonlinear effects", robot.dof(), static_cast<long>(h.size()));
  detail::rnea(robot, ws, q, qd.data(), nullptr, true, h);
}

void Robot::mass_matrix(DynamicsWorkspace& ws, const Eigen::Ref<const Eigen::VectorXd>& q,
                 Eigen::Ref<Eigen::MatrixXd> M) const {
  const Robot& robot = *this;
  detail::check_dynamics(robot, ws);
  robot.check_configuration(q, "q");
  detail::check_size("M rows", robot.dof(), static_cast<long>(M.rows()));
  detail::check_size("M cols", robot.dof(), static_cast<long>(M.cols()));
  detail::crba(robot, ws, q, M);
}

bool Robot::factorize_mass_matrix(DynamicsWorkspace& ws, const Eigen::Ref<const Eigen::VectorXd>& q) const {
  const Robot& robot = *this;
  detail::check_dynamics(robot, ws);
  robot.check_configuration(q, "q");
  detail::crba(robot, ws, q, ws.M);
  ws.llt.compute(ws.M);
  return ws.llt.info() == Eigen::Success;
}

bool Robot::forward_dynamics(DynamicsWorkspace& ws, const Eigen::Ref<const Eigen::VectorXd>& q,
                      const Eigen::Ref<const Eigen::VectorXd>& qd, const Eigen::Ref<const Eigen::VectorXd>& tau,
                      Eigen::Ref<Eigen::VectorXd> qdd) const {
  const Robot& robot = *this;
  detail::check_dynamics(robot, ws);
  robot.check_configuration(q, "q");
  robot.check_configuration(qd, "qd");
  robot.check_configuration(tau, "tau");
  detail::check_size("qdd", robot.dof(), static_cast<long>(qdd.size()));
  detail::crba(robot, ws, q, ws.M);
  ws.llt.compute(ws.M);
  if (ws.llt.info() != Eigen::Success) {
    qdd.setConstant(std::numeric_limits<double>::quiet_NaN());
    return false;
  }
  detail::rnea(robot, ws, q, qd.data(), nullptr, true, ws.tau);
  qdd = tau - ws.tau;
  ws.llt.solveInPlace(qdd);
  return true;
}

}  // namespace directik
