// Signed distances of hand-computed configurations, the validation of every shape, and the
// properties the solver relies on (symmetry, rigid-motion invariance). The comparison with an
// independent implementation (coal) is in tests/python/test_collision.py.

#include <doctest/doctest.h>

#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "directik/collision.hpp"
#include "directik/error.hpp"

using namespace directik;

namespace {
Transform at(double x, double y, double z) { return Transform::translation(x, y, z); }
std::string message_of(void (*f)()) {
  try {
    f();
  } catch (const InvalidArgument& e) {
    return e.what();
  }
  return "";
}
}  // namespace

TEST_CASE("signed distances of hand-computed configurations") {
  const Box unit(Transform::identity(), Vector3(1, 1, 1));
  // Sphere against a box face, edge and corner, and inside it.
  CHECK(signed_distance(Sphere(Vector3(3, 0, 0), 0.5), unit) == doctest::Approx(1.5).epsilon(1e-15));
  CHECK(signed_distance(Sphere(Vector3(2, 2, 0), 0), unit) == doctest::Approx(std::sqrt(2.0)).epsilon(1e-15));
  CHECK(signed_distance(Sphere(Vector3(2, 2, 2), 0), unit) == doctest::Approx(std::sqrt(3.0)).epsilon(1e-15));
  CHECK(signed_distance(Sphere(Vector3(0.5, 0, 0), 0.25), unit) == doctest::Approx(-0.75).epsilon(1e-15));
  // Parallel capsules 0.3 apart (the parallel case of segment-segment), and crossing ones.
  CHECK(signed_distance(Capsule(Vector3(0, 0, 0), Vector3(1, 0, 0), 0.1),
                        Capsule(Vector3(0.5, 0.5, 0), Vector3(2, 0.5, 0), 0.1)) == doctest::Approx(0.3).epsilon(1e-15));
  CHECK(signed_distance(Capsule(Vector3(-1, 0, 0), Vector3(1, 0, 0), 0.1),
                        Capsule(Vector3(0, -1, 0), Vector3(0, 1, 0), 0.2)) == doctest::Approx(-0.3).epsilon(1e-15));
  // Boxes: face to face apart (GJK) and overlapping by 0.25 along x (separating axes).
  CHECK(signed_distance(unit, Box(at(2.5, 0.3, 0), Vector3(0.5, 0.5, 0.5))) == doctest::Approx(1.0).epsilon(1e-14));
  CHECK(signed_distance(unit, Box(at(1.25, 0.1, 0), Vector3(0.5, 0.5, 0.5))) == doctest::Approx(-0.25).epsilon(1e-14));
  // Cylinders end to end along z, 0.5 apart, and one rotated 90 degrees beside a box.
  const Cylinder c(Transform::identity(), 0.5, 1.0);
  CHECK(signed_distance(c, Cylinder(at(0, 0, 2.5), 0.3, 1.0)) == doctest::Approx(0.5).epsilon(1e-12));
  const Cylinder lying(at(0, 0, 3) * Transform::rot_x(M_PI / 2), 0.5, 2.0);  // axis along y, lowest z = 2.5
  CHECK(signed_distance(lying, unit) == doctest::Approx(1.5).epsilon(1e-12));
  // Overlapping cylinders coaxial, 0.5 overlap along z (EPA).
  CHECK(signed_distance(c, Cylinder(at(0, 0, 1.5), 0.5, 1.0)) == doctest::Approx(-0.5).epsilon(1e-9));
  // A capsule whose segment pierces a box: depth through the nearest face plus the radius (EPA).
  CHECK(signed_distance(Capsule(Vector3(0.8, -2, 0), Vector3(0.8, 2, 0), 0.1), unit) ==
        doctest::Approx(-0.3).epsilon(1e-9));
  // Half-space: the lowest point of each shape against the floor z = 0.
  const HalfSpace floor(Vector3(0, 0, 2), 0);  // normal normalised
  CHECK(floor.normal() == Vector3(0, 0, 1));
  CHECK(signed_distance(floor, Box(at(0, 0, 3) * Transform::rot_x(M_PI / 4), Vector3(1, 1, 1))) ==
        doctest::Approx(3 - std::sqrt(2.0)).epsilon(1e-14));
  CHECK(signed_distance(lying, floor) == doctest::Approx(2.5).epsilon(1e-14));
  CHECK(signed_distance(Capsule(Vector3(0, 0, -1), Vector3(0, 0, 2), 0.5), floor) == doctest::Approx(-1.5));
}

TEST_CASE("a cylinder nearly upright on a half-space: no cancellation in the radial term") {
  // Tilted 1e-8 rad: the lowest point is h cos(t) + r sin(t) below the centre; sqrt(1 - cos^2 t)
  // would round cos t to 1 and drop r sin(t) = 1e-8 m.
  const double t = 1e-8;
  const Cylinder c(Transform::translation(0, 0, 5) * Transform::rot_x(t), 1.0, 1.0);
  CHECK(std::abs(signed_distance(c, HalfSpace(Vector3(0, 0, 1), 0)) - (5 - std::cos(t) - std::sin(t))) < 1e-14);
}

TEST_CASE("two half-spaces: the gap between opposite ones, -inf for any others") {
  const HalfSpace below(Vector3(0, 0, 1), 1.0);    // z < 1
  const HalfSpace above(Vector3(0, 0, -1), -3.0);  // z > 3
  CHECK(signed_distance(below, above) == doctest::Approx(2.0));
  CHECK(signed_distance(below, HalfSpace(Vector3(0, 0, -1), 0.0)) == doctest::Approx(-1.0));  // z > 0 overlaps by 1
  CHECK(signed_distance(below, HalfSpace(Vector3(1, 0, 0), 0.0)) == -std::numeric_limits<double>::infinity());
}

TEST_CASE("symmetric and invariant under a common rigid motion, for every pair") {
  const Transform T = at(0.3, -0.2, 0.5) * Transform::rot_z(0.7) * Transform::rot_x(-0.4);
  const Transform M = at(-1.1, 0.4, 2.0) * Transform::rot_x(1.3) * Transform::rot_z(-2.1);
  const std::vector<Shape> shapes = {Sphere(Vector3(0.1, 0.2, 0.9), 0.3),
                                     Capsule(Vector3(-0.5, 0, 0.2), Vector3(0.4, 0.3, 0.6), 0.15),
                                     Cylinder(T, 0.25, 0.4),
                                     Box(at(0.2, 0.6, 0.1) * Transform::rot_x(0.5), Vector3(0.3, 0.2, 0.4)),
                                     HalfSpace(Vector3(0.2, 0.1, 1.0), -0.3)};
  for (std::size_t i = 0; i < shapes.size(); ++i) {
    for (std::size_t j = 0; j < shapes.size(); ++j) {
      if (i == j && i >= 2) continue;  // identical cylinders and boxes: the next test case
      CAPTURE(i);
      CAPTURE(j);
      const double d = signed_distance(shapes[i], shapes[j]);
      CHECK(std::isfinite(d));
      CHECK(d == doctest::Approx(signed_distance(shapes[j], shapes[i])).epsilon(1e-9));
      CHECK(d == doctest::Approx(signed_distance(transformed(M, shapes[i]), transformed(M, shapes[j]))).epsilon(1e-9));
    }
  }
}

TEST_CASE("identical overlapping shapes: exact for boxes, EPA's documented bound for a round minimum") {
  const Transform M = Transform::translation(-1.1, 0.4, 2.0) * Transform::rot_x(1.3) * Transform::rot_z(-2.1);
  const Box box(Transform::rot_x(0.5), Vector3(0.3, 0.2, 0.4));
  CHECK(signed_distance(box, box) == doctest::Approx(-0.4).epsilon(1e-12));
  CHECK(signed_distance(transformed(M, box), transformed(M, box)) == doctest::Approx(-0.4).epsilon(1e-12));
  // Every radial direction is a minimum of the depth: EPA's polytope must refine the whole
  // circle, and its upper bound stays within 0.5% (never short of the true depth 2 r = 0.5).
  const Cylinder c(Transform::rot_x(-0.4), 0.25, 0.4);
  for (const Cylinder& k : {c, std::get<Cylinder>(transformed(M, c))}) {
    const double d = signed_distance(k, k);
    CHECK(d <= -0.5 + 1e-12);
    CHECK(d >= -0.5 * 1.005);
  }
}

TEST_CASE("the bounding sphere encloses the shape and bounds the distance from below") {
  const Cylinder c(at(1, 2, 3), 0.3, 0.4);
  const BoundingSphere b = bounding_sphere(c);
  CHECK(b.radius == doctest::Approx(0.5));
  CHECK(bounding_sphere(HalfSpace(Vector3(0, 0, 1), 0)).radius == std::numeric_limits<double>::infinity());
  const Box box(at(3, 2, 3), Vector3(0.5, 0.5, 0.5));
  CHECK(distance_lower_bound(b, bounding_sphere(box)) <= signed_distance(c, box));
  // A scene takes the smallest distance, also when the broad phase skips far obstacles.
  const Scene scene({Sphere(Vector3(10, 0, 0), 0.5), box, Sphere(Vector3(1, 2, 3.9), 0.1), HalfSpace(Vector3(0, 0, 1), -5)});
  CHECK(scene.distance(c) == doctest::Approx(0.4));
  CHECK(Scene().distance(c) == std::numeric_limits<double>::infinity());
}

TEST_CASE("a ball's signed distance equals that of the Sphere it describes, for every shape kind") {
  // signed_distance(BoundingSphere, Shape) skips building a Sphere; the reference is the
  // Sphere-shape pair, apart, touching and overlapping (centre outside and inside the shape).
  const Transform T = at(0.3, -0.2, 0.5) * Transform::rot_z(0.7) * Transform::rot_x(-0.4);
  const std::vector<Shape> shapes = {Sphere(Vector3(0.1, 0.2, 0.9), 0.3),
                                     Capsule(Vector3(-0.5, 0, 0.2), Vector3(0.4, 0.3, 0.6), 0.15),
                                     Cylinder(T, 0.25, 0.4),
                                     Box(at(0.2, 0.6, 0.1) * Transform::rot_x(0.5), Vector3(0.3, 0.2, 0.4)),
                                     HalfSpace(Vector3(0.2, 0.1, 1.0), -0.3)};
  const std::vector<Vector3> centres = {Vector3(2.0, -1.0, 1.5), Vector3(0.2, 0.3, 0.4), Vector3(0.25, 0.55, 0.15),
                                        Vector3(-0.1, 0.1, 0.3)};
  int overlapping = 0;
  for (const Shape& shape : shapes) {
    for (const Vector3& c : centres) {
      for (double r : {0.0, 0.05, 0.4}) {
        const double ref = signed_distance(Shape(Sphere(c, r)), shape);
        CHECK(signed_distance(BoundingSphere{c, r}, shape) == doctest::Approx(ref).epsilon(1e-12).scale(1.0));
        overlapping += ref < 0.0 ? 1 : 0;
      }
    }
  }
  CHECK(overlapping > 5);  // the overlapping cases are exercised too
}

TEST_CASE("bad shapes are refused, naming the field and the value") {
  CHECK(message_of([] { Sphere(Vector3(0, 0, 0), -0.1); }) == "Sphere radius: expected a finite value >= 0, got -0.1");
  CHECK(message_of([] { Sphere(Vector3(0, NAN, 0), 0.1); }).find("Sphere center") == 0);
  CHECK(message_of([] { Capsule(Vector3(0, 0, 0), Vector3(1, 0, 0), NAN); }).find("Capsule radius") == 0);
  CHECK(message_of([] { Capsule(Vector3(0, 0, INFINITY), Vector3(1, 0, 0), 0.1); }).find("Capsule a") == 0);
  CHECK(message_of([] { Cylinder(Transform::identity(), 0.1, -1); }).find("Cylinder half_length") == 0);
  CHECK(message_of([] {
          Transform T;
          T.R(0, 1) = 0.1;  // not orthonormal
          Cylinder(T, 0.1, 1);
        }).find("Cylinder pose: expected an orthonormal") == 0);
  CHECK(message_of([] { Box(Transform::identity(), Vector3(1, -2, 1)); }) ==
        "Box half_extents[1]: expected a finite value >= 0, got -2");
  CHECK(message_of([] { HalfSpace(Vector3(0, 0, 0), 1); }).find("HalfSpace normal: expected a vector of length") == 0);
  CHECK(message_of([] { HalfSpace(Vector3(0, 0, 1), INFINITY); }).find("HalfSpace offset") == 0);
  // Negative control: the limits themselves are accepted.
  CHECK(message_of([] {
          Sphere(Vector3(0, 0, 0), 0);
          Capsule(Vector3(1, 1, 1), Vector3(1, 1, 1), 0);
          Cylinder(Transform::identity(), 0, 0);
          Box(Transform::identity(), Vector3(0, 0, 0));
          HalfSpace(Vector3(0, 0, 1e-12), 0);
        }).empty());
}

// ---------------------------------------------------------------------------------------------
// Robot::distance: against brute force (every checked shape pair with signed_distance, no broad
// phase), the cap contract, and its errors.

#include <random>

#include "directik/dh.hpp"
#include "directik/robot.hpp"

namespace {
Robot geometry_arm() {
  const double h = M_PI / 2;
  std::vector<DHRow> rows = {{0, 0, 0.333, 0}, {0, -h, 0, 0}, {0, h, 0.316, 0}, {0.0825, h, 0, 0},
                             {-0.0825, -h, 0.384, 0}, {0, h, 0, 0}, {0.088, h, 0, 0}};
  Robot r = Robot::from_modified_dh(rows, Eigen::VectorXd::Constant(7, -2.8), Eigen::VectorXd::Constant(7, 2.8));
  r = r.with_collision_shapes(0, {Sphere(Vector3(0, 0, 0.05), 0.1)});
  for (int b = 1; b < r.body_count(); ++b) {
    r = r.with_collision_shapes(b, {Capsule(Vector3(0, 0, -0.12), Vector3(0, 0, 0.05), 0.06),
                                    Box(Transform::rot_z(0.2), Vector3(0.04, 0.05, 0.03))});
  }
  return r.with_disabled_collisions({{0, 2}});
}

double brute_force(const Robot& r, const Eigen::VectorXd& q, const Scene* scene, bool self) {
  std::vector<Transform> frames(r.links().size() + 2);
  r.link_frames(q, frames.data());
  const CollisionGeometry& g = r.collision_geometry();
  double best = std::numeric_limits<double>::infinity();
  if (self) {
    for (const auto& [i, j] : r.self_collision_pairs()) {
      for (const Shape& a : g.shapes[i]) {
        for (const Shape& b : g.shapes[j]) {
          best = std::min(best, signed_distance(transformed(frames[i], a), transformed(frames[j], b)));
        }
      }
    }
  }
  for (std::size_t b = 0; scene && b < g.shapes.size(); ++b) {
    for (const Shape& s : g.shapes[b]) {
      for (const Shape& o : scene->shapes()) best = std::min(best, signed_distance(transformed(frames[b], s), o));
    }
  }
  return best;
}
}  // namespace

TEST_CASE("Robot::distance equals brute force over the checked pairs, and honours cap") {
  const Robot r = geometry_arm();
  // Pairs: non-adjacent, minus the disabled (0, 2): 7 * 8 / 2 - 7 - 1.
  CHECK(r.self_collision_pairs().size() == 28u - 7u - 1u);
  const Scene scene({Sphere(Vector3(0.4, 0.1, 0.5), 0.1), Box(Transform::translation(0.5, -0.3, 0.2), Vector3(0.1, 0.1, 0.3)),
                     HalfSpace(Vector3(0, 0, 1), -0.05)});
  CollisionWorkspace ws(r);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-2.8, 2.8), cap_u(-0.05, 0.3);
  int below = 0, above = 0;
  for (int k = 0; k < 300; ++k) {
    Eigen::VectorXd q(7);
    for (int i = 0; i < 7; ++i) q[i] = u(rng);
    for (const Scene* s : {static_cast<const Scene*>(nullptr), &scene}) {
      for (bool self : {true, false}) {
        const double exact = brute_force(r, q, s, self);
        const double d = r.distance(q, s, self, ws);
        CHECK((std::isinf(exact) ? d == exact : std::abs(d - exact) <= 1e-12));
        const double cap = cap_u(rng);
        const double capped = r.distance(q, s, self, ws, cap);
        if (exact < cap) {
          CHECK(std::abs(capped - exact) <= 1e-12);
          ++below;
        } else {
          CHECK(capped >= cap);
          ++above;
        }
        CHECK(r.in_collision(q, s, self, cap, ws) == (exact < cap));
      }
    }
  }
  CHECK(below > 100);
  CHECK(above > 100);
  CHECK(std::isinf(r.distance(Eigen::VectorXd::Zero(7), nullptr, false, ws)));
}

TEST_CASE("Robot::distance errors: workspace of other geometry, incomplete geometry, bad geometry") {
  const Robot r = geometry_arm();
  const Robot bare = Robot::from_modified_dh({{0, 0, 0.3, 0}, {0.2, 0, 0, 0}}, Eigen::VectorXd::Constant(2, -1),
                                             Eigen::VectorXd::Constant(2, 1));
  CollisionWorkspace other(bare);
  CHECK_THROWS_WITH_AS(r.distance(Eigen::VectorXd::Zero(7), nullptr, true, other),
                       doctest::Contains("collision workspace: expected one built for this robot's geometry"),
                       InvalidArgument);
  CollisionGeometry g = bare.collision_geometry();
  g.shapes[1] = {Sphere(Vector3::Zero(), 0.1)};
  g.problems[2] = "mesh 'x.dae' is not STL";
  const Robot incomplete = bare.with_collision_geometry(g);
  CollisionWorkspace ws(incomplete);
  CHECK(incomplete.collision_problem() == "body 2 ('link2'): mesh 'x.dae' is not STL");
  CHECK_THROWS_WITH_AS(incomplete.distance(Eigen::VectorXd::Zero(2), nullptr, true, ws),
                       doctest::Contains("incomplete collision geometry: body 2 ('link2'): mesh 'x.dae'"), MissingData);
  CHECK(std::isinf(incomplete.distance(Eigen::VectorXd::Zero(2), nullptr, false, ws)));  // nothing asked
  g.body_names[1] = "base";
  CHECK_THROWS_WITH_AS(bare.with_collision_geometry(g), doctest::Contains("expected a unique non-empty name"),
                       InvalidArgument);
  CHECK_THROWS_WITH_AS(bare.with_collision_shapes(1, {HalfSpace()}), doctest::Contains("got a HalfSpace"),
                       InvalidArgument);
  CHECK_THROWS_WITH_AS(bare.with_disabled_collisions({{0, 3}}), doctest::Contains("expected a body index in [0, 2], got 3"),
                       InvalidArgument);
  // with_* leave the robot they copy as it was.
  CHECK(bare.collision_geometry().shapes[1].empty());
}

TEST_CASE("bounding_shape holds every point and is the smallest candidate") {
  std::mt19937 rng(3);
  std::normal_distribution<double> n(0.0, 1.0);
  for (const Vector3 scale : {Vector3(1, 1, 1), Vector3(3, 0.2, 0.2), Vector3(2, 1.5, 0.01)}) {
    std::vector<Vector3> points;
    for (int k = 0; k < 400; ++k) points.emplace_back(n(rng) * scale.x(), n(rng) * scale.y(), n(rng) * scale.z());
    const Shape s = bounding_shape(points);
    double worst = -std::numeric_limits<double>::infinity();
    for (const Vector3& p : points) worst = std::max(worst, signed_distance(Sphere(p, 0.0), s));
    CHECK(worst <= 0.0);
    CHECK(worst > -1e-6);  // some point on the surface: not padded
  }
  // A rod (rings of radius 0.05 along x): the capsule beats the box (pi r^2 against 4 r^2 per length)
  // and the sphere; a slab: the box wins.
  std::vector<Vector3> rod, slab;
  for (int i = 0; i <= 20; ++i) {
    for (int k = 0; k < 12; ++k) rod.emplace_back(0.05 * i, 0.05 * std::cos(k * M_PI / 6), 0.05 * std::sin(k * M_PI / 6));
    for (int k = 0; k <= 20; ++k) slab.emplace_back(0.05 * i, 0.05 * k, 0.0);
  }
  CHECK(std::holds_alternative<Capsule>(bounding_shape(rod)));
  CHECK(std::holds_alternative<Box>(bounding_shape(slab)));
  CHECK_THROWS_AS(bounding_shape({}), InvalidArgument);
}
