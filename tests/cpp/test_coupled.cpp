// Coupled (mimic) joints: a link moving by theta = m q[c] + b against hand-built equivalents: an
// uncoupled chain whose fixed transforms absorb the coupling (m = -1: RotZ(-q + b) =
// RotZ(b) RotX(pi) RotZ(q) RotX(pi)), and the uncoupled chain of the same links evaluated at the
// link values (Jacobian columns and torques summed with the multipliers, M = A^T M_theta A).

#include <doctest/doctest.h>

#include <cmath>
#include <random>
#include <string>

#include "directik/dh.hpp"
#include "directik/dynamics.hpp"
#include "directik/error.hpp"
#include "directik/kinematics.hpp"
#include "directik/robot.hpp"
#include "directik/search.hpp"
#include "directik/task.hpp"

using namespace directik;

namespace {

Transform rot_x(double a) {
  Transform T = Transform::identity();
  T.R << 1, 0, 0, 0, std::cos(a), -std::sin(a), 0, std::sin(a), std::cos(a);
  return T;
}

Transform rot_z(double a) {
  Transform T = Transform::identity();
  T.R << std::cos(a), -std::sin(a), 0, std::sin(a), std::cos(a), 0, 0, 0, 1;
  return T;
}

std::vector<Link> chain_links() {
  const std::vector<DHRow> rows = {{0.0, 0.0, 0.3, 0.0, JointType::Revolute},
                                   {0.2, 0.5, 0.1, 0.2, JointType::Revolute},
                                   {0.1, -0.7, 0.05, 0.0, JointType::Prismatic},
                                   {0.15, 0.4, 0.0, -0.3, JointType::Revolute}};
  Transform tail;
  return links_from_dh(rows, DHConvention::Modified, tail);
}

std::vector<Inertia> inertias(std::size_t n) {
  std::vector<Inertia> out(n);
  for (std::size_t i = 0; i < n; ++i) {
    out[i].mass = 1.0 + 0.3 * static_cast<double>(i);
    out[i].com = Vector3(0.02, -0.01 * static_cast<double>(i), 0.05);
    out[i].inertia_com = Matrix3::Identity() * (0.02 + 0.01 * static_cast<double>(i));
    out[i].inertia_com(0, 1) = out[i].inertia_com(1, 0) = 0.001;
  }
  return out;
}

const Transform kTool = [] {
  Transform T = Transform::identity();
  T.p = Vector3(0.0, 0.05, 0.1);
  return T;
}();

}  // namespace

TEST_CASE("coupled: a link with multiplier -1 and an offset equals the chain with the coupling in its transforms") {
  // Link 2 follows its own coordinate reversed and offset: theta_2 = -q_2 + b.
  const double b = 0.35;
  std::vector<Link> links = chain_links();
  const std::vector<Coupling> couplings = {{0, 1, 0}, {1, -1, b}, {2, 1, 0}, {3, 1, 0}};
  const Robot coupled(links, couplings, {}, Eigen::VectorXd::Constant(4, -2), Eigen::VectorXd::Constant(4, 2),
                      Transform::identity(), kTool);
  CHECK(coupled.coupled());
  CHECK(coupled.dof() == 4);
  std::vector<Link> flipped = links;
  flipped[1].fixed = links[1].fixed * rot_z(b) * rot_x(M_PI);
  flipped[2].fixed = rot_x(M_PI) * links[2].fixed;
  const Robot hand(flipped, Eigen::VectorXd::Constant(4, -2), Eigen::VectorXd::Constant(4, 2), Transform::identity(),
                   kTool);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-2, 2);
  for (int k = 0; k < 20; ++k) {
    const Eigen::Vector4d q(u(rng), u(rng), 0.2 * u(rng), u(rng));
    CHECK((coupled.fk(q).matrix() - hand.fk(q).matrix()).cwiseAbs().maxCoeff() < 1e-14);
    Matrix6Xd Jc(6, 4), Jh(6, 4);
    coupled.jacobian(q, Jc);
    hand.jacobian(q, Jh);
    CHECK((Jc - Jh).cwiseAbs().maxCoeff() < 1e-14);
  }
}

TEST_CASE("coupled: one coordinate driving two links is the link chain at theta = A q + b") {
  // Coordinates: 0 drives links 1 and 2 (m = 1 and m = -0.5, b = 0.2); 1 drives link 3, 2 drives link 4 (m = 2).
  const std::vector<Link> links = chain_links();
  const std::vector<Coupling> couplings = {{0, 1, 0}, {0, -0.5, 0.2}, {1, 1, 0}, {2, 2, 0.1}};
  const Robot coupled(links, couplings, {"a", "b", "c"}, Eigen::Vector3d(-1, -0.1, -1), Eigen::Vector3d(1, 0.2, 1),
                      Transform::identity(), kTool, Vector3(0, 0, -9.81), inertias(4));
  const Robot plain(links, Eigen::VectorXd::Constant(4, -5), Eigen::VectorXd::Constant(4, 5), Transform::identity(),
                    kTool, Vector3(0, 0, -9.81), inertias(4));
  REQUIRE(coupled.dof() == 3);
  CHECK(coupled.coordinate_names() == std::vector<std::string>{"a", "b", "c"});
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(4, 3);
  A(0, 0) = 1;
  A(1, 0) = -0.5;
  A(2, 1) = 1;
  A(3, 2) = 2;
  const Eigen::Vector4d b(0, 0.2, 0, 0.1);
  DynamicsWorkspace wc(coupled), wp(plain);
  std::mt19937 rng(8);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int k = 0; k < 10; ++k) {
    const Eigen::Vector3d q(u(rng), 0.1 * u(rng), u(rng)), qd(u(rng), u(rng), u(rng)), qdd(u(rng), u(rng), u(rng));
    const Eigen::Vector4d theta = A * q + b, theta_d = A * qd, theta_dd = A * qdd;
    CHECK((coupled.fk(q).matrix() - plain.fk(theta).matrix()).cwiseAbs().maxCoeff() == 0.0);
    Matrix6Xd Jc(6, 3), Jp(6, 4);
    coupled.jacobian(q, Jc);
    plain.jacobian(theta, Jp);
    CHECK((Jc - Jp * A).cwiseAbs().maxCoeff() < 1e-14);
    CHECK((coupled.jdot_qd(q, qd) - plain.jdot_qd(theta, theta_d)).cwiseAbs().maxCoeff() < 1e-13);
    std::vector<Transform> frames(6);
    coupled.link_frames(q, frames.data());  // one frame per link: links().size() + 2 entries
    CHECK((frames[5].matrix() - plain.fk(theta).matrix()).cwiseAbs().maxCoeff() == 0.0);
    Eigen::VectorXd tc(3), tp(4);
    coupled.inverse_dynamics(wc, q, qd, qdd, tc);
    plain.inverse_dynamics(wp, theta, theta_d, theta_dd, tp);
    CHECK((tc - A.transpose() * tp).cwiseAbs().maxCoeff() < 1e-12);
    Eigen::MatrixXd Mc(3, 3), Mp(4, 4);
    coupled.mass_matrix(wc, q, Mc);
    plain.mass_matrix(wp, theta, Mp);
    CHECK((Mc - A.transpose() * Mp * A).cwiseAbs().maxCoeff() < 1e-12);
    // Forward dynamics inverts the coupled inverse dynamics.
    Eigen::VectorXd back(3);
    REQUIRE(coupled.forward_dynamics(wc, q, qd, tc, back));
    CHECK((back - qdd).cwiseAbs().maxCoeff() < 1e-9);
  }
  // A workspace of the uncoupled robot does not fit the coupled one.
  DynamicsWorkspace wrong;
  wrong.resize(3);
  Eigen::VectorXd g(3);
  CHECK_THROWS_AS(coupled.gravity_torque(wrong, Eigen::Vector3d::Zero(), g), InvalidArgument);
  // Its value-only search has no objective refinement.
  SolverOptions distance;
  distance.objective = Objective::Distance;
  CHECK_THROWS_WITH_AS(Solver(coupled, distance), doctest::Contains("objective: expected First for a robot with a "
                                                                    "coordinate that drives several links"),
                       InvalidArgument);
}

TEST_CASE("coupled: a coordinate driving two links is searched by values, and q read back through FK meets the target") {
  const std::vector<Link> links = chain_links();
  const auto robot = std::make_shared<const Robot>(links, std::vector<Coupling>{{0, 1, 0}, {0, -0.5, 0.2}, {1, 1, 0}, {2, 2, 0.1}},
                                                   std::vector<std::string>{}, Eigen::Vector3d(-1, -0.1, -1),
                                                   Eigen::Vector3d(1, 0.2, 1), Transform::identity(), kTool);
  SolverOptions o;
  o.max_time = INFINITY;
  o.max_evaluations = 2000000;
  Solver solver(robot, o);
  std::mt19937 rng(10);
  std::uniform_real_distribution<double> u(0, 1);
  int solved = 0;
  for (int k = 0; k < 10; ++k) {
    Eigen::Vector3d q;
    for (int i = 0; i < 3; ++i) q[i] = robot->lower()[i] + u(rng) * (robot->upper()[i] - robot->lower()[i]);
    // A 3-coordinate robot meets a position task (a full pose is 6 constraints).
    const Task task = Task::position(robot->fk(q).p);
    const SolveResult r = solver.solve(task, robot->mid_configuration());
    CHECK(robot->within_limits(r.q));
    // success means every component within the tolerance (1e-6), read back here from the returned q
    if (r.success && (robot->fk(r.q).p - robot->fk(q).p).cwiseAbs().maxCoeff() < 1e-6) ++solved;
  }
  CHECK(solved == 10);
}

TEST_CASE("coupled: the solver searches a robot whose coordinates each drive one link, and maps q back") {
  const std::vector<Link> links = chain_links();
  const std::vector<Coupling> couplings = {{0, 1, 0}, {1, -0.5, 0.2}, {2, 1, 0}, {3, 2, -0.1}};
  const auto robot = std::make_shared<const Robot>(links, couplings, std::vector<std::string>{},
                                                   Eigen::Vector4d(-1, -1.5, -0.1, -0.7), Eigen::Vector4d(1, 1.2, 0.2, 0.8),
                                                   Transform::identity(), kTool);
  SolverOptions o;
  o.max_time = INFINITY;
  o.max_evaluations = 2000000;
  Solver solver(robot, o);
  std::mt19937 rng(9);
  std::uniform_real_distribution<double> u(0, 1);
  int solved = 0;
  for (int k = 0; k < 10; ++k) {
    Eigen::Vector4d q;
    for (int i = 0; i < 4; ++i) q[i] = robot->lower()[i] + u(rng) * (robot->upper()[i] - robot->lower()[i]);
    const Transform target = robot->fk(q);
    const SolveResult r = solver.solve(target);
    CHECK(robot->within_limits(r.q));
    const PoseError e = Task::pose(target).errors(robot->fk(r.q));  // success read back from the returned q
    if (r.success && e.position < 1e-6 && e.orientation < 1e-6) ++solved;
  }
  CHECK(solved == 10);
}

TEST_CASE("coupled: bad couplings are refused naming the link") {
  const std::vector<Link> links = chain_links();
  const Eigen::VectorXd lo = Eigen::VectorXd::Constant(4, -1), hi = Eigen::VectorXd::Constant(4, 1);
  CHECK_THROWS_WITH_AS(Robot(links, {{0, 1, 0}, {1, 0, 0}, {2, 1, 0}, {3, 1, 0}}, {}, lo, hi),
                       doctest::Contains("coupling of link 2 (joint 'q2'): expected a finite non-zero multiplier, got 0"),
                       InvalidArgument);
  CHECK_THROWS_WITH_AS(Robot(links, {{0, 1, 0}, {1, 1, 0}, {0, 1, 0}, {3, 1, 0}}, {}, lo, hi),
                       doctest::Contains("coupling of link 3 (joint 'q3'): expected the joint type of link 1"),
                       InvalidArgument);
  CHECK_THROWS_WITH_AS(Robot(links, {{0, 1, 0}, {1, 1, 0}}, {}, lo, hi), doctest::Contains("couplings"), InvalidArgument);
  CHECK_THROWS_WITH_AS(Robot(links, {{0, 1, 0}, {1, 1, NAN}, {2, 1, 0}, {3, 1, 0}}, {}, lo, hi),
                       doctest::Contains("expected a finite offset"), InvalidArgument);
  // Identity couplings are the uncoupled robot.
  CHECK_FALSE(Robot(links, {{0, 1, 0}, {1, 1, 0}, {2, 1, 0}, {3, 1, 0}}, {}, lo, hi).coupled());
}
