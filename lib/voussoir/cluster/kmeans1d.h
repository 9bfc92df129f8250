// Optimal one-dimensional k-means (edge lengths, dihedral angles).
#pragma once

#include <span>
#include <vector>

namespace voussoir {

/// A partition of 1-D values into clusters of consecutive sorted values.
struct Partition1D {
  /// Cluster of each input value; clusters are numbered by increasing centroid.
  std::vector<int> label;
  /// Mean of each cluster (increasing).
  std::vector<double> centroid;
  /// Number of values in each cluster.
  std::vector<int> size;
  /// Sum over all values of (value - centroid of its cluster)^2: E_edge (Eq. 5) or E_dihed
  /// (Eq. 6) of the paper.
  double energy = 0;
};

/// The k-means partition of `values` with the smallest energy among all partitions into at
/// most k clusters (1-D k-means is solved exactly by dynamic programming; no seeds). Returns
/// min(k, number of distinct values) non-empty clusters; equal values share a cluster. Ties
/// between equal optima (up to rounding) are broken deterministically: the last cluster starts
/// at the smallest optimal value, then the one before it, and so on; the result depends only
/// on the multiset of values, not on their order. O(k n log n) for n distinct values. Throws
/// std::invalid_argument if k < 1, values is empty or a value is not finite.
Partition1D kmeans1d(std::span<const double> values, int k);

}  // namespace voussoir
