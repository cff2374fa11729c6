// The direct-search solver: Pattern, Decision, ErrorFunction, JointScaling, Status,
// SolverOptions, SolveResult and Solver (the GIL is released during solve).

#include <pybind11/stl.h>

#include <atomic>
#include <chrono>
#include <exception>
#include <algorithm>
#include <cctype>
#include <optional>
#include <string>
#include <vector>

#include "bindings.hpp"
#include "convert.hpp"
#include "gil.hpp"
#include "pickle.hpp"
#include "value_function.hpp"
#include "directik/search.hpp"

namespace directik::bindings {

namespace {

const char* status_name(Status s) {
  switch (s) {
    case Status::Converged: return "Converged";
    case Status::LocalMinimum: return "LocalMinimum";
    case Status::Stalled: return "Stalled";
    case Status::MaxEvaluations: return "MaxEvaluations";
    case Status::MaxIterations: return "MaxIterations";
    case Status::TimeLimit: return "TimeLimit";
    case Status::Interrupted: return "Interrupted";
    case Status::OutOfReach: return "OutOfReach";
    case Status::InCollision: return "InCollision";
    case Status::ConstraintViolated: return "ConstraintViolated";
  }
  return "?";
}

}  // namespace

/// A Task, or a 4x4 pose meaning Task.pose(T).
Task to_task(const py::handle& target) {
  if (py::isinstance<Task>(target)) return target.cast<Task>();
  DoubleArg numbers;  // the same acceptance as every array argument: real numbers only
  if (!numbers.load(target, true)) {
    throw py::type_error("target: expected a (4, 4) array of real numbers or a directik.Task, got " +
                         std::string(py::str(py::type::of(target).attr("__name__"))));
  }
  return Task::pose(to_transform(numbers, "target"));
}

bool to_tasks(const py::handle& targets, std::vector<Task>& tasks) {
  if (!py::isinstance<py::list>(targets) && !py::isinstance<py::tuple>(targets)) return false;
  const py::sequence seq = py::reinterpret_borrow<py::sequence>(targets);
  bool any_task = false;
  for (py::handle item : seq) any_task = any_task || py::isinstance<Task>(item);
  if (!any_task) return false;
  tasks.clear();
  tasks.reserve(seq.size());
  for (py::handle item : seq) tasks.push_back(to_task(item));
  return true;
}

namespace {

/// Runs solver.solve(task, q0, result) with the GIL released. Every 10 ms of the solve the
/// solving thread (the caller's) takes the GIL back for a Ctrl-C check (InterruptWatch); a
/// signal stops the solve within an iteration and KeyboardInterrupt is raised. A solve shorter
/// than 10 ms never checks.
void solve_interruptibly(Solver& solver, const Task& task, const Eigen::VectorXd& q0, SolveResult& result) {
  InterruptWatch watch;
  const SolveControl control = watch.control();
  {
    ReleasedGil release;
    solver.solve(task, q0, result, control);
  }
  watch.raise_if_interrupted();
}

/// The option names: the fields SolverOptions binds (its properties), read once (dir() of the
/// class was most of SolverOptions(): 19.8 -> 0.7 us).
const std::vector<std::string>& option_names(const py::handle& cls) {
  PYBIND11_CONSTINIT static py::gil_safe_call_once_and_store<std::vector<std::string>> storage;
  return storage
      .call_once_and_store_result([&cls] {
        std::vector<std::string> names;
        const py::object property = py::module_::import("builtins").attr("property");
        for (const py::handle name : py::module_::import("builtins").attr("dir")(cls)) {
          if (py::isinstance(cls.attr(name), property)) names.push_back(name.cast<std::string>());
        }
        return names;
      })
      .get_stored();
}

/// An enum option from a member of its enum or the member's name in any case, '_' and '-'
/// ignored ("pattern_move"), plus objective="none" for First.
py::object enum_option(const std::string& name, const py::object& current, const py::handle& value) {
  const py::handle enum_type = py::type::of(current);
  if (py::isinstance(value, enum_type)) return py::reinterpret_borrow<py::object>(value);
  const py::dict members = enum_type.attr("__members__");
  if (py::isinstance<py::str>(value)) {
    std::string key;
    for (char ch : value.cast<std::string>()) {
      if (ch != '_' && ch != '-') key += static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
    }
    if (name == "objective" && key == "none") key = "first";
    for (const auto& member : members) {
      std::string lower = member.first.cast<std::string>();
      for (char& ch : lower) ch = static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
      if (lower == key) return py::reinterpret_borrow<py::object>(member.second);
    }
  }
  std::string choices;
  for (const auto& member : members) choices += (choices.empty() ? "" : ", ") + member.first.cast<std::string>();
  throw InvalidArgument(name + ": expected one of " + choices + " (or lowercase names), got " +
                        py::repr(value).cast<std::string>());
}

/// SolverOptions(**options), the one place keyword options become SolverOptions (directik's
/// make_options, Solver and every function taking **options come here): an unknown name or a
/// value of the wrong kind raises InvalidArgumentError; value ranges are the Solver's to check.
SolverOptions options_from_keywords(const py::kwargs& options) {
  py::object out = py::cast(SolverOptions());
  const std::vector<std::string>& names = option_names(py::type::of(out));
  for (const auto& item : options) {
    const std::string name = item.first.cast<std::string>();
    if (std::find(names.begin(), names.end(), name) == names.end()) {
      std::vector<std::string> sorted = names;
      std::sort(sorted.begin(), sorted.end());
      std::string all;
      for (const std::string& n : sorted) all += (all.empty() ? "" : ", ") + n;
      throw InvalidArgument("unknown option '" + name + "'; expected one of: " + all);
    }
    if (name == "objective" && PyCallable_Check(item.second.ptr()) != 0 && !py::isinstance<py::type>(item.second)) {
      out.attr("objective_function") = item.second;  // objective=f: Objective.Function minimising f
      out.attr("objective") = py::cast(Objective::Function);
      continue;
    }
    const py::object current = out.attr(name.c_str());
    const bool is_enum = py::isinstance(current, py::module_::import("enum").attr("Enum"));
    const py::object value = is_enum ? enum_option(name, current, item.second) : py::reinterpret_borrow<py::object>(item.second);
    try {
      out.attr(name.c_str()) = value;
    } catch (py::error_already_set& e) {
      // A setter's own TypeError (constraints=[1.0]: "constraints[0]: expected a callable ...") says more.
      if (!e.matches(PyExc_TypeError) || std::string(e.what()).find("incompatible function arguments") == std::string::npos) throw;
      throw InvalidArgument(name + ": expected a " + py::type::of(current).attr("__name__").cast<std::string>() +
                            ", got " + py::repr(value).cast<std::string>());
    }
  }
  return out.cast<SolverOptions>();
}

/// "SolverOptions(tolerance=1e-08, pattern=<Pattern.Simple: 0>)": the fields that differ from
/// the defaults, in name order.
std::string options_repr(const py::object& self) {
  const py::object defaults = py::cast(SolverOptions());
  const py::object array_equal = py::module_::import("numpy").attr("array_equal");
  std::string fields;
  for (const std::string& name : option_names(py::type::of(self))) {
    const py::object value = self.attr(name.c_str());
    if (array_equal(value, defaults.attr(name.c_str())).cast<bool>()) continue;
    fields += (fields.empty() ? "" : ", ") + name + "=" + py::repr(value).cast<std::string>();
  }
  return "SolverOptions(" + fields + ")";
}

SolveResult solve_py(Solver& solver, const py::object& target, const std::optional<DoubleArg>& seed) {
  const Task T = to_task(target);
  const long n = solver.robot().dof();
  SolveResult result;
  result.q.resize(n);
  result.step.resize(n);
  const Eigen::VectorXd q0 = seed ? Eigen::VectorXd(to_vector(*seed, n, "seed")) : solver.robot().mid_configuration();
  solve_interruptibly(solver, T, q0, result);
  return result;
}

}  // namespace

void bind_search(py::module_& m) {
  py::native_enum<Pattern>(m, "Pattern", "enum.Enum", "Exploration pattern of the direct search (source §3.2.2).")
      .value("Simple", Pattern::Simple, "one joint at a time, +-step: 2n trials")
      .value("Factorial", Pattern::Factorial, "every joint perturbed, all sign combinations: 2^n trials")
      .value("Exhaustive", Pattern::Exhaustive, "all combinations of -, 0, +: 3^n - 1 trials")
      .value("ExactCoordinate", Pattern::ExactCoordinate,
             "each joint in turn to its exact best value from the one-joint closed form: n trials")
      .finalize();
  py::native_enum<Decision>(m, "Decision", "enum.Enum", "Decision rule choosing the next base point (source §3.2.3).")
      .value("SteepestDescent", Decision::SteepestDescent, "evaluate all trials, take the best")
      .value("Opportunistic", Decision::Opportunistic, "take the first improving trial")
      .value("PatternMove", Decision::PatternMove, "Hooke-Jeeves: repeat a successful move while it pays")
      .finalize();
  py::native_enum<ErrorFunction>(m, "ErrorFunction", "enum.Enum", "Cartesian error minimised by the search (source eqs. 3.47-3.54).")
      .value("Squared", ErrorFunction::Squared, "E_p^2 + (c^2/2) sum (r_ij - r_ijD)^2 (smooth; the default)")
      .value("SumRotationElements", ErrorFunction::SumRotationElements, "E_p + c E_o, E_o of eq. 3.54")
      .value("SumXYZAngles", ErrorFunction::SumXYZAngles, "E_p + c E_o, E_o of eq. 3.49 / 3.53")
      .finalize();
  py::native_enum<SearchStep>(m, "SearchStep", "enum.Enum",
                              "SEARCH step of the exact-coordinate search (search/poll). GaussNewton, Curvature and\n"
                              "Secant evaluate derivatives of the scalar error (slopes and a Hessian model) and solve\n"
                              "an n x n system by Cholesky; Off evaluates none.")
      .value("Off", SearchStep::Off, "poll only: coordinate sweeps and the decision's move; no derivative evaluated")
      .value("Curvature", SearchStep::Curvature,
             "damped Newton step on the error's gradient and exact Hessian, from one forward pass")
      .value("Secant", SearchStep::Secant, "quasi-Newton step: the error's gradient and exact curvatures, BFGS-updated")
      .value("GaussNewton", SearchStep::GaussNewton,
             "damped Gauss-Newton step (the default): the error's gradient and the first-derivative part of its Hessian")
      .finalize();
  py::native_enum<Strategy>(m, "Strategy", "enum.Enum", "How a new start is chosen after a local minimum or a stall.")
      .value("Restarts", Strategy::Restarts, "uniformly within the limits")
      .value("Annealing", Strategy::Annealing, "simulated annealing over the starts' end points")
      .finalize();
  py::native_enum<Objective>(m, "Objective", "enum.Enum", "What the freedom left by the task is used for.")
      .value("First", Objective::First, "the first configuration within tolerance (objective='none')")
      .value("Distance", Objective::Distance, "closest to the seed in joint space (weighted)")
      .value("Manipulability", Objective::Manipulability, "largest sqrt(det(J J^T)) (J for scoring only)")
      .value("JointCentering", Objective::JointCentering, "farthest from the joint limits")
      .value("Function", Objective::Function,
             "smallest objective_function(q), a callable used by its values only (objective=f sets both)")
      .finalize();
  py::native_enum<JointScaling>(m, "JointScaling", "enum.Enum", "Per-joint scale factors of the step.")
      .value("Uniform", JointScaling::Uniform, "same step on every joint")
      .value("LeverArm", JointScaling::LeverArm,
             "revolute step ~ 1 / lever arm, the norm of z_i x (p_flange - o_i); sizes steps only")
      .finalize();
  py::native_enum<Status>(m, "Status", "enum.Enum", "How a solve ended.")
      .value("Converged", Status::Converged, "within tolerance")
      .value("LocalMinimum", Status::LocalMinimum, "not reached: no better trial at the step resolution, on every start")
      .value("Stalled", Status::Stalled, "not reached: progress too slow on every start")
      .value("MaxEvaluations", Status::MaxEvaluations, "not reached: evaluation budget spent")
      .value("MaxIterations", Status::MaxIterations, "not reached: iteration budget spent")
      .value("TimeLimit", Status::TimeLimit, "not reached: wall-clock budget spent")
      .value("Interrupted", Status::Interrupted, "not reached: stopped by the caller (Ctrl-C)")
      .value("OutOfReach", Status::OutOfReach,
             "beyond the robot's reach bound (Robot.reach_radius around Robot.reach_center): no search ran")
      .value("InCollision", Status::InCollision,
             "reached, but only in collision: q meets the task, its clearance is below the option clearance")
      .value("ConstraintViolated", Status::ConstraintViolated,
             "reached, but only violating a constraint: q meets the task, some constraint g(q) < 0")
      .finalize();

  py::class_<Task> task(m, "Task",
                        "What the flange must achieve: Task.pose(T, bounds=None), Task.position(p),\n"
                        "Task.pointing(p, direction, axis=(0, 0, 1)). A 4x4 pose where a task is expected means\n"
                        "Task.pose(T).");
  py::native_enum<Task::Kind>(task, "Kind", "enum.Enum", "Which kind of task.")
      .value("Pose", Task::Kind::Pose, "the whole pose, optionally with bounds (Task.pose)")
      .value("Position", Task::Kind::Position, "the flange origin only (Task.position)")
      .value("Pointing", Task::Kind::Pointing, "the origin and one flange axis along a direction (Task.pointing)")
      .finalize();
  task.def_static(
          "pose",
          [](const DoubleArg& T, const std::optional<DoubleArg>& bounds) {
            const Transform target = to_transform(T, "target");
            Vector6 b = Vector6::Zero();
            if (bounds) {  // +inf allowed (a free component); NaN and negatives are refused by Task::pose
              check_shape("bounds", *bounds, {6});
              for (int k = 0; k < 6; ++k) b[k] = bounds->data()[k];
            }
            return Task::pose(target, b);
          },
          py::arg("T"), py::arg("bounds") = py::none(),
          "The full flange pose T (4x4). bounds (6,) >= 0: allowed slack per error component in the target\n"
          "frame [x, y, z, rx, ry, rz] (m, rad); inf frees one rotation axis (e.g. [0, 0, 0, 0, 0, inf]: free\n"
          "rotation about the target's z axis) or all three; free position components are not supported.")
      .def_static(
          "position", [](const DoubleArg& p) { return Task::position(to_vector(p, 3, "position")); },
          py::arg("p"), "The flange origin at p (3,), base frame; orientation free.")
      .def_static(
          "pointing",
          [](const DoubleArg& p, const DoubleArg& direction, const DoubleArg& axis) {
            return Task::pointing(to_vector(p, 3, "position"), to_vector(direction, 3, "direction"),
                                  to_vector(axis, 3, "axis"));
          },
          py::arg("p"), py::arg("direction"), py::arg_v("axis", Eigen::Vector3d(0, 0, 1), "(0, 0, 1)"),
          "The flange origin at p and the flange's axis (flange frame) parallel to direction (base frame);\n"
          "free rotation about it.")
      .def_property_readonly("kind", &Task::kind)
      .def_property_readonly("target", [](const Task& t) -> Shaped<shape::Pose> { return to_array(t.target()); },
                             "(4, 4): the pose (Pose) or the point in target[:3, 3]")
      .def_property_readonly("bounds", [](const Task& t) { return Eigen::VectorXd(t.bounds()); })
      .def_property_readonly("axis", [](const Task& t) { return Eigen::Vector3d(t.axis()); })
      .def_property_readonly("direction", [](const Task& t) { return Eigen::Vector3d(t.direction()); })
      .def("satisfied",
           [](const Task& t, const DoubleArg& T, double tolerance) {
             return t.satisfied(to_transform(T, "T"), tolerance);
           },
           py::arg("T"), py::arg("tolerance"), "Every constrained component of the error of pose T below tolerance + bound.")
      .def(py::pickle(
          [](const Task& t) {
            return py::make_tuple(t.kind(), to_array(t.target()), Eigen::VectorXd(t.bounds()),
                                  Eigen::Vector3d(t.direction()), Eigen::Vector3d(t.axis()));
          },
          typed_state("Task", [](const py::object& state) {
            const py::tuple st = check_tuple(state, 5, "Task");
            const auto kind = st[0].cast<Task::Kind>();
            const Transform T = to_transform(state_array(st[1], "Task.target", {4, 4}), "Task.target");
            if (kind == Task::Kind::Position) return Task::position(T.p);
            if (kind == Task::Kind::Pointing) {
              return Task::pointing(T.p, to_vector(state_array(st[3], "Task.direction", {3}), 3, "Task.direction"),
                                    to_vector(state_array(st[4], "Task.axis", {3}), 3, "Task.axis"));
            }
            return Task::pose(T, Eigen::Map<const Vector6>(state_array(st[2], "Task.bounds", {6}).data()));
          })))
      .def("__repr__", [](const Task& t) {
        const char* k = t.kind() == Task::Kind::Pose ? "pose" : t.kind() == Task::Kind::Position ? "position" : "pointing";
        char buf[200];
        std::snprintf(buf, sizeof buf, "Task.%s(p=[%.6g, %.6g, %.6g])", k, t.target().p.x(), t.target().p.y(),
                      t.target().p.z());
        return std::string(buf);
      });

  py::class_<SolverOptions>(m, "SolverOptions",
                            "Options of the direct-search solver: ``SolverOptions(**options)`` takes any field by name\n"
                            "(enum fields also as lowercase names, ``pattern='exhaustive'``; see directik.Solver for\n"
                            "each and its default). An unknown name or a value of the wrong kind raises\n"
                            "InvalidArgumentError; value ranges are checked when a Solver is built.")
      .def(py::init(&options_from_keywords))
      .def("__repr__", &options_repr)
      .def_readwrite("pattern", &SolverOptions::pattern)
      .def_readwrite("decision", &SolverOptions::decision)
      .def_readwrite("error_function", &SolverOptions::error_function,
                     "error function the search minimises (SolveResult.error is its value)")
      .def_readwrite("search_step", &SolverOptions::search_step)
      .def_readwrite("search_switch", &SolverOptions::search_switch,
                     "the SEARCH step joins once a sweep lowers the error by less than this factor")
      .def_readwrite("orientation_scale", &SolverOptions::orientation_scale, "c (m/rad); <= 0: automatic")
      .def_readwrite("tolerance", &SolverOptions::tolerance,
                     "every component of p - p_target (m) and of the rotation vector of R_target^T R (rad) below it")
      .def_readwrite("initial_step", &SolverOptions::initial_step, "rad, times the joint scale")
      .def_readwrite("contraction", &SolverOptions::contraction)
      .def_readwrite("expansion", &SolverOptions::expansion)
      .def_readwrite("scaling", &SolverOptions::scaling)
      .def_readwrite("max_scale_adaptations", &SolverOptions::max_scale_adaptations)
      .def_readwrite("resolution", &SolverOptions::resolution, "rad / m")
      .def_readwrite("stall_iterations", &SolverOptions::stall_iterations)
      .def_readwrite("stall_factor", &SolverOptions::stall_factor)
      .def_readwrite("strategy", &SolverOptions::strategy)
      .def_readwrite("annealing_step", &SolverOptions::annealing_step, "fraction of each joint's range")
      .def_readwrite("annealing_cooling", &SolverOptions::annealing_cooling, "temperature factor per new start")
      .def_readwrite("objective", &SolverOptions::objective)
      .def_readwrite("objective_weights", &SolverOptions::objective_weights,
                     "Distance: per-joint weights >= 0 (empty: all 1)")
      .def_readwrite("max_evaluations", &SolverOptions::max_evaluations)
      .def_readwrite("max_iterations", &SolverOptions::max_iterations)
      .def_readwrite("max_time", &SolverOptions::max_time, "s")
      .def_readwrite("max_restarts", &SolverOptions::max_restarts,
                     "new starts allowed after the first (SolveResult.restarts counts those used)")
      .def_readwrite("rng_seed", &SolverOptions::rng_seed)
      .def_property(
          "objective_function", [](const SolverOptions& o) { return python_callable(o.objective_function); },
          [](SolverOptions& o, const py::object& f) {
            o.objective_function = f.is_none() ? ValueFunction() : to_value_function(f, "objective_function");
          },
          "Objective.Function: the cost f(q) -> float minimised (None: unset); objective=f sets it")
      .def_readwrite("objective_starts", &SolverOptions::objective_starts,
                     "further solutions screened before the refinement, the lowest cost refined; -1: per objective "
                     "(16 for Distance and Manipulability, 0 otherwise)")
      .def_readwrite("self_collision", &SolverOptions::self_collision,
                     "also keep the robot's links clear of each other (its collision shapes)")
      .def_readwrite("clearance", &SolverOptions::clearance, "m: distance a collision-free q keeps (>= 0)")
      .def_property(
          "constraints",
          [](const SolverOptions& o) {
            py::list out;
            for (const ValueFunction& g : o.constraints) out.append(python_callable(g));
            return out;
          },
          [](SolverOptions& o, const py::object& gs) {
            if (!py::isinstance<py::list>(gs) && !py::isinstance<py::tuple>(gs)) {
              throw py::type_error("constraints: expected a list of callables g(q) -> float, got " +
                                   py::str(py::type::of(gs).attr("__name__")).cast<std::string>());
            }
            std::vector<ValueFunction> out;
            std::size_t k = 0;
            for (const py::handle g : gs) out.push_back(to_value_function(g, "constraints[" + std::to_string(k++) + "]"));
            o.constraints = std::move(out);
          },
          "callables g(q) -> float; a returned q is feasible when g(q) >= 0 for each");

  py::class_<SolveResult>(m, "SolveResult", "Outcome of one solve.")
      .def_readonly("q", &SolveResult::q, "(n,) best joint vector found (within limits)")
      .def_readonly("success", &SolveResult::success, "status == Status.Converged")
      .def_readonly("status", &SolveResult::status)
      .def_readonly("position_error", &SolveResult::position_error, "m")
      .def_readonly("orientation_error", &SolveResult::orientation_error, "rad, angle of R_target^T R")
      .def_readonly("error", &SolveResult::error, "value of the error function driving the search")
      .def_readonly("iterations", &SolveResult::iterations)
      .def_readonly("evaluations", &SolveResult::evaluations)
      .def_readonly("link_products", &SolveResult::link_products)
      .def_readonly("restarts", &SolveResult::restarts)
      .def_readonly("model_steps", &SolveResult::model_steps, "accepted SEARCH steps (of the quadratic model)")
      .def_readonly("objective_value", &SolveResult::objective_value,
                    "the objective at q (distance, manipulability or centering measure); NaN for objective='none'")
      .def_readonly("clearance", &SolveResult::clearance,
                    "m: the robot's distance at q (negative: penetration) when scene or self_collision is set, else NaN")
      .def_readonly("constraint_value", &SolveResult::constraint_value,
                    "the smallest constraint value g(q) (>= 0: every constraint met); NaN without constraints")
      .def_readonly("elapsed", &SolveResult::elapsed, "s")
      .def_readonly("step", &SolveResult::step, "(n,) per-joint step of the last exploration (pattern search)")
      .def("__repr__", [](const SolveResult& r) {
        char buf[256];
        std::snprintf(buf, sizeof buf,
                      "SolveResult(status=%s, position_error=%.3g, orientation_error=%.3g, iterations=%ld, "
                      "evaluations=%ld, restarts=%d, elapsed=%.3g)",
                      status_name(r.status), r.position_error, r.orientation_error, r.iterations, r.evaluations,
                      r.restarts, r.elapsed);
        return std::string(buf);
      });

  py::class_<Solver>(m, "Solver",
                     "Direct-search IK solver bound to one robot; reuse it for many solves. Not thread-safe:\n"
                     "one Solver per thread (the robot may be shared); an overlapping second solve raises.")
      .def(py::init([](std::shared_ptr<Robot> robot, const SolverOptions& options) {
             return std::make_unique<Solver>(std::shared_ptr<const Robot>(std::move(robot)), options);
           }),
           py::arg("robot"), py::arg_v("options", SolverOptions(), "SolverOptions()"),
           "Parameters\n----------\nrobot : Robot\noptions : SolverOptions\n\n"
           "Raises\n------\nInvalidArgumentError\n    Invalid options.")
      .def("solve", &solve_py, py::arg("target"), py::arg("seed") = py::none(),
           "Solve for a flange pose.\n\nParameters\n----------\ntarget : (4, 4) array\n    Rigid transform "
           "T_base_flange.\nseed : (n,) array or None\n    Start, within limits; None = mid-point of the limits.\n\n"
           "Returns\n-------\nSolveResult\n\nRaises\n------\nInvalidArgumentError\n    Non-rigid or non-finite "
           "target, seed of the wrong length, non-finite or outside the limits.")
      .def("error_at",
           [](const Solver& s, const py::object& target, const DoubleArg& q) {
             return s.error_at(to_task(target), to_vector(q, s.robot().dof(), "q"));
           },
           py::arg("target"), py::arg("q"), "Value of the error function at q (what the search minimises).")
      .def_property_readonly("options", &Solver::options, "SolverOptions in use")
      .def_property_readonly("orientation_scale", &Solver::orientation_scale, "c in use (m/rad)");
}

}  // namespace directik::bindings
