// Clustering the polygons of a base mesh (§4 (1)-(2) of the paper): by their cyclic
// sequences of edge-cluster IDs, then by their fan diagonals.
#pragma once

#include <limits>
#include <vector>

#include "voussoir/cluster/kmeans1d.h"
#include "voussoir/mesh/base_mesh.h"

namespace voussoir {

/// How polygons are clustered into congruence classes (K_F).
struct PolygonClusterOptions {
  /// Largest allowed distance between a polygon's fan-diagonal vector and its cluster's
  /// centroid (Eq. 7 distance, not squared), as a fraction of the mean edge length. The
  /// default, infinity, groups polygons by their edge-cluster IDs alone, as the authors' code
  /// counts K_F: on Table 1 it gives fewer templates with Eq. 3 than 0.05 (with joins by shape,
  /// 176 templates in all, 17 rows at or below the paper's, against 277 and 16).
  double tolerance = std::numeric_limits<double>::infinity();
};

/// Polygon clusters with, for every face, the correspondence of its vertices to its cluster's
/// reference polygon.
struct PolygonClusters {
  /// Cluster of each face (0 .. count-1, numbered in order of first appearance).
  std::vector<int> cluster;
  /// For each face f: its vertex shift[f] corresponds to vertex 0 of its cluster's reference
  /// face (vertex shift[f] + k to the reference's vertex k, indices modulo L). Never mirrored.
  std::vector<int> shift;
  /// For each face: every shift under which it matches its cluster's reference (same
  /// edge-cluster IDs, diagonals within the tolerance); shift[f] is among them. More than one
  /// for symmetric polygons.
  std::vector<std::vector<int>> equivalent_shifts;
  /// Reference face of each cluster: its first face. (After clusters of two polygon
  /// clusters merged, merge/merge_clusters.h, the face whose polygon the members' shifts
  /// refer to; it may itself have moved to another cluster.)
  std::vector<int> reference;
  /// Number of clusters, K_F.
  int count = 0;
};

/// Clusters the base mesh's faces. Faces are grouped when their cyclic sequences of
/// edge-cluster IDs agree under one of the L cyclic shifts (mirror images are not the same:
/// top and bottom must not swap); among several matching shifts (symmetric polygons) the one
/// with the smallest rigid-alignment residual to the reference (Eq. 4) is used. Each group is
/// then split into the fewest sub-clusters that keep every member's fan diagonals (from its
/// corresponding vertex) within options.tolerance of the sub-cluster centroid: exactly for
/// quads (one diagonal: optimal 1-D k-means for increasing k), by k-means with increasing k
/// otherwise. `edge_clusters` labels the edges of mesh.topology.
PolygonClusters cluster_polygons(const BaseMesh& mesh, const Partition1D& edge_clusters,
                                 const PolygonClusterOptions& options = {});

}  // namespace voussoir
