// Polygons of the plane as Boost.Geometry rings, for the overlap tests of remesh/ (tiles over
// holes, tiles covering the domain, tiles overlapping in a tiling file).
#pragma once

#include <boost/geometry.hpp>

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

/// The area the two rings share.
inline double shared_area(const UvRing& a, const UvRing& b) {
  std::vector<UvRing> common;
  boost::geometry::intersection(a, b, common);
  double area = 0;
  for (const UvRing& c : common) area += boost::geometry::area(c);
  return area;
}

}  // namespace voussoir::detail
