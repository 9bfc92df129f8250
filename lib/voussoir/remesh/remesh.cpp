#include "voussoir/remesh/remesh.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "voussoir/geometry/dmath.h"

namespace voussoir {
namespace {

/// The tiling centred, scaled, rotated and moved in the uv plane as map_tiling() places it.
PolyMesh placed_tiling(const PolyMesh& tiling, const TilingPlacement& placement) {
  PolyMesh placed = centred_tiling(tiling);
  const dmath::SinCos a = dmath::sincos_deg(placement.rotation_deg);
  for (Vec3& p : placed.vertices) {
    const double x = placement.scale * p.x, y = placement.scale * p.y;
    p = {a.cos * x - a.sin * y + placement.offset[0], a.sin * x + a.cos * y + placement.offset[1],
         0};
  }
  return placed;
}

/// The width, in tiling units, of a square about the tiling's centre that covers the parameter
/// domain [lo, hi] at any rotation and offset shift.
double tiling_reach(const TilingPlacement& placement, Uv lo, Uv hi) {
  const double diagonal = dmath::hypot(hi[0] - lo[0], hi[1] - lo[1]);
  const double shift = dmath::hypot(placement.offset[0], placement.offset[1]);
  return (diagonal + 2 * shift) / placement.scale;
}

}  // namespace

PreparedSurface prepare_surface(const PolyMesh& surface) {
  PreparedSurface s;
  s.filled = fill_holes(surface);
  s.parameterization = parameterize_arap(s.filled.mesh);
  s.lo = s.parameterization.uv.at(0), s.hi = s.lo;
  for (const Uv& q : s.parameterization.uv)
    for (int i = 0; i < 2; ++i)
      s.lo[i] = std::min(s.lo[i], q[i]), s.hi[i] = std::max(s.hi[i], q[i]);
  return s;
}

PlacedTiling place_tiling(const PreparedSurface& s, const TilingSource& source,
                          const TilingPlacement& relative) {
  if (!has_tiling(source)) throw std::invalid_argument("no tiling given");
  if (!(relative.scale > 0) || !std::isfinite(relative.scale))
    throw std::invalid_argument("the tiling scale must be a positive number");
  TilingPlacement placement = relative;
  placement.offset = {relative.offset[0] + 0.5 * (s.lo[0] + s.hi[0]),
                      relative.offset[1] + 0.5 * (s.lo[1] + s.hi[1])};
  const PolyMesh tiling = tiling_covering(source, tiling_reach(relative, s.lo, s.hi));
  PlacedTiling out;
  out.tiling_placed = placed_tiling(tiling, placement);
  out.mapped = map_tiling(s.filled.mesh, s.parameterization, centred_tiling(tiling), placement,
                          s.filled.hole_triangles);
  return out;
}

}  // namespace voussoir
