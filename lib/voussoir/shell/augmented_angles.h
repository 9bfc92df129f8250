// Augmented angles: the angle θ between each base polygon and the partition plane through
// each of its edges (§3; initialisation of §5.2).
#pragma once

#include <array>
#include <compare>
#include <vector>

#include "voussoir/cluster/kmeans1d.h"
#include "voussoir/mesh/base_mesh.h"

namespace voussoir {

/// Which discrete value an augmented angle takes. For now: half the centroid of the edge's
/// dihedral cluster (ᾱ_k / 2), 90° on the boundary, or — when ᾱ_k / 2 would violate Eq. 2 —
/// half the edge's own dihedral angle (an "unclustered" value unique to that edge).
struct AngleLabel {
  enum class Kind { kBoundary, kClusterBisector, kUnclustered };
  Kind kind = Kind::kBoundary;
  int index = -1;  ///< the dihedral cluster (kClusterBisector) or the edge (kUnclustered)
  friend auto operator<=>(const AngleLabel&, const AngleLabel&) = default;
};

/// θ for both sides of every edge of a base mesh.
struct AugmentedAngles {
  /// theta_deg[e][s]: θ on the side of face topology.edges[e].face[s], in degrees.
  /// Interior edges: theta_deg[e][0] + theta_deg[e][1] == alpha_e (Eq. 1).
  /// Boundary edges: theta_deg[e][0] == 90 and theta_deg[e][1] is NaN.
  std::vector<std::array<double, 2>> theta_deg;
  std::vector<std::array<AngleLabel, 2>> label;
  /// The dihedral clusters: centroids ᾱ_k (degrees) and each edge's cluster (-1 on the
  /// boundary).
  std::vector<double> cluster_centroid_deg;
  std::vector<int> edge_cluster;
  double beta_deg = 10;
  /// Edges whose cluster bisector would violate Eq. 2, given θ = α/2 instead.
  int unclustered_edges = 0;
};

/// The interior edges of the mesh, in topology order (the order of dihedral_clusters' input).
std::vector<int> interior_edges(const BaseMesh& mesh);

/// The dihedral angles of the interior edges, in interior_edges() order.
std::vector<double> interior_dihedral_angles(const BaseMesh& mesh);

/// Initial augmented angles (§5.2): θ = ᾱ_k / 2 on both sides of an interior edge in dihedral
/// cluster k — the bisector of the clustered angle; the face[1] side takes α - ᾱ_k / 2 so that
/// Eq. 1 holds exactly — and 90° on the boundary. Where |ᾱ_k - α| / 2 >= β (Eq. 2 would fail),
/// θ = α / 2 on both sides. `dihedral_clusters` partitions interior_dihedral_angles(mesh).
AugmentedAngles initial_angles(const BaseMesh& mesh, const Partition1D& dihedral_clusters,
                               double beta_deg = 10);

}  // namespace voussoir
