// Counts every global operator new while the hot paths run: no std::vector/std::string (or
// other operator-new) allocation in FK, the Jacobian, J̇q̇, the solve loop, dynamics and the
// rate solutions once their workspaces exist. Eigen allocates through malloc, not operator new:
// that half is proven by the EIGEN_RUNTIME_NO_MALLOC tests (test_no_malloc.cpp,
// test_dynamics.cpp) in the DIRECTIK_NO_MALLOC_CHECKS build. Not built under AddressSanitizer,
// which owns operator new itself.

#include <doctest/doctest.h>

#if !defined(__SANITIZE_ADDRESS__)

#include <atomic>
#include <cmath>
#include <cstdlib>
#include <new>

#include "directik/collision.hpp"
#include "directik/dh.hpp"
#include "directik/dynamics.hpp"
#include "directik/kinematics.hpp"
#include "directik/rates.hpp"
#include "directik/search.hpp"
#include "directik/task.hpp"
#include "test_models.hpp"

namespace {
std::atomic<bool> counting{false};
std::atomic<long> allocations{0};

void* counted_alloc(std::size_t size) {
  if (counting.load(std::memory_order_relaxed)) allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(size ? size : 1)) return p;
  throw std::bad_alloc();
}

struct CountAllocations {
  CountAllocations() {
    allocations = 0;
    counting = true;
  }
  ~CountAllocations() { counting = false; }
};
}  // namespace

void* operator new(std::size_t size) { return counted_alloc(size); }
void* operator new[](std::size_t size) { return counted_alloc(size); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }

using namespace directik;

namespace {
Robot arm7() {
  const double h = M_PI / 2;
  std::vector<DHRow> rows = {{0, 0, 0.333, 0},  {0, -h, 0, 0},           {0, h, 0.316, 0},   {0.0825, h, 0, 0},
                             {-0.0825, -h, 0.384, 0}, {0, h, 0, 0}, {0.088, h, 0.1, 0, JointType::Prismatic}};
  std::vector<Inertia> inertias(7);
  for (int i = 0; i < 7; ++i) {
    inertias[static_cast<std::size_t>(i)].mass = 1.0 + i;
    inertias[static_cast<std::size_t>(i)].com = Vector3(0.01 * i, -0.02, 0.05);
    inertias[static_cast<std::size_t>(i)].inertia_com = Matrix3::Identity() * 0.01 * (i + 1);
  }
  return Robot::from_modified_dh(rows, Eigen::VectorXd::Constant(7, -2.5),
                       Eigen::VectorXd::Constant(7, 2.5), Transform::identity(), Transform::identity(),
                       Vector3(0, 0, -9.81), inertias);
}
}  // namespace

namespace {
/// Each scenario solved from seed with the counter on: no allocation, and its path ran.
void solve_without_allocation(const std::shared_ptr<const Robot>& m, const std::vector<test::SearchScenario>& scenarios,
                              const Eigen::VectorXd& seed, SolveResult& result) {
  for (const test::SearchScenario& scenario : scenarios) {
    INFO(scenario.name);
    Solver s(m, scenario.options);
    {
      CountAllocations guard;
      s.solve(scenario.task, scenario.seed.size() > 0 ? scenario.seed : seed, result);
    }
    CHECK(allocations == 0);
    if (scenario.must_succeed) CHECK(result.success);
    CHECK(scenario.ran(result));
  }
}
}  // namespace

TEST_CASE("hot paths make no heap allocation (global operator new counted)") {
  auto m = std::make_shared<const Robot>(arm7());
  const int n = m->dof();
  Eigen::VectorXd q(n), qd = Eigen::VectorXd::Constant(n, 0.7), tau(n), qdd(n), out(n);
  q << 0.3, -0.5, 0.4, -1.8, 0.2, 1.2, 0.2;
  Matrix6Xd J(6, n);
  Eigen::MatrixXd M(n, n);
  std::vector<Transform> frames(static_cast<std::size_t>(n) + 2);
  DynamicsWorkspace dws(*m);
  RateWorkspace rws(*m);
  const Eigen::VectorXd x6 = Eigen::VectorXd::Constant(6, 0.1);
  const Transform target = m->fk(q);
  const Eigen::VectorXd seed = m->mid_configuration();
  Solver solver(m);
  SolveResult result;
  result.q.resize(n);
  result.step.resize(n);

  {
    CountAllocations guard;
    const Transform T = m->fk(q);
    m->link_frames(q, frames.data());
    m->jacobian(q, J);
    const Vector6 a = m->jdot_qd(q, qd);
    CHECK(T.p.allFinite());
    CHECK(a.allFinite());
  }
  CHECK(allocations == 0);
  {
    CountAllocations guard;
    solver.solve(target, seed, result);
  }
  CHECK(allocations == 0);
  CHECK(result.success);
  {
    CountAllocations guard;
    m->inverse_dynamics(dws, q, qd, qd, tau);
    m->mass_matrix(dws, q, M);
    m->forward_dynamics(dws, q, qd, tau, qdd);
    min_joint_speed(*m, rws, q, x6, 0.0, out);
    min_kinetic_energy(*m, rws, q, x6, 0.0, out);
    min_joint_acceleration(*m, rws, q, qd, x6, 0.0, out);
    min_joint_torque(*m, rws, q, qd, x6, 0.0, tau, qdd);
  }
  CHECK(allocations == 0);
  // Every SEARCH step, partial tasks, annealing restarts and objective refinement: no allocation
  // either, and each of those paths did run (model steps taken, restarts, an objective value).
  solve_without_allocation(m, test::search_scenarios(*m, target), seed, result);
  {
    // The counter itself works: a std::vector allocates.
    CountAllocations guard;
    std::vector<double> v(10);
    CHECK(v.size() == 10);
  }
  CHECK(allocations > 0);
}

TEST_CASE("the collision-aware solve (a far scene, with an objective, a blocked target) makes no heap allocation") {
  auto m = std::make_shared<const Robot>(test::collision_arm(arm7()));
  Eigen::VectorXd q(7);
  q << 0.3, -0.5, 0.4, -1.8, 0.2, 1.2, 0.2;
  const Transform target = m->fk(q);
  const Eigen::VectorXd seed = m->mid_configuration();
  SolveResult result;
  result.q.resize(7);
  result.step.resize(7);
  solve_without_allocation(m, test::collision_scenarios(target), seed, result);
  Eigen::VectorXd q_image(7);  // joints 1 and 3 far enough from 0 that the shoulder image is within +-2.5
  q_image << 0.7, 0.4, -0.9, -1.6, 0.3, 1.2, 0.2;
  solve_without_allocation(m, test::constraint_image_scenarios(*m, q_image), seed, result);
  // A 6-joint arm: its solutions are isolated, so the blocked target's restarts are drawn away from
  // the infeasible end points (StartStrategy::after_infeasible).
  auto six = std::make_shared<const Robot>(test::collision_arm(*test::puma()));
  const Eigen::VectorXd q6 = (Eigen::VectorXd(6) << 0.4, -0.7, 0.9, 0.5, 1.1, -0.6).finished();
  SolveResult result6;
  result6.q.resize(6);
  result6.step.resize(6);
  solve_without_allocation(six, test::collision_scenarios(six->fk(q6)), six->mid_configuration(), result6);
}

TEST_CASE("Robot::distance and in_collision make no heap allocation once the workspace exists") {
  const Robot robot = test::collision_arm(arm7());
  CollisionWorkspace ws(robot);
  const Scene scene = test::collision_scene();
  Eigen::VectorXd q = Eigen::VectorXd::LinSpaced(7, -1.0, 1.0);
  double sum = 0.0;
  {
    CountAllocations guard;
    for (int k = 0; k < 20; ++k) {
      q[k % 7] += 0.3;
      sum += robot.distance(q, &scene, true, ws) + robot.distance(q, nullptr, true, ws, 0.01);
      sum += robot.in_collision(q, &scene, true, 0.02, ws) ? 1.0 : 0.0;
    }
  }
  CHECK(allocations == 0);
  CHECK(std::isfinite(sum));
}

TEST_CASE("signed distances of every pair make no heap allocation") {
  const std::vector<Shape> shapes = {
      Sphere(Vector3(0.1, 0.2, 0.9), 0.3), Capsule(Vector3(-0.5, 0, 0.2), Vector3(0.4, 0.3, 0.6), 0.15),
      Cylinder(Transform::rot_x(0.4), 0.25, 0.4), Box(Transform::translation(0.2, 0.6, 0.1), Vector3(0.3, 0.2, 0.4)),
      HalfSpace(Vector3(0.2, 0.1, 1.0), -0.3)};
  const Scene scene(shapes);
  double sum = 0.0;
  {
    CountAllocations guard;
    for (const Shape& a : shapes) {
      for (const Shape& b : shapes) sum += signed_distance(a, b);
      sum += scene.distance(transformed(Transform::rot_z(0.3), a));
    }
  }
  CHECK(allocations == 0);
  CHECK(std::isinf(sum));  // the half-space pair: -inf, by definition
}

#endif
