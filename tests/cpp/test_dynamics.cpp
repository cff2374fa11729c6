// Dynamics and rate solutions against independent references: a reference sample
// (tests/data/reference/puma560_dynamics.json, sample 0, copied here), column-by-column RNEA,
// the potential energy and kinetic energy computed from finite differences of link frames.

#include <doctest/doctest.h>

#include <cmath>
#include <vector>

#include "directik/dh.hpp"
#include "directik/dynamics.hpp"
#include "directik/error.hpp"
#include "directik/kinematics.hpp"
#include "directik/rates.hpp"

using namespace directik;

namespace {

Inertia inertia(double m, Vector3 c, Vector3 diag, Vector3 off = Vector3::Zero()) {
  Inertia I;
  I.mass = m;
  I.com = c;
  I.inertia_com << diag.x(), off.x(), off.y(), off.x(), diag.y(), off.z(), off.y(), off.z(), diag.z();
  return I;
}

// PUMA 560 (python/directik/robots/puma560.json): modified DH and the rtb inertias.
Robot puma() {
  const double h = M_PI / 2;
  std::vector<DHRow> rows = {{0, 0, 0.67183, 0, JointType::Revolute},      {0, h, 0, 0, JointType::Revolute},
                             {0.4318, 0, 0.15005, 0, JointType::Revolute}, {0.0203, -h, 0.4318, 0, JointType::Revolute},
                             {0, h, 0, 0, JointType::Revolute},            {0, -h, 0, 0, JointType::Revolute}};
  Transform tail;
  std::vector<Link> links = links_from_dh(rows, DHConvention::Modified, tail);
  std::vector<Inertia> in = {inertia(0.0, {0, 0, 0}, {0, 0, 0.35}),
                             inertia(17.4, {0.068, 0.006, 0.2275}, {0.13, 0.524, 0.539}),
                             inertia(4.8, {0.0, 0.07, 0.0141}, {0.066, 0.0125, 0.086}),
                             inertia(0.82, {0, 0, 0.019}, {0.0018, 0.0018, 0.0013}),
                             inertia(0.34, {0, 0, 0}, {0.0003, 0.0003, 0.0004}),
                             inertia(0.09, {0, 0, 0.032}, {0.00015, 0.00015, 4e-05})};
  return Robot(links, Eigen::VectorXd::Constant(6, -3), Eigen::VectorXd::Constant(6, 3), Transform::identity(), tail,
               Vector3(0, 0, -9.81), in, "puma560");
}

// A 7-joint chain with a prismatic joint, full inertia tensors, a rotated base and odd gravity:
// exercises every branch the bundled robots do not.
Robot odd_chain() {
  const double h = M_PI / 2;
  std::vector<DHRow> rows = {{0, 0, 0.3, 0, JointType::Revolute},      {0.1, -h, 0.05, 0.2, JointType::Revolute},
                             {0.4, 0, 0.1, 0, JointType::Prismatic},   {0.02, h, 0.3, 0, JointType::Revolute},
                             {0, -h, 0.01, 0.1, JointType::Revolute},  {0.05, h, 0, 0, JointType::Revolute},
                             {0, -h, 0.1, 0, JointType::Revolute}};
  Transform tail;
  std::vector<Link> links = links_from_dh(rows, DHConvention::Modified, tail);
  std::vector<Inertia> in;
  for (int i = 0; i < 7; ++i) {
    const double s = 1.0 / (1 + i);
    in.push_back(inertia(3.0 * s, Vector3(0.02 * i, -0.01, 0.05 * s), Vector3(0.05, 0.06, 0.04) * s,
                         Vector3(0.004, -0.003, 0.002) * s));
  }
  Transform base = Transform::rot_x(0.4) * Transform::rot_z(-0.3);
  base.p = Vector3(0.1, -0.2, 0.5);
  return Robot(links, Eigen::VectorXd::Constant(7, -3), Eigen::VectorXd::Constant(7, 3), base,
               tail * Transform::translation(0, 0, 0.08), Vector3(0.5, -1.0, -9.7), in, "odd");
}

Eigen::VectorXd vec(std::initializer_list<double> v) {
  Eigen::VectorXd out(static_cast<Eigen::Index>(v.size()));
  Eigen::Index i = 0;
  for (double x : v) out[i++] = x;
  return out;
}

Eigen::VectorXd sample(int n, double phase) {
  Eigen::VectorXd q(n);
  for (int i = 0; i < n; ++i) q[i] = 0.9 * std::sin(1.7 * i + phase) + 0.1;
  return q;
}

// World-frame COM positions and link rotations.
void com_frames(const Robot& m, const Eigen::VectorXd& q, std::vector<Vector3>& p, std::vector<Matrix3>& R) {
  std::vector<Transform> frames(static_cast<std::size_t>(m.dof()) + 2);
  m.link_frames(q, frames.data());
  p.resize(static_cast<std::size_t>(m.dof()));
  R.resize(static_cast<std::size_t>(m.dof()));
  for (int i = 0; i < m.dof(); ++i) {
    const Transform& T = frames[static_cast<std::size_t>(i) + 1];
    p[static_cast<std::size_t>(i)] = T.R * m.inertias()[static_cast<std::size_t>(i)].com + T.p;
    R[static_cast<std::size_t>(i)] = T.R;
  }
}

double potential(const Robot& m, const Eigen::VectorXd& q) {
  std::vector<Vector3> p;
  std::vector<Matrix3> R;
  com_frames(m, q, p, R);
  double V = 0;
  for (int i = 0; i < m.dof(); ++i) V -= m.inertias()[static_cast<std::size_t>(i)].mass * m.gravity().dot(p[static_cast<std::size_t>(i)]);
  return V;
}

// Kinetic energy from central differences of the COM positions and link rotations along qd.
double kinetic_energy_fd(const Robot& m, const Eigen::VectorXd& q, const Eigen::VectorXd& qd) {
  const double h = 1e-6;
  std::vector<Vector3> pp, pm;
  std::vector<Matrix3> Rp, Rm, R0;
  std::vector<Vector3> p0;
  com_frames(m, q + h * qd, pp, Rp);
  com_frames(m, q - h * qd, pm, Rm);
  com_frames(m, q, p0, R0);
  double T = 0;
  for (std::size_t i = 0; i < static_cast<std::size_t>(m.dof()); ++i) {
    const Inertia& I = m.inertias()[i];
    const Vector3 v = (pp[i] - pm[i]) / (2 * h);
    const Matrix3 W = (Rp[i] - Rm[i]) / (2 * h) * R0[i].transpose();
    const Vector3 w_world(0.5 * (W(2, 1) - W(1, 2)), 0.5 * (W(0, 2) - W(2, 0)), 0.5 * (W(1, 0) - W(0, 1)));
    const Vector3 w = R0[i].transpose() * w_world;
    T += 0.5 * I.mass * v.squaredNorm() + 0.5 * w.dot(I.inertia_com * w);
  }
  return T;
}

}  // namespace

TEST_CASE("RNEA reproduces the PUMA 560 reference sample (rtb, cross-checked with Pinocchio)") {
  const Robot m = puma();
  DynamicsWorkspace ws(m);
  const Eigen::VectorXd q = vec({-0.13683758363330156, -0.7201027206821299, -1.4704810812620726, -1.1891016052448826,
                                 -1.1007407168677807, 0.575957341606439});
  const Eigen::VectorXd qd = vec({0.09828818048020249, 0.2816575786755582, 1.3642979223774745, 1.47313205331135,
                                  -0.5199928281100734, -0.8921390018460917});
  const Eigen::VectorXd qdd = vec({-1.2673109783761858, 1.3790502340629924, 0.6914236243089054, -2.408948454276576,
                                   1.6341453050280004, 2.537409774373546});
  const Eigen::VectorXd tau_ref = vec({-3.359326855059108, 39.384310520977415, 8.148007469912349,
                                       -0.025615096718530267, -0.011533479195107726, 0.00010629427400883757});
  const Eigen::VectorXd g_ref = vec({-1.3701403505618316e-15, 35.644127429365966, 6.977963168832955,
                                     -0.019028014903866484, -0.01075100109948153, 0.0});
  const Eigen::VectorXd c_ref = vec({-0.1726750374235538, -0.0874469191449795, -0.0026944995243733997,
                                     0.0006515284744867806, -0.0012254163352141243, -4.712143342388178e-05});
  Eigen::VectorXd tau(6), g(6), c(6);
  m.inverse_dynamics(ws, q, qd, qdd, tau);
  m.gravity_torque(ws, q, g);
  m.bias(ws, q, qd, c);
  CHECK((tau - tau_ref).cwiseAbs().maxCoeff() < 1e-9);
  CHECK((g - g_ref).cwiseAbs().maxCoeff() < 1e-9);
  CHECK((c - c_ref).cwiseAbs().maxCoeff() < 1e-9);
}

TEST_CASE("CRBA equals column-by-column RNEA and is symmetric positive definite") {
  for (const Robot& m : {puma(), odd_chain()}) {
    const int n = m.dof();
    DynamicsWorkspace ws(m);
    for (double phase : {0.0, 1.3, 2.9}) {
      const Eigen::VectorXd q = sample(n, phase);
      Eigen::MatrixXd M(n, n), M_cols(n, n);
      m.mass_matrix(ws, q, M);
      const Eigen::VectorXd zero = Eigen::VectorXd::Zero(n);
      Eigen::VectorXd g(n), col(n);
      m.gravity_torque(ws, q, g);
      for (int i = 0; i < n; ++i) {
        m.inverse_dynamics(ws, q, zero, Eigen::VectorXd::Unit(n, i), col);
        M_cols.col(i) = col - g;
      }
      CHECK((M - M_cols).cwiseAbs().maxCoeff() < 1e-12);
      CHECK((M - M.transpose()).cwiseAbs().maxCoeff() == 0.0);
      CHECK(Eigen::LLT<Eigen::MatrixXd>(M).info() == Eigen::Success);
    }
  }
}

TEST_CASE("gravity torque is the gradient of the potential energy; M gives the kinetic energy") {
  for (const Robot& m : {puma(), odd_chain()}) {
    const int n = m.dof();
    DynamicsWorkspace ws(m);
    const Eigen::VectorXd q = sample(n, 0.7), qd = sample(n, 2.1);
    Eigen::VectorXd g(n);
    m.gravity_torque(ws, q, g);
    const double h = 1e-6;
    for (int i = 0; i < n; ++i) {
      const Eigen::VectorXd e = Eigen::VectorXd::Unit(n, i) * h;
      const double dV = (potential(m, q + e) - potential(m, q - e)) / (2 * h);
      CHECK(std::abs(dV - g[i]) < 1e-7);
    }
    Eigen::MatrixXd M(n, n);
    m.mass_matrix(ws, q, M);
    CHECK(std::abs(0.5 * qd.dot(M * qd) - kinetic_energy_fd(m, q, qd)) < 1e-8);
  }
}

TEST_CASE("bias: qdᵀ(Ṁ/2 qd − C qd) = 0 (passivity) and forward dynamics inverts RNEA") {
  for (const Robot& m : {puma(), odd_chain()}) {
    const int n = m.dof();
    DynamicsWorkspace ws(m);
    const Eigen::VectorXd q = sample(n, 0.4), qd = sample(n, 1.9), qdd = sample(n, 3.3);
    // d/dt(½ qdᵀ M qd) = qdᵀ(τ − g) at the same state for any qdd: qdᵀ C qd = ½ qdᵀ Ṁ qd.
    const double h = 1e-6;
    Eigen::MatrixXd Mp(n, n), Mm(n, n);
    m.mass_matrix(ws, q + h * qd, Mp);
    m.mass_matrix(ws, q - h * qd, Mm);
    Eigen::VectorXd c(n);
    m.bias(ws, q, qd, c);
    CHECK(std::abs(qd.dot(c) - 0.5 * qd.dot((Mp - Mm) / (2 * h) * qd)) < 1e-7);

    Eigen::VectorXd tau(n), qdd_back(n);
    m.inverse_dynamics(ws, q, qd, qdd, tau);
    REQUIRE(m.forward_dynamics(ws, q, qd, tau, qdd_back));
    CHECK((qdd_back - qdd).cwiseAbs().maxCoeff() < 1e-10);
  }
}

TEST_CASE("dynamics validates input and needs inertias") {
  const Robot m = puma();
  DynamicsWorkspace ws(m);
  Eigen::VectorXd tau(6), q5 = Eigen::VectorXd::Zero(5), q = Eigen::VectorXd::Zero(6);
  CHECK_THROWS_AS(m.inverse_dynamics(ws, q5, q, q, tau), InvalidArgument);
  Eigen::VectorXd qnan = q;
  qnan[2] = std::nan("");
  CHECK_THROWS_AS(m.gravity_torque(ws, qnan, tau), InvalidArgument);
  DynamicsWorkspace small;
  small.resize(5);
  CHECK_THROWS_AS(m.gravity_torque(small, q, tau), InvalidArgument);
  const Robot bare(m.links(), m.lower(), m.upper());
  DynamicsWorkspace wb(bare);
  CHECK_THROWS_AS(bare.gravity_torque(wb, q, tau), MissingData);
}

TEST_CASE("rate solutions meet their constraints; singular configurations are reported") {
  const Robot m = odd_chain();
  const int n = m.dof();
  RateWorkspace ws(m);
  const Eigen::VectorXd q = sample(n, 0.4), qd = sample(n, 1.9);
  Eigen::VectorXd xdd(6);
  xdd << 0.3, -0.2, 0.5, 0.1, -0.4, 0.2;
  Eigen::VectorXd tau(n), qdd(n);
  RateInfo info = min_joint_torque(m, ws, q, qd, xdd, 0.0, tau, qdd);
  REQUIRE(info.status == RateStatus::Ok);
  CHECK(info.rank == 6);
  // τ through forward dynamics, then J q̈ + J̇q̇, must give ẍ back.
  DynamicsWorkspace dws(m);
  Eigen::VectorXd qdd_fd(n);
  REQUIRE(m.forward_dynamics(dws, q, qd, tau, qdd_fd));
  CHECK((qdd_fd - qdd).cwiseAbs().maxCoeff() < 1e-9);
  Matrix6Xd J(6, n);
  m.jacobian(q, J);
  CHECK((J * qdd_fd + m.jdot_qd(q, qd) - xdd).cwiseAbs().maxCoeff() < 1e-9);

  // PUMA wrist singularity (q5 = 0): undamped reports it, damped returns finite values.
  const Robot p = puma();
  RateWorkspace wp(p);
  Eigen::VectorXd qs(6), out(6);
  qs << 0.2, -0.5, 0.3, 0.4, 0.0, 0.1;
  Eigen::VectorXd xd(6);
  xd << 0.1, 0.2, -0.1, 0.3, -0.2, 0.1;
  info = min_joint_speed(p, wp, qs, xd, 0.0, out);
  CHECK(info.status == RateStatus::SingularJacobian);
  CHECK(info.rank == 5);
  CHECK(info.sigma_min < 1e-12);
  CHECK(std::isnan(out[0]));
  info = min_joint_speed(p, wp, qs, xd, 1e-3, out);
  CHECK(info.status == RateStatus::Ok);
  CHECK(out.allFinite());
  CHECK_THROWS_AS(min_joint_speed(p, wp, qs, xd, -1.0, out), InvalidArgument);
  CHECK_THROWS_AS(min_joint_speed(p, wp, qs, Eigen::VectorXd::Zero(5), 0.0, out), InvalidArgument);
}

#ifdef DIRECTIK_NO_MALLOC_CHECKS
TEST_CASE("dynamics and rate solutions allocate nothing after the workspace") {
  const Robot m = odd_chain();
  const int n = m.dof();
  DynamicsWorkspace ws(m);
  RateWorkspace rw(m);
  const Eigen::VectorXd q = sample(n, 0.4), qd = sample(n, 1.9);
  Eigen::VectorXd tau(n), qdd(n), out(n);
  Eigen::MatrixXd M(n, n);
  Eigen::VectorXd x6 = Eigen::VectorXd::Constant(6, 0.1), x3 = Eigen::VectorXd::Constant(3, 0.1);
  Eigen::internal::set_is_malloc_allowed(false);
  m.inverse_dynamics(ws, q, qd, qd, tau);
  m.mass_matrix(ws, q, M);
  m.forward_dynamics(ws, q, qd, tau, qdd);
  // Undamped calls take the QR route where the task is well conditioned, damped ones the SVD.
  for (double damping : {0.0, 1e-3}) {
    for (const Eigen::VectorXd* x : {&x6, &x3}) {
      min_joint_speed(m, rw, q, *x, damping, out);
      min_kinetic_energy(m, rw, q, *x, damping, out);
      min_joint_acceleration(m, rw, q, qd, *x, damping, out);
      min_joint_torque(m, rw, q, qd, *x, damping, tau, qdd);
    }
  }
  Eigen::internal::set_is_malloc_allowed(true);
  CHECK(out.allFinite());
}
#endif
