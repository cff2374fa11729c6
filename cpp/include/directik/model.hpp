#pragma once
/// @file model.hpp
/// Deprecated header: the robot class is directik::Robot in <directik/robot.hpp>. This header
/// and the name directik::Model are kept for one release.

#include "directik/robot.hpp"

namespace directik {

/// Deprecated: use directik::Robot (the same class; Python directik.Robot).
using Model [[deprecated("directik::Model is now directik::Robot (<directik/robot.hpp>)")]] = Robot;

}  // namespace directik
