// Internal: the state of the cluster merge behind MergeState (merge_clusters.h), in parts
// a reader holds at once: the data below; the contact sharing graph and how label changes
// propagate through it (merge_graph.cpp); candidate merges (merge_candidates.cpp); trying a
// merge in its steps, labels, clusters, geometry, Eq. 3 (merge_apply.cpp); the starting
// state and undoing (merge_state.cpp).
#pragma once

#include <array>
#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <tuple>
#include <utility>
#include <vector>

#include "voussoir/merge/merge_clusters.h"
#include "voussoir/metrics/incremental.h"

namespace voussoir::detail {

/// A cluster of elements: its key, members and template.
struct Cluster {
  ElementKey key;
  std::vector<int> members;  ///< ascending; the first is the reference
  Template tmpl;
  bool alive = false;
};

/// a mod n in 0 .. n-1 (n > 0), for a side index shifted around a polygon.
inline int mod(int a, int n) { return ((a % n) + n) % n; }

}  // namespace voussoir::detail

namespace voussoir {

struct MergeState::Impl {
  using Cluster = detail::Cluster;

  BaseMesh base;
  PolygonClusters polygons;                ///< changes when clusters of two polygon clusters merge
  std::vector<std::vector<int>> side_ids;  ///< edge-cluster ID of each side of each face
  /// Of each polygon cluster as built: its reference's symmetries (shifts under which it
  /// matches itself), which stay valid however the members move.
  std::vector<std::vector<int>> polygon_symmetries;
  MergeOptions options;
  AugmentedAngles angles;
  std::vector<ElementPlanes> planes;
  std::vector<std::vector<Vec3>> raw_corners;   ///< element_corners(planes[f])
  std::vector<std::vector<Vec3>> corr_corners;  ///< in the cluster reference's order
  std::vector<int> chosen;  ///< f's vertex corresponding to its polygon reference's vertex 0
  std::vector<int> cluster_of;
  std::vector<Cluster> clusters;
  std::map<ElementKey, int> cluster_by_key;
  int alive = 0;
  std::vector<RigidTransform> placement;
  Structure structure;  ///< M'
  std::unique_ptr<IncrementalEvaluator> evaluator;
  std::optional<Metrics> metrics;
  /// Stamps for remembering failures: version of the last applied merge that changed f.
  std::vector<std::uint64_t> stamp;
  std::uint64_t version = 0;
  struct Failure {
    std::uint64_t version;
    std::vector<int> involved;  ///< elements whose contacts were evaluated
    std::vector<int> modify_members, target_members;
  };
  std::map<std::tuple<ElementKey, ElementKey, int, bool>, Failure> failures;  // by FailureKey
  /// Bumped whenever an applied merge is kept or undone: what the graph cache is valid for.
  std::uint64_t state_version = 0;
  /// The contact sharing graph: node offset[c] + k is side k of cluster c; adjacency through
  /// contacts (repeats allowed).
  struct Graph {
    std::vector<int> offset;
    std::vector<std::vector<int>> adjacent;
    std::uint64_t version = 0;
  };
  mutable std::optional<Graph> graph_cache;

  /// Everything an applied merge changed, to undo it exactly.
  struct Undo {
    std::map<int, std::pair<std::array<double, 2>, std::array<AngleLabel, 2>>> edges;
    int unclustered = 0;
    std::map<int, ElementPlanes> planes;
    std::map<int, std::vector<Vec3>> raw_corners, corr_corners;
    std::map<int, int> chosen, cluster_of;
    struct PolygonState {
      int cluster, shift;
      std::vector<int> shifts;
    };
    std::map<int, PolygonState> polygon;
    std::map<int, Cluster> clusters;
    std::size_t cluster_count = 0;
    int alive = 0;
    std::map<int, RigidTransform> placement;
    std::map<int, Element> elements;
    std::map<int, std::array<int, 2>> contact_faces;
    std::map<int, std::uint64_t> stamp;
    IncrementalEvaluator::Undo evaluation;
    std::optional<Metrics> metrics;
  };
  std::optional<Undo> last;

  /// The build's clusters, angles and M' as the starting state.
  Impl(const BuildResult& b, const MergeOptions& o);

  int sides(int f) const { return static_cast<int>(base.mesh.faces[f].size()); }

  /// f's vertex that corresponds to its cluster reference's vertex 0.
  int shift_in_cluster(int f) const;

  const Metrics& current_metrics();

  // --- the contact sharing graph -------------------------------------------------------

  /// The contact sharing graph of the current clusters (cached until the state changes).
  const Graph& graph() const;

  /// Cost h - 1 of every side of every cluster (indexed [cluster][side], sides in the
  /// polygon reference's order), h the size of the side's connected subgraph.
  std::vector<std::vector<int>> all_side_costs() const;

  /// The side labels to set for a merge: (edge, side of the edge, label).
  using Assignments = std::vector<std::tuple<int, int, AngleLabel>>;

  /// Instances only: every instance of `modify` takes the target's labels; Eq. 1 then gives
  /// each neighbour's facing side the complement.
  Assignments instance_assignments(int modify,
                                   const std::vector<std::pair<int, AngleLabel>>& ch) const;

  /// Templates: the change of each modified side propagates through its connected subgraph
  /// of the contact sharing graph, with alternating sign (each contact keeps its sum), so
  /// that every template in the subgraph changes as a whole and no cluster splits.
  MergeRejection template_assignments(int modify, const std::vector<std::pair<int, AngleLabel>>& ch,
                                      Assignments& out) const;

  // --- candidates ----------------------------------------------------------------------

  /// The side changes a candidate asks for: (side k of modify's key, target label).
  std::vector<std::pair<int, AngleLabel>> changes(int modify, int target, int rotation) const;

  /// Whether every member of `modify` can take the changed labels (label checks only).
  bool feasible(int modify, const std::vector<std::pair<int, AngleLabel>>& ch) const;

  /// The rotations r under which side k of polygon cluster a's reference corresponds to side
  /// k + r of b's: a's symmetries when a == b; when merging polygon clusters is allowed, the
  /// rotations that match the two references' edge-cluster IDs.
  std::vector<int> correspondences(int a, int b) const;

  /// The n best target clusters for `modify`, fewest changed sides and least angle change first.
  std::vector<MergeCandidate> targets(int modify, int n) const;

  // --- applying and undoing ------------------------------------------------------------

  void save_edge(Undo& u, int e) { u.edges.try_emplace(e, angles.theta_deg[e], angles.label[e]); }
  /// save_*: record what is about to change in `u`, once (the first value wins).
  void save_face(Undo& u, int f);
  void save_cluster(Undo& u, int c);
  void save_element(Undo& u, int f);

  /// Restores everything an Undo recorded (the evaluator's cache only if it was updated).
  void restore(Undo& u);

  /// Rebuilds a cluster's template and its members' placements and M' elements.
  void rebuild_cluster(Undo& u, int c);

  /// Throws std::invalid_argument unless the candidate names two live clusters whose polygons
  /// correspond under its rotation.
  void check_candidate(const MergeCandidate& cand) const;

  using FailureKey = std::tuple<ElementKey, ElementKey, int, bool>;

  /// Whether the candidate failed Eq. 3 before and nothing it touched has changed since (a
  /// stale record is dropped).
  bool known_failure(const MergeCandidate& cand, const FailureKey& key);

  /// Step 1, the labels: every instance of `modify` takes the target's angles, and Eq. 1
  /// moves the facing sides of its neighbours (or, propagating, of their whole templates) with
  /// them; instances of another polygon cluster move to the target's.
  MergeRejection assign_labels(const MergeCandidate& cand, const std::vector<int>& members,
                               Undo& u);

  /// Elements whose side labels may have changed (next to a changed edge, or moved to another
  /// polygon cluster), with their new keys and chosen shifts.
  std::vector<std::pair<int, std::pair<ElementKey, int>>> rekeyed_elements(
      const Undo& u, std::set<int>& touched) const;

  /// Whether the new keys lower K_S: more clusters emptied than keys that no live cluster has.
  bool lowers_template_count(
      const std::vector<std::pair<int, std::pair<ElementKey, int>>>& rekeyed) const;

  /// Step 2, the clusters: moves the re-keyed elements to the clusters of their new keys
  /// (made as needed) and retires emptied ones. Returns the clusters whose members or shapes
  /// changed.
  std::set<int> move_to_new_clusters(
      const std::vector<std::pair<int, std::pair<ElementKey, int>>>& rekeyed,
      const std::set<int>& touched, Undo& u);

  /// Step 3, the geometry: partition planes of the changed edges, corners, then the templates
  /// of the changed clusters and the M' elements of all their members, and the facing sides of
  /// their contacts. Returns the changed elements; false when one is not a valid element.
  bool rebuild_geometry(const std::set<int>& changed_clusters, Undo& u,
                        std::vector<int>& changed_elements);

  /// The record of a trial that broke Eq. 3: the members it started from and every element
  /// in contact with a changed one.
  Failure failure_record(const MergeCandidate& cand, const std::vector<int>& members, const Undo& u,
                         const std::vector<int>& changed_elements) const;

  MergeRejection apply(const MergeCandidate& cand, bool check_eq3);
};

}  // namespace voussoir
