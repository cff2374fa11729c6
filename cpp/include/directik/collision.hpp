#pragma once
/// @file collision.hpp
/// Collision geometry: convex primitive shapes, exact signed distances between them, and a
/// scene of obstacles. The same shapes describe link geometry (in a link frame) and obstacles
/// (in the base frame); transformed() moves a shape from one frame to the other.
///
/// Every shape validates its data at construction (InvalidArgument naming the field and the
/// value), so signed_distance() takes valid shapes only: it allocates nothing and throws
/// nothing, for the solver to call it thousands of times per solve.

#include <Eigen/Core>

#include <cstddef>
#include <limits>
#include <utility>
#include <variant>
#include <vector>

#include "directik/transform.hpp"

namespace directik {

class Robot;
class Sphere;
class Capsule;
class Cylinder;
class Box;
class HalfSpace;
using Shape = std::variant<Sphere, Capsule, Cylinder, Box, HalfSpace>;
Shape transformed(const Transform& T, const Shape& shape) noexcept;

/// A ball: the points within radius of center.
class Sphere {
 public:
  /// @param center centre (m), in the shape's frame; @param radius radius (m), >= 0 (0: a point).
  /// @throws InvalidArgument if center is not finite or radius is negative, NaN or infinite.
  Sphere(const Vector3& center, double radius);
  /// A point at the origin (radius 0).
  Sphere() = default;
  const Vector3& center() const { return center_; }
  double radius() const { return radius_; }

 private:
  friend Shape transformed(const Transform& T, const Shape& shape) noexcept;
  Vector3 center_ = Vector3::Zero();
  double radius_ = 0.0;
};

/// A capsule: the segment a-b swept by a ball of the given radius (a == b gives a sphere).
class Capsule {
 public:
  /// @param a, b the segment's end points (m); @param radius radius (m), >= 0 (0: a segment).
  /// @throws InvalidArgument if a or b is not finite or radius is negative, NaN or infinite.
  Capsule(const Vector3& a, const Vector3& b, double radius);
  /// A point at the origin.
  Capsule() = default;
  const Vector3& a() const { return a_; }
  const Vector3& b() const { return b_; }
  double radius() const { return radius_; }

 private:
  friend Shape transformed(const Transform& T, const Shape& shape) noexcept;
  Vector3 a_ = Vector3::Zero(), b_ = Vector3::Zero();
  double radius_ = 0.0;
};

/// A solid circular cylinder whose axis is the z axis of pose, centred at pose's origin:
/// {x : |z| <= half_length, sqrt(x^2 + y^2) <= radius} in pose's frame (URDF's <cylinder>
/// with length = 2 half_length).
class Cylinder {
 public:
  /// @param pose the cylinder's frame in the shape's frame (a rotation within kRotationTolerance
  ///        of orthonormal is projected onto SO(3), as Transform::from_matrix does).
  /// @param radius radius (m), >= 0; @param half_length half the length along z (m), >= 0.
  /// @throws InvalidArgument if pose is not finite or not a rotation, or radius or half_length
  ///         is negative, NaN or infinite.
  Cylinder(const Transform& pose, double radius, double half_length);
  /// A point at the origin (radius and length 0).
  Cylinder() = default;
  const Transform& pose() const { return pose_; }
  double radius() const { return radius_; }
  double half_length() const { return half_length_; }

 private:
  friend Shape transformed(const Transform& T, const Shape& shape) noexcept;
  Transform pose_;
  double radius_ = 0.0, half_length_ = 0.0;
};

/// A solid box centred at pose's origin with its edges along pose's axes:
/// {x : |x_i| <= half_extents_i} in pose's frame.
class Box {
 public:
  /// @param pose the box's frame (validated as for Cylinder); @param half_extents half the edge
  ///        lengths (m), each >= 0.
  /// @throws InvalidArgument if pose is not finite or not a rotation, or a half extent is
  ///         negative, NaN or infinite.
  Box(const Transform& pose, const Vector3& half_extents);
  /// A point at the origin (half extents 0).
  Box() = default;
  const Transform& pose() const { return pose_; }
  const Vector3& half_extents() const { return half_extents_; }

 private:
  friend Shape transformed(const Transform& T, const Shape& shape) noexcept;
  Transform pose_;
  Vector3 half_extents_ = Vector3::Zero();
};

/// A half-space obstacle {x : normal . x < offset} (a floor: normal (0, 0, 1), offset 0 is
/// everything below z = 0). The normal points out of the obstacle and is stored normalised
/// (offset scaled with it, so the set is the one given).
class HalfSpace {
 public:
  /// @throws InvalidArgument if normal or offset is not finite, or |normal| < 1e-12.
  HalfSpace(const Vector3& normal, double offset);
  /// Everything below z = 0 (normal (0, 0, 1), offset 0).
  HalfSpace() = default;
  const Vector3& normal() const { return normal_; }
  double offset() const { return offset_; }

 private:
  friend Shape transformed(const Transform& T, const Shape& shape) noexcept;
  Vector3 normal_ = Vector3::UnitZ();
  double offset_ = 0.0;
};

/// Any of the shapes (declared above, before the classes). Its alternatives are all valid by
/// construction.

/// The shape moved by T: a shape given in frame F, with T = T_G_F, comes back in frame G
/// (link frame -> base frame: T is the link's pose in the base frame). T must be a rigid
/// transform (a Transform from Transform::from_matrix, a product of link frames): it is not
/// checked again. Allocation-free, never throws.
Shape transformed(const Transform& T, const Shape& shape) noexcept;

/// Signed distance between two shapes (m): the gap between them when they are apart, and minus
/// the penetration depth (the length of the shortest translation that separates them) when they
/// overlap; 0 when they touch. Symmetric, and invariant under a rigid motion of both.
///
/// Closed forms: sphere and capsule pairs (point-segment and segment-segment distances),
/// half-space against any shape (its support function), sphere-box and sphere-cylinder (the
/// signed distance of a point to a box or cylinder). The other pairs (box-box, box-capsule,
/// box-cylinder, capsule-cylinder, cylinder-cylinder) run GJK on the shapes' support mappings
/// (capsules as a segment plus a radius) to a duality gap of 1e-13 m when apart; when they
/// overlap, the depth comes from the 15 separating axes for box-box (exact) and from EPA for the
/// others (until its lower and upper bounds meet to 1e-10 m, at most 256 expansions; it returns
/// the upper bound, never short of the true depth: within 1e-8 m on random pairs, but within
/// 0.5% when every direction about an axis is a minimum, as for two coaxial equal cylinders).
///
/// Two half-spaces with opposite normals: the gap between their boundaries, -(offset_a +
/// offset_b), which is negative where they overlap. Any two other half-spaces overlap and no
/// translation separates them: -infinity.
///
/// Allocation-free, never throws.
double signed_distance(const Shape& a, const Shape& b) noexcept;

/// A sphere enclosing a shape, for broad-phase tests. A half-space has no bounding sphere: its
/// radius is +infinity (and its centre the point of its boundary nearest the origin).
struct BoundingSphere {
  Vector3 center = Vector3::Zero();
  double radius = 0.0;
};

/// The smallest sphere about the shape's centre that encloses it (exact for spheres; centred at
/// a capsule's segment midpoint, a cylinder's or box's origin).
BoundingSphere bounding_sphere(const Shape& shape) noexcept;

/// A lower bound on signed_distance between any shapes inside a and b: |c_a - c_b| - r_a - r_b
/// (-infinity when either is unbounded).
double distance_lower_bound(const BoundingSphere& a, const BoundingSphere& b) noexcept;

/// The signed distance of the ball `ball` (a finite centre and radius >= 0, not checked) to
/// `shape`: signed_distance(Sphere(ball.center, ball.radius), shape) without building the
/// Sphere (the distance of a ball is its centre's signed distance minus its radius), hence a lower
/// bound on the distance of anything inside the ball. Allocation-free, never throws.
double signed_distance(const BoundingSphere& ball, const Shape& shape) noexcept;

/// A bounded shape that contains every point (hence their convex hull: a mesh given by its
/// vertices): the smallest by volume of three candidates, a sphere about the centre of the
/// points' box, the box along the points' principal axes, and the capsule along the major axis.
/// Each is grown by 1e-9 of the points' extent (and at least 1e-12 m) so that round-off never
/// leaves a point outside. Used for URDF STL meshes.
/// @throws InvalidArgument on no points or a non-finite coordinate
Shape bounding_shape(const std::vector<Vector3>& points);

/// Obstacles in the base frame, with their bounding spheres computed once.
class Scene {
 public:
  Scene() = default;
  explicit Scene(std::vector<Shape> shapes);

  const std::vector<Shape>& shapes() const { return shapes_; }
  std::size_t size() const { return shapes_.size(); }
  bool empty() const { return shapes_.empty(); }
  const Shape& operator[](std::size_t i) const { return shapes_[i]; }
  const BoundingSphere& bounds(std::size_t i) const { return bounds_[i]; }

  /// The smallest signed_distance from shape (in the base frame) to an obstacle (m); +infinity
  /// for an empty scene. Obstacles whose bounding sphere is already farther than the smallest
  /// distance so far are skipped (same result, fewer exact tests). Allocation-free, never throws.
  double distance(const Shape& shape) const noexcept;

 private:
  std::vector<Shape> shapes_;
  std::vector<BoundingSphere> bounds_;
};

/// Buffers for Robot::distance and Robot::in_collision, allocated once for one robot's geometry
/// (one workspace per thread; a Solver keeps its own). Built for a robot, it serves that robot and
/// any other with the same number of links and the same shapes per body (copies of it).
struct CollisionWorkspace {
  /// @throws nothing but std::bad_alloc
  explicit CollisionWorkspace(const Robot& robot);

  std::vector<Transform> frames;              ///< link_frames(q): links().size() + 2 entries
  std::vector<Shape> shapes;                  ///< the robot's shapes in the world frame (where fresh says so)
  std::vector<BoundingSphere> bounds;         ///< their bounding spheres, world frame (where fresh says so)
  std::vector<BoundingSphere> body_bounds;    ///< one sphere per body enclosing its shapes, world frame
  /// Per shape, what this query has placed: 0 nothing, 1 bounds[k], 2 bounds[k] and shapes[k]
  /// (a body its own sphere rules out never places its shapes' spheres)
  std::vector<unsigned char> fresh;
  /// Candidates (lower bound, index) sorted before exact distances, nearest first, so that the
  /// running minimum prunes the rest early: one entry per self pair or per body (pair_order),
  /// and per shape pair or shape (shape_order).
  std::vector<std::pair<double, int>> pair_order, shape_order;
};

}  // namespace directik
