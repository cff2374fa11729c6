#include "gil.hpp"

#include <chrono>
#include <condition_variable>
#include <mutex>
#include <thread>

namespace directik::bindings {

namespace py = pybind11;

namespace {

struct Gate {
  std::mutex mutex;
  std::condition_variable cv;
  bool exiting = false;
  std::thread::id exit_thread;
  int passing = 0;  // threads past the gate, not yet holding the GIL
};

// Never destroyed: parked threads and late poll hooks may still use it while the process exits.
Gate& gate() {
  static Gate* g = new Gate;
  return *g;
}

void close_gate() {
  Gate& g = gate();
  py::gil_scoped_release release;  // the threads past the gate need the GIL to get through
  std::unique_lock<std::mutex> lock(g.mutex);
  g.exiting = true;
  g.exit_thread = std::this_thread::get_id();
  g.cv.wait(lock, [&g] { return g.passing == 0; });
}

[[noreturn]] void park() {
  for (;;) std::this_thread::sleep_for(std::chrono::hours(24));
}

}  // namespace

void register_exit_gate(py::module_& m) {
  (void)m;
  py::module_::import("atexit").attr("register")(py::cpp_function(&close_gate));
}

bool enter_gate() {
  Gate& g = gate();
  std::lock_guard<std::mutex> lock(g.mutex);
  if (g.exiting) return g.exit_thread == std::this_thread::get_id();
  ++g.passing;
  return true;
}

void passed_gate() {
  Gate& g = gate();
  std::lock_guard<std::mutex> lock(g.mutex);
  if (g.passing > 0 && --g.passing == 0) g.cv.notify_all();
}

ReleasedGil::ReleasedGil() : state_(PyEval_SaveThread()) {}

ReleasedGil::~ReleasedGil() {
  if (!enter_gate()) park();
  PyEval_RestoreThread(state_);
  passed_gate();
}

SolveControl InterruptWatch::control() {
  SolveControl c;
  c.stop = &stop_;
  c.poll = &InterruptWatch::check;
  c.poll_context = this;
  return c;
}

void InterruptWatch::check(void* context) {
  auto* watch = static_cast<InterruptWatch*>(context);
  if (watch->interrupted_) return;
  const bool running = with_gil([watch] {
    if (PyErr_CheckSignals() != 0) {  // the KeyboardInterrupt stays set for raise_if_interrupted
      watch->interrupted_ = true;
      watch->stop_.store(true);
    }
  });
  if (!running) watch->stop_.store(true);  // the interpreter is exiting: end the call (its thread parks)
}

}  // namespace directik::bindings
