// Polygon clustering: edge-cluster ID sequences, then fan diagonals.
#include "voussoir/cluster/polygon_clusters.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <stdexcept>

#include "voussoir/geometry/rigid.h"

namespace voussoir {

namespace {

std::vector<Vec3> face_points(const PolyMesh& m, int f, int shift) {
  const auto& face = m.faces[f];
  const int L = static_cast<int>(face.size());
  std::vector<Vec3> p;
  for (int k = 0; k < L; ++k) p.push_back(m.vertices[face[(shift + k) % L]]);
  return p;
}

double distance(const std::vector<double>& a, const std::vector<double>& b) {
  double s = 0;
  for (std::size_t i = 0; i < a.size(); ++i) s += (a[i] - b[i]) * (a[i] - b[i]);
  return std::sqrt(s);
}

/// Lloyd's k-means on vectors from a deterministic farthest-point start.
std::vector<int> kmeans_vectors(const std::vector<std::vector<double>>& x, int k,
                                std::vector<std::vector<double>>& centres) {
  const int n = static_cast<int>(x.size());
  centres = {x[0]};
  std::vector<double> nearest(n, std::numeric_limits<double>::infinity());
  while (static_cast<int>(centres.size()) < k) {
    int far = 0;
    for (int i = 0; i < n; ++i) {
      nearest[i] = std::min(nearest[i], distance(x[i], centres.back()));
      if (nearest[i] > nearest[far]) far = i;
    }
    centres.push_back(x[far]);
  }
  std::vector<int> label(n, -1);
  for (int iteration = 0; iteration < 100; ++iteration) {
    bool changed = false;
    for (int i = 0; i < n; ++i) {
      int best = 0;
      for (int c = 1; c < k; ++c)
        if (distance(x[i], centres[c]) < distance(x[i], centres[best])) best = c;
      if (best != label[i]) label[i] = best, changed = true;
    }
    if (!changed) break;
    for (int c = 0; c < k; ++c) {
      std::vector<double> sum(x[0].size(), 0.0);
      int count = 0;
      for (int i = 0; i < n; ++i)
        if (label[i] == c) {
          for (std::size_t d = 0; d < sum.size(); ++d) sum[d] += x[i][d];
          ++count;
        }
      if (count > 0)
        for (auto& v : sum) v /= count;
      else
        sum = centres[c];
      centres[c] = sum;
    }
  }
  return label;
}

/// Splits vectors into the fewest clusters (searching k = 1, 2, ...) with every member within
/// `tol` of its cluster's mean. Returns labels.
std::vector<int> split_within(const std::vector<std::vector<double>>& x, double tol) {
  const int n = static_cast<int>(x.size());
  const std::size_t dim = x[0].size();
  if (dim == 0) return std::vector<int>(n, 0);
  for (int k = 1; k <= n; ++k) {
    std::vector<int> label;
    std::vector<std::vector<double>> centres;
    if (dim == 1) {
      std::vector<double> v;
      for (const auto& xi : x) v.push_back(xi[0]);
      const Partition1D p = kmeans1d(v, k);
      label = p.label;
      centres.clear();
      for (double c : p.centroid) centres.push_back({c});
    } else {
      label = kmeans_vectors(x, k, centres);
    }
    bool ok = true;
    for (int i = 0; i < n && ok; ++i) ok = distance(x[i], centres[label[i]]) <= tol;
    if (ok) return label;
  }
  std::vector<int> each(n);
  for (int i = 0; i < n; ++i) each[i] = i;
  return each;
}

}  // namespace

PolygonClusters cluster_polygons(const BaseMesh& bm, const Partition1D& edge_clusters,
                                 const PolygonClusterOptions& options) {
  const PolyMesh& m = bm.mesh;
  const int nf = static_cast<int>(m.faces.size());
  if (edge_clusters.label.size() != bm.topology.edges.size())
    throw std::invalid_argument("cluster_polygons: edge clusters do not match the mesh's edges");
  const double tol = options.tolerance * bm.mean_edge_length;

  // (1) Groups by cyclic edge-ID sequence, matched under the L rotations (no mirror).
  std::vector<std::vector<int>> ids(nf);
  for (int f = 0; f < nf; ++f)
    for (int e : bm.topology.face_edges[f]) ids[f].push_back(edge_clusters.label[e]);
  std::map<std::vector<int>, int> group_of_canonical;  // minimal rotation -> group
  std::vector<int> group(nf), group_reference;
  std::vector<int> shift(nf, 0);
  std::vector<std::vector<int>> id_shifts(nf);  // shifts matching the group reference's IDs
  for (int f = 0; f < nf; ++f) {
    const int L = static_cast<int>(ids[f].size());
    std::vector<int> canon = ids[f];
    for (int s = 1; s < L; ++s) {
      std::vector<int> r(L);
      for (int k = 0; k < L; ++k) r[k] = ids[f][(s + k) % L];
      canon = std::min(canon, r);
    }
    auto [it, inserted] = group_of_canonical.emplace(canon, static_cast<int>(group_reference.size()));
    if (inserted) group_reference.push_back(f);
    group[f] = it->second;
    const int ref = group_reference[group[f]];
    for (int s = 0; s < L; ++s) {
      bool same = true;
      for (int k = 0; k < L && same; ++k) same = ids[f][(s + k) % L] == ids[ref][k];
      if (same) id_shifts[f].push_back(s);
    }
    // Symmetric polygons match under several shifts: take the best rigid alignment (Eq. 4).
    const std::vector<Vec3> target = face_points(m, ref, 0);
    double best = std::numeric_limits<double>::infinity();
    for (int s : id_shifts[f]) {
      const std::vector<Vec3> p = face_points(m, f, s);
      const double r = alignment_residual(best_rigid_transform(p, target), p, target);
      if (r < best) best = r, shift[f] = s;
    }
  }

  // (2) Each group split by fan diagonals from the corresponding vertex.
  PolygonClusters out;
  out.cluster.assign(nf, -1);
  out.shift.assign(nf, 0);
  out.equivalent_shifts.assign(nf, {});
  std::vector<std::vector<int>> members(group_reference.size());
  for (int f = 0; f < nf; ++f) members[group[f]].push_back(f);
  std::vector<int> provisional(nf);  // cluster ids before renumbering
  std::vector<std::vector<double>> centre_of;  // per provisional cluster
  int next = 0;
  for (const auto& g : members) {
    std::vector<std::vector<double>> d;
    for (int f : g) d.push_back(fan_diagonals(m, f, shift[f]));
    const std::vector<int> label = split_within(d, tol);
    const int k = *std::max_element(label.begin(), label.end()) + 1;
    std::vector<std::vector<double>> centres(k, std::vector<double>(d[0].size(), 0.0));
    std::vector<int> counts(k, 0);
    for (std::size_t i = 0; i < g.size(); ++i) {
      for (std::size_t j = 0; j < d[i].size(); ++j) centres[label[i]][j] += d[i][j];
      ++counts[label[i]];
    }
    for (int c = 0; c < k; ++c)
      for (auto& v : centres[c]) v /= counts[c];
    for (std::size_t i = 0; i < g.size(); ++i) provisional[g[i]] = next + label[i];
    for (auto& c : centres) centre_of.push_back(c);
    next += k;
  }
  // Number clusters by first appearance; the first face of a cluster is its reference, and
  // shifts become relative to it.
  std::vector<int> number(next, -1);
  for (int f = 0; f < nf; ++f) {
    int& n = number[provisional[f]];
    if (n < 0) {
      n = out.count++;
      out.reference.push_back(f);
    }
    out.cluster[f] = n;
  }
  for (int f = 0; f < nf; ++f) {
    const int ref = out.reference[out.cluster[f]];
    const int L = static_cast<int>(m.faces[f].size());
    out.shift[f] = ((shift[f] - shift[ref]) % L + L) % L;
    for (int s : id_shifts[f])
      if (distance(fan_diagonals(m, f, s), centre_of[provisional[f]]) <= tol)
        out.equivalent_shifts[f].push_back(((s - shift[ref]) % L + L) % L);
    if (std::find(out.equivalent_shifts[f].begin(), out.equivalent_shifts[f].end(), out.shift[f]) ==
        out.equivalent_shifts[f].end())
      out.equivalent_shifts[f].push_back(out.shift[f]);
    std::sort(out.equivalent_shifts[f].begin(), out.equivalent_shifts[f].end());
  }
  return out;
}

}  // namespace voussoir
