// Polygons of the plane as Boost.Geometry rings, for the overlap tests of remesh/ (tiles over
// holes, tiles covering the domain, tiles overlapping in a tiling file).
#pragma once

#include <boost/geometry.hpp>

#include <algorithm>
#include <span>
#include <vector>

#include "voussoir/remesh/parameterize.h"

namespace voussoir::detail {

using UvPoint = boost::geometry::model::point<double, 2, boost::geometry::cs::cartesian>;
using UvRing = boost::geometry::model::ring<UvPoint>;
using UvBox = boost::geometry::model::box<UvPoint>;

/// The closed ring through the corners, oriented as Boost.Geometry wants it.
inline UvRing uv_ring(std::span<const Uv> corners) {
  UvRing r;
  for (const Uv& q : corners) r.push_back(UvPoint(q[0], q[1]));
  r.push_back(r.front());
  boost::geometry::correct(r);
  return r;
}

/// The area the two rings share. Boost.Geometry's robust rescaling maps the pair's box onto
/// integers: a box of extent 1e7 or more is taken unscaled and its 64-bit determinants
/// overflow, a tiny one gets a factor beyond 64 bits (both found by fuzzing the tiling reader,
/// tests/fuzz/regressions/tiling/). Pairs outside [1e-6, 1e6] are therefore intersected in
/// units of their box; the others as they are, so that their results keep every bit.
inline double shared_area(const UvRing& a, const UvRing& b) {
  namespace bg = boost::geometry;
  UvBox box = bg::return_envelope<UvBox>(a);
  bg::expand(box, bg::return_envelope<UvBox>(b));
  const double extent = std::max(bg::get<bg::max_corner, 0>(box) - bg::get<bg::min_corner, 0>(box),
                                 bg::get<bg::max_corner, 1>(box) - bg::get<bg::min_corner, 1>(box));
  const bool scaled = !(extent >= 1e-6 && extent < 1e6) && extent > 0;
  const auto in_box_units = [&](const UvRing& r) {
    UvRing out;
    for (const UvPoint& p : r)
      out.push_back(UvPoint((bg::get<0>(p) - bg::get<bg::min_corner, 0>(box)) / extent,
                            (bg::get<1>(p) - bg::get<bg::min_corner, 1>(box)) / extent));
    return out;
  };
  std::vector<UvRing> common;
  if (scaled)
    bg::intersection(in_box_units(a), in_box_units(b), common);
  else
    bg::intersection(a, b, common);
  double area = 0;
  for (const UvRing& c : common) area += bg::area(c);
  return scaled ? area * extent * extent : area;
}

}  // namespace voussoir::detail
