// solve_batch and solve_path in C++: a null robot is refused before anything dereferences it.

#include <doctest/doctest.h>

#include <memory>

#include "directik/batch.hpp"
#include "directik/error.hpp"
#include "directik/path.hpp"

using namespace directik;

TEST_CASE("solve_batch and solve_path refuse a null robot with InvalidArgument") {
  const std::shared_ptr<const Robot> none;
  const std::vector<Transform> targets(2);
  const RowMatrixXd no_seeds;
  CHECK_THROWS_WITH_AS(solve_batch(none, SolverOptions(), targets, no_seeds), "solve_batch: expected a robot, got null",
                       InvalidArgument);
  const RowMatrixXd seeds = RowMatrixXd::Zero(2, 6);
  CHECK_THROWS_AS(solve_batch(none, SolverOptions(), targets, seeds), InvalidArgument);
  CHECK_THROWS_WITH_AS(solve_path(none, SolverOptions(), targets, Eigen::VectorXd::Zero(6), 0.5),
                       "solve_path: expected a robot, got null", InvalidArgument);
  CHECK_THROWS_AS(Solver(none, SolverOptions()), InvalidArgument);
}
