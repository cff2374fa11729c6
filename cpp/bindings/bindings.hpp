#pragma once
// One registration function per area (module.cpp calls them in order) and the few helpers
// the binding files share.

#include <pybind11/native_enum.h>
#include <pybind11/pybind11.h>

#include <stdexcept>
#include <string>
#include <vector>

#include "initialised.hpp"

namespace directik {
class Robot;
class Task;
}  // namespace directik

namespace directik::bindings {

void bind_robot(pybind11::module_& m);
/// URDF / model-file loaders and the ModelWarning category; runs after bind_robot.
void bind_loaders(pybind11::module_& m);
void bind_kinematics(pybind11::module_& m);
void bind_search(pybind11::module_& m);
void bind_dynamics(pybind11::module_& m);
void bind_rates(pybind11::module_& m);
void bind_batch(pybind11::module_& m);
void bind_solve_all(pybind11::module_& m);
/// Collision shapes, Scene and shape_distance (independent of the robot types).
void bind_collision(pybind11::module_& m);
/// A robot's collision geometry and distance queries, and bounding_shape; runs after bind_robot
/// and bind_collision.
void bind_robot_collision(pybind11::module_& m);
/// Pickling of the robot and solver types; runs after the files that declare them.
void bind_pickle(pybind11::module_& m);

/// Thrown by the rate bindings when an undamped solve meets a rank-deficient task Jacobian
/// (the core reports it as RateStatus::SingularJacobian); module.cpp maps it to
/// directik.SingularJacobianError (an ArithmeticError: a numerical condition of the
/// configuration, not bad input).
class SingularJacobianError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Issues a directik.ModelWarning (raises when warnings are errors).
void warn_model(const std::string& message);
/// Warns when the robot's link inertias were unusable for dynamics (Robot::inertia_problem()).
void warn_if_unusable_inertias(const Robot& robot);

/// A directik.Task, or a 4x4 pose meaning Task.pose(T) (bind_search.cpp).
Task to_task(const pybind11::handle& target);
/// Targets given as a list or tuple containing a Task: the tasks (4x4 entries become poses);
/// false (tasks untouched) for anything else, which is then read as an (N, 4, 4) array.
bool to_tasks(const pybind11::handle& targets, std::vector<Task>& tasks);

}  // namespace directik::bindings
