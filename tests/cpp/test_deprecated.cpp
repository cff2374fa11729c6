// Names kept for one release after a rename: each old spelling still compiles (with a
// deprecation warning, silenced here) and does exactly what the new name does.

#include <doctest/doctest.h>

#include "directik/dynamics.hpp"
#include "directik/kinematics.hpp"
#include "directik/dh.hpp"
#include "directik/model_file.hpp"
#include "directik/model.hpp"
#include "directik/rates.hpp"
#include "directik/search.hpp"
#include "test_models.hpp"

#if defined(__GNUC__)
#pragma GCC diagnostic ignored "-Wdeprecated-declarations"
#endif

using namespace directik;

TEST_CASE("deprecated: directik::Model is directik::Robot, the free functions are the methods") {
  static_assert(std::is_same_v<Model, Robot>);
  const auto puma = test::puma();
  const Model& m = *puma;
  const Eigen::VectorXd q = Eigen::VectorXd::LinSpaced(6, -0.7, 0.9), qd = Eigen::VectorXd::Constant(6, 0.3);
  CHECK(forward_kinematics(m, q).matrix() == m.fk(q).matrix());
  Matrix6Xd J1(6, 6), J2(6, 6);
  jacobian(m, q, J1);
  m.jacobian(q, J2);
  CHECK(J1 == J2);
  CHECK(jdot_qd(m, q, qd) == m.jdot_qd(q, qd));
  std::vector<Transform> f1(8), f2(8);
  link_frames(m, q, f1.data());
  m.link_frames(q, f2.data());
  CHECK(f1[7].matrix() == f2[7].matrix());
}

TEST_CASE("deprecated: SolverOptions::error and ::restarts set error_function and max_restarts") {
  SolverOptions o;
  o.error = ErrorFunction::SumXYZAngles;
  o.restarts = 3;
  o.pattern = Pattern::Simple;
  const Solver solver(test::puma(), o);
  CHECK(solver.options().error_function == ErrorFunction::SumXYZAngles);
  CHECK(solver.options().max_restarts == 3);
  CHECK_FALSE(solver.options().error.has_value());
  // Negative control: left unset, the old names change nothing.
  const Solver plain(test::puma(), SolverOptions{});
  CHECK(plain.options().error_function == ErrorFunction::Squared);
  CHECK(plain.options().max_restarts == SolverOptions{}.max_restarts);
}

TEST_CASE("deprecated: RateStatus::Singular is RateStatus::SingularJacobian") {
  CHECK(RateStatus::Singular == RateStatus::SingularJacobian);
  CHECK(RateStatus::Singular != RateStatus::Ok);
}

TEST_CASE("deprecated: model_from_dh, Solver::model() and ModelFile::model() are the new loaders and accessors") {
  const double h = M_PI / 2;
  const std::vector<DHRow> rows = {{0, 0, 0.3, 0, JointType::Revolute}, {0.4, h, 0, 0.2, JointType::Revolute},
                                   {0.3, 0, 0.1, 0, JointType::Prismatic}};
  const Eigen::VectorXd lo = Eigen::VectorXd::Constant(3, -2), hi = Eigen::VectorXd::Constant(3, 2);
  const Eigen::VectorXd q(Eigen::Vector3d(0.3, -0.4, 0.2));
  for (DHConvention c : {DHConvention::Modified, DHConvention::Standard}) {
    const Robot old_way = model_from_dh(rows, c, lo, hi);
    const Robot new_way = c == DHConvention::Modified ? Robot::from_modified_dh(rows, lo, hi) : Robot::from_standard_dh(rows, lo, hi);
    CHECK(old_way.fk(q).matrix() == new_way.fk(q).matrix());
  }
  // Negative control: the two conventions do differ on this table.
  CHECK(Robot::from_modified_dh(rows, lo, hi).fk(q).matrix() != Robot::from_standard_dh(rows, lo, hi).fk(q).matrix());
  const auto puma = test::puma();
  const Solver solver(puma);
  CHECK(&solver.model() == &solver.robot());
  const ModelFile file = read_model_file(std::string(DIRECTIK_TEST_DATA) + "/../../python/directik/robots/puma560.json");
  CHECK(file.model().fk(Eigen::VectorXd::Zero(6)).matrix() == file.robot().fk(Eigen::VectorXd::Zero(6)).matrix());
}
