// solve_batch and solve_path: arrays in, arrays out, GIL released while solving.

#include <pybind11/stl.h>

#include "bindings.hpp"
#include "convert.hpp"
#include "gil.hpp"
#include "directik/batch.hpp"
#include "directik/path.hpp"
#include "directik/task.hpp"

namespace directik::bindings {

namespace {

std::vector<Transform> to_targets(const DoubleArray& a) {
  check_shape("targets", a, {-1, 4, 4});
  const py::ssize_t N = a.shape(0);
  std::vector<Transform> out(static_cast<std::size_t>(N));
  for (py::ssize_t k = 0; k < N; ++k) {
    Eigen::Map<const Eigen::Matrix<double, 4, 4, Eigen::RowMajor>> M(a.data() + 16 * k);
    const std::string what = "targets[" + std::to_string(k) + "]";
    out[static_cast<std::size_t>(k)] = Transform::from_matrix(M, what.c_str());
  }
  return out;
}

// The robot is dereferenced here (its dof sizes the seed checks) before the core's own check runs.
void require_robot(const Robot* robot, const char* where) {
  if (!robot) throw InvalidArgument(std::string(where) + ": expected a robot, got None");
}

template <typename T>
py::array_t<T> to_numpy(const std::vector<T>& v) {
  py::array_t<T> out(static_cast<py::ssize_t>(v.size()));
  std::copy(v.begin(), v.end(), out.mutable_data());
  return out;
}

py::dict to_dict(const BatchResult& r) {
  std::vector<int> status(r.status.size());
  for (std::size_t i = 0; i < status.size(); ++i) status[i] = static_cast<int>(r.status[i]);
  py::dict d;
  d["q"] = RowMatrixXd(r.q);
  d["success"] = to_numpy(r.success).attr("astype")("bool");
  d["status"] = to_numpy(status);
  d["position_error"] = Eigen::VectorXd(r.position_error);
  d["orientation_error"] = Eigen::VectorXd(r.orientation_error);
  d["elapsed"] = Eigen::VectorXd(r.elapsed);
  d["evaluations"] = to_numpy(r.evaluations);
  d["restarts"] = to_numpy(r.restarts);
  return d;
}

/// Ctrl-C and progress for a core call that runs with the GIL released: the core calls poll on
/// this (the calling) thread every 10 ms; it takes the GIL, runs Python's signal handlers
/// (PyErr_CheckSignals: SIGINT raises KeyboardInterrupt) and reports finished targets to
/// progress(count). A raised Python exception stops the call; rethrow() hands it on.
class PythonWatch {
 public:
  explicit PythonWatch(py::object progress) : progress_(std::move(progress)) {
    control_.poll = [this] { return check(); };
  }
  BatchControl* control() { return &control_; }
  /// With the GIL held, after the core call returned or threw Interrupted.
  void rethrow_or_report() {
    if (failed_) throw py::error_already_set();
    report();
  }

 private:
  bool check() {
    bool go_on = true;
    const bool running = with_gil([this, &go_on] {
      if (PyErr_CheckSignals() != 0) {
        go_on = !(failed_ = true);
        return;
      }
      try {
        report();
      } catch (py::error_already_set& e) {
        e.restore();
        go_on = !(failed_ = true);
      }
    });
    return running && go_on;  // not running: the interpreter is exiting, stop (the thread then parks)
  }
  void report() {
    if (progress_.is_none()) return;
    const long done = control_.done.load();
    if (done > reported_) progress_(done - reported_);
    reported_ = done;
  }
  BatchControl control_;
  py::object progress_;
  long reported_ = 0;
  bool failed_ = false;
};

}  // namespace

void bind_batch(py::module_& m) {
  m.def(
      "solve_batch",
      [](std::shared_ptr<Robot> robot, const SolverOptions& options, const py::object& targets,
         const py::object& seeds, int threads, py::object progress) {
        require_robot(robot.get(), "solve_batch");
        std::vector<Task> T;
        if (!to_tasks(targets, T)) T = pose_tasks(to_targets(to_double_array(targets, "targets", "an (N, 4, 4) array or a list of Tasks")));
        RowMatrixXd S;
        if (!seeds.is_none()) {
          const DoubleArray s = to_double_array(seeds, "seeds", "an array of shape (N, n)");
          check_shape("seeds", s, {static_cast<py::ssize_t>(T.size()), robot->dof()});
          S = Eigen::Map<const RowMatrixXd>(s.data(), s.shape(0), s.shape(1));
        }
        BatchResult r;
        PythonWatch watch(std::move(progress));
        try {
          ReleasedGil release;
          r = solve_batch(robot, options, T, S, threads, watch.control());
        } catch (const Interrupted&) {
          watch.rethrow_or_report();
          throw;
        }
        watch.rethrow_or_report();
        py::dict d = to_dict(r);
        d["threads"] = batch_thread_count(threads, static_cast<long>(T.size()));
        return d;
      },
      py::arg("robot"), py::arg("options"), py::arg("targets"), py::arg("seeds") = py::none(),
      py::arg("threads") = 0, py::arg("progress") = py::none(),
      "Core of directik.solve_batch: solves (N, 4, 4) targets (or a list of Tasks) on a thread pool; returns a dict of arrays.\n"
      "Ctrl-C raises KeyboardInterrupt (threads joined first); progress(k), if given, is called with the\n"
      "number of targets finished since its last call.");
  m.def(
      "solve_path",
      [](std::shared_ptr<Robot> robot, const SolverOptions& options, const py::object& targets,
         const DoubleArg& seed, double max_joint_step, py::object progress) {
        require_robot(robot.get(), "solve_path");
        std::vector<Task> T;
        if (!to_tasks(targets, T)) T = pose_tasks(to_targets(to_double_array(targets, "targets", "an (N, 4, 4) array or a list of Tasks")));
        Eigen::VectorXd q0 = to_vector(seed, robot->dof(), "seed");
        PathResult r;
        PythonWatch watch(std::move(progress));
        try {
          ReleasedGil release;
          r = solve_path(robot, options, T, q0, max_joint_step, watch.control());
        } catch (const Interrupted&) {
          watch.rethrow_or_report();
          throw;
        }
        watch.rethrow_or_report();
        py::dict d = to_dict(r.points);
        d["jump"] = to_numpy(r.jump).attr("astype")("bool");
        d["joint_step"] = Eigen::VectorXd(r.joint_step);
        d["total_time"] = r.total_time;
        return d;
      },
      py::arg("robot"), py::arg("options"), py::arg("targets"), py::arg("seed"), py::arg("max_joint_step"),
      py::arg("progress") = py::none(),
      "Core of directik.solve_path: warm-started solves along (N, 4, 4) targets (or a list of Tasks); returns a dict of arrays.\n"
      "Ctrl-C raises KeyboardInterrupt; progress(k) as for solve_batch.");
}

}  // namespace directik::bindings
