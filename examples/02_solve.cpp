// Inverse kinematics by direct search from C++: a Solver owns its workspace and is reused.
#include <directik/dh.hpp>
#include <directik/kinematics.hpp>
#include <directik/search.hpp>

#include <cmath>
#include <iostream>
#include <memory>

int main() {
  using namespace directik;
  const double h = M_PI / 2;
  const std::vector<DHRow> rows = {{0, 0, 0.67183, 0},      {0, h, 0, 0}, {0.4318, 0, 0.15005, 0},
                                   {0.0203, -h, 0.4318, 0}, {0, h, 0, 0}, {0, -h, 0, 0}};
  auto puma = std::make_shared<const Robot>(Robot::from_modified_dh(rows, Eigen::VectorXd::Constant(6, -M_PI),
                                                          Eigen::VectorXd::Constant(6, M_PI)));
  Eigen::VectorXd q_true(6);
  q_true << 0.3, -0.6, 0.9, 0.4, -0.7, 1.1;
  const Transform target = puma->fk(q_true);

  SolverOptions options;  // defaults: exact-coordinate pattern, PARTAN pattern move, squared error
  options.tolerance = 1e-8;
  Solver solver(puma, options);
  const SolveResult r = solver.solve(target);  // from the mid-point of the limits
  std::cout << "success " << r.success << ", position error " << r.position_error << " m, orientation error "
            << r.orientation_error << " rad, " << r.evaluations << " evaluations, " << r.elapsed * 1e6 << " us\n";
  return r.success ? 0 : 1;
}
