// Exact solids that need not be convex: CGAL Nef polyhedra over the exact kernel, the slow
// exact path for elements the convex polytope kernel cannot represent.
#pragma once

#include <array>
#include <memory>
#include <span>
#include <vector>

#include "voussoir/geometry/convex_polytope.h"
#include "voussoir/geometry/rational.h"
#include "voussoir/geometry/vec3.h"

namespace voussoir {

namespace detail {
struct SolidData;  // the Nef polyhedron (exact_solid.cpp)
}

/// A closed point set of space held exactly as a CGAL Nef_polyhedron_3 over exact
/// rationals; its volume counts only its three-dimensional part. Immutable and cheap to copy.
class ExactSolid {
 public:
  /// The empty set.
  ExactSolid();
  /// The solid held in the library's representation (exact_solid.cpp).
  explicit ExactSolid(std::shared_ptr<const detail::SolidData> data);
  /// The library's representation (detail/, not installed).
  const detail::SolidData& data() const { return *data_; }

 private:
  std::shared_ptr<const detail::SolidData> data_;
};

/// A solid read from polygon faces (a closed surface), and which input faces it reversed.
struct SolidFromFaces {
  ExactSolid solid;  ///< the solid the faces bound
  /// reversed[f]: face f's vertex order was reversed so that every face runs
  /// counter-clockwise seen from outside the solid.
  std::vector<char> reversed;
  /// The exact volume of the solid.
  Rational volume;
};

/// The solid bounded by polygon faces over exact double points. The faces are oriented
/// consistently (CGAL's orient_polygon_soup) and outward (positive integral of the winding
/// number). Each face is cut into its face_triangles() (solid_pieces.h), which define the
/// surface of a face whose corners are not exactly coplanar, and the solid is the set the
/// surface winds around an odd number of times (the even–odd rule): the solid it bounds when
/// it does not cross itself, and a defined answer when a face is a self-intersecting polygon.
/// Throws std::invalid_argument with the reason when the faces do not form a closed manifold
/// surface or enclose no volume.
SolidFromFaces solid_from_faces(const std::vector<Vec3>& points,
                                const std::vector<std::vector<int>>& faces);

/// The solid of a convex polytope (the hull of its exact vertices); empty below dimension 3.
ExactSolid solid_of(const ConvexPolytope& polytope);

/// The points covered by an odd number of the polytopes, closed: for signed convex pieces
/// whose indicators add up to 0 or 1 (solid_pieces.h), the solid they make.
ExactSolid odd_cover_solid(std::span<const ConvexPolytope> pieces);

/// The intersection of two solids.
ExactSolid intersect(const ExactSolid& a, const ExactSolid& b);

/// The exact volume of a solid's three-dimensional part (0 for flat or empty sets).
Rational volume(const ExactSolid& solid);

}  // namespace voussoir
