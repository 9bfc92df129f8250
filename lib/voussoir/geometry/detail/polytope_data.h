// Internal representation of exact convex polytopes (not part of the public API).
#pragma once

#include <boost/container/small_vector.hpp>

#include <array>
#include <atomic>
#include <cstdint>
#include <memory>
#include <mutex>
#include <optional>
#include <vector>

#include "voussoir/geometry/certified.h"
#include "voussoir/geometry/convex_polytope.h"
#include "voussoir/geometry/rational.h"
#include "voussoir/geometry/vec3.h"

namespace voussoir::detail {

/// Exact integer coefficients of the halfspace a x + b y + c z + d <= 0, up to a positive
/// factor (exact arithmetic without fractions: no gcd on every operation).
struct ExactPlane {
  mpz_class a, b, c, d;
};

/// Exact homogeneous integer coordinates of a point: (x/w, y/w, z/w) with w > 0.
struct ExactPoint {
  mpz_class x, y, z, w;
};

/// Exact data computed on first use and shared by every copy of the record that owns it
/// (thread-safe: copies of one polytope may be used from several threads).
template <class T>
class LazyExact {
 public:
  /// The value, computing it with `make` on first use.
  template <class Make>
  const T& get(Make&& make) {
    if (!ready_.load(std::memory_order_acquire)) {
      std::lock_guard<std::mutex> lock(mutex_);
      if (!ready_.load(std::memory_order_relaxed)) {
        value_ = make();
        ready_.store(true, std::memory_order_release);
      }
    }
    return value_;
  }

 private:
  std::atomic<bool> ready_{false};
  std::mutex mutex_;
  T value_;
};

/// The lazily computed data of a plane, shared by every copy of its record (and by its
/// negation): exact coefficients and certified double-double ones, both without `negated`.
struct PlaneLazy {
  LazyExact<ExactPlane> exact;
  LazyExact<std::array<certified::ApproxDD, 4>> enclosure;
};

/// The lazily computed data of a vertex, shared by every copy of its record: exact
/// coordinates, and certified double-double ones for the predicates' second filter.
struct VertexLazy {
  LazyExact<ExactPoint> exact;
  LazyExact<std::array<certified::ApproxDD, 3>> enclosure;
};

/// A plane known exactly. The halfspace it bounds is {x : a x + b y + c z + d <= 0}, with the
/// normal (a, b, c) pointing out of the polytope.
struct PlaneRec {
  enum class Kind : std::uint8_t {
    kCoefficients,  ///< (a, b, c) = pts[0], d = pts[1].x, exactly
    kThreePoints,   ///< through pts[0..2]; normal (pts[1]-pts[0]) x (pts[2]-pts[0])
    kExact,         ///< integer coefficients held in `exact`
  };
  Kind kind = Kind::kCoefficients;
  bool negated = false;  ///< the opposite halfspace (all coefficients negated)
  std::array<Vec3, 3> pts{};
  /// Filter data: |a - a*|, |b - b*|, |c - c*| <= en and |d - d*| <= ed.
  double a = 0, b = 0, c = 0, d = 0, en = 0, ed = 0;
  /// Exact and double-double coefficients without `negated` applied (lazily computed).
  std::shared_ptr<PlaneLazy> lazy;
};

/// A vertex: an input point (exact double coordinates) or the intersection of three planes.
struct VertexRec {
  enum class Kind : std::uint8_t { kPoint, kPlanes };
  Kind kind = Kind::kPoint;
  std::array<int, 3> planes{-1, -1, -1};  ///< indices into PolytopeData::planes (kPlanes)
  /// When two of the three planes are planes through the same two input points, the vertex
  /// is also where the line through those points meets the third plane (`line_plane`, or -1
  /// when there is no such pair): a far better conditioned formula than solving the three
  /// planes, which for nearly coplanar planes (the two triangles of a slightly non-planar
  /// face meeting a nearly parallel face) loses most of the precision of double-doubles.
  std::array<Vec3, 2> line{};
  int line_plane = -1;
  Vec3 p;                            ///< exact (kPoint) or approximate coordinates
  double err = 0;                    ///< bound on |p_i - exact_i| for each coordinate
  std::shared_ptr<VertexLazy> lazy;  ///< exact and double-double coordinates (lazily computed)
};

/// One face: its supporting plane and its vertices in cyclic order (counter-clockwise seen
/// from outside, i.e. from the positive side of the plane, for solids).
/// Containers with inline storage sized for the small polytopes of a shell, so that copying
/// a polytope (which every intersection does) rarely allocates.
template <class T, std::size_t N>
using SmallVector = boost::container::small_vector<T, N>;
using Cycle = SmallVector<int, 8>;

struct FaceRec {
  int plane = -1;
  Cycle cycle;
};

/// A convex polytope of dimension -1..3.
///  - dim 3: `faces` are the facets.
///  - dim 2: `faces[0]` is the polygon (plane = supporting plane); `edge_planes[k]` is a
///    plane through the edge cycle[k] -> cycle[k+1], distinct from the supporting plane.
///  - dim 1: `vertices[0]`, `vertices[1]` are the endpoints; `edge_planes` holds two distinct
///    planes through the line.
///  - dim 0: `vertices[0]` is the point.
struct PolytopeData {
  int dim = -1;
  SmallVector<PlaneRec, 16> planes;
  SmallVector<VertexRec, 24> vertices;
  SmallVector<FaceRec, 12> faces;
  SmallVector<int, 8> edge_planes;
};

// ---- planes -------------------------------------------------------------------------

/// The plane n · x + d = 0 with exact double coefficients.
PlaneRec coefficient_plane(Vec3 n, double d);
/// The plane through three points, oriented so that they appear counter-clockwise from the
/// positive side. The points must not be collinear.
PlaneRec three_point_plane(Vec3 p0, Vec3 p1, Vec3 p2);
/// A plane with exact integer coefficients.
PlaneRec exact_coefficient_plane(const ExactPlane& e);
/// The same plane bounding the opposite halfspace.
PlaneRec negated(const PlaneRec& p);
/// Exact coefficients of the plane *without* its `negated` flag applied (computed once).
const ExactPlane& exact_plane(const PlaneRec& p);
/// Certified coefficients a, b, c, d in number type T (certified::ApproxDD or ApproxMP).
template <class T>
std::array<T, 4> plane_enclosure(const PlaneRec& p);

// ---- vertices -----------------------------------------------------------------------

VertexRec point_vertex(Vec3 p);
/// The vertex where planes i, j, k of `poly` meet. They must meet in a single point.
VertexRec plane_vertex(const PolytopeData& poly, int i, int j, int k);
/// Exact coordinates (computed once).
const ExactPoint& exact_point(const PolytopeData& poly, const VertexRec& v);
/// Coordinate k of an exact point as a rational.
Rational exact_coordinate(const ExactPoint& p, int k);
/// Certified coordinates in number type T; `plane_cache` (indexed like poly.planes) keeps
/// plane coefficients between calls.
template <class T>
std::array<T, 3> vertex_enclosure(const PolytopeData& poly, const VertexRec& v,
                                  std::vector<std::optional<std::array<T, 4>>>& plane_cache);

/// vertex_enclosure<ApproxDD>, computed once per vertex and shared by the record's copies.
std::array<certified::ApproxDD, 3> vertex_enclosure_dd(const PolytopeData& poly,
                                                       const VertexRec& v);

// ---- predicates ---------------------------------------------------------------------

/// Sign of `plane` evaluated at vertex `v` of `poly`: -1 inside, 0 on, +1 outside, decided
/// exactly (floating-point filter, CGAL's orientation predicate, or integer arithmetic).
int side_of(const PlaneRec& plane, const PolytopeData& poly, const VertexRec& v);

/// The kernel's access to a ConvexPolytope's representation, which users do not see.
struct PolytopeAccess {
  static const PolytopeData& data(const ConvexPolytope& p) { return p.data(); }
  static ConvexPolytope make(std::shared_ptr<const PolytopeData> d) {
    return ConvexPolytope(std::move(d));
  }
};

}  // namespace voussoir::detail
