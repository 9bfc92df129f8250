// Mapping a 2D tiling onto a parameterized surface: the initial base mesh T (paper §3,
// Fig. 3 b).
#pragma once

#include <array>
#include <vector>

#include "voussoir/mesh/poly_mesh.h"
#include "voussoir/remesh/parameterize.h"

namespace voussoir {

/// Where the tiling lies in the uv plane. A tiling point p = (x, y) (its z is ignored) goes to
///   uv = R(rotation_deg) * (scale * p) + offset,
/// i.e. first scaled about the tiling's origin, then rotated counter-clockwise about it,
/// then translated. parameterize_arap() places uv close to the surface's plan view (x, y) at
/// the surface's scale, so with the defaults a unit-edge tiling lands with unit edges on the
/// surface, where its (x, y) coordinates say.
struct TilingPlacement {
  double scale = 1;                    ///< > 0: tiling units -> uv (≈ model) units
  double rotation_deg = 0;             ///< counter-clockwise, degrees
  std::array<double, 2> offset{0, 0};  ///< translation in uv units
};

/// What became of a tiling face in map_tiling().
enum TileFate : signed char {
  kTileKept = 0,
  kTileOutside = 1,       ///< a vertex outside the uv domain
  kTileOverHole = 2,      ///< over a hole of the surface
  kTileDisconnected = 3,  ///< outside the largest connected piece, or removed at a pinch
};

/// The base mesh made by mapping a tiling onto a surface, with what was left out.
struct MappedBaseMesh {
  /// The polygons kept, lifted onto the surface, oriented counter-clockwise about the
  /// surface's normals; vertices are the tiling vertices they use, in tiling order.
  PolyMesh mesh;
  /// For each face of `mesh`, the index of its tiling face; for each vertex, its tiling vertex.
  ///@{
  std::vector<int> tiling_face, tiling_vertex;
  ///@}
  /// Faces of `mesh` (= tiling faces kept).
  int kept = 0;
  /// Tiling faces with a vertex outside the uv domain.
  int dropped_outside = 0;
  /// Tiling faces inside the domain but not in the largest connected piece (pieces connect
  /// through shared edges; a vertex where pieces touch only at a corner does not join them).
  int dropped_disconnected = 0;
  /// Tiling faces dropped to undo a pinch: at a vertex where faces of the kept piece form
  /// several fans (touching only at that vertex), all fans but the largest are dropped.
  int dropped_nonmanifold = 0;
  /// Tiling faces over a hole of the surface: their uv polygon overlaps (with positive area)
  /// a triangle that closes the hole (fill_holes()).
  int dropped_holes = 0;
  /// The fraction of the surface's uv domain (its own triangles, not those that close holes,
  /// by area) that no placed tile covers, sampled at the triangles' centroids: about 0 for a
  /// tiling that covers the surface (tiles cut by the boundary still count), large for a
  /// patch smaller than the surface.
  double uncovered_fraction = 0;
  /// What became of each tiling face: TileFate (kept, outside, over a hole, disconnected or
  /// pinched), indexed like the tiling's faces.
  std::vector<signed char> tiling_fate;
  /// True if the uv map reverses the surface's orientation, so that the tiling's polygons
  /// (counter-clockwise in uv) were reversed.
  bool reversed = false;
};

/// Maps `tiling` (a polygon mesh in the xy plane, e.g. from tilings.h; faces in either
/// orientation) onto `surface` (the triangle mesh that `uv` parameterizes, uv.uv[i] the image
/// of its vertex i): every tiling vertex is placed in the uv plane by `placement`, located in
/// the uv triangle containing it (a boost R-tree over the triangles' bounding boxes; a point
/// on an edge or within 1e-9 of the triangle's size outside it counts as inside, the most
/// interior candidate wins) and lifted to 3D by barycentric interpolation of that triangle's
/// corners. Polygons with a vertex in no triangle are dropped; so are those outside the
/// largest connected piece and those removed to make every vertex manifold (see
/// MappedBaseMesh); unused vertices are removed. Faces are oriented like the surface: each
/// face is made counter-clockwise in uv when the uv map keeps the surface's orientation
/// (total signed uv area > 0), clockwise otherwise, so its normal agrees with the surface's.
/// Polygons are not clipped: one whose vertices are all inside but whose edges cross a notch
/// of a non-convex uv domain is kept. `hole_triangles` are faces of `surface` that close holes
/// (fill_holes()): polygons over them are dropped, after those outside.
///
/// Throws std::invalid_argument if the surface is not a triangle mesh with valid indices, the
/// uv count differs from the vertex count, a uv or tiling coordinate is not finite, a tiling
/// face has fewer than 3 vertices or an index out of range, the scale is not positive and
/// finite, or no polygon is left (the message gives the uv domain's and the placed tiling's
/// bounding boxes).
MappedBaseMesh map_tiling(const PolyMesh& surface, const Parameterization& uv,
                          const PolyMesh& tiling, const TilingPlacement& placement = {},
                          const std::vector<int>& hole_triangles = {});

}  // namespace voussoir
