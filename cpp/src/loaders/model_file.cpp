#include "directik/model_file.hpp"

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <fstream>
#include <functional>
#include <nlohmann/json.hpp>
#include <sstream>

#include "directik/error.hpp"
#include "loaders/read_file.hpp"
#include "loaders/utf8.hpp"
#include "robot/kinematics_kernels.hpp"

namespace directik {

namespace {

using nlohmann::json;

std::string dump(const json& v) {
  std::string s = v.dump();
  if (s.size() > 200) {
    std::size_t cut = 200;
    while (cut > 0 && (static_cast<unsigned char>(s[cut]) & 0xC0) == 0x80) --cut;  // keep UTF-8 whole
    s = s.substr(0, cut) + "...";
  }
  return s;
}

std::string shape_string(const std::vector<std::size_t>& shape) {
  std::string s = "(";
  for (std::size_t i = 0; i < shape.size(); ++i) s += (i ? ", " : "") + std::to_string(shape[i]);
  return s + (shape.size() == 1 ? ",)" : ")");
}

const json& require(const json& obj, const char* key, const std::string& where) {
  if (!obj.is_object()) {
    throw InvalidArgument(where + ": expected an object with key '" + key + "', got " + obj.type_name());
  }
  const auto it = obj.find(key);
  if (it == obj.end()) {
    std::string keys = "[";
    for (const auto& [k, v] : obj.items()) {
      (void)v;
      keys += (keys.size() > 1 ? ", '" : "'") + k + "'";
    }
    throw InvalidArgument(where + ": expected key '" + key + "', got " + keys + "]");
  }
  return *it;
}

// The value of key, or null when absent.
const json& optional_key(const json& obj, const char* key) {
  static const json null;
  const auto it = obj.find(key);
  return it == obj.end() ? null : *it;
}

bool is_number(const json& v) { return v.is_number(); }  // JSON booleans are not numbers

// Shape of a regular nested list of numbers; nullopt when ragged or not numbers. Each element is
// visited once (time linear in the number of values times the depth, which parse() bounds).
std::optional<std::vector<std::size_t>> shape_of(const json& v) {
  if (is_number(v)) return std::vector<std::size_t>{};
  if (!v.is_array()) return std::nullopt;
  std::optional<std::vector<std::size_t>> inner;
  for (const json& e : v) {
    auto s = shape_of(e);
    if (!s || (inner && *s != *inner)) return std::nullopt;
    if (!inner) inner = std::move(s);
  }
  std::vector<std::size_t> out{v.size()};
  if (inner) out.insert(out.end(), inner->begin(), inner->end());
  return out;
}

// Numbers of the given shape, flattened row-major.
std::vector<double> numbers(const json& v, const std::vector<std::size_t>& shape, const std::string& where) {
  const auto got = shape_of(v);
  if (!got) throw InvalidArgument(where + ": expected numbers of shape " + shape_string(shape) + ", got " + dump(v));
  if (*got != shape) {
    throw InvalidArgument(where + ": expected shape " + shape_string(shape) + ", got " + shape_string(*got));
  }
  std::vector<double> out;
  // Depth-first, in order: a regular array flattens row-major.
  std::function<void(const json&)> walk = [&](const json& e) {
    if (e.is_array()) {
      for (const json& c : e) walk(c);
    } else {
      out.push_back(e.get<double>());
    }
  };
  walk(v);
  return out;
}

Matrix4 matrix4(const json& v, const std::string& where) {
  const auto a = numbers(v, {4, 4}, where);
  Matrix4 M;
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) M(r, c) = a[static_cast<std::size_t>(4 * r + c)];
  return M;
}

Vector3 vector3(const json& v, const std::string& where) {
  const auto a = numbers(v, {3}, where);
  return Vector3(a[0], a[1], a[2]);
}

JointType joint_type(const json& v, const std::string& where) {
  if (v.is_string()) {
    std::string s = v.get<std::string>();
    std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return static_cast<char>(std::toupper(c)); });
    if (s == "R" || s == "REVOLUTE") return JointType::Revolute;
    if (s == "P" || s == "PRISMATIC") return JointType::Prismatic;
  }
  throw InvalidArgument(where + ": expected joint type 'R' or 'P', got " + dump(v));
}

}  // namespace

namespace {

// Step 1: the JSON document, its nesting depth bounded while parsing so that no recursive walk
// (the checks here, dump() in messages) can exhaust the stack; a JSON object at top level.
json parse_json(const std::string& json_text, const std::string& source) {
  const json::parser_callback_t bounded = [&source](int depth, json::parse_event_t event, json&) {
    const bool opens = event == json::parse_event_t::object_start || event == json::parse_event_t::array_start;
    if (opens && depth >= max_model_file_depth) {  // depth counts the enclosing objects and arrays
      throw InvalidArgument(source + ": expected a nesting depth of at most " + std::to_string(max_model_file_depth) +
                            " objects and arrays, got more");
    }
    return true;
  };
  json data;
  try {
    data = json::parse(json_text, bounded);
  } catch (const json::exception& e) {  // parse_error, and out_of_range for a number that overflows (1e999)
    throw InvalidArgument(source + ": expected valid JSON, got " + e.what());
  }
  if (!data.is_object()) {
    throw InvalidArgument(source + ": expected a JSON object at top level, got " + data.type_name());
  }
  return data;
}

// "convention": absent keeps the ModelFile default.
void parse_convention(const json& data, const std::string& source, ModelFile& out) {
  const json& convention = optional_key(data, "convention");
  if (convention.is_null()) return;
  const std::string c = convention.is_string() ? convention.get<std::string>() : std::string();
  if (c == "craig_modified_dh" || c == "modified") {
    out.convention = DHConvention::Modified;
  } else if (c == "standard_dh" || c == "standard") {
    out.convention = DHConvention::Standard;
  } else {
    throw InvalidArgument(source +
                          " 'convention': expected one of ['craig_modified_dh', 'modified', 'standard', "
                          "'standard_dh'], got " + dump(convention));
  }
}

// One "dh" row: a, alpha, d, theta_offset (finite numbers) and an optional joint type.
DHRow parse_dh_row(const json& entry, const std::string& where) {
  DHRow row;
  double* fields[] = {&row.a, &row.alpha, &row.d, &row.theta_offset};
  const char* keys[] = {"a", "alpha", "d", "theta_offset"};
  json values = json::array();
  for (const char* key : keys) values.push_back(require(entry, key, where));
  for (std::size_t k = 0; k < 4; ++k) {
    if (!is_number(values[k]) || !std::isfinite(values[k].get<double>())) {
      throw InvalidArgument(where + ": expected finite numbers for a, alpha, d, theta_offset, got " + dump(values));
    }
    *fields[k] = values[k].get<double>();
  }
  const json& type = optional_key(entry, "type");
  row.type = type.is_null() ? JointType::Revolute : joint_type(type, where + " 'type'");
  return row;
}

// "dh": a non-empty list of rows (required).
void parse_dh(const json& data, const std::string& source, ModelFile& out) {
  const json& dh = require(data, "dh", source);
  if (!dh.is_array() || dh.empty()) {
    throw InvalidArgument(source + " 'dh': expected a non-empty list of rows, got " + dump(dh));
  }
  for (std::size_t i = 0; i < dh.size(); ++i) {
    out.rows.push_back(parse_dh_row(dh[i], source + " dh[" + std::to_string(i) + "]"));
  }
}

std::size_t coordinate_count(const ModelFile& f);

// "joint_limits": {"lower": [n], "upper": [n]}, optional (n: the coordinates).
void parse_limits(const json& data, const std::string& source, ModelFile& out) {
  const json& limits = optional_key(data, "joint_limits");
  if (limits.is_null()) return;
  const std::size_t n = coordinate_count(out);
  const std::string where = source + " 'joint_limits'";
  const auto lo = numbers(require(limits, "lower", where), {n}, source + " joint_limits.lower");
  const auto hi = numbers(require(limits, "upper", where), {n}, source + " joint_limits.upper");
  out.lower = Eigen::Map<const Eigen::VectorXd>(lo.data(), static_cast<long>(n));
  out.upper = Eigen::Map<const Eigen::VectorXd>(hi.data(), static_cast<long>(n));
}

// "base_transform", "tool_transform" (4x4) and "gravity" (3), each optional.
void parse_frames(const json& data, const std::string& source, ModelFile& out) {
  if (data.contains("base_transform")) out.base = matrix4(data["base_transform"], source + " base_transform");
  if (data.contains("tool_transform")) out.tool = matrix4(data["tool_transform"], source + " tool_transform");
  if (data.contains("gravity")) out.gravity = vector3(data["gravity"], source + " gravity");
}

// One "inertial" entry: mass, com (3) and inertia_com (3x3).
Inertia parse_inertia(const json& entry, const std::string& where) {
  Inertia I;
  I.mass = numbers(require(entry, "mass", where), {}, where + ".mass")[0];
  I.com = vector3(require(entry, "com", where), where + ".com");
  const auto m = numbers(require(entry, "inertia_com", where), {3, 3}, where + ".inertia_com");
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) I.inertia_com(r, c) = m[static_cast<std::size_t>(3 * r + c)];
  return I;
}

// "inertial": one entry per row, optional.
void parse_inertias(const json& data, const std::string& source, ModelFile& out) {
  const json& inertial = optional_key(data, "inertial");
  if (inertial.is_null()) return;
  const std::size_t n = out.rows.size();
  if (!inertial.is_array() || inertial.size() != n) {
    throw InvalidArgument(source + " 'inertial': expected a list of " + std::to_string(n) + " entries, got " +
                          (inertial.is_array() ? std::to_string(inertial.size()) : inertial.type_name()));
  }
  out.inertias.emplace();
  for (std::size_t i = 0; i < n; ++i) {
    out.inertias->push_back(parse_inertia(inertial[i], source + " inertial[" + std::to_string(i) + "]"));
  }
}

// The display name: "key", else "name" (the first non-empty string of the two), optional.
void parse_name(const json& data, const std::string& source, ModelFile& out) {
  for (const char* key : {"key", "name"}) {
    const json& v = optional_key(data, key);
    if (v.is_null()) continue;
    if (!v.is_string()) throw InvalidArgument(source + " '" + key + "': expected a string, got " + dump(v));
    if (!v.get<std::string>().empty()) {
      out.name = v.get<std::string>();
      return;
    }
  }
}

// One collision shape: {"type": ..., fields}.
Shape parse_shape(const json& e, const std::string& where) {
  const json& type = require(e, "type", where);
  const std::string t = type.is_string() ? type.get<std::string>() : std::string();
  auto length = [&](const char* key) { return numbers(require(e, key, where), {}, where + "." + key)[0]; };
  try {
    if (t == "sphere") return Sphere(vector3(require(e, "center", where), where + ".center"), length("radius"));
    if (t == "capsule") {
      return Capsule(vector3(require(e, "a", where), where + ".a"), vector3(require(e, "b", where), where + ".b"),
                     length("radius"));
    }
    if (t == "cylinder" || t == "box") {
      const Transform pose = Transform::from_matrix(matrix4(require(e, "pose", where), where + ".pose"),
                                                    (where + ".pose").c_str());
      if (t == "box") return Box(pose, vector3(require(e, "half_extents", where), where + ".half_extents"));
      const double l = length("length");
      if (!(l >= 0.0)) throw InvalidArgument("length: expected a finite value >= 0, got " + dump(e["length"]));
      return Cylinder(pose, length("radius"), 0.5 * l);
    }
  } catch (const InvalidArgument& err) {
    const std::string msg = err.what();
    if (msg.rfind(where, 0) == 0) throw;
    throw InvalidArgument(where + ": " + msg);
  }
  throw InvalidArgument(where + " 'type': expected one of ['box', 'capsule', 'cylinder', 'sphere'], got " + dump(type));
}

// "collision": {"shapes": {body: [shapes]}, "disabled": [[body, body], ...]}, optional.
void parse_collision(const json& data, const std::string& source, ModelFile& out) {
  const json& collision = optional_key(data, "collision");
  if (collision.is_null()) return;
  const std::string where = source + " 'collision'";
  if (!collision.is_object()) throw InvalidArgument(where + ": expected an object, got " + dump(collision));
  const json& shapes = optional_key(collision, "shapes");
  if (!shapes.is_null()) {
    if (!shapes.is_object()) throw InvalidArgument(where + " 'shapes': expected an object {body: [shapes]}, got " + dump(shapes));
    for (const auto& [body, list] : shapes.items()) {
      const std::string at = where + " shapes['" + body + "']";
      if (!list.is_array()) throw InvalidArgument(at + ": expected a list of shapes, got " + dump(list));
      std::vector<Shape> parsed;
      for (std::size_t i = 0; i < list.size(); ++i) parsed.push_back(parse_shape(list[i], at + "[" + std::to_string(i) + "]"));
      out.collision_shapes.emplace_back(body, std::move(parsed));
    }
  }
  const json& disabled = optional_key(collision, "disabled");
  if (disabled.is_null()) return;
  if (!disabled.is_array()) throw InvalidArgument(where + " 'disabled': expected a list of [body, body], got " + dump(disabled));
  for (const json& pair : disabled) {
    if (!pair.is_array() || pair.size() != 2 || !pair[0].is_string() || !pair[1].is_string()) {
      throw InvalidArgument(where + " 'disabled': expected pairs of body names [\"a\", \"b\"], got " + dump(pair));
    }
    out.disabled_collisions.emplace_back(pair[0].get<std::string>(), pair[1].get<std::string>());
  }
}

// ---- couplings (mimic joints) ----

// One "couplings" entry: coordinate (a non-negative integer), multiplier and offset.
Coupling parse_coupling(const json& entry, const std::string& where) {
  const json& c = require(entry, "coordinate", where);
  if (!c.is_number_integer() || c.get<long long>() < 0 || c.get<long long>() > 1000000) {
    throw InvalidArgument(where + ".coordinate: expected an integer in [0, 1000000], got " + dump(c));
  }
  Coupling k;
  k.coordinate = static_cast<int>(c.get<long long>());
  if (!optional_key(entry, "multiplier").is_null()) k.multiplier = numbers(entry["multiplier"], {}, where + ".multiplier")[0];
  if (!optional_key(entry, "offset").is_null()) k.offset = numbers(entry["offset"], {}, where + ".offset")[0];
  return k;
}

// "couplings" (one per dh row) and "joint_names" (one per coordinate), optional; read before the
// limits, whose size is the number of coordinates.
void parse_couplings(const json& data, const std::string& source, ModelFile& out) {
  const json& couplings = optional_key(data, "couplings");
  if (couplings.is_null()) return;
  const std::size_t n = out.rows.size();
  if (!couplings.is_array() || couplings.size() != n) {
    throw InvalidArgument(source + " 'couplings': expected a list of " + std::to_string(n) + " entries (one per dh row), got " +
                          (couplings.is_array() ? std::to_string(couplings.size()) : couplings.type_name()));
  }
  for (std::size_t i = 0; i < n; ++i) {
    out.couplings.push_back(parse_coupling(couplings[i], source + " couplings[" + std::to_string(i) + "]"));
  }
  const json& names = optional_key(data, "joint_names");
  if (names.is_null()) return;
  if (!names.is_array()) throw InvalidArgument(source + " 'joint_names': expected a list of strings, got " + dump(names));
  for (const json& v : names) {
    if (!v.is_string()) throw InvalidArgument(source + " 'joint_names': expected strings, got " + dump(v));
    out.joint_names.push_back(v.get<std::string>());
  }
}

// Number of coordinates: the rows without couplings, else the joint names' or the largest index + 1.
std::size_t coordinate_count(const ModelFile& f) {
  if (f.couplings.empty()) return f.rows.size();
  if (!f.joint_names.empty()) return f.joint_names.size();
  int count = 0;
  for (const Coupling& k : f.couplings) count = std::max(count, k.coordinate + 1);
  return static_cast<std::size_t>(count);
}

ModelFile parse(const std::string& json_text, const std::string& source) {
  const json data = parse_json(json_text, source);
  ModelFile out;
  parse_convention(data, source, out);
  parse_dh(data, source, out);
  parse_couplings(data, source, out);
  parse_limits(data, source, out);
  parse_frames(data, source, out);
  parse_inertias(data, source, out);
  parse_name(data, source, out);
  parse_collision(data, source, out);
  return out;
}

}  // namespace

ModelFile parse_model_file(const std::string& json_text, const std::string& source) {
  try {
    return parse(json_text, source);
  } catch (const InvalidArgument& e) {
    throw InvalidArgument(detail::valid_utf8(e.what()));
  }
}

ModelFile read_model_file(const std::string& path) {
  std::string text;
  try {
    text = detail::read_bounded_file(path, "model file");
  } catch (const InvalidArgument& e) {
    throw InvalidArgument(detail::valid_utf8(e.what()));
  }
  return parse_model_file(text, "model file '" + path + "'");
}

namespace {

// The file's collision geometry on the robot: shapes moved from the convention's frame i into the
// robot's body frame (standard DH: distal frame i = link frame i * TransX(a_i) RotX(alpha_i)).
Robot with_file_collision(const ModelFile& f, Robot robot) {
  if (f.collision_shapes.empty() && f.disabled_collisions.empty()) return robot;
  CollisionGeometry g = robot.collision_geometry();
  auto body = [&robot](const std::string& name) {
    try {
      return robot.body_index(name);
    } catch (const InvalidArgument& e) {
      throw InvalidArgument(std::string("model file 'collision': ") + e.what());
    }
  };
  for (const auto& [name, shapes] : f.collision_shapes) {
    const int b = body(name);
    for (const Shape& s : shapes) {
      if (f.convention == DHConvention::Standard && b > 0) {
        const DHRow& r = f.rows[static_cast<std::size_t>(b - 1)];
        g.shapes[static_cast<std::size_t>(b)].push_back(
            transformed(Transform::translation(r.a, 0, 0) * Transform::rot_x(r.alpha), s));
      } else {
        g.shapes[static_cast<std::size_t>(b)].push_back(s);
      }
    }
  }
  for (const auto& [a, b] : f.disabled_collisions) g.disabled.emplace_back(body(a), body(b));
  return robot.with_collision_geometry(std::move(g));
}

}  // namespace

Robot ModelFile::robot() const {
  const long n = static_cast<long>(rows.size());
  auto rigid = [](const std::optional<Matrix4>& M, const char* what) {
    return M ? Transform::from_matrix(*M, what) : Transform::identity();
  };
  const bool coupled = !couplings.empty();
  Robot chain = detail::robot_from_dh(
      rows, convention, lower && !coupled ? *lower : Eigen::VectorXd::Constant(n, -INFINITY),
      upper && !coupled ? *upper : Eigen::VectorXd::Constant(n, INFINITY), rigid(base, "base transform"),
      rigid(tool, "tool transform"), gravity ? *gravity : Vector3(0.0, 0.0, -9.81), inertias, name);
  if (!coupled) return with_file_collision(*this, std::move(chain));
  // The DH chain's links and link-frame inertias, on the file's coordinates.
  const auto k = static_cast<long>(coordinate_count(*this));
  return with_file_collision(
      *this, Robot(chain.links(), couplings, joint_names, lower ? *lower : Eigen::VectorXd::Constant(k, -INFINITY),
                   upper ? *upper : Eigen::VectorXd::Constant(k, INFINITY), chain.base(), chain.tool(), chain.gravity(),
                   detail::RobotAccess::given_inertias(chain), chain.name()));
}

Robot Robot::from_file(const std::string& path) { return read_model_file(path).robot(); }

}  // namespace directik
