// Exact convex polytopes: construction from halfspaces or points, intersection, dimension
// and volume, all decided exactly.
//
// Model: every plane is known exactly — either from double coefficients taken as exact
// rationals, or as the plane through three double points — and every vertex is either an
// input point or the intersection of three such planes. Combinatorial decisions (which
// side of a plane a vertex lies on) use a floating-point filter with a rigorous error bound
// and fall back to exact rational arithmetic (GMP) when the filter cannot decide, so the
// face structure is always the exact one, degenerate contacts included. Volumes are
// computed as certified double-double enclosures and, when the enclosure does not pin down
// the nearest double, exactly.
#pragma once

#include <array>
#include <cstddef>
#include <memory>
#include <span>
#include <vector>

#include "voussoir/geometry/certified.h"
#include "voussoir/geometry/rational.h"
#include "voussoir/geometry/vec3.h"

namespace voussoir {

namespace detail {
struct PolytopeData;
struct PolytopeAccess;  // the kernel's access to the representation (detail/polytope_data.h)
}  // namespace detail

/// The closed halfspace {x : normal · x + offset <= 0}. Coefficients are taken exactly.
struct Halfspace {
  Vec3 normal;        ///< outward normal (any length)
  double offset = 0;  ///< offset: normal · x + offset <= 0 inside
};

/// An exact convex polytope of dimension -1 (empty), 0 (point), 1 (segment), 2 (polygon)
/// or 3 (solid). Immutable; copies are cheap (shared representation).
class ConvexPolytope {
 public:
  /// The empty set.
  ConvexPolytope();

  /// -1 for the empty set, else the dimension of the affine hull.
  int dimension() const;
  /// Whether it is the empty set.
  bool is_empty() const { return dimension() < 0; }

  /// Number of vertices (0 for the empty set).
  std::size_t vertex_count() const;
  /// A double approximation of vertex i: exact for input points, otherwise within a few
  /// units in the last place of the exact rational vertex.
  Vec3 vertex(std::size_t i) const;
  /// The exact coordinates of vertex i.
  std::array<Rational, 3> exact_vertex(std::size_t i) const;

  /// Number of faces: the facets of a solid, 1 for a polygon, 0 otherwise.
  std::size_t face_count() const;
  /// Vertex indices of face f in cyclic order (counter-clockwise seen from outside for a
  /// solid).
  std::span<const int> face(std::size_t f) const;

 private:
  friend struct detail::PolytopeAccess;
  explicit ConvexPolytope(std::shared_ptr<const detail::PolytopeData> data);
  const detail::PolytopeData& data() const { return *data_; }

  std::shared_ptr<const detail::PolytopeData> data_;
};

/// The face of `p` whose supporting plane is exactly the plane of halfspace `h` (same double
/// coefficients), or -1 if `h` bounds no face (it is redundant).
int face_of_halfspace(const ConvexPolytope& p, const Halfspace& h);

/// The outward normal of face f, exactly (the coefficients of its plane).
std::array<Rational, 3> exact_face_normal(const ConvexPolytope& p, std::size_t f);

/// True if every vertex of face fb of b lies exactly on the plane of face fa of a, and
/// vice versa.
bool faces_coplanar(const ConvexPolytope& a, std::size_t fa, const ConvexPolytope& b,
                    std::size_t fb);

/// The intersection of the given halfspaces. Throws std::invalid_argument if it is
/// unbounded (or its coordinates exceed 2^200). Empty and lower-dimensional intersections
/// are valid results.
ConvexPolytope polytope_from_halfspaces(std::span<const Halfspace> halfspaces);

/// The convex hull of a finite point set (exact; any dimension). Throws
/// std::invalid_argument for an empty set or a non-finite coordinate.
ConvexPolytope convex_hull(std::span<const Vec3> points);

/// The tetrahedron of four points that are not coplanar, built directly from them (no hull):
/// its vertices are the points, its faces the planes through three of them. Throws
/// std::invalid_argument for coplanar or non-finite points.
ConvexPolytope tetrahedron(Vec3 a, Vec3 b, Vec3 c, Vec3 d);

/// The intersection a ∩ b, exact, of any dimensions.
ConvexPolytope intersect(const ConvexPolytope& a, const ConvexPolytope& b);

/// Convex pieces covering the closure of a \ b, with pairwise disjoint interiors: their
/// volumes add up to vol(a) - vol(a ∩ b) with no cancellation, and an empty or
/// lower-dimensional difference yields no pieces. (Solid pieces only.)
std::vector<ConvexPolytope> difference_pieces(const ConvexPolytope& a, const ConvexPolytope& b);

/// True if the point lies in the closed polytope (decided exactly).
bool contains(const ConvexPolytope& p, Vec3 point);

/// The volume, correctly rounded to the nearest double (0 below dimension 3).
double volume(const ConvexPolytope& p);

/// How hard volume_enclosure() works: double-double arithmetic (fast; loose for slivers with
/// ill-conditioned vertices), or ~250-bit MPFR arithmetic (about ten times slower, tight).
enum class EnclosurePrecision { kDoubleDouble, kHigh };

/// A certified double-double enclosure of the volume (exact 0 below dimension 3).
certified::ApproxDD volume_enclosure(
    const ConvexPolytope& p, EnclosurePrecision precision = EnclosurePrecision::kDoubleDouble);

/// The exact volume as a rational number.
Rational exact_volume(const ConvexPolytope& p);

}  // namespace voussoir
