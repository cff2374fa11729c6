// Robot, Link, Inertia, JointType and the DH conversion.

#include <pybind11/stl.h>

#include "bindings.hpp"
#include "convert.hpp"
#include "directik/dh.hpp"
#include "directik/robot.hpp"

namespace directik::bindings {

namespace {

/// The constructor's couplings and joint_names (coordinate names): empty lists for none.
std::pair<std::vector<Coupling>, std::vector<std::string>> couplings_arg(
    const std::optional<std::vector<std::tuple<int, double, double>>>& couplings,
    const std::optional<std::vector<std::string>>& joint_names, const std::vector<Link>& links) {
  if (!couplings) {
    if (joint_names) throw InvalidArgument("joint_names: expected None without couplings (a link's name is its joint_name)");
    return {};
  }
  if (couplings->size() != links.size()) {
    throw InvalidArgument("couplings: expected one per link (" + std::to_string(links.size()) + "), got " +
                          std::to_string(couplings->size()));
  }
  std::vector<Coupling> out;
  for (const auto& [c, m, b] : *couplings) out.push_back(Coupling{c, m, b});
  return {std::move(out), joint_names ? *joint_names : std::vector<std::string>{}};
}

Eigen::VectorXd limits_or(const py::object& obj, long n, double fill, const char* what) {
  if (obj.is_none()) return Eigen::VectorXd::Constant(n, fill);
  const DoubleArray a = to_double_array(obj, what, ("a (" + std::to_string(n) + ",) array").c_str());
  check_shape(what, a, {static_cast<py::ssize_t>(n)});
  Eigen::VectorXd v = Eigen::Map<const Eigen::VectorXd>(a.data(), n);
  for (long i = 0; i < n; ++i) {
    if (std::isnan(v[i])) {
      throw InvalidArgument(std::string(what) + ": expected a number or +-inf, got nan at index " + std::to_string(i));
    }
  }
  return v;
}

Transform transform_or_identity(const py::object& obj, const char* what) {
  if (obj.is_none()) return Transform::identity();
  return to_transform(to_double_array(obj, what, "a (4, 4) array"), what);
}

}  // namespace

void bind_robot(py::module_& m) {
  py::native_enum<JointType>(m, "JointType", "enum.Enum", "Joint motion about/along the link's local z axis.")
      .value("Revolute", JointType::Revolute, "rotation about z by q (rad)")
      .value("Prismatic", JointType::Prismatic, "translation along z by q (m)")
      .finalize();

  py::native_enum<DHConvention>(m, "DHConvention", "enum.Enum", "Denavit-Hartenberg convention of a table.")
      .value("Modified", DHConvention::Modified, "Craig's proximal DH: row i = a_{i-1}, alpha_{i-1}, d_i, offset_i")
      .value("Standard", DHConvention::Standard, "distal DH: row i = a_i, alpha_i, d_i, offset_i")
      .finalize();

  py::class_<Link>(m, "Link", "One link: a fixed rigid transform followed by one joint motion about/along local z.")
      .def(py::init([](const DoubleArg& fixed, JointType type, std::string joint_name) {
             return Link{to_transform(fixed, "Link.fixed"), type, std::move(joint_name)};
           }),
           py::arg("fixed"), py::arg("type") = JointType::Revolute, py::arg("joint_name") = "",
           "Parameters\n----------\nfixed : (4, 4) array\n    Rigid transform from the previous link frame.\n"
           "type : JointType\n    Joint motion after the fixed transform.\njoint_name : str\n    Optional name.")
      .def_property_readonly("fixed", [](const Link& l) -> Shaped<shape::Pose> { return to_array(l.fixed); }, "(4, 4) fixed transform.")
      .def_readonly("type", &Link::type, "Joint type.")
      .def_readonly("joint_name", &Link::joint_name, "Joint name.");

  py::class_<Inertia>(m, "Inertia", "Rigid-body inertia of one link in its own frame.")
      .def(py::init([](double mass, const DoubleArg& com, const DoubleArg& inertia_com) {
             check_shape("Inertia.com", com, {3});
             check_shape("Inertia.inertia_com", inertia_com, {3, 3});
             Inertia I;
             I.mass = mass;
             I.com = Eigen::Map<const Vector3>(com.data());
             I.inertia_com = Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(inertia_com.data());
             return I;
           }),
           py::arg("mass"), py::arg("com"), py::arg("inertia_com"),
           "Parameters\n----------\nmass : float\n    kg.\ncom : (3,) array\n    Centre of mass in the link frame (m).\n"
           "inertia_com : (3, 3) array\n    Inertia about the COM, link-frame axes (kg m^2).")
      .def_readonly("mass", &Inertia::mass)
      .def_property_readonly("com", [](const Inertia& I) { return Eigen::Vector3d(I.com); })
      .def_property_readonly("inertia_com", [](const Inertia& I) { return Eigen::Matrix3d(I.inertia_com); });

  py::class_<DHRow>(m, "DHRow", "One Denavit-Hartenberg row (meaning depends on the DHConvention).")
      .def(py::init<double, double, double, double, JointType>(), py::arg("a"), py::arg("alpha"), py::arg("d"),
           py::arg("theta_offset"), py::arg("type") = JointType::Revolute)
      .def_readonly("a", &DHRow::a)
      .def_readonly("alpha", &DHRow::alpha)
      .def_readonly("d", &DHRow::d)
      .def_readonly("theta_offset", &DHRow::theta_offset)
      .def_readonly("type", &DHRow::type);

  m.def(
      "links_from_dh",
      [](const std::vector<DHRow>& rows, DHConvention convention) {
        Transform tail;
        std::vector<Link> links = links_from_dh(rows, convention, tail);
        return py::make_tuple(links, to_array(tail));
      },
      py::arg("rows"), py::arg("convention"),
      "Convert DH rows to robot links.\n\nReturns\n-------\n(links, tail) : (list[Link], (4, 4) array)\n"
      "    tail is the transform that must precede the tool (identity for modified DH).");

  m.def(
      "inertias_to_link_frames",
      [](const std::vector<DHRow>& rows, DHConvention convention, std::vector<Inertia> inertias) {
        inertias_to_link_frames(rows, convention, inertias);
        return inertias;
      },
      py::arg("rows"), py::arg("convention"), py::arg("inertias"),
      "Link inertias given in the convention's DH frames, re-expressed in the robot's link frames.");

  py::class_<Robot, std::shared_ptr<Robot>>(
      m, "Robot",
      "Immutable serial-chain robot (shareable across threads).\n\n"
      "Flange pose = base * prod_i(links[i].fixed * Motion_i(q_i)) * tool.")
      .def(py::init([](std::vector<Link> links, const py::object& lower, const py::object& upper,
                       const py::object& base, const py::object& tool, const py::object& gravity,
                       std::optional<std::vector<Inertia>> inertias, std::string name,
                       std::optional<std::vector<std::tuple<int, double, double>>> couplings,
                       std::optional<std::vector<std::string>> joint_names) {
             auto [coupling_list, names] = couplings_arg(couplings, joint_names, links);
             long n = static_cast<long>(names.size());  // coordinates: the names given, else the largest index + 1
             if (coupling_list.empty()) n = static_cast<long>(links.size());
             for (const Coupling& k : coupling_list) n = names.empty() ? std::max(n, k.coordinate + 1L) : n;
             Vector3 g(0.0, 0.0, -9.81);
             if (!gravity.is_none()) {
               g = to_vector(to_double_array(gravity, "gravity", "a (3,) array"), 3, "gravity");
             }
             auto robot = std::make_shared<Robot>(std::move(links), std::move(coupling_list), std::move(names),
                                                  limits_or(lower, n, -INFINITY, "lower limits"),
                                                  limits_or(upper, n, INFINITY, "upper limits"),
                                                  transform_or_identity(base, "base transform"),
                                                  transform_or_identity(tool, "tool transform"), g,
                                                  std::move(inertias), std::move(name));
             warn_if_unusable_inertias(*robot);
             return robot;
           }),
           py::arg("links"), py::arg("lower") = py::none(), py::arg("upper") = py::none(),
           py::arg("base") = py::none(), py::arg("tool") = py::none(), py::arg("gravity") = py::none(),
           py::arg("inertias") = py::none(), py::arg("name") = "robot", py::arg("couplings") = py::none(),
           py::arg("joint_names") = py::none(),
           "Parameters\n----------\nlinks : list[Link]\n    The chain, at least one link.\n"
           "lower, upper : (n,) arrays or None\n    Joint limits (rad or m); None or +-inf means unlimited.\n"
           "base, tool : (4, 4) arrays or None\n    world_T_frame0 and frame_n_T_flange.\n"
           "gravity : (3,) array or None\n    m/s^2 in the world frame, default (0, 0, -9.81).\n"
           "inertias : list[Inertia] or None\n    One per link, in the link frames.\nname : str\n"
           "couplings : list[tuple[int, float, float]] or None\n    Coupled (mimic) joints: per link, (coordinate, "
           "multiplier, offset):\n    link i moves by multiplier * q[coordinate] + offset. None: each link its own "
           "coordinate.\n"
           "joint_names : list[str] or None\n    With couplings: one name per coordinate (default: the joint name of "
           "its first link).\n    lower and upper are then per coordinate.\n\n"
           "Raises\n------\nInvalidArgumentError\n    Empty chain, size mismatch, NaN, lower > upper, non-rigid transform, "
           "a coupling\n    with a zero or non-finite multiplier, a coordinate out of range or driving no link.\n\n"
           "Warns\n-----\nModelWarning\n    Link inertias unusable for dynamics (the robot still serves kinematics and IK).")
      .def(py::init([](const Robot& robot) { return std::make_shared<Robot>(robot); }), py::arg("robot"),
           "A copy of a robot (Robot(robot) wraps what the loaders return).")
      .def_property_readonly("dof", &Robot::dof,
                             "Number of independent coordinates n (the size of q); len(links) unless joints are coupled.")
      .def_property_readonly("name", &Robot::name, "Display name.")
      .def_property_readonly("lower", [](const Robot& mo) { return Eigen::VectorXd(mo.lower()); },
                             "(n,) lower joint limits (-inf for unlimited).")
      .def_property_readonly("upper", [](const Robot& mo) { return Eigen::VectorXd(mo.upper()); },
                             "(n,) upper joint limits (+inf for unlimited).")
      .def_property_readonly("base", [](const Robot& mo) -> Shaped<shape::Pose> { return to_array(mo.base()); }, "(4, 4) world_T_frame0.")
      .def_property_readonly("tool", [](const Robot& mo) -> Shaped<shape::Pose> { return to_array(mo.tool()); }, "(4, 4) frame_n_T_flange.")
      .def_property_readonly("gravity", [](const Robot& mo) { return Eigen::Vector3d(mo.gravity()); },
                             "(3,) gravity in the world frame (m/s^2).")
      .def_property_readonly("links", &Robot::links, "The links of the chain.")
      .def_property_readonly("reach_center", [](const Robot& mo) { return Eigen::Vector3d(mo.reach_center()); },
                             "(3,) world frame: origin of the frame joint 1 moves in (base @ links[0].fixed).")
      .def_property_readonly("reach_radius", &Robot::reach_radius,
                             "Upper bound (m) on the flange's distance from reach_center over all q within the limits:\n"
                             "the later fixed translations, the tool's and each prismatic joint's largest travel\n"
                             "(inf for an unlimited prismatic joint). A target beyond it is Status.OutOfReach.")
      .def_property_readonly("joint_types", [](const Robot& mo) {
        std::vector<JointType> t;
        for (int i = 0; i < mo.dof(); ++i) t.push_back(mo.coordinate_type(i));
        return t;
      }, "Joint type per coordinate (n entries).")
      .def_property_readonly("joint_names", &Robot::coordinate_names,
                             "Name per coordinate (n entries): the joint's name; a mimic joint's master's for a "
                             "coupled coordinate.")
      .def_property_readonly("couplings", [](const Robot& mo) {
        std::vector<std::tuple<int, double, double>> t;
        for (const Coupling& k : mo.couplings()) t.emplace_back(k.coordinate, k.multiplier, k.offset);
        return t;
      }, "Per link, (coordinate, multiplier, offset): link i moves by multiplier * q[coordinate] + offset\n"
         "((i, 1.0, 0.0) for every link of a robot without coupled (mimic) joints).")
      .def_property_readonly("coupled", &Robot::coupled, "True when some link follows a coupled (mimic) joint.")
      .def_property_readonly("has_inertias", &Robot::has_inertias, "True when usable link inertias are present.")
      .def_property_readonly("inertia_problem", &Robot::inertia_problem,
                             "Why the given link inertias are unusable for dynamics ('' when usable or absent).")
      .def_property_readonly("inertias", [](const Robot& mo) -> py::object {
        if (!mo.has_inertias()) return py::none();
        return py::cast(mo.inertias());
      }, "Link inertias (list[Inertia]) or None.")
      .def("mid_configuration", &Robot::mid_configuration,
           "Mid-point of the joint limits (0 for unlimited joints): the default IK seed.")
      .def("within_limits", [](const Robot& mo, const DoubleArg& q, double tol) {
        return mo.within_limits(to_vector(q, mo.dof(), "q"), tol);
      }, py::arg("q"), py::arg("tol") = 0.0, "True when lower - tol <= q <= upper + tol.");
}

}  // namespace directik::bindings
