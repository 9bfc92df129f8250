#include "voussoir/merge/detail/merge_state.h"

#include <algorithm>
#include <numeric>
#include <stdexcept>

#include "voussoir/parallel.h"

namespace voussoir {

using detail::mod;

MergeState::Impl::Impl(const BuildResult& b, const MergeOptions& o)
    : base(b.base),
      polygons(b.polygons),
      options(o),
      angles(b.angles),
      planes(b.planes),
      structure(b.replaced) {
  const int nf = static_cast<int>(base.mesh.faces.size());
  raw_corners.resize(nf);
  corr_corners.resize(nf);
  chosen.resize(nf);
  cluster_of.assign(nf, -1);
  placement = b.replacement.placement;
  stamp.assign(nf, 0);
  side_ids.resize(nf);
  for (int f = 0; f < nf; ++f)
    for (int e : base.topology.face_edges[f]) side_ids[f].push_back(b.edges.label.at(e));
  for (int pc = 0; pc < polygons.count; ++pc)
    polygon_symmetries.push_back(polygons.equivalent_shifts[polygons.reference[pc]]);
  for (int f = 0; f < nf; ++f) {
    raw_corners[f] = element_corners(planes[f]);
    auto [key, shift] = element_key(base, polygons, angles, f);
    chosen[f] = shift;
    auto [it, inserted] = cluster_by_key.emplace(std::move(key), static_cast<int>(clusters.size()));
    if (inserted) clusters.push_back({it->first, {}, {}, true});
    cluster_of[f] = it->second;
    clusters[it->second].members.push_back(f);
  }
  alive = static_cast<int>(clusters.size());
  if (alive != b.classes.size())
    throw std::logic_error("merge: the build's element classes do not match its angles");
  for (std::size_t c = 0; c < clusters.size(); ++c) {
    clusters[c].tmpl = b.replacement.templates[b.classes.cls[clusters[c].members[0]]];
    for (int f : clusters[c].members)
      corr_corners[f] = corresponding_corners(raw_corners[f], shift_in_cluster(f));
  }
  evaluator = std::make_unique<IncrementalEvaluator>(structure, b.options.metrics);
}

int MergeState::Impl::shift_in_cluster(int f) const {
  return mod(chosen[f] - chosen[clusters[cluster_of[f]].members[0]], sides(f));
}

const Metrics& MergeState::Impl::current_metrics() {
  if (!metrics) metrics = evaluator->metrics();
  return *metrics;
}

void MergeState::Impl::save_face(Undo& u, int f) {
  u.chosen.try_emplace(f, chosen[f]);
  u.cluster_of.try_emplace(f, cluster_of[f]);
}

void MergeState::Impl::save_cluster(Undo& u, int c) {
  if (c < static_cast<int>(u.cluster_count)) u.clusters.try_emplace(c, clusters[c]);
}

void MergeState::Impl::save_element(Undo& u, int f) {
  if (u.elements.count(f)) return;
  u.elements.emplace(f, structure.elements[f]);
  u.placement.emplace(f, placement[f]);
  u.corr_corners.emplace(f, corr_corners[f]);
  u.stamp.emplace(f, stamp[f]);
  for (int k : evaluator->contacts_of(f))
    u.contact_faces.try_emplace(k, structure.contacts[k].face);
}

void MergeState::Impl::restore(Undo& u) {
  for (auto& [e, v] : u.edges) {
    angles.theta_deg[e] = v.first;
    angles.label[e] = v.second;
  }
  angles.unclustered_edges = u.unclustered;
  for (auto& [f, p] : u.planes) planes[f] = std::move(p);
  for (auto& [f, c] : u.raw_corners) raw_corners[f] = std::move(c);
  for (auto& [f, c] : u.corr_corners) corr_corners[f] = std::move(c);
  for (auto& [f, s] : u.chosen) chosen[f] = s;
  for (auto& [f, p] : u.polygon) {
    polygons.cluster[f] = p.cluster;
    polygons.shift[f] = p.shift;
    polygons.equivalent_shifts[f] = std::move(p.shifts);
  }
  for (auto& [f, c] : u.cluster_of) cluster_of[f] = c;
  // Clusters: drop the keys of the current versions, restore the old ones.
  for (std::size_t c = u.cluster_count; c < clusters.size(); ++c)
    if (clusters[c].alive) cluster_by_key.erase(clusters[c].key);
  for (auto& [c, old] : u.clusters)
    if (clusters[c].alive) cluster_by_key.erase(clusters[c].key);
  clusters.resize(u.cluster_count);
  for (auto& [c, old] : u.clusters) {
    clusters[c] = std::move(old);
    if (clusters[c].alive) cluster_by_key[clusters[c].key] = c;
  }
  alive = u.alive;
  for (auto& [f, p] : u.placement) placement[f] = p;
  for (auto& [f, e] : u.elements) structure.elements[f] = std::move(e);
  for (auto& [k, faces] : u.contact_faces) structure.contacts[k].face = faces;
  for (auto& [f, s] : u.stamp) stamp[f] = s;
  if (!u.evaluation.empty()) evaluator->revert(std::move(u.evaluation));
  metrics = std::move(u.metrics);
}

void MergeState::Impl::rebuild_cluster(Undo& u, int c) {
  Cluster& cl = clusters[c];
  for (int f : cl.members) {
    save_element(u, f);
    corr_corners[f] = corresponding_corners(raw_corners[f], shift_in_cluster(f));
  }
  cl.tmpl = class_template(corr_corners, cl.members);
  parallel_for_each_index(cl.members.size(), [&](std::size_t i) {
    const int f = cl.members[i];
    placement[f] = best_rigid_transform(cl.tmpl.corners, corr_corners[f]);
    structure.elements[f] = placed_element(cl.tmpl, placement[f], shift_in_cluster(f), f);
  });
}

MergeState::MergeState(const BuildResult& build, const MergeOptions& options)
    : impl_(std::make_unique<Impl>(build, options)) {}
MergeState::~MergeState() = default;

int MergeState::template_count() const { return impl_->alive; }

std::vector<int> MergeState::clusters() const {
  std::vector<int> out;
  for (int c = 0; c < static_cast<int>(impl_->clusters.size()); ++c)
    if (impl_->clusters[c].alive) out.push_back(c);
  return out;
}

const std::vector<int>& MergeState::members(int cluster) const {
  return impl_->clusters.at(cluster).members;
}

std::vector<int> MergeState::side_costs(int cluster) const {
  return impl_->all_side_costs().at(cluster);
}

std::vector<int> MergeState::modification_candidates(int m) const {
  const auto costs = impl_->all_side_costs();
  std::vector<std::tuple<int, int, int>> order;  // cost, size, id
  for (int c : clusters())
    order.emplace_back(std::accumulate(costs[c].begin(), costs[c].end(), 0),
                       static_cast<int>(impl_->clusters[c].members.size()), c);
  std::sort(order.begin(), order.end());
  std::vector<int> out;
  for (const auto& [cost, size, c] : order) {
    if (static_cast<int>(out.size()) >= m) break;
    out.push_back(c);
  }
  return out;
}

std::vector<MergeCandidate> MergeState::target_candidates(int modify, int n) const {
  return impl_->targets(modify, n);
}

MergeRejection MergeState::try_merge(const MergeCandidate& candidate, bool check_eq3) {
  return impl_->apply(candidate, check_eq3);
}

void MergeState::undo_last() {
  if (!impl_->last) throw std::logic_error("merge: nothing to undo");
  Impl::Undo u = std::move(*impl_->last);
  impl_->last.reset();
  impl_->restore(u);
  ++impl_->state_version;
}

const Metrics& MergeState::metrics() { return impl_->current_metrics(); }
const PolygonClusters& MergeState::polygons() const { return impl_->polygons; }
const Structure& MergeState::structure() const { return impl_->structure; }
const AugmentedAngles& MergeState::angles() const { return impl_->angles; }
const std::vector<ElementPlanes>& MergeState::planes() const { return impl_->planes; }
const Template& MergeState::cluster_template(int cluster) const {
  return impl_->clusters.at(cluster).tmpl;
}
const RigidTransform& MergeState::placement(int element) const {
  return impl_->placement.at(element);
}
int MergeState::cluster_of(int element) const { return impl_->cluster_of.at(element); }
std::size_t MergeState::contacts_evaluated() const {
  return impl_->evaluator->contacts_evaluated();
}

}  // namespace voussoir
