// Optimising the augmented angles (§5.2 of the paper): merge element clusters on the contact
// sharing graph, so that fewer templates are needed, while the structure stays seamless and
// buildable (Eq. 1, 2 and 3 under the exact metrics).
#pragma once

#include <cstddef>
#include <functional>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "voussoir/build/build.h"
#include "voussoir/metrics/metrics.h"
#include "voussoir/progress.h"

namespace voussoir {

/// How merge_clusters() merges: the candidates tried per round, the rules and the budgets.
struct MergeOptions {
  /// m: how many clusters to modify are tried per round (those with the lowest cost on the
  /// contact sharing graph that have a feasible target). 0: all of them.
  int modify_candidates = 10;
  /// n: how many target clusters are tried for each cluster to modify (those needing the
  /// fewest changed augmented angles, then the smallest change). 0: all of them.
  int target_candidates = 10;
  /// Let boundary side faces (which touch no other element) take any augmented angle of the
  /// discrete set, not only 90°. Eq. 1 and 2 do not constrain them.
  bool change_boundary_sides = true;
  /// Beyond the paper: also merge clusters of different polygon clusters whose polygons have
  /// the same edge-cluster IDs (the same polygon up to its fan diagonals), so that their
  /// instances share one template averaged over both shapes. Eq. 3 decides, as for every
  /// merge; K_F can then drop too.
  bool merge_polygon_clusters = false;
  /// Beyond the paper: after the angle merges, join classes by shape (merge_by_shape) while
  /// Eq. 3 holds, the lowest errors first. The labels then no longer decide the classes.
  bool join_by_shape = false;
  /// Joins by shape: how many of the pairs closest in shape are evaluated exactly per join
  /// (merge_by_shape's candidates; 0: all pairs, quadratic in K_S).
  int shape_candidates = 10;
  /// Fixed-count mode (the paper's Fig. 15) when > 0: exactly this many templates, any count
  /// from the number of polygon side counts to N. After the merges that keep Eq. 3, keep
  /// merging angles past the thresholds, each step taking the merge whose errors (the largest
  /// ratio of an error to its threshold) are lowest; when no angle merge is left, join
  /// classes by shape (merge_by_shape). Above the build's K_S, its classes are refined by
  /// shape instead.
  int target_templates = 0;
  /// Stop after this many seconds (the structure is valid at every stop). Where it is
  /// reached the result depends on the machine's speed; trial_budget does not.
  double time_budget_seconds = std::numeric_limits<double>::infinity();
  /// Stop after this many merge trials (MergeStats::trials): a budget whose result is the
  /// same on every machine.
  int trial_budget = std::numeric_limits<int>::max();
  /// Beyond the paper: when set, a merge (or join by shape) is kept only if the merged M'
  /// passes it too, after Eq. 3 (e.g. that it stands: analysis/requirement.h). Called with
  /// M' as it would be; empty: no such check.
  std::function<bool(const Structure&)> keeps_standing = {};
  /// What keeps_standing asks, in words (merge.json's require_stand).
  std::string stand_requirement = {};
};

/// Why a merge trial did not go through.
enum class MergeRejection {
  kNone,              ///< accepted
  kNotRepresentable,  ///< a target angle has no exact Eq. 1 pair on some instance's edge
  kViolatesEq2,       ///< some changed angle would break Eq. 2
  kBoundaryFixed,     ///< a boundary side would change, and boundary sides are fixed
  kConflict,          ///< two instances ask for different angles on one edge
  kNoDecrease,        ///< K_S would not decrease (the changes split other clusters), or would drop
                      ///< below the fixed-count target
  kViolatesEq3,       ///< the merged structure breaks Eq. 3
  kInvalidElement,    ///< a changed element or template is not a valid convex element
  kKnownFailure,      ///< not tried again: it broke Eq. 3 and nothing it touches changed since
  kUnstable,          ///< the merged M' fails MergeOptions::keeps_standing
};

/// "accepted", "not representable", "Eq. 2", ...
std::string_view to_string(MergeRejection r);

/// Counts of what the merge loop did.
struct MergeStats {
  int trials = 0;  ///< merges tried (each checked for Eq. 1, 2, K_S and, if those pass, Eq. 3)
  /// Merges accepted.
  int accepted = 0;
  int rejected_labels = 0;  ///< not representable, Eq. 2, boundary fixed or conflicting
  /// Merges rejected because K_S would not decrease (MergeRejection::kNoDecrease).
  int rejected_no_decrease = 0;
  /// Merges rejected because M' would break Eq. 3.
  int rejected_eq3 = 0;
  int rejected_unstable = 0;  ///< kept Eq. 3 but failed MergeOptions::keeps_standing
  int skipped_known_failures =
      0;  ///< trials not repeated: they failed Eq. 3 and nothing they touch changed
  std::size_t contacts_evaluated = 0;  ///< contact evaluations by the exact evaluator
  /// Of the accepted merges, the joins by shape (fixed-count mode), and the contact
  /// evaluations they made.
  ///@{
  int shape_joins = 0;
  std::size_t contacts_evaluated_by_shape = 0;
  ///@}
  /// Wall-clock time of the merge.
  double seconds = 0;
};

/// The state after one accepted merge.
struct MergeStep {
  int templates = 0;  ///< K_S after the merge
  /// Members of the modified cluster.
  int modified_class_size = 0;
  /// The errors of M' after the merge.
  ErrorSummary errors;
  double seconds = 0;  ///< since the merge loop started
  /// A join of two classes by shape (merge_by_shape), not a change of augmented angles.
  bool by_shape = false;
};

/// The structure after the angle merges of §5.2, before any join by shape: the paper's rule.
struct AngleMerged {
  int templates = 0;         ///< K_S
  int polygon_clusters = 0;  ///< K_F
  Metrics metrics;           ///< of replaced
  Structure replaced;        ///< M'
  double seconds = 0;        ///< since the merge started
};

/// What merge_clusters() did: K_S and K_F before and after, the steps and the counts.
struct MergeResult {
  /// K_S before and after the merge.
  ///@{
  int templates_before = 0;
  int templates_after = 0;
  ///@}
  /// K_F before and after the merge.
  ///@{
  int polygon_clusters_before = 0;  ///< K_F
  int polygon_clusters_after = 0;
  ///@}
  /// The metrics of M' before the merge.
  Metrics metrics_before;
  /// What the merge loop did.
  MergeStats stats;
  /// The accepted merges, in order.
  std::vector<MergeStep> steps;
  bool stopped_by_budget = false;  ///< the time or the trial budget ran out
  /// M' broke Eq. 3 before merging, so no merge could keep it and none was tried (except in
  /// the fixed-count mode's second phase).
  bool started_invalid = false;
  /// Fixed-count mode with a target above the build's K_S: the build's classes were refined,
  /// from one template per element joined by shape within them; these are that start's
  /// errors (K_S = N).
  std::optional<ErrorSummary> refined_from;
  /// Fixed-count mode: false when the target count was not reached (a budget ran out, or no
  /// join left gives valid elements).
  bool target_reached = true;
  /// With join_by_shape: where the paper's rule ends, so that one merge gives both results.
  std::optional<AngleMerged> before_joins;
};

/// Runs the cluster merge of §5.2 on a build and updates it in place: angles, planes, M,
/// classes, templates, M' and its metrics then describe the merged structure (as if
/// build_shell had produced them from the final augmented angles). Each round builds the
/// contact sharing graph, picks the m cheapest clusters to modify and for each the n closest
/// targets in the same polygon cluster, and applies the first valid merge: every changed
/// angle keeps Eq. 1 exactly and Eq. 2, K_S strictly decreases, and Eq. 3 holds under
/// build.options.metrics (evaluated exactly, incrementally: only contacts whose elements
/// changed). Invalid merges are undone exactly. Ends when a round finds no valid merge.
MergeResult merge_clusters(BuildResult& build, const MergeOptions& options = {},
                           Progress* progress = nullptr);

/// One proposed merge: change the clusters `modify`'s augmented angles to those of `target`,
/// whose side (k + rotation) mod L corresponds to `modify`'s side k (sides in the order of
/// each cluster's polygon reference).
struct MergeCandidate {
  /// Cluster ids of the current state.
  ///@{
  int modify = -1, target = -1;
  ///@}
  /// Side k of `modify` corresponds to side (k + rotation) mod L of `target`.
  int rotation = 0;
  int changed_sides = 0;        ///< sides whose angle changes
  double angle_change_deg = 0;  ///< total change of those angles (nominal values)
  /// How Eq. 1 is kept: false changes only the facing sides of the instances' neighbours
  /// (a neighbour cluster may split); true propagates each change through its connected
  /// subgraph of the contact sharing graph, changing every template there as a whole.
  bool propagate = false;
};

/// The merge loop's state, exposed for tests and experiments: the structure M' with its
/// clusters, kept up to date incrementally (templates of changed clusters only, contacts of
/// changed elements only). Cluster ids are stable until the cluster empties.
class MergeState {
 public:
  /// Takes the build's base mesh, clusters, angles and M' as the starting point.
  MergeState(const BuildResult& build, const MergeOptions& options = {});
  ~MergeState();
  MergeState(const MergeState&) = delete;
  MergeState& operator=(const MergeState&) = delete;

  /// K_S.
  int template_count() const;
  /// Ids of the non-empty clusters, ascending.
  std::vector<int> clusters() const;
  /// Members (base faces) of a cluster, ascending.
  const std::vector<int>& members(int cluster) const;
  /// Cost of modifying each side of a cluster on the contact sharing graph: h - 1 for a side
  /// in a connected subgraph of h nodes; the cluster's cost is their sum.
  std::vector<int> side_costs(int cluster) const;
  /// The m clusters with the lowest cost (ties: fewer members, then lower id).
  std::vector<int> modification_candidates(int m) const;
  /// Up to n targets for `modify` in its polygon cluster (or, with merge_polygon_clusters, in
  /// any polygon cluster with the same edge-cluster IDs), each under its best rotation,
  /// ordered by fewest changed sides then smallest angle change; only targets whose angles
  /// every instance of `modify` can take (Eq. 1 pair exists, Eq. 2 holds).
  std::vector<MergeCandidate> target_candidates(int modify, int n) const;

  /// Applies a merge. With check_eq3, a merge that breaks Eq. 3 is undone; merges that fail
  /// the label checks or do not decrease K_S are always undone. Returns kNone if applied.
  MergeRejection try_merge(const MergeCandidate& candidate, bool check_eq3 = true);
  /// Undoes the last applied merge (only the last one).
  void undo_last();

  /// The metrics of the current M' (exactly evaluate(structure())).
  const Metrics& metrics();
  /// The current M' (elements in base-face order).
  const Structure& structure() const;
  /// The current augmented angles.
  const AugmentedAngles& angles() const;
  /// The current polygon clusters (they change only when merging polygon clusters).
  const PolygonClusters& polygons() const;
  /// The current element planes (structure M).
  const std::vector<ElementPlanes>& planes() const;
  /// The current template of a cluster and the placement of an element's template.
  ///@{
  const Template& cluster_template(int cluster) const;
  const RigidTransform& placement(int element) const;
  ///@}
  /// The current cluster of an element.
  int cluster_of(int element) const;
  /// Contact evaluations done so far by the incremental evaluator.
  std::size_t contacts_evaluated() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace voussoir
