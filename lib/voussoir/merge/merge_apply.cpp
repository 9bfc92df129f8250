#include "voussoir/merge/detail/merge_state.h"

#include <exception>
#include <stdexcept>

namespace voussoir {

using detail::mod;

namespace {

MergeRejection rejection_of(LabelChange c) {
  switch (c) {
    case LabelChange::kDone:
      return MergeRejection::kNone;
    case LabelChange::kNotRepresentable:
      return MergeRejection::kNotRepresentable;
    case LabelChange::kViolatesEq2:
      return MergeRejection::kViolatesEq2;
    case LabelChange::kBoundaryFixed:
      return MergeRejection::kBoundaryFixed;
  }
  return MergeRejection::kNotRepresentable;
}

}  // namespace

bool MergeState::Impl::known_failure(const MergeCandidate& cand, const FailureKey& key) {
  const auto it = failures.find(key);
  if (it == failures.end()) return false;
  bool unchanged = it->second.modify_members == clusters[cand.modify].members &&
                   it->second.target_members == clusters[cand.target].members;
  for (int f : it->second.involved) unchanged = unchanged && stamp[f] <= it->second.version;
  if (unchanged) return true;
  failures.erase(it);
  return false;
}

MergeRejection MergeState::Impl::assign_labels(const MergeCandidate& cand,
                                               const std::vector<int>& members, Undo& u) {
  const int pc_from = clusters[cand.modify].key.polygon_cluster,
            pc_to = clusters[cand.target].key.polygon_cluster;
  const auto ch = changes(cand.modify, cand.target, cand.rotation);
  Assignments required;
  if (cand.propagate) {
    const MergeRejection r = template_assignments(cand.modify, ch, required);
    if (r != MergeRejection::kNone) return r;
  } else {
    required = instance_assignments(cand.modify, ch);
  }
  if (pc_from != pc_to) {
    // The instances become polygons of the target's polygon cluster: side k of the old
    // reference is side k + rotation of the new one.
    const std::vector<int>& symmetries = polygon_symmetries[pc_to];
    for (int f : members) {
      u.polygon.try_emplace(f, Undo::PolygonState{polygons.cluster[f], polygons.shift[f],
                                                  polygons.equivalent_shifts[f]});
      polygons.cluster[f] = pc_to;
      polygons.shift[f] = mod(chosen[f] - cand.rotation, sides(f));
      polygons.equivalent_shifts[f].clear();
      for (int sym : symmetries)
        polygons.equivalent_shifts[f].push_back(mod(chosen[f] - cand.rotation + sym, sides(f)));
    }
  }
  for (const auto& [e, s, label] : required) {
    save_edge(u, e);
    const LabelChange r = set_side_label(base, angles, e, s, label, options.change_boundary_sides);
    if (r != LabelChange::kDone) {
      restore(u);
      return rejection_of(r);
    }
  }
  for (const auto& [e, s, label] : required)
    if (angles.label[e][s] != label) {
      restore(u);
      return MergeRejection::kConflict;
    }
  return MergeRejection::kNone;
}

std::vector<std::pair<int, std::pair<ElementKey, int>>> MergeState::Impl::rekeyed_elements(
    const Undo& u, std::set<int>& touched) const {
  for (const auto& [e, old] : u.edges) {
    if (angles.label[e] == old.second) continue;
    const MeshEdge& edge = base.topology.edges[e];
    touched.insert(edge.face[0]);
    if (!edge.is_boundary()) touched.insert(edge.face[1]);
  }
  for (const auto& [f, p] : u.polygon) touched.insert(f);
  std::vector<std::pair<int, std::pair<ElementKey, int>>> rekeyed;
  for (int f : touched) rekeyed.emplace_back(f, element_key(base, polygons, angles, f));
  return rekeyed;
}

bool MergeState::Impl::lowers_template_count(
    const std::vector<std::pair<int, std::pair<ElementKey, int>>>& rekeyed) const {
  std::map<int, int> leaving;     // cluster -> members leaving it
  std::set<ElementKey> arriving;  // keys gaining members that no live cluster has
  for (const auto& [f, kv] : rekeyed) {
    if (kv.first == clusters[cluster_of[f]].key) continue;
    ++leaving[cluster_of[f]];
    auto it = cluster_by_key.find(kv.first);
    if (it == cluster_by_key.end()) {
      arriving.insert(kv.first);
    } else {
      --leaving[it->second];  // an arrival keeps a cluster alive
    }
  }
  int emptied = 0;
  for (const auto& [c, n] : leaving)
    if (n == static_cast<int>(clusters[c].members.size())) ++emptied;
  // A cluster that loses all its members but gains some is counted by the arrivals above.
  return static_cast<int>(arriving.size()) - emptied < 0;
}

std::set<int> MergeState::Impl::move_to_new_clusters(
    const std::vector<std::pair<int, std::pair<ElementKey, int>>>& rekeyed,
    const std::set<int>& touched, Undo& u) {
  std::set<int> changed_clusters;
  for (auto& [f, kv] : rekeyed) {
    save_face(u, f);
    const int old = cluster_of[f];
    const bool labels_same = kv.second == chosen[f] && kv.first == clusters[old].key;
    chosen[f] = kv.second;
    if (kv.first == clusters[old].key) {
      if (!labels_same) changed_clusters.insert(old);
      continue;
    }
    save_cluster(u, old);
    auto& m = clusters[old].members;
    m.erase(std::find(m.begin(), m.end(), f));
    changed_clusters.insert(old);
    auto [it, inserted] = cluster_by_key.try_emplace(kv.first, static_cast<int>(clusters.size()));
    if (inserted) {
      clusters.push_back({kv.first, {}, {}, true});
      ++alive;
    }
    save_cluster(u, it->second);
    auto& nm = clusters[it->second].members;
    nm.insert(std::lower_bound(nm.begin(), nm.end(), f), f);
    cluster_of[f] = it->second;
    changed_clusters.insert(it->second);
  }
  // Elements whose side labels changed changed shape even if their key did not.
  for (int f : touched) changed_clusters.insert(cluster_of[f]);
  for (int c : changed_clusters) {
    save_cluster(u, c);
    if (clusters[c].members.empty() && clusters[c].alive) {
      clusters[c].alive = false;
      cluster_by_key.erase(clusters[c].key);
      --alive;
    }
  }
  if (alive >= u.alive) throw std::logic_error("merge: K_S bookkeeping went wrong");
  return changed_clusters;
}

bool MergeState::Impl::rebuild_geometry(const std::set<int>& changed_clusters, Undo& u,
                                        std::vector<int>& changed_elements) {
  try {
    for (const auto& [e, old] : u.edges) {
      const MeshEdge& edge = base.topology.edges[e];
      for (int s = 0; s < (edge.is_boundary() ? 1 : 2); ++s)
        u.planes.try_emplace(edge.face[s], planes[edge.face[s]]);
      update_partition_plane(base, angles, e, planes);
    }
    for (const auto& [f, p] : u.planes) {
      u.raw_corners.emplace(f, raw_corners[f]);
      raw_corners[f] = element_corners(planes[f]);
    }
    for (int c : changed_clusters)
      if (clusters[c].alive) rebuild_cluster(u, c);
  } catch (const std::exception&) {
    return false;
  }
  for (const auto& [f, e] : u.elements) {
    changed_elements.push_back(f);
    for (int k : evaluator->contacts_of(f)) {
      Contact& c = structure.contacts[k];
      c.face = facing_faces(base.topology.edges[c.base_edge], structure.elements);
    }
  }
  return true;
}

MergeState::Impl::Failure MergeState::Impl::failure_record(
    const MergeCandidate& cand, const std::vector<int>& members, const Undo& u,
    const std::vector<int>& changed_elements) const {
  Failure fail{version,
               {},
               members,
               u.clusters.count(cand.target) ? u.clusters.at(cand.target).members
                                             : clusters[cand.target].members};
  std::set<int> involved;
  for (int f : changed_elements)
    for (int k : evaluator->contacts_of(f))
      for (int g : structure.contacts[k].element) involved.insert(g);
  fail.involved.assign(involved.begin(), involved.end());
  return fail;
}

MergeRejection MergeState::Impl::apply(const MergeCandidate& cand, bool check_eq3) {
  check_candidate(cand);
  last.reset();
  const FailureKey failure_key{clusters[cand.modify].key, clusters[cand.target].key, cand.rotation,
                               cand.propagate};
  if (check_eq3 && known_failure(cand, failure_key)) return MergeRejection::kKnownFailure;
  Undo u;
  u.unclustered = angles.unclustered_edges;
  u.cluster_count = clusters.size();
  u.alive = alive;
  u.metrics = metrics;
  const std::vector<int> members = clusters[cand.modify].members;
  if (const MergeRejection r = assign_labels(cand, members, u); r != MergeRejection::kNone)
    return r;

  // K_S must decrease.
  std::set<int> touched;
  const auto rekeyed = rekeyed_elements(u, touched);
  if (!lowers_template_count(rekeyed)) {
    restore(u);
    return MergeRejection::kNoDecrease;
  }
  const std::set<int> changed_clusters = move_to_new_clusters(rekeyed, touched, u);
  std::vector<int> changed_elements;
  if (!rebuild_geometry(changed_clusters, u, changed_elements)) {
    restore(u);
    return MergeRejection::kInvalidElement;
  }

  // Step 4, Eq. 3, evaluating only the contacts of changed elements.
  try {
    u.evaluation = evaluator->update(changed_elements);
  } catch (const std::exception&) {
    restore(u);
    return MergeRejection::kInvalidElement;
  }
  metrics.reset();
  if (check_eq3 && !current_metrics().pass.all()) {
    Failure fail = failure_record(cand, members, u, changed_elements);
    restore(u);
    failures[failure_key] = std::move(fail);
    return MergeRejection::kViolatesEq3;
  }
  if (options.keeps_standing && !options.keeps_standing(structure)) {
    restore(u);
    return MergeRejection::kUnstable;
  }
  ++version;
  ++state_version;
  for (int f : changed_elements) stamp[f] = version;
  last = std::move(u);
  return MergeRejection::kNone;
}

}  // namespace voussoir
