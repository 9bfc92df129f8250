// Closed polygon surfaces as solids for the convex kernel: their consistent orientation, the
// triangles a face stands for (which define it when its corners are not coplanar), and the
// signed convex pieces (tetrahedra) of the solid they bound.
#pragma once

#include <array>
#include <cstddef>
#include <optional>
#include <span>
#include <vector>

#include "voussoir/geometry/convex_polytope.h"
#include "voussoir/geometry/vec3.h"

namespace voussoir {

/// Orients polygon faces (indices into `points`) consistently, in place (CGAL's
/// orient_polygon_soup), and returns reversed[f]: whether face f was turned. Throws
/// std::invalid_argument with the reason unless they form a closed manifold surface.
std::vector<char> orient_closed_surface(const std::vector<Vec3>& points,
                                        std::vector<std::vector<int>>& faces);

/// Where a face's triangulation starts: the position in `face` of its lexicographically
/// smallest point (x, then y, then z; the first of equal ones), so that the triangles do not
/// depend on which corner the face's list starts from.
std::size_t triangulation_start(const std::vector<Vec3>& points, std::span<const int> face);

/// The triangles a polygon face stands for, as point indices in the face's orientation: ear
/// clipping of the face projected onto the coordinate plane most nearly parallel to it (exact
/// 2-D orientation predicates on the dropped-coordinate points), always clipping the ear of
/// smallest area (the first of equal ones, counting from the triangulation_start() corner).
/// For a planar simple face the triangles tile it; for a face whose corners are not coplanar
/// they define its surface; what is left of a face that is not simple in that projection is
/// fanned from its first remaining corner.
std::vector<std::array<int, 3>> face_triangles(const std::vector<Vec3>& points,
                                               std::span<const int> face);

/// face_triangles() of every face, in face order, less the pairs of equal triangles that
/// two faces hold running opposite ways (which cancel).
std::vector<std::array<int, 3>> surface_triangles(const std::vector<Vec3>& points,
                                                  const std::vector<std::vector<int>>& faces);

/// A solid as signed convex pieces: tetrahedra whose indicator functions, the `positive` ones
/// counted +1 and the `negative` ones -1, add up to the solid's indicator (away from their
/// boundaries). With no negative ones they have disjoint interiors and their union is it.
struct ConePieces {
  /// The pieces counted +1 and -1.
  ///@{
  std::vector<ConvexPolytope> positive, negative;
  ///@}
  /// The faces run clockwise seen from outside the solid (all of them are to be reversed).
  bool inward = false;
};

/// The solid a closed, consistently oriented surface of polygon faces bounds (faces as
/// surface_triangles()), as the tetrahedra coned from one point to its triangles, each
/// counted with the side from which the point sees its triangle: the signed cones add up to
/// the winding number of the surface. The surface must not cross itself (CGAL's
/// self-intersection test on the triangles, exact predicates), so the winding number is
/// 0 or 1 and the pieces are the solid CGAL Nef's even–odd rule gives. The point is a corner
/// or the mean of the corners: the one seeing the fewest triangles from outside, then giving
/// the fewest pieces (lexicographically smallest among equals; the mean last). nullopt when
/// the triangles cross or touch other than along shared edges and corners; the caller then needs an
/// exact solid (exact_solid.h).
std::optional<ConePieces> cone_pieces(const std::vector<Vec3>& points,
                                      const std::vector<std::vector<int>>& faces);

}  // namespace voussoir
