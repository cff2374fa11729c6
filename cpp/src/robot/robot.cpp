#include "directik/robot.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "robot/checks.hpp"
#include "robot/link_form.hpp"
#include "directik/error.hpp"

namespace directik {

namespace {

// Far beyond any robot, and far enough from overflow that chains of them stay finite.
constexpr double kMaxTranslation = 1e6;  // m

/// T under the pose rule every transform entering the library follows (Transform::from_matrix:
/// round-off-level rotations kept bit for bit, float32-level ones projected onto SO(3), anything
/// else refused), with its translation bounded.
Transform rigid(const Transform& T, const char* what) {
  const Transform out = Transform::from_matrix(T.matrix(), what);
  const double t = T.p.cwiseAbs().maxCoeff();
  if (t > kMaxTranslation) {
    std::ostringstream msg;
    msg << what << ": expected translations within " << kMaxTranslation << " m, got " << t << " m";
    throw InvalidArgument(msg.str());
  }
  return out;
}

// The DH form of a fixed transform when it has one: R = RotX(alpha) RotZ(theta0) and
// p = (a, -sin(alpha) d, cos(alpha) d), reconstructed to within 1e-15 (relative for p).
detail::LinkForm link_form(const Transform& T) {
  detail::LinkForm f;
  f.cos_alpha = T.R(2, 2);
  f.sin_alpha = -T.R(1, 2);
  f.cos_theta0 = T.R(0, 0);
  f.sin_theta0 = -T.R(0, 1);
  f.a = T.p.x();
  f.d = f.cos_alpha * T.p.z() - f.sin_alpha * T.p.y();
  Matrix3 R;
  R << f.cos_theta0, -f.sin_theta0, 0.0,                                              //
      f.cos_alpha * f.sin_theta0, f.cos_alpha * f.cos_theta0, -f.sin_alpha,           //
      f.sin_alpha * f.sin_theta0, f.sin_alpha * f.cos_theta0, f.cos_alpha;
  const Vector3 p(f.a, -f.sin_alpha * f.d, f.cos_alpha * f.d);
  constexpr double tol = 1e-15;
  f.dh = (R - T.R).cwiseAbs().maxCoeff() <= tol &&
         (p - T.p).cwiseAbs().maxCoeff() <= tol * std::max(1.0, T.p.cwiseAbs().maxCoeff());
  return f;
}

/// Each coordinate's limits: lower in [-inf, finite], upper in [finite, +inf], lower <= upper.
void check_limits(const Eigen::VectorXd& lower_, const Eigen::VectorXd& upper_) {
  for (long i = 0; i < lower_.size(); ++i) {
    if (std::isnan(lower_[i]) || std::isnan(upper_[i]) || lower_[i] == std::numeric_limits<double>::infinity() ||
        upper_[i] == -std::numeric_limits<double>::infinity()) {
      std::ostringstream msg;
      msg << "joint " << i + 1 << " limits: expected lower in [-inf, finite] and upper in [finite, +inf], got ["
          << lower_[i] << ", " << upper_[i] << "]";
      throw InvalidArgument(msg.str());
    }
    if (lower_[i] > upper_[i]) {
      std::ostringstream msg;
      msg << "joint " << i + 1 << " limits: expected lower <= upper, got lower = " << lower_[i]
          << " > upper = " << upper_[i];
      throw InvalidArgument(msg.str());
    }
  }
}

}  // namespace

namespace detail {

std::string inertia_problem(const Inertia& I) {
  std::ostringstream msg;
  const bool finite = std::isfinite(I.mass) && I.com.allFinite() && I.inertia_com.allFinite();
  if (!finite) {
    msg << "expected finite mass, com and inertia, got mass " << I.mass << ", com [" << I.com.transpose()
        << "], inertia [" << I.inertia_com.row(0) << "; " << I.inertia_com.row(1) << "; " << I.inertia_com.row(2)
        << "]";
    return msg.str();
  }
  if (I.mass < 0.0) {
    msg << "expected mass >= 0, got " << I.mass << " kg";
    return msg.str();
  }
  const Matrix3 sym = 0.5 * (I.inertia_com + I.inertia_com.transpose());
  const Eigen::Vector3d m = Eigen::SelfAdjointEigenSolver<Matrix3>(sym, Eigen::EigenvaluesOnly).eigenvalues();
  constexpr double kMinRadius = 1e-3;  // m: the mass spread over at least a millimetre
  const double scale =
      std::max({m.cwiseAbs().maxCoeff(), I.mass * I.com.squaredNorm(), I.mass * kMinRadius * kMinRadius});
  if (!std::isfinite(scale)) {  // every entry finite, but m |com|^2 overflows: so would the dynamics
    msg << "expected an inertia scale max(|principal moment|, m |com|^2) that is finite, got an overflow (mass "
        << I.mass << " kg, largest |com| entry " << I.com.cwiseAbs().maxCoeff() << " m)";
    return msg.str();
  }
  const double tol = kInertiaTolerance * scale;
  const double asym = (I.inertia_com - I.inertia_com.transpose()).cwiseAbs().maxCoeff();
  if (asym > tol) {
    msg << "expected a symmetric 3x3 inertia (to " << kInertiaTolerance << " of its scale " << scale
        << " kg m^2), got asymmetry " << asym;
    return msg.str();
  }
  if (m.minCoeff() < -tol) {
    msg << "expected non-negative principal moments (to " << kInertiaTolerance << " of the inertia scale " << scale
        << " kg m^2), got " << m.transpose();
    return msg.str();
  }
  return {};
}

void throw_missing_inertias(const Robot& robot) {
  if (!robot.inertia_problem().empty()) {
    throw MissingData("robot '" + robot.name() + "' has no usable link inertias (dynamics needs them; kinematics and IK "
                      "do not): " + robot.inertia_problem());
  }
  throw MissingData("robot '" + robot.name() + "' has no link inertias; dynamics needs mass, com and inertia per link");
}

}  // namespace detail

Robot::Robot(const Robot& other) = default;
Robot::Robot(Robot&& other) noexcept = default;
Robot& Robot::operator=(const Robot& other) = default;
Robot& Robot::operator=(Robot&& other) noexcept = default;
Robot::~Robot() = default;

Robot::Robot(std::vector<Link> links, Eigen::VectorXd lower, Eigen::VectorXd upper, Transform base,
             Transform tool, Vector3 gravity, std::optional<std::vector<Inertia>> inertias, std::string name)
    : Robot(std::move(links), {}, {}, std::move(lower), std::move(upper), base, tool, gravity, std::move(inertias),
            std::move(name)) {}

Robot::Robot(std::vector<Link> links, std::vector<Coupling> couplings, std::vector<std::string> coordinate_names,
             Eigen::VectorXd lower, Eigen::VectorXd upper, Transform base, Transform tool, Vector3 gravity,
             std::optional<std::vector<Inertia>> inertias, std::string name)
    : links_(std::move(links)),
      lower_(std::move(lower)),
      upper_(std::move(upper)),
      base_(base),
      tool_(tool),
      gravity_(gravity),
      inertias_(std::move(inertias)),
      name_(std::move(name)) {
  const long n = static_cast<long>(links_.size());
  if (n == 0) {
    throw InvalidArgument("chain: expected at least 1 joint, got 0");
  }
  for (std::size_t i = 0; i < links_.size(); ++i) {
    if (links_[i].joint_name.empty()) links_[i].joint_name = "q" + std::to_string(i + 1);
  }
  set_couplings(std::move(couplings), std::move(coordinate_names));
  const long nq = static_cast<long>(coordinate_names_.size());
  detail::check_size("lower limits", nq, lower_.size());
  detail::check_size("upper limits", nq, upper_.size());
  check_limits(lower_, upper_);
  for (long i = 0; i < n; ++i) {
    links_[i].fixed = rigid(links_[i].fixed, ("fixed transform of link " + std::to_string(i + 1)).c_str());
  }
  base_ = rigid(base_, "base transform");
  tool_ = rigid(tool_, "tool transform");
  forms_.reserve(links_.size());
  for (const Link& link : links_) forms_.push_back(link_form(link.fixed));
  base_identity_ = base_.R == Matrix3::Identity() && base_.p == Vector3::Zero();
  tool_identity_ = tool_.R == Matrix3::Identity() && tool_.p == Vector3::Zero();
  detail::check_finite("gravity", gravity_.data(), 3);
  set_reach();
  collision_ = detail::default_collision_data(links_.size());
  if (inertias_) {
    detail::check_size("inertias", n, static_cast<long>(inertias_->size()));
    for (long i = 0; i < n; ++i) {
      const std::string problem = detail::inertia_problem((*inertias_)[static_cast<std::size_t>(i)]);
      if (!problem.empty()) {
        inertia_problem_ = "inertia of link " + std::to_string(i + 1) + " (joint '" +
                           links_[static_cast<std::size_t>(i)].joint_name + "'): " + problem;
        rejected_inertias_ = std::move(inertias_);  // kept so that a copy or pickle says the same
        inertias_.reset();
        break;
      }
    }
  }
}

// Soundness of the reach bound. Write the flange position as the nested sum
//   p = c + R_0 (m_1 + M_1 (t_1 + R_1 (m_2 + M_2 (t_2 + ... (m_n + M_n t_tool)))))
// where c = reach_center_ (the translation of base * links[0].fixed) and R_0 its rotation, each
// joint motion Motion_i = (M_i, m_i) is a rotation about the local z axis through the origin
// (m_i = 0, revolute) or a translation m_i = (0, 0, q_i) (prismatic), and (R_i, t_i) =
// links[i].fixed for i = 1..n-1. Rotations preserve length, so by the triangle inequality
// |p - c| <= sum_i |m_i| + sum_{i>=1} |t_i| + |t_tool|, and |m_i| = |q_i| <= max(|lower_i|, |upper_i|)
// within the limits. The bound depends on no q, so it holds for every configuration.
void Robot::set_reach() {
  const Transform first = base_ * links_.front().fixed;
  reach_center_ = first.p;
  double radius = tool_.p.norm();
  for (std::size_t i = 0; i < links_.size(); ++i) {
    if (i > 0) radius += links_[i].fixed.p.norm();
    if (links_[i].type != JointType::Prismatic) continue;
    if (couplings_.empty()) {
      radius += std::max(std::abs(lower_[static_cast<long>(i)]), std::abs(upper_[static_cast<long>(i)]));
    } else {  // the link's travel m q + b over the coordinate's limits (inf where q is unlimited)
      const Coupling& k = couplings_[i];
      const double lo = k.multiplier * lower_[k.coordinate] + k.offset, hi = k.multiplier * upper_[k.coordinate] + k.offset;
      radius += std::max(std::abs(lo), std::abs(hi));
    }
  }
  reach_radius_ = radius;
}

const std::vector<Inertia>& Robot::inertias() const {
  if (!inertias_) detail::throw_missing_inertias(*this);
  return *inertias_;
}

bool Robot::is_continuous(int i) const {
  if (coordinate_type(i) != JointType::Revolute || std::isfinite(lower_[i]) || std::isfinite(upper_[i])) return false;
  for (const Coupling& k : couplings_) {
    if (k.coordinate == i && k.multiplier != std::round(k.multiplier)) return false;
  }
  return true;
}

JointType Robot::coordinate_type(int i) const {
  if (couplings_.empty()) return links_[static_cast<std::size_t>(i)].type;
  for (std::size_t k = 0; k < links_.size(); ++k) {
    if (couplings_[k].coordinate == i) return links_[k].type;
  }
  return JointType::Revolute;  // unreachable: set_couplings requires a link per coordinate
}

std::pair<double, double> Robot::sample_interval(int i) const {
  const double lo = lower_[i], hi = upper_[i];
  if (std::isfinite(lo) && std::isfinite(hi)) return {lo, hi};
  // Unlimited sides: one turn for a revolute joint, one metre for a prismatic one.
  const double span = coordinate_type(i) == JointType::Revolute ? 2.0 * M_PI : 1.0;
  if (std::isfinite(lo)) return {lo, lo + span};
  if (std::isfinite(hi)) return {hi - span, hi};
  return {-0.5 * span, 0.5 * span};
}

Eigen::VectorXd Robot::mid_configuration() const {
  Eigen::VectorXd q(dof());
  for (int i = 0; i < dof(); ++i) {
    const bool lo = std::isfinite(lower_[i]), hi = std::isfinite(upper_[i]);
    // 0.5 lower + 0.5 upper: the sum overflows for limits beyond +-9e307.
    q[i] = (lo && hi) ? 0.5 * lower_[i] + 0.5 * upper_[i] : lo ? lower_[i] : hi ? upper_[i] : 0.0;
  }
  return q;
}

void Robot::check_configuration(const Eigen::Ref<const Eigen::VectorXd>& q, const char* what) const {
  detail::check_size(what, dof(), q.size());
  detail::check_finite(what, q.data(), q.size());
}

bool Robot::within_limits(const Eigen::Ref<const Eigen::VectorXd>& q, double tol) const {
  for (int i = 0; i < dof(); ++i) {
    if (q[i] < lower_[i] - tol || q[i] > upper_[i] + tol) return false;
  }
  return true;
}

// ---- couplings (mimic joints) ----

namespace {
[[noreturn]] void coupling_error(std::size_t link, const Link& l, const std::string& what) {
  throw InvalidArgument("coupling of link " + std::to_string(link + 1) + " (joint '" + l.joint_name + "'): " + what);
}
}  // namespace

namespace {

/// The number of coordinates: the names given, else the largest index + 1.
int coordinate_count(const std::vector<Coupling>& couplings, const std::vector<std::string>& names) {
  int count = 0;
  for (const Coupling& k : couplings) count = std::max(count, k.coordinate + 1);
  return names.empty() ? count : static_cast<int>(names.size());
}

/// Checks each link's coupling; returns the first link of each coordinate (throws for none).
std::vector<int> check_couplings(const std::vector<Link>& links, const std::vector<Coupling>& couplings, int count) {
  std::vector<int> first(static_cast<std::size_t>(count), -1);
  for (std::size_t i = 0; i < links.size(); ++i) {
    const Coupling& k = couplings[i];
    if (k.coordinate < 0 || k.coordinate >= count) {
      coupling_error(i, links[i], "expected a coordinate index in [0, " + std::to_string(count) + "), got " +
                                      std::to_string(k.coordinate));
    }
    if (!std::isfinite(k.multiplier) || k.multiplier == 0.0) {
      coupling_error(i, links[i], "expected a finite non-zero multiplier, got " + detail::format_number(k.multiplier));
    }
    if (!std::isfinite(k.offset)) coupling_error(i, links[i], "expected a finite offset, got " + detail::format_number(k.offset));
    int& f = first[static_cast<std::size_t>(k.coordinate)];
    if (f < 0) {
      f = static_cast<int>(i);
    } else if (links[static_cast<std::size_t>(f)].type != links[i].type) {
      coupling_error(i, links[i], "expected the joint type of link " + std::to_string(f + 1) +
                                      " (same coordinate), got a revolute and a prismatic joint on one coordinate");
    }
  }
  for (int c = 0; c < count; ++c) {
    if (first[static_cast<std::size_t>(c)] < 0) {
      throw InvalidArgument("couplings: expected every coordinate to drive a link, got none for coordinate " +
                            std::to_string(c + 1) + " of " + std::to_string(count));
    }
  }
  return first;
}

bool is_identity(const std::vector<Coupling>& couplings) {
  for (std::size_t i = 0; i < couplings.size(); ++i) {
    const Coupling& k = couplings[i];
    if (k.coordinate != static_cast<int>(i) || k.multiplier != 1.0 || k.offset != 0.0) return false;
  }
  return true;
}

}  // namespace

void Robot::set_couplings(std::vector<Coupling> couplings, std::vector<std::string> names) {
  std::vector<std::string> link_names;
  for (const Link& l : links_) link_names.push_back(l.joint_name);
  if (couplings.empty()) {
    if (!names.empty() && names != link_names) {
      throw InvalidArgument("coordinate names: expected none (or the links' joint names) without couplings, got " +
                            std::to_string(names.size()) + " other names");
    }
    coordinate_names_ = std::move(link_names);
    return;
  }
  detail::check_size("couplings", static_cast<long>(links_.size()), static_cast<long>(couplings.size()));
  const int count = coordinate_count(couplings, names);
  const std::vector<int> first = check_couplings(links_, couplings, count);
  if (names.empty()) {
    for (const int f : first) names.push_back(links_[static_cast<std::size_t>(f)].joint_name);
  }
  coordinate_names_ = std::move(names);
  const bool identity = static_cast<std::size_t>(count) == links_.size() && is_identity(couplings);
  if (!(identity && coordinate_names_ == link_names)) couplings_ = std::move(couplings);  // else uncoupled, bit for bit
}

std::vector<Coupling> Robot::couplings() const {
  if (!couplings_.empty()) return couplings_;
  std::vector<Coupling> out(links_.size());
  for (std::size_t i = 0; i < out.size(); ++i) out[i].coordinate = static_cast<int>(i);
  return out;
}

void Robot::link_values(const Eigen::Ref<const Eigen::VectorXd>& q, Eigen::Ref<Eigen::VectorXd> theta) const {
  for (std::size_t i = 0; i < links_.size(); ++i) theta[static_cast<Eigen::Index>(i)] = link_value(q, i);
}

void Robot::link_rates(const Eigen::Ref<const Eigen::VectorXd>& qd, Eigen::Ref<Eigen::VectorXd> theta_d) const {
  for (std::size_t i = 0; i < links_.size(); ++i) {
    theta_d[static_cast<Eigen::Index>(i)] =
        couplings_.empty() ? qd[static_cast<Eigen::Index>(i)] : couplings_[i].multiplier * qd[couplings_[i].coordinate];
  }
}

void Robot::fold_link_forces(const Eigen::Ref<const Eigen::VectorXd>& f_theta, Eigen::Ref<Eigen::VectorXd> f_q) const {
  if (couplings_.empty()) {
    f_q = f_theta;
    return;
  }
  f_q.setZero();
  for (std::size_t i = 0; i < links_.size(); ++i) {
    f_q[couplings_[i].coordinate] += couplings_[i].multiplier * f_theta[static_cast<Eigen::Index>(i)];
  }
}

}  // namespace directik
