// Polygons of the plane as Boost.Geometry rings, for the overlap tests of remesh/ (tiles over
// holes, tiles covering the domain, tiles overlapping in a tiling file).
#pragma once

#include <boost/geometry.hpp>

#include <algorithm>
#include <span>
#include <vector>

#include "voussoir/geometry/detail/overlay_units.h"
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

/// The area the two rings share, intersected in the units of detail/overlay_units.h.
inline double shared_area(const UvRing& a, const UvRing& b) {
  namespace bg = boost::geometry;
  UvBox box = bg::return_envelope<UvBox>(a);
  bg::expand(box, bg::return_envelope<UvBox>(b));
  const OverlayUnits units =
      overlay_units(bg::get<bg::min_corner, 0>(box), bg::get<bg::min_corner, 1>(box),
                    bg::get<bg::max_corner, 0>(box), bg::get<bg::max_corner, 1>(box));
  const auto in_units = [&](const UvRing& r) {
    UvRing out;
    for (const UvPoint& p : r)
      out.push_back(UvPoint((bg::get<0>(p) - units.origin_x) / units.unit,
                            (bg::get<1>(p) - units.origin_y) / units.unit));
    return out;
  };
  std::vector<UvRing> common;
  if (units.scaled)
    bg::intersection(in_units(a), in_units(b), common);
  else
    bg::intersection(a, b, common);
  double area = 0;
  for (const UvRing& c : common) area += bg::area(c);
  return units.scaled ? area * units.unit * units.unit : area;
}

}  // namespace voussoir::detail
