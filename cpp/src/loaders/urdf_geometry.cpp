// The collision part of the URDF loader: <collision> primitives, STL meshes as bounding shapes,
// mesh filename resolution, and SRDF <disable_collisions> (rules at Robot::from_urdf, robot.hpp).

#include "loaders/urdf_geometry.hpp"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <sstream>

#include "directik/error.hpp"
#include "loaders/read_file.hpp"

namespace directik::detail {

namespace {

namespace fs = std::filesystem;
using tinyxml2::XMLElement;

std::string quote(const std::string& s) { return "'" + s + "'"; }

// count whitespace-separated finite numbers from attribute `name` of e (fallback when absent).
std::vector<double> numbers(const XMLElement* e, const char* name, std::size_t count, const std::string& where,
                            std::vector<double> fallback = {}) {
  const char* v = e->Attribute(name);
  if (!v) {
    if (!fallback.empty()) return fallback;
    throw InvalidArgument(where + ": expected attribute " + name + " with " + std::to_string(count) +
                          " numbers, got none");
  }
  std::vector<double> out;
  const char* p = v;
  const char* end = v + std::strlen(v);
  while (true) {
    while (p < end && std::isspace(static_cast<unsigned char>(*p))) ++p;
    if (p == end) break;
    if (*p == '+') ++p;
    double x = 0.0;
    const auto [next, ec] = std::from_chars(p, end, x);
    if (ec != std::errc() || next == p || (next < end && !std::isspace(static_cast<unsigned char>(*next)))) {
      out.clear();
      break;
    }
    out.push_back(x);
    p = next;
  }
  bool ok = out.size() == count;
  for (double x : out) ok = ok && std::isfinite(x);
  if (!ok) {
    throw InvalidArgument(where + " " + name + ": expected " + std::to_string(count) + " finite numbers, got " +
                          quote(v));
  }
  return out;
}

double size_value(const XMLElement* e, const char* name, const std::string& where) {
  const double v = numbers(e, name, 1, where)[0];
  if (!(v >= 0.0)) {
    throw InvalidArgument(where + " " + name + ": expected a finite value >= 0, got " +
                          format_number(v, NumberFormat::Exact));
  }
  return v;
}

// R = Rz(yaw) Ry(pitch) Rx(roll), the URDF rpy convention.
Transform origin_of(const XMLElement* collision, const std::string& where) {
  Transform T;
  const XMLElement* e = collision->FirstChildElement("origin");
  if (!e) return T;
  const auto xyz = numbers(e, "xyz", 3, where + " origin", {0, 0, 0});
  const auto rpy = numbers(e, "rpy", 3, where + " origin", {0, 0, 0});
  T.p = Vector3(xyz[0], xyz[1], xyz[2]);
  T.R = (Eigen::AngleAxisd(rpy[2], Vector3::UnitZ()) * Eigen::AngleAxisd(rpy[1], Vector3::UnitY()) *
         Eigen::AngleAxisd(rpy[0], Vector3::UnitX()))
            .toRotationMatrix();
  return T;
}

std::string lower_extension(const std::string& filename) {
  std::string ext = fs::path(filename).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext;
}

// package://pkg/rest: a folder pkg in the start folder or one of its parents, or a parent named pkg.
std::string resolve_package(const std::string& url, const fs::path& start, std::string& problem) {
  const std::string rest = url.substr(10);
  const std::size_t slash = rest.find('/');
  const std::string pkg = rest.substr(0, slash);
  const std::string inside = slash == std::string::npos ? "" : rest.substr(slash + 1);
  fs::path dir = fs::absolute(start).lexically_normal();
  for (int depth = 0; depth < 64; ++depth) {
    for (const fs::path& root : {dir / pkg, dir}) {
      if (root.filename() != pkg) continue;
      std::error_code ec;
      if (fs::is_regular_file(root / inside, ec)) return (root / inside).string();
    }
    if (!dir.has_parent_path() || dir.parent_path() == dir) break;
    dir = dir.parent_path();
  }
  problem = "package " + quote(pkg) + " not found in " + quote(start.string()) +
            " or its parents (a folder named " + quote(pkg) + ")";
  return {};
}

// The mesh file's path, or "" with problem set.
std::string resolve_mesh(const std::string& filename, const UrdfMeshContext& context, std::string& problem) {
  const fs::path start = context.base_dir.empty() ? fs::current_path() : fs::path(context.base_dir);
  std::string path;
  if (filename.rfind("package://", 0) == 0) {
    path = resolve_package(filename, start, problem);
    if (path.empty()) return {};
  } else if (filename.rfind("file://", 0) == 0) {
    path = filename.substr(7);
  } else {
    path = fs::path(filename).is_absolute() ? filename : (start / filename).string();
  }
  std::error_code ec;
  if (!fs::is_regular_file(path, ec)) {
    problem = "file " + quote(path) + " not found";
    return {};
  }
  return path;
}

Vector3 read_scale(const XMLElement* mesh, const std::string& where) {
  const auto s = numbers(mesh, "scale", 3, where + " mesh", {1, 1, 1});
  for (double v : s) {
    if (v == 0.0) {
      throw InvalidArgument(where + " mesh scale: expected non-zero factors, got " + quote(mesh->Attribute("scale")));
    }
  }
  return Vector3(s[0], s[1], s[2]);
}

// An STL mesh as its bounding shape in the collision frame; nullopt-like false with problem set.
bool mesh_shape(const XMLElement* mesh, const std::string& where, const UrdfMeshContext& context, Shape& out,
                std::string& problem) {
  const char* name = mesh->Attribute("filename");
  if (!name) throw InvalidArgument(where + " mesh: expected a filename attribute, got none");
  const Vector3 scale = read_scale(mesh, where);
  const std::string todo =
      "; convert the mesh to STL, give the link <sphere>/<box>/<cylinder>/<capsule> collision elements, or set its "
      "shapes with Robot.with_collision_shapes (directik.bounding_shape(vertices) bounds any vertex list)";
  const std::string ext = lower_extension(name);
  if (ext != ".stl") {
    problem = where + " mesh " + quote(name) + ": expected an STL mesh (.stl), got " +
              (ext.empty() ? std::string("no extension") : quote(ext)) + todo;
    return false;
  }
  std::string why;
  const std::string path = resolve_mesh(name, context, why);
  if (path.empty()) {
    problem = where + " mesh " + quote(name) + ": " + why + todo;
    return false;
  }
  try {
    std::vector<Vector3> vertices = read_stl_vertices(read_bounded_file(path, "STL mesh"), "STL mesh " + quote(path));
    for (Vector3& v : vertices) v = v.cwiseProduct(scale);
    out = bounding_shape(vertices);
  } catch (const InvalidArgument& e) {
    problem = where + ": " + e.what() + todo;
    return false;
  }
  return true;
}

// One <collision> element's shape in the link frame; false (problem set) for an unusable mesh.
bool collision_shape(const XMLElement* collision, const std::string& where, const UrdfMeshContext& context,
                     Shape& out, std::string& problem, bool& stl) {
  const XMLElement* geometry = collision->FirstChildElement("geometry");
  const XMLElement* g = geometry ? geometry->FirstChildElement() : nullptr;
  if (!g) throw InvalidArgument(where + ": expected a <geometry> with one shape, got none");
  const Transform T = origin_of(collision, where);
  const std::string kind = g->Name();
  const std::string at = where + " <" + kind + ">";
  try {
    if (kind == "sphere") {
      out = Sphere(T.p, size_value(g, "radius", at));
    } else if (kind == "box") {
      const auto s = numbers(g, "size", 3, at);
      out = Box(T, 0.5 * Vector3(s[0], s[1], s[2]));
    } else if (kind == "cylinder") {
      out = Cylinder(T, size_value(g, "radius", at), 0.5 * size_value(g, "length", at));
    } else if (kind == "capsule") {
      const double r = size_value(g, "radius", at), h = 0.5 * size_value(g, "length", at);
      out = Capsule(T.R * Vector3(0, 0, -h) + T.p, T.R * Vector3(0, 0, h) + T.p, r);
    } else if (kind == "mesh") {
      Shape local;
      if (!mesh_shape(g, where, context, local, problem)) return false;
      out = transformed(T, local);
      stl = true;
    } else {
      throw InvalidArgument(where + ": expected geometry sphere, box, cylinder, capsule or mesh, got <" + kind + ">");
    }
  } catch (const InvalidArgument& e) {
    const std::string msg = e.what();
    if (msg.rfind(context.where, 0) == 0) throw;
    throw InvalidArgument(at + ": " + msg);
  }
  return true;
}

}  // namespace

void read_link_collisions(const XMLElement* link, const Transform& T_frame_link, const UrdfMeshContext& context,
                          LinkCollisions& out) {
  const std::string where = context.where + " link " + quote(link->Attribute("name")) + " <collision>";
  for (const XMLElement* c = link->FirstChildElement("collision"); c; c = c->NextSiblingElement("collision")) {
    Shape shape;
    std::string problem;
    if (collision_shape(c, where, context, shape, problem, out.used_stl)) {
      out.shapes.push_back(transformed(T_frame_link, shape));
    } else if (out.problem.empty()) {
      out.problem = problem;
    }
  }
}

std::vector<Vector3> read_stl_vertices(const std::string& bytes, const std::string& what) {
  std::vector<Vector3> out;
  if (bytes.size() >= 84) {
    std::uint32_t n = 0;
    std::memcpy(&n, bytes.data() + 80, 4);  // little-endian on every platform directik builds for
    if (bytes.size() == 84 + 50ULL * n) {
      out.reserve(3ULL * n);
      for (std::uint32_t t = 0; t < n; ++t) {
        for (int v = 0; v < 3; ++v) {
          float xyz[3];
          std::memcpy(xyz, bytes.data() + 84 + 50ULL * t + 12 + 12ULL * static_cast<unsigned>(v), 12);
          out.emplace_back(xyz[0], xyz[1], xyz[2]);
        }
      }
      if (out.empty()) throw InvalidArgument(what + ": expected at least one triangle, got 0");
      return out;
    }
  }
  const std::size_t first = bytes.find_first_not_of(" \t\r\n");
  if (first == std::string::npos || bytes.compare(first, 5, "solid") != 0) {
    throw InvalidArgument(what + ": expected binary STL (84 + 50 n bytes) or ASCII STL ('solid ...'), got " +
                          std::to_string(bytes.size()) + " bytes of neither");
  }
  std::istringstream in(bytes);
  in.imbue(std::locale::classic());
  std::string word;
  while (in >> word) {
    if (word != "vertex") continue;
    Vector3 v;
    if (!(in >> v.x() >> v.y() >> v.z()) || !v.allFinite()) {
      throw InvalidArgument(what + ": expected 'vertex x y z' with 3 finite numbers, got a malformed vertex");
    }
    out.push_back(v);
  }
  if (out.empty()) throw InvalidArgument(what + ": expected at least one vertex, got 0");
  return out;
}

std::vector<std::pair<std::string, std::string>> read_srdf_disabled(const std::string& path_or_xml) {
  const std::size_t first = path_or_xml.find_first_not_of(" \t\r\n");
  const bool text = first != std::string::npos && path_or_xml[first] == '<';
  const std::string where = text ? "SRDF text" : "SRDF " + quote(path_or_xml);
  const std::string xml = text ? path_or_xml : read_bounded_file(path_or_xml, "SRDF");
  if (xml.find("<!ENTITY") != std::string::npos) {
    throw InvalidArgument(where + ": expected an SRDF without entity declarations, got <!ENTITY ...>");
  }
  tinyxml2::XMLDocument doc;
  if (doc.Parse(xml.data(), xml.size()) != tinyxml2::XML_SUCCESS) {
    throw InvalidArgument(where + ": expected well-formed XML, got a parse error: " + doc.ErrorStr());
  }
  const XMLElement* root = doc.RootElement();
  if (!root || std::strcmp(root->Name(), "robot") != 0) {
    throw InvalidArgument(where + ": expected root element <robot>, got " +
                          (root ? "<" + std::string(root->Name()) + ">" : std::string("none")));
  }
  std::vector<std::pair<std::string, std::string>> pairs;
  for (const XMLElement* e = root->FirstChildElement("disable_collisions"); e;
       e = e->NextSiblingElement("disable_collisions")) {
    const char* a = e->Attribute("link1");
    const char* b = e->Attribute("link2");
    if (!a || !b) {
      throw InvalidArgument(where + ": expected <disable_collisions> with link1 and link2, got " +
                            (a ? "link1 " + quote(a) + " only" : b ? "link2 " + quote(b) + " only" : "neither"));
    }
    pairs.emplace_back(a, b);
  }
  return pairs;
}

}  // namespace directik::detail
