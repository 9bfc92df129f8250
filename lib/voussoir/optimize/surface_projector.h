// Closest points on a fixed polygon surface and on its boundary polyline, for pulling the
// vertices of an optimized mesh back onto the original surface.
#pragma once

#include <memory>

#include "voussoir/geometry/vec3.h"
#include "voussoir/mesh/poly_mesh.h"

namespace voussoir {

/// Closest points on a fixed polygon surface (polygons fan-triangulated from their first
/// vertex) and on its boundary polyline, through CGAL AABB trees (Epick kernel, built once,
/// distance queries accelerated). Queries are const and safe to call from several threads at
/// once. Zero-area fan triangles and zero-length boundary edges are left out (they add no
/// point that their neighbours do not already cover, except for isolated degenerate pieces).
/// Ties (several closest points at the same distance) are resolved arbitrarily.
class SurfaceProjector {
 public:
  /// Builds the trees. Throws std::invalid_argument if the surface has no faces, a face
  /// index out of range, a non-finite coordinate, only zero-area triangles, or (from
  /// build_topology) a non-manifold edge.
  explicit SurfaceProjector(const PolyMesh& surface);
  ~SurfaceProjector();
  /// Moves are cheap and keep the trees valid; a moved-from projector may only be destroyed
  /// or assigned to.
  SurfaceProjector(SurfaceProjector&&) noexcept;
  SurfaceProjector& operator=(SurfaceProjector&&) noexcept;
  SurfaceProjector(const SurfaceProjector&) = delete;
  SurfaceProjector& operator=(const SurfaceProjector&) = delete;

  /// Closest point of the surface to p. Throws std::invalid_argument if p is not finite.
  Vec3 closest_point(Vec3 p) const;
  /// Same, using `hint` (e.g. last iteration's answer) to start the search; the result is
  /// the same closest point, found faster when the hint is a point of the surface near it.
  /// Any hint is accepted: one off the surface, or non-finite, only costs speed.
  Vec3 closest_point(Vec3 p, Vec3 hint) const;

  /// True if the surface has boundary edges (edges of one face only) of non-zero length.
  bool has_boundary() const;
  /// Closest point of the boundary polyline (union of boundary edges) to p. Throws
  /// std::logic_error if there is no boundary, std::invalid_argument if p is not finite.
  Vec3 closest_boundary_point(Vec3 p) const;
  /// Same as closest_boundary_point(p), starting the search from `hint` (see the hinted
  /// closest_point).
  Vec3 closest_boundary_point(Vec3 p, Vec3 hint) const;

  /// Number of (non-degenerate) triangles in the surface tree.
  int triangle_count() const;
  /// Number of (non-degenerate) segments in the boundary tree.
  int boundary_segment_count() const;

 private:
  struct Impl;
  std::unique_ptr<const Impl> impl_;
};

}  // namespace voussoir
