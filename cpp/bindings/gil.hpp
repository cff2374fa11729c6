#pragma once
// Releasing the GIL for a core call, safely at interpreter exit.
//
// A daemon thread still inside a GIL-released call when the interpreter exits would take the
// GIL back during finalisation: CPython then ends the thread with pthread_exit, whose forced
// unwinding through py::gil_scoped_release's noexcept destructor calls std::terminate
// (SIGABRT). Here, an atexit hook (run while the interpreter is still whole) closes a gate:
// from then on a thread leaving a released call, or a poll hook wanting the GIL, never asks for
// it; the released call parks its thread (the process exits around it), a poll hook reports
// that the call should stop. The hook waits for threads already past the gate to hold the GIL,
// so no thread is between the gate and the GIL when finalisation starts.

#include <pybind11/pybind11.h>

#include <atomic>
#include <utility>

#include "directik/search.hpp"

namespace directik::bindings {

/// Registers the atexit hook that closes the gate (module.cpp, once).
void register_exit_gate(pybind11::module_& m);

/// Passes the gate with the GIL released: true when the caller may now take the GIL and must
/// call passed_gate() once it holds it; false once the interpreter is exiting (the thread that
/// runs the exit itself always passes).
bool enter_gate();
/// With the GIL held, after enter_gate() returned true.
void passed_gate();

/// py::gil_scoped_release for a core call: releases the GIL; at the end of the scope takes it
/// back, or, once the interpreter is exiting, parks the thread for good (it never touches
/// Python again; the process exits around it).
class ReleasedGil {
 public:
  ReleasedGil();
  ~ReleasedGil();
  ReleasedGil(const ReleasedGil&) = delete;
  ReleasedGil& operator=(const ReleasedGil&) = delete;

 private:
  PyThreadState* state_;
};

/// From inside a ReleasedGil scope (a poll hook): runs f with the GIL held and returns true;
/// returns false without running f once the interpreter is exiting (the call should stop).
template <typename F>
bool with_gil(F&& f) {
  if (!enter_gate()) return false;
  pybind11::gil_scoped_acquire gil;
  passed_gate();
  std::forward<F>(f)();
  return true;
}

/// Ctrl-C for one GIL-released core call that polls (SolveControl::poll, Solver.solve and
/// solve_all): the poll takes the GIL and runs Python's signal handlers; a raised
/// KeyboardInterrupt sets the stop flag (the call returns within an iteration or a start) and is
/// raised by raise_if_interrupted() once the call is back; an exiting interpreter also stops it.
/// The watch is the call's own: a concurrent call never touches it.
class InterruptWatch {
 public:
  /// A control whose stop flag and poll hook are this watch's (other fields default).
  SolveControl control();
  /// With the GIL held, after the call: throws the pending KeyboardInterrupt, if any.
  void raise_if_interrupted() const {
    if (interrupted_) throw pybind11::error_already_set();
  }

 private:
  static void check(void* context);
  std::atomic<bool> stop_{false};
  bool interrupted_ = false;
};

}  // namespace directik::bindings
