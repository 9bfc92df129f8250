// The orientation predicate from CGAL's Epick kernel: a static and a dynamic floating-point
// filter with an exact fallback (fast multiprecision floats), exact on double input.
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>

#include "voussoir/geometry/detail/orientation.h"

namespace voussoir::detail {

int orient3d(Vec3 p0, Vec3 p1, Vec3 p2, Vec3 q) {
  using P = CGAL::Epick::Point_3;
  return static_cast<int>(CGAL::orientation(P(p0.x, p0.y, p0.z), P(p1.x, p1.y, p1.z),
                                            P(p2.x, p2.y, p2.z), P(q.x, q.y, q.z)));
}

}  // namespace voussoir::detail
