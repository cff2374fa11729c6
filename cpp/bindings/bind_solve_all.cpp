// solve_all_classes: the search loop of directik.solve_all, arrays in, a dict out, GIL released.

#include <pybind11/stl.h>

#include <atomic>

#include "bindings.hpp"
#include "convert.hpp"
#include "gil.hpp"
#include "directik/solve_all.hpp"

namespace directik::bindings {

namespace {

Eigen::VectorXd vector_arg(const DoubleArg& a, long n, const char* what) { return Eigen::VectorXd(to_vector(a, n, what)); }

std::vector<SolutionMap> maps_arg(const DoubleArg& signs, const DoubleArg& shifts, long n) {
  check_shape("signs", signs, {-1, n});
  check_shape("shifts", shifts, {signs.shape(0), n});
  std::vector<SolutionMap> maps(static_cast<std::size_t>(signs.shape(0)));
  for (std::size_t k = 0; k < maps.size(); ++k) {
    maps[k].sign = Eigen::Map<const Eigen::VectorXd>(signs.data() + static_cast<long>(k) * n, n);
    maps[k].shift = Eigen::Map<const Eigen::VectorXd>(shifts.data() + static_cast<long>(k) * n, n);
  }
  return maps;
}

}  // namespace

void bind_solve_all(py::module_& m) {
  m.def(
      "solve_all_classes",
      [](std::shared_ptr<Robot> robot, std::shared_ptr<Robot> free, const SolverOptions& options, const DoubleArg& target,
         const DoubleArg& seed, double separation, long max_starts, long patience, bool estimate, int count_bound,
         double max_time, std::uint64_t rng_seed, int round_size, double polish_tolerance, const DoubleArg& map_signs,
         const DoubleArg& map_shifts, const DoubleArg& flip_signs, const DoubleArg& flip_shifts,
         const DoubleArg& start_lo, const DoubleArg& start_hi, long max_twins) {
        if (!robot || !free) throw InvalidArgument("solve_all_classes: expected a robot, got None");
        const long n = robot->dof();
        SolveAllSettings s;
        s.separation = separation;
        s.max_starts = max_starts;
        s.patience = patience;
        s.estimate = estimate;
        s.count_bound = count_bound;
        s.max_time = max_time;
        s.rng_seed = rng_seed;
        s.round_size = round_size;
        s.polish_tolerance = polish_tolerance;
        s.maps = maps_arg(map_signs, map_shifts, n);
        s.flips = maps_arg(flip_signs, flip_shifts, n);
        s.start_lo = vector_arg(start_lo, n, "start_lo");
        s.start_hi = vector_arg(start_hi, n, "start_hi");
        const Transform T = to_transform(target, "target");
        const Eigen::VectorXd q0 = vector_arg(seed, n, "seed");
        // Ctrl-C as in Solver.solve (InterruptWatch): checked between starts.
        InterruptWatch watch;
        const SolveControl control = watch.control();
        s.control = &control;
        SolveAllClasses r;
        {
          ReleasedGil release;
          r = solve_all_classes(robot, free, options, T, q0, s);
        }
        watch.raise_if_interrupted();
        py::dict d;
        Eigen::MatrixXd rows;
        if (place_classes(*robot, r.classes, T, options.tolerance, q0, max_twins, rows)) {
          d["rows"] = RowMatrixXd(rows);
        } else {
          d["rows"] = py::none();
        }
        d["classes"] = RowMatrixXd(r.classes);
        d["orbit"] = r.orbit;
        d["hits"] = r.hits;
        d["starts"] = r.starts;
        d["timed_out"] = r.timed_out;
        d["stopped"] = r.stopped;
        return d;
      },
      py::arg("robot"), py::arg("free"), py::arg("options"), py::arg("target"), py::arg("seed"), py::arg("separation"),
      py::arg("max_starts"), py::arg("patience"), py::arg("estimate"), py::arg("count_bound"), py::arg("max_time"),
      py::arg("rng_seed"), py::arg("round_size"), py::arg("polish_tolerance"), py::arg("map_signs"),
      py::arg("map_shifts"), py::arg("flip_signs"), py::arg("flip_shifts"), py::arg("start_lo"), py::arg("start_hi"),
      py::arg("max_twins"),
      "Core of directik.solve_all: the classes of solutions modulo 2π of one pose target (the method: the\n"
      "docstring of directik.solve_all). Returns a dict: classes (k, n), orbit (k,), hits (per orbit),\n"
      "starts, timed_out, stopped, and rows: the classes placed within the limits, verified and sorted\n"
      "by distance to the seed (place_classes), or None where the caller must place them (a class with\n"
      "more than max_twins placements, a one-sided or very wide revolute limit).");
}

}  // namespace directik::bindings
