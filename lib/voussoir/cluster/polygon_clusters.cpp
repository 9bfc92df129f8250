// Polygon clustering: edge-cluster ID sequences, then fan diagonals.
#include "voussoir/cluster/polygon_clusters.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <stdexcept>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include "voussoir/geometry/rigid.h"

namespace voussoir {

namespace {

double distance(const double* a, const double* b, std::size_t d) {
  double s = 0;
  for (std::size_t i = 0; i < d; ++i) s += (a[i] - b[i]) * (a[i] - b[i]);
  return std::sqrt(s);
}

double distance(const std::vector<double>& a, const std::vector<double>& b) {
  return distance(a.data(), b.data(), a.size());
}

/// Vectors of one length, stored row after row.
struct Rows {
  std::size_t n = 0, d = 0;
  std::vector<double> v;
  explicit Rows(const std::vector<std::vector<double>>& x) : n(x.size()), d(x[0].size()) {
    v.reserve(n * d);
    for (const auto& xi : x) v.insert(v.end(), xi.begin(), xi.end());
  }
  Rows(std::size_t rows, std::size_t dim) : n(rows), d(dim), v(rows * dim, 0.0) {}
  const double* row(std::size_t i) const { return v.data() + i * d; }
  double* row(std::size_t i) { return v.data() + i * d; }
};

/// Index of the centre nearest to `p`, the first of equals.
int nearest_centre(const double* p, const Rows& centres) {
  int best = 0;
  double best_distance = distance(p, centres.row(0), centres.d);
  for (std::size_t c = 1; c < centres.n; ++c) {
    const double dc = distance(p, centres.row(c), centres.d);
    if (dc < best_distance) best = static_cast<int>(c), best_distance = dc;
  }
  return best;
}

/// Deterministic farthest-point start: the first vector, then repeatedly the one farthest
/// from the centres so far (the first of equals).
Rows farthest_point_centres(const Rows& x, int k) {
  Rows centres(k, x.d);
  std::copy(x.row(0), x.row(0) + x.d, centres.row(0));
  std::vector<double> nearest(x.n, std::numeric_limits<double>::infinity());
  for (int c = 1; c < k; ++c) {
    std::size_t far = 0;
    for (std::size_t i = 0; i < x.n; ++i) {
      nearest[i] = std::min(nearest[i], distance(x.row(i), centres.row(c - 1), x.d));
      if (nearest[i] > nearest[far]) far = i;
    }
    std::copy(x.row(far), x.row(far) + x.d, centres.row(c));
  }
  return centres;
}

/// Each centre moved to the mean of its members (summed in index order); an empty cluster
/// keeps its centre.
void update_centres(const Rows& x, const std::vector<int>& label, Rows& centres) {
  Rows sum(centres.n, x.d);
  std::vector<int> count(centres.n, 0);
  for (std::size_t i = 0; i < x.n; ++i) {
    double* s = sum.row(label[i]);
    for (std::size_t d = 0; d < x.d; ++d) s[d] += x.row(i)[d];
    ++count[label[i]];
  }
  for (std::size_t c = 0; c < centres.n; ++c)
    if (count[c] > 0)
      for (std::size_t d = 0; d < x.d; ++d) centres.row(c)[d] = sum.row(c)[d] / count[c];
}

/// Lloyd's k-means on vectors from a deterministic farthest-point start. Written by hand (no
/// packaged library gives this start and tie rule); the assignment step runs in parallel, each
/// vector on its own, so the labels do not depend on the thread count.
std::vector<int> kmeans_vectors(const std::vector<std::vector<double>>& vectors, int k,
                                std::vector<std::vector<double>>& centres_out) {
  const Rows x(vectors);
  Rows centres = farthest_point_centres(x, k);
  std::vector<int> label(x.n, -1), next(x.n);
  for (int iteration = 0; iteration < 100; ++iteration) {
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, x.n, 64), [&](const auto& r) {
      for (std::size_t i = r.begin(); i != r.end(); ++i)
        next[i] = nearest_centre(x.row(i), centres);
    });
    if (next == label) break;
    label = next;
    update_centres(x, label, centres);
  }
  centres_out.assign(centres.n, {});
  for (std::size_t c = 0; c < centres.n; ++c)
    centres_out[c].assign(centres.row(c), centres.row(c) + x.d);
  return label;
}

/// Labels for k clusters and whether every member lies within `tol` of its cluster's mean.
std::pair<std::vector<int>, bool> clusters_within(const std::vector<std::vector<double>>& x, int k,
                                                  double tol) {
  std::vector<int> label;
  std::vector<std::vector<double>> centres;
  if (x[0].size() == 1) {
    std::vector<double> v;
    for (const auto& xi : x) v.push_back(xi[0]);
    const Partition1D p = kmeans1d(v, k);
    label = p.label;
    for (double c : p.centroid) centres.push_back({c});
  } else {
    label = kmeans_vectors(x, k, centres);
  }
  for (std::size_t i = 0; i < x.size(); ++i)
    if (distance(x[i], centres[label[i]]) > tol) return {label, false};
  return {label, true};
}

/// Splits vectors into few clusters with every member within `tol` of its cluster's mean:
/// the smallest such k found by doubling k and then bisecting (exact for one dimension, where
/// the optimal k-means radius only shrinks as k grows; a search over k-means otherwise).
std::vector<int> split_within(const std::vector<std::vector<double>>& x, double tol) {
  const int n = static_cast<int>(x.size());
  if (x[0].empty()) return std::vector<int>(n, 0);
  auto [best, ok] = clusters_within(x, 1, tol);
  if (ok) return best;
  int lo = 1, hi = 2;  // lo fails; find a hi that passes
  while (true) {
    if (hi >= n) {
      std::vector<int> each(n);
      for (int i = 0; i < n; ++i) each[i] = i;
      best = each;
      hi = n;
      break;
    }
    auto [label, pass] = clusters_within(x, hi, tol);
    if (pass) {
      best = label;
      break;
    }
    lo = hi;
    hi *= 2;
  }
  while (hi - lo > 1) {
    const int mid = (lo + hi) / 2;
    auto [label, pass] = clusters_within(x, mid, tol);
    if (pass) {
      best = label;
      hi = mid;
    } else {
      lo = mid;
    }
  }
  return best;
}

/// The shifts s under which face f's cyclic edge-ID sequence equals face ref's.
std::vector<int> matching_shifts(const std::vector<std::vector<int>>& ids, int f, int ref) {
  const int L = static_cast<int>(ids[f].size());
  std::vector<int> shifts;
  for (int s = 0; s < L; ++s) {
    bool same = true;
    for (int k = 0; k < L && same; ++k) same = ids[f][(s + k) % L] == ids[ref][k];
    if (same) shifts.push_back(s);
  }
  return shifts;
}

/// Of `shifts`, the one under which face f aligns best (Eq. 4) with face ref from its vertex 0;
/// `fallback` when there is none.
int best_aligned_shift(const PolyMesh& m, int f, int ref, const std::vector<int>& shifts,
                       int fallback) {
  const std::vector<Vec3> target = face_points(m, m.faces[ref]);
  double best = std::numeric_limits<double>::infinity();
  int chosen = fallback;
  for (int s : shifts) {
    const std::vector<Vec3> p = face_points(m, m.faces[f], s);
    const double r = alignment_residual(best_rigid_transform(p, target), p, target);
    if (r < best) best = r, chosen = s;
  }
  return chosen;
}

/// Faces grouped by cyclic edge-ID sequence, matched under the L rotations (no mirror).
struct EdgeIdGroups {
  std::vector<std::vector<int>> ids;  ///< each face's edge-cluster IDs, side by side
  std::vector<int> group;             ///< each face's group
  std::vector<int> reference;         ///< each group's first face
  std::vector<int> shift;             ///< each face's best-aligned shift onto its group's reference
};

EdgeIdGroups group_by_edge_ids(const BaseMesh& bm, const Partition1D& edge_clusters) {
  const PolyMesh& m = bm.mesh;
  const int nf = static_cast<int>(m.faces.size());
  EdgeIdGroups g;
  g.ids.resize(nf);
  for (int f = 0; f < nf; ++f)
    for (int e : bm.topology.face_edges[f]) g.ids[f].push_back(edge_clusters.label[e]);
  std::map<std::vector<int>, int> group_of_canonical;  // minimal rotation -> group
  g.group.resize(nf);
  g.shift.assign(nf, 0);
  for (int f = 0; f < nf; ++f) {
    const int L = static_cast<int>(g.ids[f].size());
    std::vector<int> canon = g.ids[f];
    for (int s = 1; s < L; ++s) {
      std::vector<int> r(L);
      for (int k = 0; k < L; ++k) r[k] = g.ids[f][(s + k) % L];
      canon = std::min(canon, r);
    }
    auto [it, inserted] = group_of_canonical.emplace(canon, static_cast<int>(g.reference.size()));
    if (inserted) g.reference.push_back(f);
    g.group[f] = it->second;
    // Symmetric polygons match under several shifts: take the best rigid alignment (Eq. 4).
    const int ref = g.reference[g.group[f]];
    g.shift[f] = best_aligned_shift(m, f, ref, matching_shifts(g.ids, f, ref), 0);
  }
  return g;
}

/// Each group split by fan diagonals from the corresponding vertex (within `tol`); clusters
/// numbered by first appearance, the first face of a cluster its reference.
void split_by_diagonals(const PolyMesh& m, const EdgeIdGroups& g, double tol,
                        PolygonClusters& out) {
  const int nf = static_cast<int>(m.faces.size());
  std::vector<std::vector<int>> members(g.reference.size());
  for (int f = 0; f < nf; ++f) members[g.group[f]].push_back(f);
  std::vector<int> provisional(nf);  // cluster ids before renumbering
  int next = 0;
  for (const auto& group : members) {
    std::vector<std::vector<double>> d;
    for (int f : group) d.push_back(fan_diagonals(m, f, g.shift[f]));
    const std::vector<int> label = split_within(d, tol);
    for (std::size_t i = 0; i < group.size(); ++i) provisional[group[i]] = next + label[i];
    next += *std::max_element(label.begin(), label.end()) + 1;
  }
  std::vector<int> number(next, -1);
  for (int f = 0; f < nf; ++f) {
    int& n = number[provisional[f]];
    if (n < 0) {
      n = out.count++;
      out.reference.push_back(f);
    }
    out.cluster[f] = n;
  }
}

/// Correspondences against each face's own cluster reference: among the rotations with the
/// same edge IDs, the best rigid alignment (Eq. 4) is the shift. The equivalent shifts are the
/// chosen one composed with the face's own rotational symmetries: rotations with the same IDs
/// under which the face aligns with itself within the tolerance (largest vertex distance), and
/// within kSymmetryTolerance mean edge lengths at most: a rectangle is not its quarter turn,
/// even when the clusters do not look at diagonals (tolerance infinity).
constexpr double kSymmetryTolerance = 0.05;

void set_correspondences(const BaseMesh& bm, const std::vector<std::vector<int>>& ids, double tol,
                         PolygonClusters& out) {
  const PolyMesh& m = bm.mesh;
  for (int f = 0; f < static_cast<int>(m.faces.size()); ++f) {
    const int ref = out.reference[out.cluster[f]];
    const int L = static_cast<int>(m.faces[f].size());
    const std::vector<int> same_ids = matching_shifts(ids, f, ref);
    out.shift[f] = best_aligned_shift(m, f, ref, same_ids, out.shift[f]);
    const std::vector<Vec3> chosen = face_points(m, m.faces[f], out.shift[f]);
    for (int s : same_ids) {
      const std::vector<Vec3> p = face_points(m, m.faces[f], s);
      const RigidTransform t = best_rigid_transform(p, chosen);
      double worst = 0;
      for (int k = 0; k < L; ++k) worst = std::max(worst, norm(t.apply(p[k]) - chosen[k]));
      // (a floor for rounding: exact symmetries align to ~1e-16, not to 0)
      const double symmetry = std::min(tol, kSymmetryTolerance * bm.mean_edge_length);
      if (worst <= std::max(symmetry, 1e-9 * bm.mean_edge_length) || s == out.shift[f])
        out.equivalent_shifts[f].push_back(s);
    }
  }
}

}  // namespace

PolygonClusters cluster_polygons(const BaseMesh& bm, const Partition1D& edge_clusters,
                                 const PolygonClusterOptions& options) {
  if (edge_clusters.label.size() != bm.topology.edges.size())
    throw std::invalid_argument("cluster_polygons: edge clusters do not match the mesh's edges");
  const double tol = options.tolerance * bm.mean_edge_length;
  const int nf = static_cast<int>(bm.mesh.faces.size());
  const EdgeIdGroups groups = group_by_edge_ids(bm, edge_clusters);
  PolygonClusters out;
  out.cluster.assign(nf, -1);
  out.shift.assign(nf, 0);
  out.equivalent_shifts.assign(nf, {});
  split_by_diagonals(bm.mesh, groups, tol, out);
  set_correspondences(bm, groups.ids, tol, out);
  return out;
}

}  // namespace voussoir
