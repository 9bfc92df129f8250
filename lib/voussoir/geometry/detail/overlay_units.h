// The units in which two plane polygons are handed to Boost.Geometry's overlay (intersection),
// shared by shell/assembly.cpp (contact areas) and remesh/detail/uv_rings.h (tile overlaps).
#pragma once

#include <algorithm>

namespace voussoir::detail {

/// Boost.Geometry's robust rescaling maps a pair's box onto 64-bit integers: a box of extent
/// 1e7 or more is taken unscaled and its determinants overflow, a tiny one gets a factor
/// beyond 64 bits (both found by fuzzing the tiling reader, tests/fuzz/regressions/tiling/).
/// Pairs whose box is outside [1e-6, 1e6] are therefore intersected in units of their box:
/// p' = (p - origin) / unit. The others keep origin 0 and unit 1 (scaled false), so that their
/// results keep every bit.
struct OverlayUnits {
  bool scaled = false;
  double origin_x = 0, origin_y = 0, unit = 1;
};

/// The units for a pair whose common box is [min_x, max_x] x [min_y, max_y].
inline OverlayUnits overlay_units(double min_x, double min_y, double max_x, double max_y) {
  const double extent = std::max(max_x - min_x, max_y - min_y);
  if (extent >= 1e-6 && extent < 1e6) return {};
  if (!(extent > 0)) return {};
  return {true, min_x, min_y, extent};
}

}  // namespace voussoir::detail
