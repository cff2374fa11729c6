#pragma once
/// @file batch/batch_poller.hpp
/// Internal: how solve_batch's and solve_path's loops serve a BatchControl. Not part of the API.

#include <chrono>

#include "directik/batch.hpp"

namespace directik {

namespace detail {
/// The loops' side of a BatchControl (which may be null): stop test, progress count, the
/// calling thread's throttled poll, and the final Interrupted.
class BatchPoller {
 public:
  explicit BatchPoller(BatchControl* control);
  bool stopped() const;
  void solved();
  /// Runs control->poll when poll_interval has passed since the last one (or always, if force).
  void poll(bool force);
  /// The control of one solve: a worker's watches the stop flag; the calling thread's also runs
  /// poll(false) during the solve, so a long single solve neither delays a stop nor Ctrl-C.
  SolveControl solve_control(bool calling);
  /// Throws Interrupted("<what>: stopped after k of total targets") if stopped before the end.
  void finish(const char* what, long total) const;

 private:
  BatchControl* control_;
  std::chrono::steady_clock::time_point last_;
};
}  // namespace detail

}  // namespace directik
