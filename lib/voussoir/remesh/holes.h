// Surfaces with holes (genus 0, several boundary loops) made into disks for the
// parameterization: every boundary loop but the outer one is closed by a fan of triangles,
// and the tiling's polygons over those fans are dropped afterwards (map_tiling).
#pragma once

#include <vector>

#include "voussoir/mesh/poly_mesh.h"

namespace voussoir {

/// A triangle surface with its holes closed.
struct FilledSurface {
  /// The surface's vertices and triangles, then one centre vertex per hole and its fan.
  PolyMesh mesh;
  /// The faces of `mesh` that close holes (ascending, all after the surface's own).
  std::vector<int> hole_triangles;
  /// Boundary loops closed (0 for a disk: then `mesh` is the surface).
  int holes = 0;
};

/// Closes every boundary loop of a connected, genus-0 triangle surface except the longest (in
/// 3D length, the outer boundary), each with triangles from its corners to a new vertex at
/// their centroid, oriented like the surface. A disk comes back unchanged. Anything else
/// (several pieces, genus above 0, no boundary) is left to parameterize_arap(), whose
/// message says what the surface is; a surface of genus above 0 with boundary gets this
/// function's own message. Throws std::invalid_argument for a surface of higher genus.
FilledSurface fill_holes(const PolyMesh& triangle_surface);

}  // namespace voussoir
