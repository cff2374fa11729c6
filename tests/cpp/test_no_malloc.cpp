// Proves hot paths allocate nothing. Meaningful in the build configured with
// -DDIRECTIK_NO_MALLOC_CHECKS=ON (EIGEN_RUNTIME_NO_MALLOC), where Eigen asserts on any heap
// allocation while allocation is switched off; scripts/test.sh runs that build (RelWithDebInfo,
// so with -DNDEBUG: tests/cpp/eigen_assert_throws.hpp keeps that assertion live, and the
// negative control below proves it fires).

#include <doctest/doctest.h>

#include <stdexcept>
#include <string>

#include "directik/collision.hpp"
#include "directik/dh.hpp"
#include "directik/kinematics.hpp"
#include "directik/search.hpp"
#include "test_models.hpp"

using namespace directik;

#ifdef EIGEN_RUNTIME_NO_MALLOC

namespace {
Robot panda_like() {
  const double h = M_PI / 2;
  std::vector<DHRow> rows = {{0, 0, 0.333, 0},     {0, -h, 0, 0},          {0, h, 0.316, 0},
                             {0.0825, h, 0, 0},    {-0.0825, -h, 0.384, 0}, {0, h, 0, 0},
                             {0.088, h, 0, 0}};
  return Robot::from_modified_dh(rows, Eigen::VectorXd::Constant(7, -3), Eigen::VectorXd::Constant(7, 3));
}

/// Forbids Eigen heap allocation for its lifetime; allowed again even when a check throws.
struct ForbidEigenMalloc {
  ForbidEigenMalloc() { Eigen::internal::set_is_malloc_allowed(false); }
  ~ForbidEigenMalloc() { Eigen::internal::set_is_malloc_allowed(true); }
  ForbidEigenMalloc(const ForbidEigenMalloc&) = delete;
  ForbidEigenMalloc& operator=(const ForbidEigenMalloc&) = delete;
};

/// Runs f with Eigen allocation forbidden; returns the failed check's message, or "" if none fired.
template <typename F>
std::string forbidden_allocation_message(F&& f) {
  ForbidEigenMalloc forbid;
  try {
    f();
  } catch (const std::logic_error& e) {  // the throwing eigen_assert of this build
    return e.what();
  }
  return "";
}
}  // namespace

TEST_CASE("negative control: an Eigen heap allocation while allocation is forbidden is caught") {
  // Without a live eigen_assert (plain assert under -DNDEBUG) nothing fires and these fail.
  const std::string direct = forbidden_allocation_message([] {
    Eigen::VectorXd v = Eigen::VectorXd::LinSpaced(64, 0.0, 1.0);  // 512 bytes from the heap
    volatile double sink = v.sum();
    (void)sink;
  });
  CHECK(direct.find("heap allocation is forbidden") != std::string::npos);

  // The mistake the guard exists for: a product assigned without .noalias() evaluates into a
  // hidden dynamic-size temporary, although every named matrix was allocated beforehand.
  Eigen::MatrixXd A = Eigen::MatrixXd::Random(6, 7), B = Eigen::MatrixXd::Random(7, 6), C(6, 6);
  const std::string hidden = forbidden_allocation_message([&] { C = A * B; });
  CHECK(hidden.find("heap allocation is forbidden") != std::string::npos);
  // ... and the same product written for a preallocated destination passes the check.
  CHECK(forbidden_allocation_message([&] { C.noalias() = A * B; }).empty());
  CHECK(C.isApprox(Eigen::MatrixXd(A * B)));
}

TEST_CASE("forward kinematics, link frames, Jacobian and Jdot*qd allocate nothing") {
  const Robot m = panda_like();
  Eigen::VectorXd q = Eigen::VectorXd::LinSpaced(7, -1.0, 1.0), qd = Eigen::VectorXd::Constant(7, 0.5);
  Matrix6Xd J(6, 7);
  std::vector<Transform> frames(9);
  Transform T;
  Vector6 a;
  CHECK(forbidden_allocation_message([&] {
          T = m.fk(q);
          m.link_frames(q, frames.data());
          m.jacobian(q, J);
          a = m.jdot_qd(q, qd);
        }) == "");
  CHECK(T.p.allFinite());
  CHECK(J.allFinite());
  CHECK(a.allFinite());
}

TEST_CASE("the direct-search solve loop allocates nothing, for every pattern and decision") {
  auto m = std::make_shared<const Robot>(panda_like());
  Eigen::VectorXd q_true(7);
  q_true << 0.3, -0.5, 0.4, -1.8, 0.2, 1.2, -0.6;
  const Transform target = m->fk(q_true);
  const Eigen::VectorXd seed = m->mid_configuration();
  for (Pattern pattern : {Pattern::Simple, Pattern::Factorial, Pattern::Exhaustive, Pattern::ExactCoordinate}) {
    for (Decision decision : {Decision::SteepestDescent, Decision::Opportunistic, Decision::PatternMove}) {
      SolverOptions options;
      options.pattern = pattern;
      options.decision = decision;
      options.max_evaluations = 20000;
      options.max_restarts = 3;
      Solver solver(m, options);
      SolveResult result;
      result.q.resize(7);
      result.step.resize(7);
      CHECK(forbidden_allocation_message([&] { solver.solve(target, seed, result); }) == "");
      CHECK(result.q.allFinite());
      CHECK(result.evaluations > 0);
    }
  }
}

namespace {
/// Each scenario solved from the mid-point under the check: nothing allocated, and its path ran.
void check_scenarios(const std::shared_ptr<const Robot>& m, const std::vector<test::SearchScenario>& scenarios) {
  const Eigen::VectorXd seed = m->mid_configuration();
  SolveResult result;
  result.q.resize(m->dof());
  result.step.resize(m->dof());
  for (const test::SearchScenario& scenario : scenarios) {
    INFO(scenario.name);
    Solver solver(m, scenario.options);
    const Eigen::VectorXd& start = scenario.seed.size() > 0 ? scenario.seed : seed;
    CHECK(forbidden_allocation_message([&] { solver.solve(scenario.task, start, result); }) == "");
    if (scenario.must_succeed) CHECK(result.success);
    CHECK(scenario.ran(result));  // the path ran under the check
  }
}
}  // namespace

TEST_CASE("the SEARCH steps, partial tasks, annealing and objectives allocate nothing either") {
  auto m = std::make_shared<const Robot>(panda_like());
  Eigen::VectorXd q_true(7);
  q_true << 0.3, -0.5, 0.4, -1.8, 0.2, 1.2, -0.6;
  check_scenarios(m, test::search_scenarios(*m, m->fk(q_true)));
}

TEST_CASE("the collision-aware solve (a far scene, with an objective, a blocked target) allocates nothing") {
  auto m = std::make_shared<const Robot>(test::collision_arm(panda_like()));
  Eigen::VectorXd q_true(7);
  q_true << 0.3, -0.5, 0.4, -1.8, 0.2, 1.2, -0.6;
  check_scenarios(m, test::collision_scenarios(m->fk(q_true)));
  Eigen::VectorXd q_image(7);  // joints 1 and 3 far enough from 0 that the shoulder image is within the limits
  q_image << 0.7, 0.4, -0.9, -1.6, 0.3, 1.2, -0.6;
  check_scenarios(m, test::constraint_image_scenarios(*m, q_image));
  // A 6-joint arm: the blocked target's restarts are drawn away from the infeasible end points.
  auto six = std::make_shared<const Robot>(test::collision_arm(*test::puma()));
  const Eigen::VectorXd q6 = (Eigen::VectorXd(6) << 0.4, -0.7, 0.9, 0.5, 1.1, -0.6).finished();
  check_scenarios(six, test::collision_scenarios(six->fk(q6)));
}

TEST_CASE("Robot::distance and in_collision (self and scene, any cap) allocate nothing") {
  const Robot robot = test::collision_arm(panda_like());
  CollisionWorkspace ws(robot);
  const Scene scene = test::collision_scene();
  Eigen::VectorXd q = Eigen::VectorXd::LinSpaced(7, -1.0, 1.0);
  double sum = 0.0;
  bool hit = false;
  CHECK(forbidden_allocation_message([&] {
          for (int k = 0; k < 20; ++k) {
            q[k % 7] += 0.3;
            sum += robot.distance(q, &scene, true, ws);
            sum += robot.distance(q, nullptr, true, ws, 0.01);
            hit = hit || robot.in_collision(q, &scene, false, 0.02, ws);
          }
        }) == "");
  CHECK(std::isfinite(sum));
  (void)hit;
}

TEST_CASE("signed distances (closed forms, GJK, EPA, separating axes) allocate nothing") {
  // Apart and overlapping placements of every pair, so that each algorithm runs.
  std::vector<Shape> shapes;
  for (double x : {0.0, 2.0}) {
    shapes.push_back(Sphere(Vector3(x, 0.1, 0), 0.3));
    shapes.push_back(Capsule(Vector3(x - 0.5, 0, 0.2), Vector3(x + 0.4, 0.3, 0.1), 0.15));
    shapes.push_back(Cylinder(Transform::translation(x, 0, 0) * Transform::rot_x(0.4), 0.25, 0.4));
    shapes.push_back(Box(Transform::translation(x + 0.1, 0.05, 0) * Transform::rot_z(0.3), Vector3(0.3, 0.2, 0.4)));
  }
  shapes.push_back(HalfSpace(Vector3(0.2, 0.1, 1.0), -0.3));
  const Scene scene(shapes);
  double sum = 0.0;
  CHECK(forbidden_allocation_message([&] {
          for (const Shape& a : shapes) {
            for (const Shape& b : shapes) sum += signed_distance(a, b);
            sum += scene.distance(transformed(Transform::rot_z(0.2), a));
          }
        }) == "");
  CHECK(!std::isnan(sum));
}

#else

TEST_CASE("no-malloc checks need -DDIRECTIK_NO_MALLOC_CHECKS=ON" * doctest::skip()) {}

#endif
