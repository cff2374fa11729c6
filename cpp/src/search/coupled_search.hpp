#pragma once
/// @file search/coupled_search.hpp
/// Internal: the search for a coupled robot in which one coordinate drives several links (a
/// mimic joint whose master is on the same chain). Its error along one coordinate is no
/// one-joint sinusoid, so neither the exact sweeps nor the tree patterns' shared link products
/// apply; this is a value-only Hooke–Jeeves search (coordinate exploration, then a pattern move
/// repeated while it pays, the step contracted at an impasse) over full forward passes, with
/// random restarts. It decides from error values alone (docs/search.md, "Coupled joints"). Not
/// part of the API.

#include <Eigen/Core>
#include <random>

#include "search/search_run.hpp"
#include "search/start_strategy.hpp"

namespace directik::detail {

/// Runs the search from run.q (the seed) under run's budget; best_q / best_step receive the best
/// end point and its step. Allocates nothing (run.ws holds every buffer).
StartsOutcome coupled_search(SearchRun& run, std::mt19937_64& rng, Eigen::VectorXd& best_q, Eigen::VectorXd& best_step);

}  // namespace directik::detail
