// Internal: clipping of exact polytopes by planes, and halfspace descriptions.
#pragma once

#include <span>
#include <vector>

#include "voussoir/geometry/detail/polytope_data.h"

namespace voussoir::detail {

/// Replaces `poly` by its intersection with the halfspace of `plane`, which is appended to
/// poly.planes only if it cuts. Works in every dimension; the result may have a lower
/// dimension.
void clip(PolytopeData& poly, const PlaneRec& plane);

/// Planes whose halfspaces intersect to exactly `poly` (for dimension >= 0): the facets of a
/// solid; for lower dimensions also the opposite halfspaces of the supporting planes and
/// end caps.
std::vector<PlaneRec> halfspace_description(const PolytopeData& poly);

/// Drops vertices not referenced by any face (dim >= 2) and renumbers.
void compact_vertices(PolytopeData& poly, std::span<const char> keep);

/// The axis-aligned box [-b, b]^3 as a solid (planes 0..5, corners as points).
PolytopeData box(double b);

}  // namespace voussoir::detail
