// The seamless structure M: one exact convex element per base face, bounded by the
// partition planes of its edges and two caps (DESIGN.md § Definitions).
#pragma once

#include <vector>

#include "voussoir/geometry/convex_polytope.h"
#include "voussoir/mesh/base_mesh.h"
#include "voussoir/shell/augmented_angles.h"
#include "voussoir/shell/structure.h"

namespace voussoir {

/// The halfspaces of one element: a partition plane per side of its base polygon (side k runs
/// from vertex k to k+1) and the caps N·x <= N·c + τ/2 (top) and -N·x <= -N·c + τ/2 (bottom).
struct ElementPlanes {
  std::vector<Halfspace> side;  ///< side[k]: the partition plane of side k
  /// The caps.
  ///@{
  Halfspace top, bottom;
  ///@}
};

/// The planes of every element. The partition plane of an interior edge is computed once,
/// from the frame of the edge's face[0] (it contains the edge and makes the angle θ with that
/// face, measured toward -N), and used by both neighbours — by one of them with exactly
/// negated coefficients — so the two elements share it exactly.
std::vector<ElementPlanes> element_planes(const BaseMesh& mesh, const AugmentedAngles& angles,
                                          double thickness);

/// Recomputes the partition plane of edge e from angles.theta_deg[e][0] (as element_planes
/// does) and stores it in the side planes of the edge's one or two faces.
void update_partition_plane(const BaseMesh& mesh, const AugmentedAngles& angles, int e,
                            std::vector<ElementPlanes>& planes);

/// The 2L corner points of an element: the top corners (top cap ∩ sides k-1 and k) for
/// k = 0..L-1, then the bottom corners likewise (double precision; for alignment and
/// templates).
std::vector<Vec3> element_corners(const ElementPlanes& planes);

/// The structure M: every element the exact intersection of its halfspaces; faces carry their
/// polytope face, so that the evaluator uses exact planes (C = G = O = 0 exactly for M).
/// Throws std::invalid_argument naming the face if an element lacks a cap or a side face
/// (the thickness is too large for its polygon).
Structure seamless_structure(const BaseMesh& mesh, const std::vector<ElementPlanes>& planes);

}  // namespace voussoir
