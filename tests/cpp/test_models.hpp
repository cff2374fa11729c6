#pragma once
// Models shared by the C++ tests.

#include <cmath>
#include <memory>
#include <vector>

#include "directik/dh.hpp"

namespace directik::test {

/// The PUMA 560's modified-DH table, limits +-3 rad on every joint.
inline std::shared_ptr<const Robot> puma() {
  const double h = M_PI / 2;
  std::vector<DHRow> rows = {{0, 0, 0.67183, 0, JointType::Revolute},      {0, h, 0, 0, JointType::Revolute},
                             {0.4318, 0, 0.15005, 0, JointType::Revolute}, {0.0203, -h, 0.4318, 0, JointType::Revolute},
                             {0, h, 0, 0, JointType::Revolute},            {0, -h, 0, 0, JointType::Revolute}};
  return std::make_shared<const Robot>(Robot::from_modified_dh(rows, Eigen::VectorXd::Constant(6, -3),
                                                     Eigen::VectorXd::Constant(6, 3)));
}

}  // namespace directik::test
