// Forward kinematics and the Jacobian of the PUMA 560 built from its modified-DH table.
#include <directik/dh.hpp>
#include <directik/kinematics.hpp>

#include <cmath>
#include <iostream>

int main() {
  using namespace directik;
  const double h = M_PI / 2;
  const std::vector<DHRow> rows = {{0, 0, 0.67183, 0},      {0, h, 0, 0}, {0.4318, 0, 0.15005, 0},
                                   {0.0203, -h, 0.4318, 0}, {0, h, 0, 0}, {0, -h, 0, 0}};
  const Robot puma = Robot::from_modified_dh(rows, Eigen::VectorXd::Constant(6, -M_PI),
                                   Eigen::VectorXd::Constant(6, M_PI));
  Eigen::VectorXd q(6);
  q << 0.1, 0.5, -1.2, 0.3, 0.8, -0.4;
  std::cout << "T_base_flange =\n" << puma.fk(q).matrix() << "\n";
  Matrix6Xd J(6, puma.dof());
  puma.jacobian(q, J);
  std::cout << "J (rows v; omega) =\n" << J << "\n";
  return 0;
}
