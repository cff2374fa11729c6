// Proves hot paths allocate nothing. Meaningful in the build configured with
// -DDIRECTIK_NO_MALLOC_CHECKS=ON (EIGEN_RUNTIME_NO_MALLOC), where Eigen asserts on any heap
// allocation while allocation is switched off; scripts/test.sh runs that build.

#include <doctest/doctest.h>

#include "directik/dh.hpp"
#include "directik/kinematics.hpp"
#include "directik/search.hpp"

using namespace directik;

#ifdef EIGEN_RUNTIME_NO_MALLOC

namespace {
Model panda_like() {
  const double h = M_PI / 2;
  std::vector<DHRow> rows = {{0, 0, 0.333, 0},     {0, -h, 0, 0},          {0, h, 0.316, 0},
                             {0.0825, h, 0, 0},    {-0.0825, -h, 0.384, 0}, {0, h, 0, 0},
                             {0.088, h, 0, 0}};
  return model_from_dh(rows, DHConvention::Modified, Eigen::VectorXd::Constant(7, -3), Eigen::VectorXd::Constant(7, 3));
}
}  // namespace

TEST_CASE("forward kinematics, link frames, Jacobian and Jdot*qd allocate nothing") {
  const Model m = panda_like();
  Eigen::VectorXd q = Eigen::VectorXd::LinSpaced(7, -1.0, 1.0), qd = Eigen::VectorXd::Constant(7, 0.5);
  Matrix6Xd J(6, 7);
  std::vector<Transform> frames(9);
  Eigen::internal::set_is_malloc_allowed(false);
  const Transform T = forward_kinematics(m, q);
  link_frames(m, q, frames.data());
  jacobian(m, q, J);
  const Vector6 a = jdot_qd(m, q, qd);
  Eigen::internal::set_is_malloc_allowed(true);
  CHECK(T.p.allFinite());
  CHECK(J.allFinite());
  CHECK(a.allFinite());
}

TEST_CASE("the direct-search solve loop allocates nothing, for every pattern and decision") {
  auto m = std::make_shared<const Model>(panda_like());
  Eigen::VectorXd q_true(7);
  q_true << 0.3, -0.5, 0.4, -1.8, 0.2, 1.2, -0.6;
  const Transform target = forward_kinematics(*m, q_true);
  const Eigen::VectorXd seed = m->mid_configuration();
  for (Pattern pattern : {Pattern::Simple, Pattern::Factorial, Pattern::Exhaustive, Pattern::ExactCoordinate}) {
    for (Decision decision : {Decision::SteepestDescent, Decision::Opportunistic, Decision::PatternMove}) {
      SolverOptions options;
      options.pattern = pattern;
      options.decision = decision;
      options.max_evaluations = 20000;
      options.restarts = 3;
      Solver solver(m, options);
      SolveResult result;
      result.q.resize(7);
      result.step.resize(7);
      Eigen::internal::set_is_malloc_allowed(false);
      solver.solve(target, seed, result);
      Eigen::internal::set_is_malloc_allowed(true);
      CHECK(result.q.allFinite());
      CHECK(result.evaluations > 0);
    }
  }
}

#else

TEST_CASE("no-malloc checks need -DDIRECTIK_NO_MALLOC_CHECKS=ON" * doctest::skip()) {}

#endif
