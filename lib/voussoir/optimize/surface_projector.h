// Closest points on a fixed polygon surface and on its boundary polyline, for pulling the
// vertices of an optimized mesh back onto the original surface.
#pragma once

#include <memory>
#include <vector>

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
  ///@{
  SurfaceProjector(SurfaceProjector&&) noexcept;
  SurfaceProjector& operator=(SurfaceProjector&&) noexcept;
  ///@}
  SurfaceProjector(const SurfaceProjector&) = delete;
  SurfaceProjector& operator=(const SurfaceProjector&) = delete;

  /// Closest point of the surface to p. Throws std::invalid_argument if p is not finite.
  Vec3 closest_point(Vec3 p) const;

  /// True if the surface has boundary edges (edges of one face only) of non-zero length.
  bool has_boundary() const;
  /// Closest point of the boundary polyline (union of boundary edges) to p. Throws
  /// std::logic_error if there is no boundary, std::invalid_argument if p is not finite.
  Vec3 closest_boundary_point(Vec3 p) const;

  /// The triangles (boundary: segments) that have a point within `radius` of p, in increasing
  /// index order (`radius` slightly enlarged, so that none is missed by rounding).
  ///@{
  std::vector<int> triangles_near(Vec3 p, double radius) const;
  std::vector<int> segments_near(Vec3 p, double radius) const;
  ///@}
  /// Closest point of p on the given triangles (boundary: segments), which must not be empty;
  /// the first of equally close ones. Triangles whose bounding sphere is farther than the best
  /// so far are skipped without projecting.
  ///@{
  Vec3 closest_point_among(Vec3 p, const std::vector<int>& triangles) const;
  Vec3 closest_boundary_point_among(Vec3 p, const std::vector<int>& segments) const;
  ///@}

  /// Number of (non-degenerate) triangles in the surface tree.
  int triangle_count() const;
  /// Number of (non-degenerate) segments in the boundary tree.
  int boundary_segment_count() const;

 private:
  struct Impl;
  std::unique_ptr<const Impl> impl_;
};

/// Closest points of many moving points (0 .. count-1) on one SurfaceProjector's surface or
/// boundary, each point keeping the primitives near where it was (a neighbour list with a
/// skin, as in molecular dynamics): while a point stays within `skin` of where its list was
/// gathered, its closest point is found among the list alone, and it is the same closest
/// point as a query of the whole surface: a point p0 at distance d0 from the surface gathers
/// every primitive within d0 + 2 skin of p0, and a point p within skin of p0 has its closest
/// point within d0 + skin of p, so within d0 + 2 skin of p0. A point that moved farther
/// gathers again. Queries of distinct points may run concurrently; the answers depend only on
/// each point's sequence of positions (not on threads or timing).
class TrackedClosestPoints {
 public:
  /// Tracks `count` points on `projector`'s surface (boundary: its boundary polyline, which
  /// must exist) with the given skin (> 0, model units). The projector must outlive this.
  TrackedClosestPoints(const SurfaceProjector& projector, bool boundary, int count, double skin);
  /// Closest point of point i, now at p. Throws std::invalid_argument if p is not finite.
  Vec3 closest_point(int i, Vec3 p);

 private:
  struct Tracked {
    Vec3 anchor;
    std::vector<int> near;  ///< empty until gathered (a gathered list never is)
  };
  const SurfaceProjector* projector_;
  bool boundary_;
  double skin_;
  std::vector<Tracked> points_;
};

}  // namespace voussoir
