#include "directik/collision.hpp"

// Shapes, their validation, and signed distances: closed forms where they exist, GJK / EPA on
// support mappings for the other convex pairs.

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <type_traits>
#include <utility>

#include <Eigen/Eigenvalues>

#include "directik/error.hpp"

namespace directik {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

void check_length(const char* what, double v) {
  if (!(std::isfinite(v) && v >= 0.0)) {
    throw InvalidArgument(std::string(what) + ": expected a finite value >= 0, got " +
                          detail::format_number(v, detail::NumberFormat::Exact));
  }
}

void check_point(const char* what, const Vector3& v) { detail::check_finite(what, v.data(), 3); }

Transform checked_pose(const Transform& pose, const char* what) { return Transform::from_matrix(pose.matrix(), what); }

}  // namespace

Sphere::Sphere(const Vector3& center, double radius) : center_(center), radius_(radius) {
  check_point("Sphere center", center);
  check_length("Sphere radius", radius);
}

Capsule::Capsule(const Vector3& a, const Vector3& b, double radius) : a_(a), b_(b), radius_(radius) {
  check_point("Capsule a", a);
  check_point("Capsule b", b);
  check_length("Capsule radius", radius);
}

Cylinder::Cylinder(const Transform& pose, double radius, double half_length)
    : pose_(checked_pose(pose, "Cylinder pose")), radius_(radius), half_length_(half_length) {
  check_length("Cylinder radius", radius);
  check_length("Cylinder half_length", half_length);
}

Box::Box(const Transform& pose, const Vector3& half_extents)
    : pose_(checked_pose(pose, "Box pose")), half_extents_(half_extents) {
  check_length("Box half_extents[0]", half_extents.x());
  check_length("Box half_extents[1]", half_extents.y());
  check_length("Box half_extents[2]", half_extents.z());
}

HalfSpace::HalfSpace(const Vector3& normal, double offset) {
  check_point("HalfSpace normal", normal);
  detail::check_finite("HalfSpace offset", &offset, 1);
  const double norm = normal.norm();
  if (!(norm >= 1e-12)) {
    throw InvalidArgument("HalfSpace normal: expected a vector of length >= 1e-12, got length " +
                          detail::format_number(norm, detail::NumberFormat::Exact));
  }
  normal_ = normal / norm;
  offset_ = offset / norm;
}

Shape transformed(const Transform& T, const Shape& shape) noexcept {
  // T is rigid (the caller's contract), so the moved shape is valid as it stands: built field by
  // field, without the constructors' checks (which could only throw on round-off).
  return std::visit(
      [&T](const auto& s) -> Shape {
        using S = std::decay_t<decltype(s)>;
        S out = s;
        if constexpr (std::is_same_v<S, Sphere>) {
          out.center_.noalias() = T.R * s.center_;
          out.center_ += T.p;
        } else if constexpr (std::is_same_v<S, Capsule>) {
          out.a_.noalias() = T.R * s.a_;
          out.a_ += T.p;
          out.b_.noalias() = T.R * s.b_;
          out.b_ += T.p;
        } else if constexpr (std::is_same_v<S, Cylinder> || std::is_same_v<S, Box>) {
          out.pose_ = T * s.pose_;
        } else {
          out.normal_.noalias() = T.R * s.normal_;
          out.offset_ = s.offset_ + out.normal_.dot(T.p);
        }
        return out;
      },
      shape);
}

namespace {

// ---------------------------------------------------------------------------------------------
// Closed forms.

/// Squared distance from point p to segment a-b.
double point_segment_sq(const Vector3& p, const Vector3& a, const Vector3& b) {
  const Vector3 d = b - a;
  const double dd = d.squaredNorm();
  double t = dd > 0.0 ? (p - a).dot(d) / dd : 0.0;
  t = std::clamp(t, 0.0, 1.0);
  return (a + t * d - p).squaredNorm();
}

/// Squared distance between segments p1-q1 and p2-q2 (Ericson, Real-Time Collision Detection,
/// 5.1.9), including parallel and degenerate (point) segments.
double segment_segment_sq(const Vector3& p1, const Vector3& q1, const Vector3& p2, const Vector3& q2) {
  const Vector3 d1 = q1 - p1, d2 = q2 - p2, r = p1 - p2;
  const double a = d1.squaredNorm(), e = d2.squaredNorm(), f = d2.dot(r);
  constexpr double tiny = 1e-300;
  double s = 0.0, t = 0.0;
  if (a <= tiny && e <= tiny) return r.squaredNorm();
  if (a <= tiny) {
    t = std::clamp(f / e, 0.0, 1.0);
  } else {
    const double c = d1.dot(r);
    if (e <= tiny) {
      s = std::clamp(-c / a, 0.0, 1.0);
    } else {
      const double b = d1.dot(d2);
      const double denom = a * e - b * b;  // >= 0; 0 (to round-off) for parallel segments
      // Parallel: any s gives a closest pair on the overlap; s = 0 and the t for it is one.
      s = denom > 1e-14 * a * e ? std::clamp((b * f - c * e) / denom, 0.0, 1.0) : 0.0;
      t = (b * s + f) / e;
      if (t < 0.0) {
        t = 0.0;
        s = std::clamp(-c / a, 0.0, 1.0);
      } else if (t > 1.0) {
        t = 1.0;
        s = std::clamp((b - c) / a, 0.0, 1.0);
      }
    }
  }
  return (p1 + s * d1 - (p2 + t * d2)).squaredNorm();
}

/// Signed distance from a point (local coordinates) to the box |x_i| <= e_i.
double point_box(const Vector3& p, const Vector3& e) {
  const Vector3 q = p.cwiseAbs() - e;
  const double inside = q.maxCoeff();
  return inside > 0.0 ? q.cwiseMax(0.0).norm() : inside;
}

/// Signed distance from a point (local coordinates) to the cylinder rho <= r, |z| <= h.
double point_cylinder(const Vector3& p, double r, double h) {
  const double dr = std::hypot(p.x(), p.y()) - r;
  const double dz = std::abs(p.z()) - h;
  if (dr > 0.0 || dz > 0.0) return std::hypot(std::max(dr, 0.0), std::max(dz, 0.0));
  return std::max(dr, dz);
}

/// min over the shape of n . x (n a unit vector): the half-space distance plus the offset.
double min_along(const Sphere& s, const Vector3& n) { return n.dot(s.center()) - s.radius(); }
double min_along(const Capsule& s, const Vector3& n) { return std::min(n.dot(s.a()), n.dot(s.b())) - s.radius(); }
double min_along(const Cylinder& s, const Vector3& n) {
  const Vector3 z = s.pose().R.col(2);
  const double nz = n.dot(z);
  // |n_perp| directly: sqrt(1 - nz^2) would lose ~1e-9 to cancellation for n near the axis.
  const double radial = (n - nz * z).norm();
  return n.dot(s.pose().p) - std::abs(nz) * s.half_length() - radial * s.radius();
}
double min_along(const Box& s, const Vector3& n) {
  const Vector3 local = s.pose().R.transpose() * n;
  return n.dot(s.pose().p) - local.cwiseAbs().dot(s.half_extents());
}

// ---------------------------------------------------------------------------------------------
// Support mappings for GJK / EPA. A shape is a core (point, segment, box, cylinder) inflated by
// a radius; the signed distance of the shapes is the cores' signed distance minus both radii
// (the Minkowski difference of the shapes is that of the cores grown by a ball of r_a + r_b).

struct Core {
  enum class Kind { Point, Segment, Box, Cylinder } kind = Kind::Point;
  Vector3 p0 = Vector3::Zero(), p1 = Vector3::Zero();  // point / segment end points; box / cylinder centre in p0
  Matrix3 R = Matrix3::Identity();
  Vector3 e = Vector3::Zero();  // box half extents; cylinder (radius, -, half_length)
  double radius = 0.0;          // inflation

  Vector3 centre() const { return kind == Kind::Segment ? Vector3(0.5 * (p0 + p1)) : p0; }

  Vector3 support(const Vector3& d) const {
    switch (kind) {
      case Kind::Point:
        return p0;
      case Kind::Segment:
        return d.dot(p0) >= d.dot(p1) ? p0 : p1;
      case Kind::Box: {
        const Vector3 l = R.transpose() * d;
        const Vector3 corner(l.x() >= 0.0 ? e.x() : -e.x(), l.y() >= 0.0 ? e.y() : -e.y(),
                             l.z() >= 0.0 ? e.z() : -e.z());
        return p0 + R * corner;
      }
      case Kind::Cylinder: {
        const Vector3 l = R.transpose() * d;
        const double rho = std::hypot(l.x(), l.y());
        Vector3 local(0.0, 0.0, l.z() >= 0.0 ? e.z() : -e.z());
        if (rho > 0.0) {
          local.x() = e.x() * l.x() / rho;
          local.y() = e.x() * l.y() / rho;
        }
        return p0 + R * local;
      }
    }
    return p0;
  }
};

Core core(const Capsule& s) {
  Core c;
  c.kind = Core::Kind::Segment;
  c.p0 = s.a();
  c.p1 = s.b();
  c.radius = s.radius();
  return c;
}
Core core(const Box& s) {
  Core c;
  c.kind = Core::Kind::Box;
  c.p0 = s.pose().p;
  c.R = s.pose().R;
  c.e = s.half_extents();
  return c;
}
Core core(const Cylinder& s) {
  Core c;
  c.kind = Core::Kind::Cylinder;
  c.p0 = s.pose().p;
  c.R = s.pose().R;
  c.e = Vector3(s.radius(), 0.0, s.half_length());
  return c;
}

/// Support point of the Minkowski difference A - B in direction d.
Vector3 support(const Core& A, const Core& B, const Vector3& d) { return A.support(d) - B.support(-d); }

struct Simplex {
  Vector3 p[4];
  int n = 0;
};

/// Replaces the simplex by the smallest sub-simplex whose hull holds the point of hull(simplex)
/// nearest the origin and returns that point in v; true when the origin lies inside a
/// tetrahedron (v = 0). Every face whose projection of the origin has positive barycentric
/// coordinates is a candidate and the nearest candidate wins, which is exact (the nearest point
/// lies in the relative interior of one face) and needs no case analysis that round-off could
/// mislead.
// Complexity (lizard CCN 25): one loop over the faces, edges and vertices of a simplex of up to
// four points, each with its barycentric test; splitting it would scatter one textbook algorithm.
bool nearest_on_simplex(Simplex& s, Vector3& v) {
  double best = kInf;
  int best_mask = 1;
  Vector3 best_v = s.p[0];
  const int full = (1 << s.n) - 1;
  if (s.n == 4) {
    const Vector3 &a = s.p[0], &b = s.p[1], &c = s.p[2], &d = s.p[3];
    const double det = (b - a).dot((c - a).cross(d - a));
    const double scale = (b - a).norm() * (c - a).norm() * (d - a).norm();
    if (std::abs(det) > 1e-12 * scale) {
      // Barycentric coordinates of the origin: signed volumes with the origin for each vertex.
      const double l0 = (b).dot(c.cross(d)) / det;
      const double l1 = -(a).dot(c.cross(d)) / det;
      const double l2 = (a).dot(b.cross(d)) / det;
      const double l3 = 1.0 - l0 - l1 - l2;
      if (l0 > 0.0 && l1 > 0.0 && l2 > 0.0 && l3 > 0.0) {
        v.setZero();
        return true;
      }
    }
  }
  for (int mask = 1; mask <= full; ++mask) {
    if (mask == full && s.n == 4) continue;
    int idx[3];
    int k = 0;
    for (int i = 0; i < s.n; ++i) {
      if (mask & (1 << i)) idx[k++] = i;
    }
    if (k > 3) continue;
    Vector3 cand;
    if (k == 1) {
      cand = s.p[idx[0]];
    } else if (k == 2) {
      const Vector3& a = s.p[idx[0]];
      const Vector3 d = s.p[idx[1]] - a;
      const double dd = d.squaredNorm();
      if (!(dd > 0.0)) continue;
      const double t = -a.dot(d) / dd;
      if (!(t > 0.0 && t < 1.0)) continue;
      cand = a + t * d;
    } else {
      const Vector3 &a = s.p[idx[0]], &b = s.p[idx[1]], &c = s.p[idx[2]];
      const Vector3 nrm = (b - a).cross(c - a);
      const double nn = nrm.squaredNorm();
      if (!(nn > 1e-24 * (b - a).squaredNorm() * (c - a).squaredNorm())) continue;
      const Vector3 o = nrm * (nrm.dot(a) / nn);  // the origin projected onto the plane
      const double la = (b - o).cross(c - o).dot(nrm), lb = (c - o).cross(a - o).dot(nrm),
                   lc = (a - o).cross(b - o).dot(nrm);
      if (!(la > 0.0 && lb > 0.0 && lc > 0.0)) continue;
      cand = o;
    }
    const double dist = cand.squaredNorm();
    if (dist < best) {
      best = dist;
      best_mask = mask;
      best_v = cand;
    }
  }
  Simplex out;
  for (int i = 0; i < s.n; ++i) {
    if (best_mask & (1 << i)) out.p[out.n++] = s.p[i];
  }
  s = out;
  v = best_v;
  return false;
}

/// GJK distance between the cores (0 when they intersect, with the final simplex in s).
double gjk(const Core& A, const Core& B, Simplex& s) {
  constexpr int kMaxIterations = 128;
  constexpr double kGap = 1e-13;  // m: |v| - (v . w) / |v| bounds the error of |v|
  // Start from the support point towards the centres' difference (the simplex must hold v, so
  // that |v| decreases from one iteration to the next).
  Vector3 dir = A.centre() - B.centre();
  if (dir.squaredNorm() == 0.0) dir = Vector3::UnitX();
  Vector3 v = support(A, B, -dir);
  s.p[0] = v;
  s.n = 1;
  for (int iter = 0; iter < kMaxIterations; ++iter) {
    const double vv = v.squaredNorm();
    if (vv < 1e-28) return 0.0;
    const Vector3 w = support(A, B, -v);
    if (vv - v.dot(w) <= kGap * std::sqrt(vv)) return std::sqrt(vv);
    for (int i = 0; i < s.n; ++i) {
      if (s.p[i] == w) return std::sqrt(vv);
    }
    s.p[s.n++] = w;
    Vector3 next;
    if (nearest_on_simplex(s, next)) return 0.0;
    // Round-off can stall progress near the optimum: keep the best point reached.
    if (next.squaredNorm() >= vv) return std::sqrt(vv);
    v = next;
  }
  return v.norm();
}

/// Completes a simplex around the origin (which lies in its hull, possibly on a face) to a
/// tetrahedron of support points; false when the Minkowski difference is flat.
bool complete_tetrahedron(const Core& A, const Core& B, Simplex& s) {
  const Vector3 axes[3] = {Vector3::UnitX(), Vector3::UnitY(), Vector3::UnitZ()};
  if (s.n == 0) s.p[s.n++] = support(A, B, Vector3::UnitX());
  while (s.n < 4) {
    Vector3 dirs[6];
    int nd = 0;
    if (s.n == 1) {
      for (const Vector3& ax : axes) {
        dirs[nd++] = ax;
        dirs[nd++] = -ax;
      }
    } else if (s.n == 2) {
      const Vector3 e = s.p[1] - s.p[0];
      for (const Vector3& ax : axes) {
        const Vector3 d = e.cross(ax);
        if (d.squaredNorm() > 0.0) {
          dirs[nd++] = d;
          dirs[nd++] = -d;
        }
      }
    } else {
      const Vector3 nrm = (s.p[1] - s.p[0]).cross(s.p[2] - s.p[0]);
      dirs[nd++] = nrm;
      dirs[nd++] = -nrm;
    }
    bool added = false;
    for (int i = 0; i < nd && !added; ++i) {
      const Vector3 w = support(A, B, dirs[i]);
      double off;  // distance of w from the affine hull of the simplex
      if (s.n == 1) {
        off = (w - s.p[0]).norm();
      } else if (s.n == 2) {
        const Vector3 e = s.p[1] - s.p[0];
        off = e.cross(w - s.p[0]).norm() / e.norm();
      } else {
        const Vector3 nrm = (s.p[1] - s.p[0]).cross(s.p[2] - s.p[0]);
        off = std::abs(nrm.dot(w - s.p[0])) / nrm.norm();
      }
      if (off > 1e-12) {
        s.p[s.n++] = w;
        added = true;
      }
    }
    if (!added) return false;
  }
  return true;
}

/// EPA penetration depth of the cores (>= 0), from a GJK simplex that holds the origin.
// Complexity (lizard CCN 24): the polytope expansion of EPA (find the nearest face, add the support
// point, remove the faces it sees, stitch the horizon) in one function, as the algorithm reads.
double epa(const Core& A, const Core& B, Simplex s) {
  constexpr int kMaxVertices = 260, kMaxFaces = 2 * kMaxVertices, kMaxEdges = 3 * kMaxFaces;
  constexpr double kTolerance = 1e-10;  // m: support distance minus face distance
  if (!complete_tetrahedron(A, B, s)) return 0.0;
  struct Face {
    int v[3];
    Vector3 n;
    double d;
  };
  Vector3 verts[kMaxVertices];
  Face faces[kMaxFaces];
  int edges[kMaxEdges][2];
  int nv = 4, nf = 0;
  for (int i = 0; i < 4; ++i) verts[i] = s.p[i];
  const Vector3 inner = 0.25 * (verts[0] + verts[1] + verts[2] + verts[3]);
  // An outward face from vertices a, b, c (reordered so the normal points away from `inner`).
  auto make_face = [&](int a, int b, int c, Face& f) {
    Vector3 n = (verts[b] - verts[a]).cross(verts[c] - verts[a]);
    if (n.dot(verts[a] - inner) < 0.0) {
      std::swap(b, c);
      n = -n;
    }
    const double len = n.norm();
    if (!(len > 0.0)) return false;
    f.v[0] = a;
    f.v[1] = b;
    f.v[2] = c;
    f.n = n / len;
    f.d = f.n.dot(verts[a]);
    return true;
  };
  const int tet[4][3] = {{0, 1, 2}, {0, 1, 3}, {0, 2, 3}, {1, 2, 3}};
  for (const auto& t : tet) {
    if (!make_face(t[0], t[1], t[2], faces[nf])) return 0.0;
    ++nf;
  }
  // The nearest face's distance is a lower bound on the depth, the support value n . w in its
  // direction an upper bound (the Minkowski difference reaches no farther than w along n).
  // Curved sides (a cylinder's) need many vertices before the lower bound closes in, while the
  // upper bound is accurate at once; the smallest upper bound is returned.
  double upper = kInf;
  for (int iter = 0; iter < kMaxVertices - 4; ++iter) {
    int fi = 0;
    for (int i = 1; i < nf; ++i) {
      if (faces[i].d < faces[fi].d) fi = i;
    }
    const double lower = faces[fi].d;
    const Vector3 n = faces[fi].n;
    const Vector3 w = support(A, B, n);
    upper = std::min(upper, n.dot(w));
    if (upper - lower <= kTolerance) break;
    const int wi = nv++;
    verts[wi] = w;
    // Remove the faces w sees; the edges that only one removed face has form the horizon.
    int ne = 0;
    int kept = 0;
    bool overflow = false;
    for (int i = 0; i < nf; ++i) {
      Face& f = faces[i];
      if (f.n.dot(w - verts[f.v[0]]) > 0.0) {
        for (int k = 0; k < 3; ++k) {
          const int a = f.v[k], b = f.v[(k + 1) % 3];
          int j = 0;
          while (j < ne && !(edges[j][0] == b && edges[j][1] == a)) ++j;
          if (j < ne) {
            edges[j][0] = edges[ne - 1][0];
            edges[j][1] = edges[ne - 1][1];
            --ne;
          } else if (ne < kMaxEdges) {
            edges[ne][0] = a;
            edges[ne][1] = b;
            ++ne;
          } else {
            overflow = true;
          }
        }
      } else {
        faces[kept++] = f;
      }
    }
    nf = kept;
    if (overflow || nf + ne > kMaxFaces) break;
    for (int j = 0; j < ne; ++j) {
      if (make_face(edges[j][0], edges[j][1], wi, faces[nf])) ++nf;
    }
    if (nf == 0) break;
  }
  return std::max(upper, 0.0);
}

/// Penetration depth of two boxes (>= 0): the smallest overlap over the 15 separating axes,
/// which is exact for convex polytopes (the depth direction is a face normal of their Minkowski
/// difference: a face normal of either box or the cross product of an edge of each).
double box_box_depth(const Box& a, const Box& b) {
  const Matrix3 &Ra = a.pose().R, &Rb = b.pose().R;
  const Vector3 &ea = a.half_extents(), &eb = b.half_extents();
  const Vector3 t = b.pose().p - a.pose().p;
  double depth = kInf;
  auto axis = [&](const Vector3& l) {
    const double len = l.norm();
    if (!(len > 1e-9)) return;  // parallel edges: their cross product adds no direction
    const Vector3 u = l / len;
    const double ra = (Ra.transpose() * u).cwiseAbs().dot(ea);
    const double rb = (Rb.transpose() * u).cwiseAbs().dot(eb);
    depth = std::min(depth, ra + rb - std::abs(u.dot(t)));
  };
  for (int i = 0; i < 3; ++i) {
    axis(Ra.col(i));
    axis(Rb.col(i));
  }
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) axis(Ra.col(i).cross(Rb.col(j)));
  }
  return std::max(depth, 0.0);
}

/// Signed distance by GJK (apart) or EPA (overlapping cores).
double gjk_epa(const Core& A, const Core& B) {
  Simplex s;
  const double d = gjk(A, B, s);
  const double core = d > 0.0 ? d : -epa(A, B, s);
  return core - A.radius - B.radius;
}

// Pairs, ordered as the variant orders its alternatives: Sphere, Capsule, Cylinder, Box, HalfSpace.
double pair(const Sphere& a, const Sphere& b) { return (a.center() - b.center()).norm() - a.radius() - b.radius(); }
double pair(const Sphere& a, const Capsule& b) {
  return std::sqrt(point_segment_sq(a.center(), b.a(), b.b())) - a.radius() - b.radius();
}
double pair(const Sphere& a, const Cylinder& b) {
  const Vector3 local = b.pose().R.transpose() * (a.center() - b.pose().p);
  return point_cylinder(local, b.radius(), b.half_length()) - a.radius();
}
double pair(const Sphere& a, const Box& b) {
  const Vector3 local = b.pose().R.transpose() * (a.center() - b.pose().p);
  return point_box(local, b.half_extents()) - a.radius();
}
double pair(const Capsule& a, const Capsule& b) {
  return std::sqrt(segment_segment_sq(a.a(), a.b(), b.a(), b.b())) - a.radius() - b.radius();
}
double pair(const Capsule& a, const Cylinder& b) { return gjk_epa(core(a), core(b)); }
double pair(const Capsule& a, const Box& b) { return gjk_epa(core(a), core(b)); }
double pair(const Cylinder& a, const Cylinder& b) { return gjk_epa(core(a), core(b)); }
double pair(const Cylinder& a, const Box& b) { return gjk_epa(core(a), core(b)); }
double pair(const Box& a, const Box& b) {
  Simplex s;
  const double d = gjk(core(a), core(b), s);
  return d > 0.0 ? d : -box_box_depth(a, b);
}
template <typename S>
double pair(const S& a, const HalfSpace& h) {
  return min_along(a, h.normal()) - h.offset();
}
/// Position of S among the Shape variant's alternatives.
template <typename S, std::size_t I = 0>
constexpr std::size_t index_of() {
  if constexpr (std::is_same_v<S, std::variant_alternative_t<I, Shape>>) {
    return I;
  } else {
    return index_of<S, I + 1>();
  }
}
template <typename S>
constexpr std::size_t kIndex = index_of<S>();

double pair(const HalfSpace& a, const HalfSpace& b) {
  // Opposite normals: a = {n . x < oa}, b = {n . x > -ob}; the gap is -ob - oa.
  if (a.normal().dot(b.normal()) <= -1.0 + 1e-12) return -(a.offset() + b.offset());
  return -kInf;
}

}  // namespace

double signed_distance(const Shape& a, const Shape& b) noexcept {
  return std::visit(
      [](const auto& x, const auto& y) -> double {
        using X = std::decay_t<decltype(x)>;
        using Y = std::decay_t<decltype(y)>;
        if constexpr (kIndex<X> <= kIndex<Y>) {
          return pair(x, y);
        } else {
          return pair(y, x);
        }
      },
      a, b);
}

BoundingSphere bounding_sphere(const Shape& shape) noexcept {
  return std::visit(
      [](const auto& s) -> BoundingSphere {
        using S = std::decay_t<decltype(s)>;
        if constexpr (std::is_same_v<S, Sphere>) {
          return {s.center(), s.radius()};
        } else if constexpr (std::is_same_v<S, Capsule>) {
          return {0.5 * (s.a() + s.b()), 0.5 * (s.b() - s.a()).norm() + s.radius()};
        } else if constexpr (std::is_same_v<S, Cylinder>) {
          return {s.pose().p, std::hypot(s.radius(), s.half_length())};
        } else if constexpr (std::is_same_v<S, Box>) {
          return {s.pose().p, s.half_extents().norm()};
        } else {
          return {s.offset() * s.normal(), kInf};
        }
      },
      shape);
}

double signed_distance(const BoundingSphere& ball, const Shape& shape) noexcept {
  const Vector3& c = ball.center;
  const double r = ball.radius;
  return std::visit(
      [&](const auto& s) -> double {
        using S = std::decay_t<decltype(s)>;
        if constexpr (std::is_same_v<S, Sphere>) {
          return (c - s.center()).norm() - r - s.radius();
        } else if constexpr (std::is_same_v<S, Capsule>) {
          return std::sqrt(point_segment_sq(c, s.a(), s.b())) - r - s.radius();
        } else if constexpr (std::is_same_v<S, Cylinder>) {
          return point_cylinder(s.pose().R.transpose() * (c - s.pose().p), s.radius(), s.half_length()) - r;
        } else if constexpr (std::is_same_v<S, Box>) {
          return point_box(s.pose().R.transpose() * (c - s.pose().p), s.half_extents()) - r;
        } else {
          return s.normal().dot(c) - r - s.offset();
        }
      },
      shape);
}

double distance_lower_bound(const BoundingSphere& a, const BoundingSphere& b) noexcept {
  if (a.radius == kInf || b.radius == kInf) return -kInf;
  return (a.center - b.center).norm() - a.radius - b.radius;
}

Scene::Scene(std::vector<Shape> shapes) : shapes_(std::move(shapes)) {
  bounds_.reserve(shapes_.size());
  for (const Shape& s : shapes_) bounds_.push_back(bounding_sphere(s));
}

double Scene::distance(const Shape& shape) const noexcept {
  const BoundingSphere bound = bounding_sphere(shape);
  double best = kInf;
  for (std::size_t i = 0; i < shapes_.size(); ++i) {
    if (distance_lower_bound(bound, bounds_[i]) >= best) continue;
    best = std::min(best, signed_distance(shape, shapes_[i]));
  }
  return best;
}

namespace {

struct Candidate {
  Shape shape;
  double volume = kInf;
};

Candidate sphere_about_box(const std::vector<Vector3>& points, double margin) {
  Vector3 lo = points.front(), hi = lo;
  for (const Vector3& p : points) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  const Vector3 c = 0.5 * (lo + hi);
  double r = 0.0;
  for (const Vector3& p : points) r = std::max(r, (p - c).norm());
  r += margin;
  return {Sphere(c, r), 4.0 / 3.0 * M_PI * r * r * r};
}

/// Principal axes of the points (columns, major axis first) and their mean.
std::pair<Matrix3, Vector3> principal_axes(const std::vector<Vector3>& points) {
  Vector3 mean = Vector3::Zero();
  for (const Vector3& p : points) mean += p;
  mean /= static_cast<double>(points.size());
  Matrix3 cov = Matrix3::Zero();
  for (const Vector3& p : points) cov += (p - mean) * (p - mean).transpose();
  const Eigen::SelfAdjointEigenSolver<Matrix3> eig(cov);
  Matrix3 R = eig.eigenvectors().rowwise().reverse();  // ascending eigenvalues: major axis last
  if (!R.allFinite()) R.setIdentity();
  R = nearest_rotation(R.determinant() < 0 ? Matrix3(R * Vector3(1, 1, -1).asDiagonal()) : R);
  return {R, mean};
}

Candidate oriented_box(const std::vector<Vector3>& points, const Matrix3& R, double margin) {
  Vector3 lo = R.transpose() * points.front(), hi = lo;
  for (const Vector3& p : points) {
    const Vector3 l = R.transpose() * p;
    lo = lo.cwiseMin(l);
    hi = hi.cwiseMax(l);
  }
  Transform pose;
  pose.R = R;
  pose.p = R * (0.5 * (lo + hi));
  const Vector3 e = 0.5 * (hi - lo) + Vector3::Constant(margin);
  return {Box(pose, e), 8.0 * e.x() * e.y() * e.z()};
}

/// The capsule on the line through mean along axis: the radius is the largest distance from the
/// line, the segment the shortest that keeps every point within that radius of it.
Candidate axis_capsule(const std::vector<Vector3>& points, const Vector3& axis, const Vector3& mean, double margin) {
  double r = 0.0;
  for (const Vector3& p : points) {
    const Vector3 d = p - mean;
    r = std::max(r, (d - d.dot(axis) * axis).norm());
  }
  // The segment is fitted to radius r + margin / 2 and the capsule gets r + margin: the half margin
  // left covers round-off at the points the fit makes tight.
  const double fit = r + 0.5 * margin;
  r += margin;
  double t_lo = kInf, t_hi = -kInf;
  for (const Vector3& p : points) {
    const Vector3 d = p - mean;
    const double t = d.dot(axis);
    const double perp2 = (d - t * axis).squaredNorm();
    const double s = std::sqrt(std::max(fit * fit - perp2, 0.0));
    t_lo = std::min(t_lo, t + s);  // the segment must start at or before this
    t_hi = std::max(t_hi, t - s);  // and end at or after this
  }
  double a = t_lo, b = t_hi;
  if (a > b) a = b = 0.5 * (t_lo + t_hi);  // one point of the line is within r of every point
  const double length = b - a;
  return {Capsule(mean + a * axis, mean + b * axis, r), M_PI * r * r * length + 4.0 / 3.0 * M_PI * r * r * r};
}

}  // namespace

Shape bounding_shape(const std::vector<Vector3>& points) {
  if (points.empty()) throw InvalidArgument("bounding_shape points: expected at least 1 point, got 0");
  for (const Vector3& p : points) check_point("bounding_shape point", p);
  double extent = 0.0;
  for (const Vector3& p : points) extent = std::max(extent, (p - points.front()).cwiseAbs().maxCoeff());
  const double margin = std::max(1e-9 * extent, 1e-12) + 1e-12 * points.front().cwiseAbs().maxCoeff();
  const auto [R, mean] = principal_axes(points);
  Candidate best = sphere_about_box(points, margin);
  for (Candidate c : {oriented_box(points, R, margin), axis_capsule(points, R.col(0), mean, margin)}) {
    if (c.volume < best.volume) best = std::move(c);
  }
  return best.shape;
}

}  // namespace directik
