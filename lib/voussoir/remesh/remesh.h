// The remesh stage (§3) on its own: a surface parameterized once (ARAP), then tilings placed
// on it and mapped onto it as often as wanted. run_pipeline() does it once; the studio on
// every change of the tiling's placement.
#pragma once

#include "voussoir/mesh/poly_mesh.h"
#include "voussoir/remesh/holes.h"
#include "voussoir/remesh/map_tiling.h"
#include "voussoir/remesh/parameterize.h"
#include "voussoir/remesh/tiling_source.h"

namespace voussoir {

/// A triangle surface ready for tilings: its holes closed and its ARAP parameterization.
struct PreparedSurface {
  FilledSurface filled;               ///< the surface with its holes closed (fill_holes)
  Parameterization parameterization;  ///< of filled.mesh
  Uv lo{0, 0};                        ///< the uv domain's bounding box: its lower corner
  Uv hi{0, 0};                        ///< and its upper corner
};

/// Closes the holes of the surface and parameterizes it. Throws std::invalid_argument for a
/// surface that parameterize_arap() refuses.
PreparedSurface prepare_surface(const PolyMesh& surface);

/// A tiling placed on a prepared surface.
struct PlacedTiling {
  PolyMesh tiling_placed;  ///< the tiling in the uv plane (uv as x, y), as placed
  MappedBaseMesh mapped;   ///< the tiling mapped onto the surface: the initial base mesh T
};

/// The tiling of `source`, large enough for the domain at any rotation and offset, centred on
/// the uv domain, then scaled, rotated and moved by `placement` (its offset relative to the
/// domain's centre), and mapped onto the surface. Throws std::invalid_argument when no tiling
/// is given or the scale is not a positive number.
PlacedTiling place_tiling(const PreparedSurface& surface, const TilingSource& source,
                          const TilingPlacement& placement);

}  // namespace voussoir
