#pragma once
/// @file directik.hpp
/// The whole public C++ API in one include: models and loaders, kinematics, the direct-search
/// solver and its tasks, batches and paths, dynamics and the rate-level solutions, collision shapes.

#include "directik/batch.hpp"
#include "directik/collision.hpp"
#include "directik/dh.hpp"
#include "directik/dynamics.hpp"
#include "directik/error.hpp"
#include "directik/error_function.hpp"
#include "directik/kinematics.hpp"
#include "directik/robot.hpp"
#include "directik/model_file.hpp"
#include "directik/path.hpp"
#include "directik/patterns.hpp"
#include "directik/rates.hpp"
#include "directik/search.hpp"
#include "directik/task.hpp"
#include "directik/transform.hpp"
