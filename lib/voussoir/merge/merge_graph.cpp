#include "voussoir/merge/detail/merge_state.h"

#include <algorithm>

#include "voussoir/mesh/disjoint_sets.h"

namespace voussoir {

using detail::mod;

const MergeState::Impl::Graph& MergeState::Impl::graph() const {
  if (graph_cache && graph_cache->version == state_version) return *graph_cache;
  Graph g;
  g.version = state_version;
  g.offset.assign(clusters.size() + 1, 0);
  for (std::size_t c = 0; c < clusters.size(); ++c)
    g.offset[c + 1] =
        g.offset[c] + (clusters[c].alive ? static_cast<int>(clusters[c].key.labels.size()) : 0);
  g.adjacent.resize(g.offset.back());
  auto node = [&](int f, int j) { return g.offset[cluster_of[f]] + mod(j - chosen[f], sides(f)); };
  for (const Contact& c : structure.contacts) {
    const MeshEdge& edge = base.topology.edges[c.base_edge];
    const int p = node(edge.face[0], edge.side[0]), q = node(edge.face[1], edge.side[1]);
    g.adjacent[p].push_back(q);
    g.adjacent[q].push_back(p);
  }
  graph_cache = std::move(g);
  return *graph_cache;
}

std::vector<std::vector<int>> MergeState::Impl::all_side_costs() const {
  const Graph& g = graph();
  DisjointSets sets(g.adjacent.size());
  for (std::size_t p = 0; p < g.adjacent.size(); ++p)
    for (int q : g.adjacent[p]) sets.unite(static_cast<int>(p), q);
  std::vector<std::vector<int>> cost(clusters.size());
  for (std::size_t c = 0; c < clusters.size(); ++c) {
    if (!clusters[c].alive) continue;
    for (int k = g.offset[c]; k < g.offset[c + 1]; ++k)
      cost[c].push_back(sets.size[sets.find(k)] - 1);
  }
  return cost;
}

MergeState::Impl::Assignments MergeState::Impl::instance_assignments(
    int modify, const std::vector<std::pair<int, AngleLabel>>& ch) const {
  Assignments out;
  for (int f : clusters[modify].members)
    for (const auto& [k, label] : ch) {
      const int j = mod(chosen[f] + k, sides(f));
      out.emplace_back(base.topology.face_edges[f][j], edge_side(base, f, j), label);
    }
  return out;
}

MergeRejection MergeState::Impl::template_assignments(
    int modify, const std::vector<std::pair<int, AngleLabel>>& ch, Assignments& out) const {
  const Graph& g = graph();
  std::map<int, AngleLabel> next;  // node -> new label
  auto label_of = [&](int node) -> const AngleLabel& {
    const int c = static_cast<int>(std::upper_bound(g.offset.begin(), g.offset.end(), node) -
                                   g.offset.begin()) -
                  1;
    return clusters[c].key.labels[node - g.offset[c]];
  };
  for (const auto& [k, to] : ch) {
    const int start = g.offset[modify] + k;
    const AngleLabel from = label_of(start);
    std::vector<std::pair<int, int>> stack{{start, 1}};
    while (!stack.empty()) {
      const auto [p, sign] = stack.back();
      stack.pop_back();
      std::optional<AngleLabel> label;
      if (p == start && g.adjacent[p].empty()) {
        label = to;  // a side that touches nothing (boundary) takes any value
      } else {
        label = shifted_label(label_of(p), from, to, sign);
        if (!label) return MergeRejection::kNotRepresentable;
      }
      auto [it, inserted] = next.emplace(p, *label);
      if (!inserted) {
        if (it->second != *label) return MergeRejection::kConflict;
        continue;
      }
      for (int q : g.adjacent[p]) stack.emplace_back(q, -sign);
    }
  }
  for (const auto& [p, label] : next) {
    const int c =
        static_cast<int>(std::upper_bound(g.offset.begin(), g.offset.end(), p) - g.offset.begin()) -
        1;
    const int k = p - g.offset[c];
    for (int f : clusters[c].members) {
      const int j = mod(chosen[f] + k, sides(f));
      out.emplace_back(base.topology.face_edges[f][j], edge_side(base, f, j), label);
    }
  }
  return MergeRejection::kNone;
}

}  // namespace voussoir
