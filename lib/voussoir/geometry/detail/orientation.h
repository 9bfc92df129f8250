// Internal: the exact orientation predicate of four double points (CGAL, filtered).
#pragma once

#include "voussoir/geometry/vec3.h"

namespace voussoir::detail {

/// Sign of ((p1 - p0) x (p2 - p0)) . (q - p0), exactly: +1 when q lies on the side from which
/// p0, p1, p2 appear counter-clockwise.
int orient3d(Vec3 p0, Vec3 p1, Vec3 p2, Vec3 q);

}  // namespace voussoir::detail
