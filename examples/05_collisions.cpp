// Collision-free IK from C++: a UR5 whose links are capsules, a sphere on the elbow of the first
// solution, and the solve that keeps 2 cm from it; then a user's constraint as a ValueFunction.
#include <directik/collision.hpp>
#include <directik/dh.hpp>
#include <directik/search.hpp>

#include <cmath>
#include <iostream>
#include <memory>
#include <vector>

int main() {
  using namespace directik;
  const double h = M_PI / 2;
  // UR5, modified DH (as the bundled model): limits of two turns.
  const std::vector<DHRow> rows = {{0, 0, 0.089159, 0},       {0, h, 0, 0},  {-0.425, 0, 0, 0},
                                   {-0.39225, 0, 0.10915, 0}, {0, h, 0.09465, 0}, {0, -h, 0.0823, 0}};
  Robot arm = Robot::from_modified_dh(rows, Eigen::VectorXd::Constant(6, -2 * M_PI), Eigen::VectorXd::Constant(6, 2 * M_PI));
  // One capsule per link, from its frame's origin to the next frame's (radius 4 cm).
  for (int i = 0; i < arm.dof(); ++i) {
    const Vector3 next = i + 1 < arm.dof() ? arm.links()[static_cast<std::size_t>(i) + 1].fixed.p : arm.tool().p;
    if (next.norm() > 1e-6) arm = arm.with_collision_shapes(i + 1, {Capsule(Vector3::Zero(), next, 0.04)});
  }
  auto robot = std::make_shared<const Robot>(arm);

  Eigen::VectorXd q_goal(6);
  q_goal << 0.4, -2.2, -1.6, -0.9, 1.2, 0.3;
  const Transform target = robot->fk(q_goal);
  Solver free_solver(robot);
  const SolveResult first = free_solver.solve(target);
  std::vector<Transform> frames(static_cast<std::size_t>(robot->dof()) + 2);
  robot->link_frames(first.q, frames.data());
  auto scene = std::make_shared<const Scene>(std::vector<Shape>{Sphere(frames[3].p, 0.08)});  // on the elbow

  CollisionWorkspace ws(*robot);
  std::cout << "default solve: clearance " << robot->distance(first.q, scene.get(), false, ws) << " m\n";

  SolverOptions options;
  options.scene = scene;
  options.clearance = 0.02;
  // A user's constraint, known by its values only: the elbow at least 0.3 m above the base.
  // Its buffer is allocated once here; the solver calls it on the solving thread only.
  auto buffer = std::make_shared<std::vector<Transform>>(static_cast<std::size_t>(robot->dof()) + 2);
  options.constraints = {[robot, buffer](const Eigen::Ref<const Eigen::VectorXd>& q) {
    robot->link_frames(q, buffer->data());
    return (*buffer)[3].p.z() - 0.3;
  }};
  Solver solver(robot, options);
  const SolveResult r = solver.solve(target);
  std::cout << "with the scene and the constraint: success " << r.success << ", clearance " << r.clearance
            << " m, constraint " << r.constraint_value << ", " << r.restarts << " restarts\n";
  return r.success && r.clearance >= 0.02 && r.constraint_value >= 0 ? 0 : 1;
}
