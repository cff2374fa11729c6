// A robot's collision geometry (CollisionGeometry, validated once into CollisionData with its
// broad-phase spheres and the self-collision pairs) and the distance queries
// Robot::distance / Robot::in_collision (robot.hpp documents them).

#include <algorithm>
#include <cmath>
#include <limits>
#include <set>
#include <string>
#include <type_traits>
#include <utility>

#include "directik/error.hpp"
#include "directik/robot.hpp"
#include "robot/collision_access.hpp"

namespace directik {

namespace detail {

/// The validated geometry and what the queries precompute from it. Shapes are flattened in body
/// order: body b owns shapes[first[b] .. first[b + 1]).
struct CollisionData {
  CollisionGeometry geometry;
  std::vector<Shape> shapes;                // body frames
  std::vector<BoundingSphere> bounds;       // per shape, body frame
  std::vector<int> owner;                   // body of each shape
  std::vector<int> first;                   // body_count + 1 offsets
  std::vector<BoundingSphere> body_bounds;  // per body, body frame (radius -1: no shapes)
  std::vector<std::pair<int, int>> pairs;   // checked self pairs
  std::string problem;                      // first problem, with its body
  std::size_t max_candidates = 0;           // most shape pairs of one body pair (or shapes of one body)
};

}  // namespace detail

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

std::string body_list(const std::vector<std::string>& names) {
  std::string out = "[";
  for (std::size_t i = 0; i < names.size(); ++i) out += (i ? ", '" : "'") + names[i] + "'";
  return out + "]";
}

void check_body(int body, int count, const char* what) {
  if (body < 0 || body >= count) {
    throw InvalidArgument(std::string(what) + ": expected a body index in [0, " + std::to_string(count - 1) +
                          "], got " + std::to_string(body));
  }
}

/// The smallest sphere about the centre of the shapes' spheres' box that holds them all.
BoundingSphere enclosing(const std::vector<BoundingSphere>& spheres, int begin, int end) {
  if (begin == end) return {Vector3::Zero(), -1.0};
  Vector3 lo = spheres[static_cast<std::size_t>(begin)].center, hi = lo;
  for (int k = begin; k < end; ++k) {
    const BoundingSphere& s = spheres[static_cast<std::size_t>(k)];
    lo = lo.cwiseMin(s.center - Vector3::Constant(s.radius));
    hi = hi.cwiseMax(s.center + Vector3::Constant(s.radius));
  }
  BoundingSphere out{0.5 * (lo + hi), 0.0};
  for (int k = begin; k < end; ++k) {
    const BoundingSphere& s = spheres[static_cast<std::size_t>(k)];
    out.radius = std::max(out.radius, (s.center - out.center).norm() + s.radius);
  }
  // Round-off in the norm must not let a shape poke out of its body's sphere.
  out.radius *= 1.0 + 1e-12;
  return out;
}

void check_geometry(const CollisionGeometry& g, std::size_t count) {
  detail::check_size("collision geometry body_names", static_cast<long>(count), static_cast<long>(g.body_names.size()));
  detail::check_size("collision geometry shapes", static_cast<long>(count), static_cast<long>(g.shapes.size()));
  detail::check_size("collision geometry problems", static_cast<long>(count), static_cast<long>(g.problems.size()));
  std::set<std::string> seen;
  for (std::size_t b = 0; b < count; ++b) {
    const std::string& name = g.body_names[b];
    if (name.empty() || !seen.insert(name).second) {
      throw InvalidArgument("collision geometry body " + std::to_string(b) + ": expected a unique non-empty name, got '" +
                            name + "' (names " + body_list(g.body_names) + ")");
    }
    for (const Shape& s : g.shapes[b]) {
      if (std::holds_alternative<HalfSpace>(s)) {
        throw InvalidArgument("collision shapes of body '" + name +
                              "': expected bounded shapes (Sphere, Capsule, Cylinder, Box), got a HalfSpace "
                              "(a half-space is an obstacle: put it in a Scene)");
      }
    }
  }
  for (const auto& [i, j] : g.disabled) {
    check_body(i, static_cast<int>(count), "disabled collision pair");
    check_body(j, static_cast<int>(count), "disabled collision pair");
  }
}

std::shared_ptr<const detail::CollisionData> make_data(CollisionGeometry g, std::size_t links) {
  const std::size_t count = links + 1;
  if (g.problems.empty()) g.problems.assign(count, "");
  check_geometry(g, count);
  auto d = std::make_shared<detail::CollisionData>();
  d->first.push_back(0);
  for (std::size_t b = 0; b < count; ++b) {
    for (const Shape& s : g.shapes[b]) {
      d->shapes.push_back(s);
      d->bounds.push_back(bounding_sphere(s));
      d->owner.push_back(static_cast<int>(b));
    }
    d->first.push_back(static_cast<int>(d->shapes.size()));
    d->body_bounds.push_back(enclosing(d->bounds, d->first[b], d->first[b + 1]));
    if (d->problem.empty() && !g.problems[b].empty()) {
      d->problem = "body " + std::to_string(b) + " ('" + g.body_names[b] + "'): " + g.problems[b];
    }
  }
  std::set<std::pair<int, int>> disabled;
  for (const auto& [i, j] : g.disabled) disabled.insert({std::min(i, j), std::max(i, j)});
  for (int i = 0; i < static_cast<int>(count); ++i) {
    for (int j = i + 2; j < static_cast<int>(count); ++j) {
      if (g.shapes[static_cast<std::size_t>(i)].empty() || g.shapes[static_cast<std::size_t>(j)].empty()) continue;
      if (!disabled.count({i, j})) d->pairs.emplace_back(i, j);
    }
  }
  for (std::size_t i = 0; i < count; ++i) {
    d->max_candidates = std::max(d->max_candidates, g.shapes[i].size());
    for (std::size_t j = i + 1; j < count; ++j) {
      d->max_candidates = std::max(d->max_candidates, g.shapes[i].size() * g.shapes[j].size());
    }
  }
  d->geometry = std::move(g);
  return d;
}

BoundingSphere moved(const BoundingSphere& s, const Transform& T) {
  BoundingSphere out;
  out.center.noalias() = T.R * s.center;
  out.center += T.p;
  out.radius = s.radius;
  return out;
}

/// Shape k's state in ws.fresh during a query (place_bounds resets every shape to kStale).
constexpr unsigned char kStale = 0, kBoundPlaced = 1, kShapePlaced = 2;

/// The world-frame bounding spheres of body b's shapes, placed on first use in this query: a body
/// its own sphere rules out never touches them.
void place_shape_bounds(const detail::CollisionData& d, CollisionWorkspace& ws, std::size_t b) {
  const Transform& T = ws.frames[b];
  for (int k = d.first[b]; k < d.first[b + 1]; ++k) {
    const auto sk = static_cast<std::size_t>(k);
    if (ws.fresh[sk] != kStale) continue;
    ws.bounds[sk] = moved(d.bounds[sk], T);
    ws.fresh[sk] = kBoundPlaced;
  }
}

/// Robot shape k in the world frame, transformed on first use in this query (its bound is placed:
/// it was a candidate).
const Shape& world_shape(const detail::CollisionData& d, CollisionWorkspace& ws, std::size_t k) {
  if (ws.fresh[k] != kShapePlaced) {
    ws.shapes[k] = transformed(ws.frames[static_cast<std::size_t>(d.owner[k])], d.shapes[k]);
    ws.fresh[k] = kShapePlaced;
  }
  return ws.shapes[k];
}

/// The body spheres in the world frame, every shape marked stale (its sphere and pose are placed
/// on demand).
void place_bounds(const detail::CollisionData& d, CollisionWorkspace& ws) {
  const std::size_t count = d.body_bounds.size();
  for (std::size_t b = 0; b < count; ++b) {
    if (d.first[b] != d.first[b + 1]) ws.body_bounds[b] = moved(d.body_bounds[b], ws.frames[b]);
  }
  std::fill(ws.fresh.begin(), ws.fresh.end(), kStale);
}

/// Sorts the first n candidates by lower bound (insertion sort: a few dozen entries).
void sort_candidates(std::vector<std::pair<double, int>>& c, std::size_t n) {
  for (std::size_t i = 1; i < n; ++i) {
    const std::pair<double, int> x = c[i];
    std::size_t j = i;
    for (; j > 0 && c[j - 1].first > x.first; --j) c[j] = c[j - 1];
    c[j] = x;
  }
}

/// min(best, distance of body b's shapes to obstacle o), nearest first, skipping what the spheres
/// rule out. The caller (scene_distance) has found the body's sphere-sphere bound below best. Each
/// sphere's own signed distance to the obstacle, signed_distance(BoundingSphere, Shape), bounds
/// the distance of anything inside it (closed form for every obstacle kind; signed distance is
/// monotone under inclusion, for the gap and the depth alike): tighter than the sphere-sphere
/// bound for a large box or a half-space, whose bounding sphere is loose or unbounded, and exact
/// for a robot sphere.
double body_obstacle(const detail::CollisionData& d, CollisionWorkspace& ws, const Scene& scene, std::size_t b,
                     std::size_t o, double best) {
  const Shape& obstacle = scene[o];
  if (signed_distance(ws.body_bounds[b], obstacle) >= best) return best;
  place_shape_bounds(d, ws, b);
  std::size_t n = 0;
  for (int k = d.first[b]; k < d.first[b + 1]; ++k) {
    const auto sk = static_cast<std::size_t>(k);
    const double lb = signed_distance(ws.bounds[sk], obstacle);
    if (lb >= best) continue;
    if (std::holds_alternative<Sphere>(d.shapes[sk])) {
      best = lb;  // the bound of a sphere is its distance
    } else {
      ws.shape_order[n++] = {lb, k};
    }
  }
  sort_candidates(ws.shape_order, n);
  for (std::size_t c = 0; c < n && ws.shape_order[c].first < best; ++c) {
    const auto sk = static_cast<std::size_t>(ws.shape_order[c].second);
    best = std::min(best, signed_distance(world_shape(d, ws, sk), obstacle));
  }
  return best;
}

/// min(best, distance between bodies i and j), nearest bounding spheres first, skipping what the
/// spheres rule out.
double body_body(const detail::CollisionData& d, CollisionWorkspace& ws, int i, int j, double best) {
  const auto bi = static_cast<std::size_t>(i), bj = static_cast<std::size_t>(j);
  const int nj = d.first[bj + 1] - d.first[bj];
  place_shape_bounds(d, ws, bi);
  place_shape_bounds(d, ws, bj);
  std::size_t n = 0;
  for (int k = d.first[bi]; k < d.first[bi + 1]; ++k) {
    const auto sk = static_cast<std::size_t>(k);
    if (distance_lower_bound(ws.bounds[sk], ws.body_bounds[bj]) >= best) continue;
    for (int l = d.first[bj]; l < d.first[bj + 1]; ++l) {
      const double lb = distance_lower_bound(ws.bounds[sk], ws.bounds[static_cast<std::size_t>(l)]);
      if (lb < best) ws.shape_order[n++] = {lb, (k - d.first[bi]) * nj + (l - d.first[bj])};
    }
  }
  sort_candidates(ws.shape_order, n);
  for (std::size_t c = 0; c < n && ws.shape_order[c].first < best; ++c) {
    const int code = ws.shape_order[c].second;
    const auto sk = static_cast<std::size_t>(d.first[bi] + code / nj), sl = static_cast<std::size_t>(d.first[bj] + code % nj);
    best = std::min(best, signed_distance(world_shape(d, ws, sk), world_shape(d, ws, sl)));
  }
  return best;
}

/// min(best, the self-collision distance): the body pairs nearest first.
double self_distance(const detail::CollisionData& d, CollisionWorkspace& ws, double best) {
  std::size_t n = 0;
  for (std::size_t p = 0; p < d.pairs.size(); ++p) {
    const auto [i, j] = d.pairs[p];
    const double lb = distance_lower_bound(ws.body_bounds[static_cast<std::size_t>(i)],
                                           ws.body_bounds[static_cast<std::size_t>(j)]);
    if (lb < best) ws.pair_order[n++] = {lb, static_cast<int>(p)};
  }
  sort_candidates(ws.pair_order, n);
  for (std::size_t c = 0; c < n && ws.pair_order[c].first < best; ++c) {
    const auto [i, j] = d.pairs[static_cast<std::size_t>(ws.pair_order[c].second)];
    best = body_body(d, ws, i, j, best);
  }
  return best;
}

}  // namespace

std::shared_ptr<const detail::CollisionData> detail::default_collision_data(std::size_t links) {
  CollisionGeometry g;
  g.body_names.push_back("base");
  for (std::size_t i = 1; i <= links; ++i) g.body_names.push_back("link" + std::to_string(i));
  g.shapes.resize(links + 1);
  g.problems.resize(links + 1);
  return make_data(std::move(g), links);
}

CollisionWorkspace::CollisionWorkspace(const Robot& robot)
    : frames(robot.links().size() + 2),
      shapes(robot.collision_geometry().shapes.size()),  // resized below to the flat count
      bounds(),
      body_bounds(static_cast<std::size_t>(robot.body_count())),
      fresh() {
  std::size_t total = 0;
  for (const auto& body : robot.collision_geometry().shapes) total += body.size();
  shapes.assign(total, Shape());
  bounds.assign(total, BoundingSphere());
  fresh.assign(total, 0);
  const auto& g = robot.collision_geometry().shapes;
  std::size_t most = 0;  // the most candidates one body pair or one body against an obstacle gives
  for (std::size_t i = 0; i < g.size(); ++i) {
    most = std::max(most, g[i].size());
    for (std::size_t j = i + 1; j < g.size(); ++j) most = std::max(most, g[i].size() * g[j].size());
  }
  // One entry per self pair (self_distance) or per body (scene_distance, which runs first).
  pair_order.assign(std::max(robot.self_collision_pairs().size(), body_bounds.size()), {0.0, 0});
  shape_order.assign(most, {0.0, 0});
}

const CollisionGeometry& Robot::collision_geometry() const { return collision_->geometry; }

const std::vector<std::pair<int, int>>& Robot::self_collision_pairs() const { return collision_->pairs; }

const std::string& Robot::collision_problem() const { return collision_->problem; }

int Robot::body_index(const std::string& name) const {
  const auto& names = collision_->geometry.body_names;
  const auto it = std::find(names.begin(), names.end(), name);
  if (it == names.end()) {
    throw InvalidArgument("body: expected one of " + body_list(names) + ", got '" + name + "'");
  }
  return static_cast<int>(it - names.begin());
}

Robot Robot::with_collision_geometry(CollisionGeometry geometry) const {
  Robot out(*this);
  out.collision_ = make_data(std::move(geometry), links_.size());
  return out;
}

Robot Robot::with_collision_shapes(int body, std::vector<Shape> shapes) const {
  check_body(body, body_count(), "collision shapes");
  CollisionGeometry g = collision_->geometry;
  g.shapes[static_cast<std::size_t>(body)] = std::move(shapes);
  g.problems[static_cast<std::size_t>(body)].clear();
  return with_collision_geometry(std::move(g));
}

Robot Robot::with_disabled_collisions(std::vector<std::pair<int, int>> pairs) const {
  CollisionGeometry g = collision_->geometry;
  g.disabled = std::move(pairs);
  return with_collision_geometry(std::move(g));
}

namespace {

void check_workspace(const detail::CollisionData& d, const CollisionWorkspace& ws, std::size_t links) {
  if (ws.frames.size() != links + 2 || ws.shapes.size() != d.shapes.size() ||
      ws.body_bounds.size() != d.body_bounds.size() ||
      ws.pair_order.size() < std::max(d.pairs.size(), d.body_bounds.size()) ||
      ws.shape_order.size() < d.max_candidates) {
    throw InvalidArgument("collision workspace: expected one built for this robot's geometry (" +
                          std::to_string(d.shapes.size()) + " shapes on " + std::to_string(d.body_bounds.size()) +
                          " bodies), got one for " + std::to_string(ws.shapes.size()) + " shapes on " +
                          std::to_string(ws.body_bounds.size()) + " bodies");
  }
}

/// min(best, the distance of every robot shape to every obstacle): per obstacle, the bodies
/// nearest first by their bounding spheres (pair_order holds one entry per body here), so that
/// the running minimum rules out the rest early.
double scene_distance(const detail::CollisionData& d, CollisionWorkspace& ws, const Scene& scene, double best) {
  for (std::size_t o = 0; o < scene.size(); ++o) {
    std::size_t n = 0;
    for (std::size_t b = 0; b + 1 < d.first.size(); ++b) {
      if (d.first[b] == d.first[b + 1]) continue;
      const double lb = distance_lower_bound(ws.body_bounds[b], scene.bounds(o));
      if (lb < best) ws.pair_order[n++] = {lb, static_cast<int>(b)};
    }
    sort_candidates(ws.pair_order, n);
    for (std::size_t c = 0; c < n && ws.pair_order[c].first < best; ++c)
      best = body_obstacle(d, ws, scene, static_cast<std::size_t>(ws.pair_order[c].second), o, best);
  }
  return best;
}

}  // namespace

double Robot::distance(const Eigen::Ref<const Eigen::VectorXd>& q, const Scene* scene, bool self_collision,
                       CollisionWorkspace& ws, double cap) const {
  check_configuration(q);
  const detail::CollisionData& d = *collision_;
  check_workspace(d, ws, links_.size());
  if (!d.problem.empty() && (self_collision || scene != nullptr)) {
    throw MissingData("robot '" + name_ + "' has incomplete collision geometry: " + d.problem);
  }
  const bool with_scene = scene != nullptr && !scene->empty() && !d.shapes.empty();
  const bool with_self = self_collision && !d.pairs.empty();
  if (!with_scene && !with_self) return kInf;
  link_frames(q, ws.frames.data());
  place_bounds(d, ws);
  return detail::CollisionAccess::placed_distance(*this, scene, self_collision, ws, cap);
}

double detail::CollisionAccess::placed_distance(const Robot& robot, const Scene* scene, bool self_collision,
                                                CollisionWorkspace& ws, double cap) {
  const detail::CollisionData& d = *robot.collision_;
  const bool with_scene = scene != nullptr && !scene->empty() && !d.shapes.empty();
  const bool with_self = self_collision && !d.pairs.empty();
  double best = with_scene || with_self ? cap : kInf;
  if (with_scene) best = scene_distance(d, ws, *scene, best);
  if (with_self) best = self_distance(d, ws, best);
  return best;
}

bool Robot::in_collision(const Eigen::Ref<const Eigen::VectorXd>& q, const Scene* scene, bool self_collision,
                         double clearance, CollisionWorkspace& ws) const {
  if (!std::isfinite(clearance)) {
    throw InvalidArgument("clearance: expected a finite distance (m), got " +
                          detail::format_number(clearance, detail::NumberFormat::Exact));
  }
  return distance(q, scene, self_collision, ws, clearance) < clearance;
}

}  // namespace directik
