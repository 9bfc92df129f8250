#include "voussoir/merge/detail/merge_state.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace voussoir {

using detail::mod;

std::vector<std::pair<int, AngleLabel>> MergeState::Impl::changes(int modify, int target,
                                                                  int rotation) const {
  const auto& a = clusters[modify].key.labels;
  const auto& b = clusters[target].key.labels;
  const int L = static_cast<int>(a.size());
  std::vector<std::pair<int, AngleLabel>> out;
  for (int k = 0; k < L; ++k)
    if (a[k] != b[mod(k + rotation, L)]) out.emplace_back(k, b[mod(k + rotation, L)]);
  return out;
}

bool MergeState::Impl::feasible(int modify,
                                const std::vector<std::pair<int, AngleLabel>>& ch) const {
  for (int f : clusters[modify].members)
    for (const auto& [k, label] : ch) {
      const int j = mod(chosen[f] + k, sides(f));
      const int e = base.topology.face_edges[f][j];
      if (check_side_label(base, angles, e, edge_side(base, f, j), label,
                           options.change_boundary_sides) != LabelChange::kDone)
        return false;
    }
  return true;
}

std::vector<int> MergeState::Impl::correspondences(int a, int b) const {
  if (a == b) return polygon_symmetries[a];
  if (!options.merge_polygon_clusters) return {};
  const std::vector<int>& ia = side_ids[polygons.reference[a]];
  const std::vector<int>& ib = side_ids[polygons.reference[b]];
  const int L = static_cast<int>(ia.size());
  std::vector<int> out;
  if (static_cast<int>(ib.size()) != L) return out;
  for (int r = 0; r < L; ++r) {
    bool same = true;
    for (int k = 0; k < L && same; ++k) same = ia[k] == ib[(k + r) % L];
    if (same) out.push_back(r);
  }
  return out;
}

std::vector<MergeCandidate> MergeState::Impl::targets(int modify, int n) const {
  const Cluster& md = clusters.at(modify);
  if (!md.alive) throw std::invalid_argument("merge: no such cluster");
  const int pc = md.key.polygon_cluster;
  std::vector<MergeCandidate> out;
  for (int t = 0; t < static_cast<int>(clusters.size()); ++t) {
    const Cluster& tg = clusters[t];
    if (t == modify || !tg.alive) continue;
    const std::vector<int> rotations = correspondences(pc, tg.key.polygon_cluster);
    std::optional<MergeCandidate> best;
    for (int rotation : rotations) {
      const auto ch = changes(modify, t, rotation);
      MergeCandidate c{modify, t, rotation, static_cast<int>(ch.size()), 0, false};
      for (const auto& [k, label] : ch)
        c.angle_change_deg += std::fabs(nominal_angle_deg(base, angles, label) -
                                        nominal_angle_deg(base, angles, md.key.labels[k]));
      if (best && std::tie(best->changed_sides, best->angle_change_deg) <=
                      std::tie(c.changed_sides, c.angle_change_deg))
        continue;
      if (feasible(modify, ch)) best = c;
    }
    if (best) out.push_back(*best);
  }
  std::sort(out.begin(), out.end(), [](const MergeCandidate& a, const MergeCandidate& b) {
    return std::tie(a.changed_sides, a.angle_change_deg, a.target) <
           std::tie(b.changed_sides, b.angle_change_deg, b.target);
  });
  if (static_cast<int>(out.size()) > n) out.resize(n);
  return out;
}

void MergeState::Impl::check_candidate(const MergeCandidate& cand) const {
  if (cand.modify < 0 || cand.target < 0 || cand.modify >= static_cast<int>(clusters.size()) ||
      cand.target >= static_cast<int>(clusters.size()) || !clusters[cand.modify].alive ||
      !clusters[cand.target].alive || cand.modify == cand.target)
    throw std::invalid_argument("merge: the candidate does not name two clusters");
  const int pc_from = clusters[cand.modify].key.polygon_cluster,
            pc_to = clusters[cand.target].key.polygon_cluster;
  const auto r = correspondences(pc_from, pc_to);
  if (std::find(r.begin(), r.end(), cand.rotation) == r.end())
    throw std::invalid_argument(pc_from == pc_to
                                    ? "merge: the rotation is not a symmetry of the polygon"
                                    : "merge: the clusters' polygons do not correspond");
}

}  // namespace voussoir
