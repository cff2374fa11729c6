// Partial tasks and objectives from C++: a position-only task, a pointing task (the flange z axis
// along a direction, rotation about it free) and a full pose with free yaw, on a 7-joint arm;
// then the pose again, closest to the current configuration (objective Distance).
#include <directik/directik.hpp>  // the whole API in one include

#include <cmath>
#include <iostream>
#include <limits>
#include <memory>

int main() {
  using namespace directik;
  const double h = M_PI / 2;
  const std::vector<DHRow> rows = {{0, 0, 0.333, 0},     {0, -h, 0, 0},           {0, h, 0.316, 0},
                                   {0.0825, h, 0, 0},    {-0.0825, -h, 0.384, 0}, {0, h, 0, 0},
                                   {0.088, h, 0, 0}};
  auto arm = std::make_shared<const Robot>(Robot::from_modified_dh(rows, Eigen::VectorXd::Constant(7, -2.8),
                                                         Eigen::VectorXd::Constant(7, 2.8)));
  Eigen::VectorXd q_true(7), q_now(7);
  q_true << 0.3, -0.6, 0.4, -1.9, 0.2, 1.4, 0.5;
  q_now << 0.2, -0.4, 0.2, -1.6, 0.0, 1.2, 0.3;
  const Transform T = arm->fk(q_true);

  SolverOptions options;
  options.tolerance = 1e-8;
  Solver solver(arm, options);
  const Vector6 free_yaw = (Vector6() << 0, 0, 0, 0, 0, std::numeric_limits<double>::infinity()).finished();
  const Task tasks[] = {Task::position(T.p), Task::pointing(T.p, T.R.col(2)), Task::pose(T, free_yaw)};
  const char* names[] = {"position", "pointing", "pose, free yaw"};
  bool ok = true;
  for (int k = 0; k < 3; ++k) {
    const SolveResult r = solver.solve(tasks[k], q_now);
    std::cout << names[k] << ": success " << r.success << ", position error " << r.position_error
              << " m, orientation error " << r.orientation_error << " rad\n";
    ok = ok && r.success;
  }

  options.objective = Objective::Distance;
  // Bounded by evaluations, not the clock, so that the result is the same on a loaded machine.
  options.max_time = std::numeric_limits<double>::infinity();
  options.max_evaluations = 1000000;
  Solver closest(arm, options);
  const SolveResult r = closest.solve(T, q_now);
  std::cout << "closest to q_now: success " << r.success << ", distance " << r.objective_value << " rad (the "
            << "configuration that made the target is " << (q_true - q_now).norm() << " rad away)\n";
  return ok && r.success ? 0 : 1;
}
