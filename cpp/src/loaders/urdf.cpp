// The URDF loader, Robot::from_urdf (its rules are documented at the declaration in robot.hpp).
//
// The parser is TinyXML-2 (no DTD processing at all; the loader refuses DTD declarations
// before parsing, so neither entity expansion nor external entities can happen). urdfdom (the
// ROS parser) was not used: its parseURDF returns null and reports why only through
// console_bridge's log, so no message could name the joint or list the links; it requires
// <limit> on revolute joints and a single-rooted tree of the whole file (visuals, materials
// included), which refuses chains of files whose other parts it dislikes; Debian's 3.0 builds on
// the unmaintained TinyXML 1 (in its public header) and exports absolute library paths rather
// than targets. What the loader needs (joints, origins, axes, limits, mimic, inertials) is a
// small part of the format.

#include <tinyxml2.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstring>
#include <fstream>
#include <limits>
#include <map>
#include <optional>
#include <set>
#include <sstream>

#include "directik/error.hpp"
#include "directik/robot.hpp"
#include "loaders/read_file.hpp"
#include "loaders/urdf_geometry.hpp"
#include "loaders/utf8.hpp"

namespace directik {

namespace {

using tinyxml2::XMLElement;

std::string quoted(const std::string& s) { return "'" + s + "'"; }


std::string attr(const XMLElement* e, const char* name, const char* fallback = "") {
  const char* v = e ? e->Attribute(name) : nullptr;
  return v ? std::string(v) : std::string(fallback);
}

// Whitespace-separated decimal numbers, parsed independently of the C locale.
std::vector<double> parse_numbers(const std::string& text, std::size_t count, const std::string& where) {
  std::vector<double> out;
  const char* p = text.data();
  const char* end = p + text.size();
  while (true) {
    while (p < end && std::isspace(static_cast<unsigned char>(*p))) ++p;
    if (p == end) break;
    const char* start = p;
    if (*p == '+') ++p;  // from_chars takes no leading '+'
    double v = 0.0;
    const auto [next, ec] = std::from_chars(p, end, v);
    if (ec != std::errc() || (next < end && !std::isspace(static_cast<unsigned char>(*next))) || next == start) {
      throw InvalidArgument(where + ": expected " + std::to_string(count) + " numbers, got " + quoted(text));
    }
    out.push_back(v);
    p = next;
  }
  bool finite = out.size() == count;
  for (double v : out) finite = finite && std::isfinite(v);
  if (!finite) {
    throw InvalidArgument(where + ": expected " + std::to_string(count) + " finite numbers, got " + quoted(text));
  }
  return out;
}

// The attribute's numbers, or fallback when the attribute is absent.
std::vector<double> numbers(const XMLElement* e, const char* name, std::size_t count, const std::string& where,
                            std::vector<double> fallback) {
  const char* v = e ? e->Attribute(name) : nullptr;
  if (!v) return fallback;
  return parse_numbers(v, count, where);
}

// R = Rz(yaw) Ry(pitch) Rx(roll), the URDF rpy convention.
Matrix3 rpy_matrix(double r, double p, double y) {
  const double cr = std::cos(r), sr = std::sin(r), cp = std::cos(p), sp = std::sin(p), cy = std::cos(y),
               sy = std::sin(y);
  Matrix3 R;
  R << cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr,  //
      sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr,   //
      -sp, cp * sr, cp * cr;
  return R;
}

Transform origin(const XMLElement* e, const std::string& where) {
  Transform T;
  if (!e) return T;
  const auto xyz = numbers(e, "xyz", 3, where + " origin xyz", {0, 0, 0});
  const auto rpy = numbers(e, "rpy", 3, where + " origin rpy", {0, 0, 0});
  T.p = Vector3(xyz[0], xyz[1], xyz[2]);
  T.R = rpy_matrix(rpy[0], rpy[1], rpy[2]);
  return T;
}

// Rotation R with R e_z = axis (unit): Rodrigues about e_z x axis.
Transform z_to_axis(const Vector3& axis) {
  Transform T;
  const double c = axis.z();
  if (c > 1.0 - 1e-15) return T;
  if (c < -1.0 + 1e-15) {
    T.R = Vector3(1.0, -1.0, -1.0).asDiagonal();
    return T;
  }
  Vector3 k = Vector3::UnitZ().cross(axis);
  const double s = k.norm();
  k /= s;
  Matrix3 K;
  K << 0, -k[2], k[1], k[2], 0, -k[0], -k[1], k[0], 0;
  T.R = Matrix3::Identity() + s * K + (1.0 - c) * (K * K);
  return T;
}

// A rigid body in some frame: mass, COM and inertia about the COM.
struct Body {
  double mass = 0.0;
  Vector3 com = Vector3::Zero();
  Matrix3 inertia = Matrix3::Zero();
};

std::optional<Body> link_inertial(const XMLElement* link, const std::string& where) {
  const XMLElement* inertial = link->FirstChildElement("inertial");
  if (!inertial) return std::nullopt;
  const XMLElement* mass_e = inertial->FirstChildElement("mass");
  const char* mass_text = mass_e ? mass_e->Attribute("value") : nullptr;
  if (!mass_text) throw InvalidArgument(where + " mass: expected 1 numbers, got nothing");
  Body b;
  b.mass = parse_numbers(mass_text, 1, where + " mass")[0];
  const Transform T = origin(inertial->FirstChildElement("origin"), where + " inertial");
  const XMLElement* ie = inertial->FirstChildElement("inertia");
  const char* names[] = {"ixx", "ixy", "ixz", "iyy", "iyz", "izz"};
  double v[6] = {0, 0, 0, 0, 0, 0};
  for (int k = 0; k < 6; ++k) {
    v[k] = numbers(ie, names[k], 1, where + " inertia " + names[k], {0.0})[0];
  }
  Matrix3 I_local;
  I_local << v[0], v[1], v[2], v[1], v[3], v[4], v[2], v[4], v[5];
  b.com = T.p;
  b.inertia = T.R * I_local * T.R.transpose();
  return b;
}

// The body given in frame B, expressed in frame A (T = A_T_B).
Body moved(const Body& b, const Transform& T) {
  return Body{b.mass, T.R * b.com + T.p, T.R * b.inertia * T.R.transpose()};
}

// Two bodies in one frame combined (parallel-axis theorem). A negative mass is not averaged
// away: the result keeps it (the most negative of the two), so that detail::inertia_problem
// refuses the body, as it refuses a negative mass given directly (a +1 kg and a -1 kg link
// must not merge into a massless body that passes the checks). NaN propagates.
Body merged(const Body& a, const Body& b) {
  if (a.mass < 0.0 || b.mass < 0.0) return a.mass <= b.mass ? a : b;
  const double m = a.mass + b.mass;
  if (m == 0.0) return Body{0.0, Vector3::Zero(), a.inertia + b.inertia};
  Body out;
  out.mass = m;
  out.com = (a.mass * a.com + b.mass * b.com) / m;
  for (const Body* k : {&a, &b}) {
    const Vector3 d = k->com - out.com;
    out.inertia += k->inertia + k->mass * (d.dot(d) * Matrix3::Identity() - d * d.transpose());
  }
  return out;
}

struct Source {
  std::string text;
  std::string where;  // "URDF 'path'" or "URDF text"
  bool from_file = false;
  std::string path;  // the file, when from_file
};

// Refuses a <robot>, <link> or <joint> whose name is not valid UTF-8, on the chain or not: the
// names reach Python as str (name, joint_names, repr, pickle), which could not decode them.
void check_utf8_names(const Source& src, const XMLElement* root) {
  for (const XMLElement* e = root; e; e = e == root ? root->FirstChildElement() : e->NextSiblingElement()) {
    if (e != root && std::strcmp(e->Name(), "link") != 0 && std::strcmp(e->Name(), "joint") != 0) continue;
    const char* name = e->Attribute("name");
    if (name && !detail::is_valid_utf8(name)) {
      throw InvalidArgument(src.where + ": expected UTF-8 names, got a <" + e->Name() + "> named " + quoted(name) +
                            " whose name is not valid UTF-8 (each invalid byte shown as '?'); re-save the file as UTF-8");
    }
  }
}

Source read_source(const std::string& path_or_xml) {
  const std::size_t first = path_or_xml.find_first_not_of(" \t\r\n");
  if (first != std::string::npos && path_or_xml[first] == '<') return {path_or_xml, "URDF text", false, ""};
  struct stat info {};
  if (::stat(path_or_xml.c_str(), &info) != 0) {
    throw InvalidArgument("URDF: expected a readable file or XML text, got " + quoted(path_or_xml) + " (" +
                          std::strerror(errno) + ")");
  }
  return {detail::read_bounded_file(path_or_xml, "URDF"), "URDF " + quoted(path_or_xml), true, path_or_xml};
}

// Refuses DTD declarations before parsing: entity declarations (expansion bombs, external
// entities) and external DTDs. A bare <!DOCTYPE robot> is harmless and allowed.
void refuse_dtd(const Source& src) {
  const std::string& t = src.text;
  if (t.find("<!ENTITY") != std::string::npos) {
    throw InvalidArgument(src.where +
                          ": expected a URDF without entity declarations, got <!ENTITY ...> (entity expansion and "
                          "external entities are refused)");
  }
  const std::size_t doctype = t.find("<!DOCTYPE");
  if (doctype != std::string::npos) {
    const std::size_t close = t.find('>', doctype);
    const std::string decl = t.substr(doctype, close == std::string::npos ? std::string::npos : close - doctype + 1);
    if (decl.find("SYSTEM") != std::string::npos || decl.find("PUBLIC") != std::string::npos) {
      throw InvalidArgument(src.where + ": expected a URDF without an external DTD, got " + decl +
                            " (external entities are refused)");
    }
  }
}

[[noreturn]] void refuse_xacro(const Source& src, const std::string& found) {
  const std::string input = src.from_file ? src.where.substr(5) : "robot.urdf.xacro";
  throw InvalidArgument(src.where + ": expected a URDF, got xacro input (" + found +
                        "); expand it first: xacro " + input + " > robot.urdf");
}

// The first xacro construct in the document (a <xacro:...> element or a ${...} / $(...)
// substitution in an attribute), or "". A bare xmlns:xacro declaration is not one: expanded files
// keep it.
std::string find_xacro(const XMLElement* e) {
  if (std::strncmp(e->Name(), "xacro:", 6) == 0) return std::string("<") + e->Name() + ">";
  for (const tinyxml2::XMLAttribute* a = e->FirstAttribute(); a; a = a->Next()) {
    if (std::strstr(a->Value(), "${") || std::strstr(a->Value(), "$(")) {
      return std::string(a->Name()) + "=\"" + a->Value() + "\" on <" + e->Name() + ">";
    }
  }
  for (const XMLElement* c = e->FirstChildElement(); c; c = c->NextSiblingElement()) {
    std::string found = find_xacro(c);
    if (!found.empty()) return found;
  }
  return {};
}

std::string list_names(const std::vector<std::string>& names) {
  std::string out = "[";
  for (const std::string& name : names) out += (out.size() > 1 ? ", " : "") + quoted(name);
  return out + "]";
}

std::string list_names(const std::map<std::string, const XMLElement*>& links) {
  std::vector<std::string> names;
  for (const auto& entry : links) names.push_back(entry.first);
  return list_names(names);
}

// Step 1: the document, parsed and checked: no DTD, well-formed XML, no xacro, a <robot> root,
// UTF-8 names. Returns the <robot> element (owned by doc).
const XMLElement* parse_document(const Source& src, tinyxml2::XMLDocument& doc) {
  refuse_dtd(src);
  if (doc.Parse(src.text.data(), src.text.size()) != tinyxml2::XML_SUCCESS) {
    throw InvalidArgument(src.where + ": expected well-formed XML, got a parse error: " + doc.ErrorStr());
  }
  const XMLElement* root = doc.RootElement();
  if (!root) throw InvalidArgument(src.where + ": expected a root element <robot>, got none");
  const std::string xacro = find_xacro(root);
  if (!xacro.empty()) refuse_xacro(src, xacro);
  if (std::strcmp(root->Name(), "robot") != 0) {
    throw InvalidArgument(src.where + ": expected root element <robot>, got <" + root->Name() + ">");
  }
  check_utf8_names(src, root);
  return root;
}

using LinkMap = std::map<std::string, const XMLElement*>;

// Step 2: every <link> by name (names present and unique).
LinkMap collect_links(const Source& src, const XMLElement* root) {
  LinkMap links;
  for (const XMLElement* e = root->FirstChildElement("link"); e; e = e->NextSiblingElement("link")) {
    const char* name = e->Attribute("name");
    if (!name) throw InvalidArgument(src.where + ": expected every <link> to have a name, got one without");
    if (!links.emplace(name, e).second) {
      throw InvalidArgument(src.where + ": expected unique link names, got " + quoted(name) + " twice");
    }
  }
  return links;
}

void require_link(const Source& src, const LinkMap& links, const std::string& name) {
  if (!links.count(name)) {
    throw InvalidArgument(src.where + ": expected a link named " + quoted(name) + ", got links " + list_names(links));
  }
}

// The joint's <parent> and <child> both present and naming links.
void check_joint_ends(const Source& src, const LinkMap& links, const XMLElement* j) {
  const std::string where = src.where + " joint " + quoted(attr(j, "name"));
  const XMLElement* parent = j->FirstChildElement("parent");
  const XMLElement* child = j->FirstChildElement("child");
  if (!parent || !child) throw InvalidArgument(where + ": expected <parent> and <child>, got neither or one");
  for (const auto& [role, e] : {std::pair<const char*, const XMLElement*>{"parent", parent}, {"child", child}}) {
    const char* link = e->Attribute("link");
    if (!link || !links.count(link)) {
      throw InvalidArgument(where + ": expected its " + role + " to name a <link>, got " +
                            (link ? quoted(link) : std::string("none")));
    }
  }
}

// Step 3: the joint above each link (child link name -> joint), refusing a link with two parents.
LinkMap collect_parent_joints(const Source& src, const XMLElement* root, const LinkMap& links) {
  LinkMap joint_to_child;
  for (const XMLElement* j = root->FirstChildElement("joint"); j; j = j->NextSiblingElement("joint")) {
    check_joint_ends(src, links, j);
    const std::string child_name = j->FirstChildElement("child")->Attribute("link");
    if (!joint_to_child.emplace(child_name, j).second) {
      throw InvalidArgument(src.where + ": link " + quoted(child_name) +
                            " expected one parent joint, got two (not a tree)");
    }
  }
  return joint_to_child;
}

// Step 4: the joints from base_link down to tip_link, in chain order (base to tip).
std::vector<const XMLElement*> chain_joints(const Source& src, const LinkMap& joint_to_child,
                                            const std::string& base_link, const std::string& tip_link) {
  std::vector<const XMLElement*> path;
  for (std::string link = tip_link; link != base_link;) {
    if (path.size() > joint_to_child.size()) {
      throw InvalidArgument(src.where + ": expected a tree of links, got a cycle of joints through " + quoted(link));
    }
    const auto it = joint_to_child.find(link);
    if (it == joint_to_child.end()) {
      throw InvalidArgument(src.where + ": expected " + quoted(tip_link) + " to be a descendant of " +
                            quoted(base_link) + ", got no serial chain between them");
    }
    path.push_back(it->second);
    link = it->second->FirstChildElement("parent")->Attribute("link");
  }
  std::reverse(path.begin(), path.end());
  return path;
}

// The links that are no joint's child.
std::vector<std::string> root_links(const LinkMap& links, const LinkMap& joint_to_child) {
  std::vector<std::string> roots;
  for (const auto& [name, e] : links) {
    (void)e;
    if (!joint_to_child.count(name)) roots.push_back(name);
  }
  return roots;
}

// True when link lies below ancestor (walking up at most one step per joint, so a cycle ends).
bool is_below(const LinkMap& joint_to_child, std::string link, const std::string& ancestor) {
  for (std::size_t steps = 0; steps <= joint_to_child.size(); ++steps) {
    const auto it = joint_to_child.find(link);
    if (it == joint_to_child.end()) return false;
    link = it->second->FirstChildElement("parent")->Attribute("link");
    if (link == ancestor) return true;
  }
  return false;
}

// The links below base that are no joint's parent.
std::vector<std::string> leaves_below(const LinkMap& links, const LinkMap& joint_to_child, const std::string& base) {
  std::set<std::string> parents;
  for (const auto& [child, j] : joint_to_child) {
    (void)child;
    parents.insert(j->FirstChildElement("parent")->Attribute("link"));
  }
  std::vector<std::string> leaves;
  for (const auto& [name, e] : links) {
    (void)e;
    if (!parents.count(name) && is_below(joint_to_child, name, base)) leaves.push_back(name);
  }
  return leaves;
}


// The chain's ends: base_link, or the root link when it is empty; tip_link, or the one leaf
// below the base when it is empty. An ambiguous default is refused, listing the candidates.
std::pair<std::string, std::string> chain_ends(const Source& src, const LinkMap& links, const LinkMap& joint_to_child,
                                               std::string base_link, std::string tip_link) {
  const std::vector<std::string> roots = root_links(links, joint_to_child);
  if (base_link.empty()) {
    if (roots.size() != 1) {
      throw InvalidArgument(src.where + ": expected one root link to default base_link to, got roots " +
                            list_names(roots) + "; pass base_link");
    }
    base_link = roots.front();
  }
  if (tip_link.empty()) {
    const std::vector<std::string> leaves = leaves_below(links, joint_to_child, base_link);
    if (leaves.size() != 1) {
      throw InvalidArgument(src.where + ": expected one leaf link below base " + quoted(base_link) +
                            " to default tip_link to, got leaves " + list_names(leaves) + " (root links " +
                            list_names(roots) + "); pass tip_link");
    }
    tip_link = leaves.front();
  }
  return {base_link, tip_link};
}

// ---- <mimic> joints (coupled joints) ----

// A chain joint's <mimic>: it moves by multiplier * q_master + offset.
struct Mimic {
  std::string master;       // empty: an independent joint
  double multiplier = 1.0;  // URDF default
  double offset = 0.0;      // URDF default
};

Mimic read_mimic(const XMLElement* j, const std::string& where) {
  Mimic m;
  const XMLElement* e = j->FirstChildElement("mimic");
  if (!e) return m;
  m.master = attr(e, "joint");
  if (m.master.empty()) throw InvalidArgument(where + " <mimic>: expected a joint attribute naming the master joint, got none");
  m.multiplier = numbers(e, "multiplier", 1, where + " mimic multiplier", {1.0})[0];
  m.offset = numbers(e, "offset", 1, where + " mimic offset", {0.0})[0];
  if (m.multiplier == 0.0) {
    throw InvalidArgument(where + " <mimic>: expected a non-zero multiplier, got 0 (the joint would not follow " +
                          quoted(m.master) + "; make it a fixed joint instead)");
  }
  return m;
}

// The joint's limits: continuous joints and joints without <limit> are unlimited; a missing
// attribute is 0 (the URDF default).
std::pair<double, double> joint_limits(const XMLElement* j, const std::string& where) {
  const XMLElement* limit = j->FirstChildElement("limit");
  if (attr(j, "type") == "continuous" || !limit) {
    return {-std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity()};
  }
  return {numbers(limit, "lower", 1, where + " limit lower", {0.0})[0],
          numbers(limit, "upper", 1, where + " limit upper", {0.0})[0]};
}

// The robot's coordinates from the chain's links and their <mimic> elements: one per independent
// chain joint, one per master joint (in the chain or not) shared by the joints that mimic it, in
// the order of their first link. A coordinate's limits: its own joint's (the master's), intersected
// with each mimic link's limits mapped back through (theta - offset) / multiplier.
class MimicCoordinates {
 public:
  MimicCoordinates(const Source& src, const XMLElement* root, std::vector<std::string>* warnings)
      : src_(src), root_(root), warnings_(warnings) {}

  // Link i of the chain (its joint element, limits and mimic), in chain order.
  void add_link(const XMLElement* j, const Mimic& mimic, double lower, double upper) {
    const std::string name = attr(j, "name");
    const std::string where = src_.where + " joint " + quoted(name);
    if (mimic.master.empty()) {
      couplings_.push_back(Coupling{coordinate(name), 1.0, 0.0});
      own_limits_[static_cast<std::size_t>(couplings_.back().coordinate)] = true;
      intersect(couplings_.back().coordinate, lower, upper, where);
      return;
    }
    any_ = true;
    check_master(mimic, where);
    const int c = coordinate(mimic.master);
    couplings_.push_back(Coupling{c, mimic.multiplier, mimic.offset});
    // + 0.0: no -0 limit ((0 - 0) / -1 is -0).
    const double a = (lower - mimic.offset) / mimic.multiplier + 0.0, b = (upper - mimic.offset) / mimic.multiplier + 0.0;
    intersect(c, std::min(a, b), std::max(a, b), where + " (mimic of " + quoted(mimic.master) + ")");
  }

  bool any() const { return any_; }

  // The coordinates whose joints are not on the chain (outside masters) take their own limits.
  Robot robot(std::vector<Link> links, Transform tool, std::optional<std::vector<Inertia>> inertias,
              const std::string& name) {
    for (std::size_t c = 0; c < names_.size(); ++c) {
      if (own_limits_[c]) continue;
      const std::string where = src_.where + " joint " + quoted(names_[c]);
      const auto [lo, hi] = joint_limits(find_joint(names_[c]), where);
      intersect(static_cast<int>(c), lo, hi, where + " (master, not in the chain)");
    }
    const auto n = static_cast<Eigen::Index>(names_.size());
    return Robot(std::move(links), couplings_, names_, Eigen::Map<const Eigen::VectorXd>(lower_.data(), n),
                 Eigen::Map<const Eigen::VectorXd>(upper_.data(), n), Transform::identity(), tool,
                 Vector3(0.0, 0.0, -9.81), std::move(inertias), name);
  }

 private:
  int coordinate(const std::string& joint) {
    for (std::size_t c = 0; c < names_.size(); ++c) {
      if (names_[c] == joint) return static_cast<int>(c);
    }
    names_.push_back(joint);
    lower_.push_back(-std::numeric_limits<double>::infinity());
    upper_.push_back(std::numeric_limits<double>::infinity());
    own_limits_.push_back(false);
    return static_cast<int>(names_.size()) - 1;
  }

  void intersect(int c, double lo, double hi, const std::string& where) {
    const auto k = static_cast<std::size_t>(c);
    const bool moved = lower_[k] < upper_[k];
    lower_[k] = std::max(lower_[k], lo);
    upper_[k] = std::min(upper_[k], hi);
    if (moved && lower_[k] == upper_[k] && lo < hi && warnings_) {
      std::ostringstream msg;
      msg << where << ": its limits [" << lo << ", " << hi << "] leave coordinate " << quoted(names_[k])
          << " the single value " << lower_[k]
          << " (the limits of the joints that share it do not overlap otherwise); it stays a coordinate, held there";
      warnings_->push_back(msg.str());
    }
    if (lower_[k] > upper_[k]) {
      std::ostringstream msg;
      msg << where << ": expected limits that overlap those of the other joints on coordinate " << quoted(names_[k])
          << ", got an empty range [" << lower_[k] << ", " << upper_[k] << "] after intersecting [" << lo << ", " << hi
          << "]";
      throw InvalidArgument(msg.str());
    }
  }

  const XMLElement* find_joint(const std::string& name) const {
    for (const XMLElement* j = root_->FirstChildElement("joint"); j; j = j->NextSiblingElement("joint")) {
      if (attr(j, "name") == name) return j;
    }
    return nullptr;
  }

  // The master exists, moves, and is no mimic joint itself.
  void check_master(const Mimic& mimic, const std::string& where) const {
    const XMLElement* m = find_joint(mimic.master);
    if (!m) {
      throw InvalidArgument(where + " <mimic>: expected a master joint named " + quoted(mimic.master) +
                            " in the file, got no joint of that name");
    }
    if (!is_moving_type(attr(m, "type"))) {
      throw InvalidArgument(where + " <mimic>: expected master joint " + quoted(mimic.master) +
                            " of type revolute, continuous or prismatic, got " + quoted(attr(m, "type")));
    }
    if (const XMLElement* e = m->FirstChildElement("mimic")) {
      throw InvalidArgument(where + " <mimic>: expected a master joint that is independent, got " +
                            quoted(mimic.master) + ", itself a mimic of " + quoted(attr(e, "joint")) +
                            " (chained mimic joints are not supported: make the joint mimic " +
                            quoted(attr(e, "joint")) + " directly)");
    }
  }

  static bool is_moving_type(const std::string& kind) {
    return kind == "revolute" || kind == "continuous" || kind == "prismatic";
  }

  const Source& src_;
  const XMLElement* root_;
  std::vector<std::string>* warnings_;
  std::vector<Coupling> couplings_;
  std::vector<std::string> names_;
  std::vector<double> lower_, upper_;
  std::vector<bool> own_limits_;  // a chain joint of that name set them (else: an outside master)
  bool any_ = false;
};

// The joint axis, unit length (URDF default x).
Vector3 joint_axis(const XMLElement* j, const std::string& where) {
  const auto axis_v = numbers(j->FirstChildElement("axis"), "xyz", 3, where + " axis", {1, 0, 0});
  const Vector3 axis(axis_v[0], axis_v[1], axis_v[2]);
  const double norm = axis.norm();
  if (norm < 1e-12) {
    std::ostringstream msg;
    msg << where << " axis: expected a non-zero vector, got [" << axis.transpose() << "]";
    throw InvalidArgument(msg.str());
  }
  return axis / norm;
}

// The warning for a moving joint that its limits hold still (lower == upper).
std::string frozen_joint_warning(const XMLElement* limit, double value, const std::string& where) {
  std::ostringstream msg;
  if (!limit->Attribute("lower") && !limit->Attribute("upper")) {
    msg << where << ": <limit> gives neither lower nor upper, so both are 0 (the URDF default): lower == upper "
        << "== 0 and the joint cannot move; it stays a joint of the robot, held at 0 by its limits (a joint "
           "meant to turn freely is type=\"continuous\")";
  } else {
    msg << where << ": lower == upper == " << value
        << ", so the joint cannot move; it stays a joint of the robot, held at that value by its limits";
  }
  return msg.str();
}

bool is_moving(const std::string& kind) {
  return kind == "revolute" || kind == "continuous" || kind == "prismatic";
}

// The collision geometry of the chain's bodies (step 5, beside the kinematics): each link's
// <collision> shapes in the frame of the body it rides on, with the links that fixed joints attach
// beside the chain; the SRDF's disabled pairs mapped onto bodies.
class GeometryBuilder {
 public:
  GeometryBuilder(const Source& src, const LinkMap& links, const XMLElement* root,
                  const std::vector<const XMLElement*>& chain)
      : src_(src), links_(links), chain_(chain.begin(), chain.end()) {
    context_.where = src.where;
    if (src.from_file) {
      const std::size_t slash = src.path.find_last_of('/');
      context_.base_dir = slash == std::string::npos ? "." : src.path.substr(0, slash + 1);
    }
    for (const XMLElement* j = root->FirstChildElement("joint"); j; j = j->NextSiblingElement("joint")) {
      children_.emplace(j->FirstChildElement("parent")->Attribute("link"), j);
    }
  }

  /// A new body (the base first, then one per moving joint), named after its first link.
  void add_body(const std::string& name) {
    names_.push_back(name);
    shapes_.emplace_back();
    problems_.emplace_back();
  }

  /// The geometry of URDF link `name` (pose T_body_link in the current body), and of the links
  /// fixed joints attach to it beside the chain.
  void add_link(const std::string& name, const Transform& T_body_link, std::size_t depth = 0) {
    const XMLElement* link = links_.at(name);
    detail::LinkCollisions got;
    detail::read_link_collisions(link, T_body_link, context_, got);
    auto& shapes = shapes_.back();
    shapes.insert(shapes.end(), got.shapes.begin(), got.shapes.end());
    // A problem quotes the file (a mesh filename): its bytes must not make the string undecodable.
    if (problems_.back().empty()) problems_.back() = detail::valid_utf8(got.problem);
    if (got.used_stl) stl_links_.push_back(quoted(name));
    link_body_[name] = static_cast<int>(names_.size()) - 1;
    if (depth > links_.size()) return;  // a cycle beside the chain
    const auto range = children_.equal_range(name);
    for (auto it = range.first; it != range.second; ++it) {
      const XMLElement* j = it->second;
      if (chain_.count(j) || attr(j, "type") != "fixed") continue;
      const Transform T = origin(j->FirstChildElement("origin"), src_.where + " joint " + quoted(attr(j, "name")));
      add_link(j->FirstChildElement("child")->Attribute("link"), T_body_link * T, depth + 1);
    }
  }

  /// The geometry, with the SRDF pairs (link names) that name two bodies of the robot.
  CollisionGeometry geometry(const std::vector<std::pair<std::string, std::string>>& srdf,
                             std::vector<std::string>* warnings) const {
    CollisionGeometry g;
    g.body_names = names_;
    g.shapes = shapes_;
    g.problems = problems_;
    for (const auto& [a, b] : srdf) {
      const auto ia = link_body_.find(a), ib = link_body_.find(b);
      if (ia != link_body_.end() && ib != link_body_.end() && ia->second != ib->second) {
        g.disabled.emplace_back(ia->second, ib->second);
      }
    }
    if (!stl_links_.empty() && warnings) {
      std::string list;
      for (const std::string& l : stl_links_) list += (list.empty() ? "" : ", ") + l;
      warnings->push_back(src_.where + ": the STL collision meshes of links " + list +
                          " are each replaced by a bounding shape that contains every vertex (a sphere, oriented "
                          "box or capsule, whichever is smallest): distances to it are conservative, never larger "
                          "than to the mesh; give primitive <collision> shapes for exact distances");
    }
    return g;
  }

 private:
  const Source& src_;
  const LinkMap& links_;
  std::set<const XMLElement*> chain_;
  std::multimap<std::string, const XMLElement*> children_;  // parent link -> joints
  detail::UrdfMeshContext context_;
  std::vector<std::string> names_, problems_;
  std::vector<std::vector<Shape>> shapes_;
  std::map<std::string, int> link_body_;
  std::vector<std::string> stl_links_;
};

// Steps 5 and 6: the chain's joints folded into Links (fixed joints into the neighbouring
// transforms), their limits, and the bodies they move (link inertials merged), with warnings.
class ChainBuilder {
 public:
  ChainBuilder(const Source& src, const XMLElement* root, const LinkMap& links, std::vector<std::string>* warnings,
               GeometryBuilder& geometry)
      : src_(src), links_(links), warnings_(warnings), geometry_(geometry), mimics_(src, root, warnings) {}

  void add_joint(const XMLElement* j) {
    const std::string kind = attr(j, "type");
    const std::string where = src_.where + " joint " + quoted(attr(j, "name"));
    const Transform T_origin = origin(j->FirstChildElement("origin"), where);
    if (kind == "fixed") {
      T_acc_ = T_acc_ * T_origin;
    } else if (is_moving(kind)) {
      add_moving(j, kind, where, T_origin);
    } else {
      throw InvalidArgument(where + ": expected joint type revolute, continuous, prismatic or fixed, got " +
                            quoted(kind));
    }
    add_inertial(links_.at(j->FirstChildElement("child")->Attribute("link")));
    geometry_.add_link(j->FirstChildElement("child")->Attribute("link"), T_acc_);
  }

  Robot robot(const std::string& base_link, const std::string& tip_link, const std::string& name) {
    if (links_out_.empty()) {
      throw InvalidArgument(src_.where + ": expected at least 1 moving joint between " + quoted(base_link) + " and " +
                            quoted(tip_link) + ", got 0");
    }
    auto inertias = body_inertias();
    if (mimics_.any()) return mimics_.robot(std::move(links_out_), T_acc_, std::move(inertias), name);
    const long n = static_cast<long>(links_out_.size());
    return Robot(std::move(links_out_), Eigen::Map<const Eigen::VectorXd>(lower_.data(), n),
                 Eigen::Map<const Eigen::VectorXd>(upper_.data(), n), Transform::identity(), T_acc_,
                 Vector3(0.0, 0.0, -9.81), std::move(inertias), name);
  }

 private:
  void add_moving(const XMLElement* j, const std::string& kind, const std::string& where, const Transform& T_origin) {
    const Mimic mimic = read_mimic(j, where);
    const Transform R_axis = z_to_axis(joint_axis(j, where));
    links_out_.push_back(Link{T_acc_ * T_origin * R_axis,
                              kind == "prismatic" ? JointType::Prismatic : JointType::Revolute, attr(j, "name")});
    add_limits(j->FirstChildElement("limit"), kind == "continuous", where);
    mimics_.add_link(j, mimic, lower_.back(), upper_.back());
    T_acc_ = R_axis.inverse();
    bodies_.emplace_back();
    body_links_.emplace_back();
    geometry_.add_body(j->FirstChildElement("child")->Attribute("link"));
  }

  // Continuous joints and joints without <limit> are unlimited; a missing attribute is 0.
  void add_limits(const XMLElement* limit, bool continuous, const std::string& where) {
    if (continuous || !limit) {
      lower_.push_back(-std::numeric_limits<double>::infinity());
      upper_.push_back(std::numeric_limits<double>::infinity());
      return;
    }
    lower_.push_back(numbers(limit, "lower", 1, where + " limit lower", {0.0})[0]);
    upper_.push_back(numbers(limit, "upper", 1, where + " limit upper", {0.0})[0]);
    if (lower_.back() == upper_.back() && warnings_) {
      warnings_->push_back(frozen_joint_warning(limit, lower_.back(), where));
    }
  }

  // The link's inertial merges into the body of the last moving joint (none before the first).
  void add_inertial(const XMLElement* link) {
    const std::string link_name = link->Attribute("name");
    const auto inertial = link_inertial(link, src_.where + " link " + quoted(link_name));
    if (!inertial || bodies_.empty()) return;
    any_inertial_ = true;
    bodies_.back() = merged(bodies_.back(), moved(*inertial, T_acc_));
    body_links_.back() += (body_links_.back().empty() ? "" : ", ") + quoted(link_name);
  }

  // The bodies as link inertias (nullopt when no link on the chain has an inertial), warning
  // about each that is unusable for dynamics.
  std::optional<std::vector<Inertia>> body_inertias() {
    if (!any_inertial_) return std::nullopt;
    std::vector<Inertia> inertias;
    for (std::size_t i = 0; i < bodies_.size(); ++i) {
      Inertia I;
      I.mass = bodies_[i].mass;
      I.com = bodies_[i].com;
      I.inertia_com = bodies_[i].inertia;
      const std::string problem = detail::inertia_problem(I);
      if (!problem.empty() && warnings_) {
        warnings_->push_back(src_.where + ": the inertia of the body that joint " +
                             quoted(links_out_[i].joint_name) + " moves (URDF links " + body_links_[i] +
                             ") is unusable for dynamics: " + problem +
                             "; the robot loads for kinematics and IK, and its dynamics raise MissingData");
      }
      inertias.push_back(I);
    }
    return inertias;
  }

  const Source& src_;
  const LinkMap& links_;
  std::vector<std::string>* warnings_;
  GeometryBuilder& geometry_;
  std::vector<Link> links_out_;
  std::vector<double> lower_, upper_;
  std::vector<Body> bodies_;
  std::vector<std::string> body_links_;  // URDF links merged into each body, for messages
  Transform T_acc_;                      // current moving frame (or base) _T_ current URDF link frame
  bool any_inertial_ = false;
  MimicCoordinates mimics_;              // the coordinates, when a chain joint is a <mimic> joint
};

Robot load_chain(const std::string& path_or_xml, const std::string& base_link, const std::string& tip_link,
                 std::vector<std::string>* warnings, const std::string& srdf) {
  const Source src = read_source(path_or_xml);
  tinyxml2::XMLDocument doc;
  const XMLElement* root = parse_document(src, doc);
  const LinkMap links = collect_links(src, root);
  for (const std::string& name : {base_link, tip_link}) {
    if (!name.empty()) require_link(src, links, name);
  }
  const LinkMap joint_to_child = collect_parent_joints(src, root, links);
  const auto [base, tip] = chain_ends(src, links, joint_to_child, base_link, tip_link);
  const std::vector<const XMLElement*> joints = chain_joints(src, joint_to_child, base, tip);
  GeometryBuilder geometry(src, links, root, joints);
  geometry.add_body(base);
  geometry.add_link(base, Transform::identity());
  ChainBuilder chain(src, root, links, warnings, geometry);
  for (const XMLElement* j : joints) chain.add_joint(j);
  const Robot robot = chain.robot(base, tip, attr(root, "name", "robot"));
  const auto disabled = srdf.empty() ? std::vector<std::pair<std::string, std::string>>() : detail::read_srdf_disabled(srdf);
  return robot.with_collision_geometry(geometry.geometry(disabled, warnings));
}

}  // namespace

Robot Robot::from_urdf(const std::string& path_or_xml, const std::string& base_link, const std::string& tip_link,
                       std::vector<std::string>* warnings, const std::string& srdf) {
  std::vector<std::string> found;
  try {
    Robot robot = load_chain(path_or_xml, base_link, tip_link, &found, srdf);
    if (warnings) {
      for (const std::string& w : found) warnings->push_back(detail::valid_utf8(w));
    }
    return robot;
  } catch (const InvalidArgument& e) {
    throw InvalidArgument(detail::valid_utf8(e.what()));
  }
}

}  // namespace directik
