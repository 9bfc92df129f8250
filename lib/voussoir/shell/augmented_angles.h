// Augmented angles: the angle θ between each base polygon and the partition plane through
// each of its edges (§3; initialisation of §5.2).
#pragma once

#include <array>
#include <compare>
#include <optional>
#include <utility>
#include <vector>

#include "voussoir/cluster/kmeans1d.h"
#include "voussoir/mesh/base_mesh.h"

namespace voussoir {

/// Which discrete value an augmented angle takes (§4, §5.2). The values are built from the
/// dihedral-cluster centroids ᾱ_k:
/// - kBoundary: 90°, a side face perpendicular to its base polygon;
/// - kClusterBisector (index k): ᾱ_k / 2, the initial value on both sides of an edge of
///   cluster k;
/// - kClusterCombination (terms): Σ c_k ᾱ_k / 2 over terms (k, c_k) — e.g. ᾱ_i - ᾱ_k / 2
///   = {(i, 2), (k, -1)}, the value left for the other side of an edge of cluster i whose
///   first side takes ᾱ_k / 2. Cluster merging (§5.2) moves a side to another side's value,
///   and Eq. 1 gives the other side of the edge the complement; sums of centroids with
///   half-integer coefficients are what that can reach, and comparing them exactly keeps
///   "the same angle" exact. Terms are sorted by cluster with no zero coefficient, and a
///   combination equal to one ᾱ_k / 2 is written as kClusterBisector.
/// - kUnclustered (index e): α_e / 2, when no cluster value satisfies Eq. 2 for edge e.
/// On an edge, the values are nominal: the actual θ of one side is the label's value and the
/// other side takes α - θ, so that Eq. 1 holds exactly (the simpler label is the exact one).
struct AngleLabel {
  /// Which of the forms above the label has.
  enum class Kind { kBoundary, kClusterBisector, kUnclustered, kClusterCombination };
  Kind kind = Kind::kBoundary;  ///< its form
  int index = -1;  ///< the dihedral cluster (kClusterBisector) or the edge (kUnclustered)
  std::vector<std::pair<int, int>> terms;  ///< kClusterCombination only
  /// Labels compare by kind, index, then terms.
  friend auto operator<=>(const AngleLabel&, const AngleLabel&) = default;
};

/// θ for both sides of every edge of a base mesh.
struct AugmentedAngles {
  /// theta_deg[e][s]: θ on the side of face topology.edges[e].face[s], in degrees.
  /// Interior edges: theta_deg[e][0] + theta_deg[e][1] == alpha_e (Eq. 1).
  /// Boundary edges: theta_deg[e][0] == 90 and theta_deg[e][1] is NaN.
  std::vector<std::array<double, 2>> theta_deg;
  std::vector<std::array<AngleLabel, 2>>
      label;  ///< label[e][s]: the exact label of theta_deg[e][s]
  /// The dihedral clusters: centroids ᾱ_k (degrees) and each edge's cluster (-1 on the
  /// boundary).
  ///@{
  std::vector<double> cluster_centroid_deg;
  std::vector<int> edge_cluster;
  ///@}
  double beta_deg = 10;  ///< β of Eq. 2, degrees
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

/// The label on side k (vertex k to k+1) of face f.
AngleLabel side_label(const BaseMesh& mesh, const AugmentedAngles& angles, int f, int k);

/// Which side (0 or 1 of topology.edges[e].face) side k of face f is.
int edge_side(const BaseMesh& mesh, int f, int k);

/// The value a label stands for, in degrees: 90, ᾱ_k / 2, Σ c_k ᾱ_k / 2 or α_e / 2.
double nominal_angle_deg(const BaseMesh& mesh, const AugmentedAngles& angles,
                         const AngleLabel& label);

/// Why a label cannot be given to a side.
enum class LabelChange {
  kDone,
  kNotRepresentable,  ///< no exact Eq. 1 pair on this edge has this value on this side
  kViolatesEq2,       ///< |θ - α/2| >= β on the edge
  kBoundaryFixed,     ///< a boundary side, and boundary sides may not change
};

/// The label for the other side of an edge of dihedral cluster i whose one side has `label`
/// (value ᾱ_i - value), or nullopt when that is not a cluster value (boundary, unclustered).
std::optional<AngleLabel> complement_label(int i, const AngleLabel& label);

/// `label` + sign · (`to` - `from`) as a cluster value (terms added exactly), or nullopt when
/// one of them is not a cluster value or the result is zero. Used to move a side's value by
/// the change another side makes (§5.2's propagation along the contact sharing graph).
std::optional<AngleLabel> shifted_label(const AngleLabel& label, const AngleLabel& from,
                                        const AngleLabel& to, int sign);

/// Gives `label` to side `side` of edge `e` and sets both sides' θ and labels, keeping Eq. 1
/// exact: on an interior edge of dihedral cluster i, the other side gets complement_label(i,
/// label); the side whose label has fewer terms (face[0] on a tie) takes its nominal value
/// exactly and the other α minus it — as initial_angles does (both bisector i: face[0] holds
/// ᾱ_i / 2). The edge's own unclustered label is allowed too. A boundary side takes any label's
/// nominal value unless `allow_boundary` is false. Nothing changes unless the result is kDone.
LabelChange set_side_label(const BaseMesh& mesh, AugmentedAngles& angles, int e, int side,
                           const AngleLabel& label, bool allow_boundary = true);

/// What set_side_label would return, without changing anything.
LabelChange check_side_label(const BaseMesh& mesh, const AugmentedAngles& angles, int e, int side,
                             const AngleLabel& label, bool allow_boundary = true);

}  // namespace voussoir
