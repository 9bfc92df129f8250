#include "voussoir/merge/merge_clusters.h"

#include <fmt/format.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cstdint>
#include <functional>
#include <map>
#include <numeric>
#include <optional>
#include <set>
#include <stdexcept>
#include <tuple>

#include "voussoir/merge/merge_by_shape.h"
#include "voussoir/mesh/disjoint_sets.h"
#include "voussoir/metrics/incremental.h"
#include "voussoir/metrics/report.h"
#include "voussoir/parallel.h"

namespace voussoir {

std::string_view to_string(MergeRejection r) {
  switch (r) {
    case MergeRejection::kNone:
      return "accepted";
    case MergeRejection::kNotRepresentable:
      return "not representable";
    case MergeRejection::kViolatesEq2:
      return "Eq. 2";
    case MergeRejection::kBoundaryFixed:
      return "boundary fixed";
    case MergeRejection::kConflict:
      return "conflict";
    case MergeRejection::kNoDecrease:
      return "K_S does not decrease";
    case MergeRejection::kViolatesEq3:
      return "Eq. 3";
    case MergeRejection::kInvalidElement:
      return "invalid element";
    case MergeRejection::kKnownFailure:
      return "known failure";
    case MergeRejection::kUnstable:
      return "does not stand";
  }
  return "?";
}

namespace {

double error_score(const Metrics& m) { return largest_threshold_ratio(m.errors, m.thresholds); }

MergeStep step_of(const Metrics& m, int templates, int modified_size, double seconds) {
  return {templates, modified_size, m.errors, seconds};
}

/// Polygon clusters renumbered 0 .. K_F-1 in order of first appearance, empty ones dropped.
/// Each keeps its reference face, the polygon its members' shifts refer to (re-expressing
/// them relative to another face could change which of a symmetric polygon's equivalent
/// shifts gives the smallest label sequence, and so the element classes).
PolygonClusters compact_polygon_clusters(const PolygonClusters& p) {
  const int nf = static_cast<int>(p.cluster.size());
  PolygonClusters out = p;
  out.reference.clear();
  out.count = 0;
  std::map<int, int> renumber;
  for (int f = 0; f < nf; ++f) {
    auto [it, inserted] = renumber.emplace(p.cluster[f], out.count);
    if (inserted) {
      out.reference.push_back(p.reference[p.cluster[f]]);
      ++out.count;
    }
    out.cluster[f] = it->second;
  }
  return out;
}

void check_merge_options(const MergeOptions& options) {
  if (options.modify_candidates < 0 || options.target_candidates < 0 ||
      options.shape_candidates < 0)
    throw std::invalid_argument(
        "merge: m, n and the shape candidates must be at least 1 (or 0 for all)");
  if (options.target_templates < 0)
    throw std::invalid_argument("merge: the target template count must be positive");
  if (!(options.time_budget_seconds > 0))
    throw std::invalid_argument("merge: the time budget must be positive");
  if (options.trial_budget < 1)
    throw std::invalid_argument("merge: the trial budget must be positive");
}

/// The merge loop of merge_clusters(): the state, the counts, the budgets and the two phases
/// (merges that keep Eq. 3, then the fixed-count mode).
class MergeLoop {
 public:
  MergeLoop(const BuildResult& build, const MergeOptions& options, Progress* progress)
      : options_(options),
        progress_(progress),
        start_(std::chrono::steady_clock::now()),
        state_(build, options) {
    result_.templates_before = state_.template_count();
    result_.polygon_clusters_before = build.polygons.count;
    result_.metrics_before = state_.metrics();
    evaluated_before_ = state_.contacts_evaluated();
  }

  /// Runs the phases, then describes the merged structure in `build`: the merges that keep
  /// Eq. 3, then in fixed-count mode angle merges past the thresholds and joins by shape down
  /// to the target; a target above the build's K_S refines its classes by shape instead.
  MergeResult run(BuildResult& build) {
    const bool refine = options_.target_templates > state_.template_count();
    if (!refine) {
      keep_eq3_phase();
      fixed_count_phase();
      report(options_.target_templates > 0 ? "merge (fixed count)" : "merge", true);
    }
    update_build(build);
    const bool fixed_count = options_.target_templates > 0;
    if (!result_.stopped_by_budget && fixed_count &&
        build.classes.size() != options_.target_templates)
      shape_phase(build, refine, false);
    if (!fixed_count && options_.join_by_shape)
      result_.before_joins =
          AngleMerged{static_cast<int>(build.classes.size()), build.polygons.count, build.metrics,
                      build.replaced, elapsed()};
    if (!result_.stopped_by_budget && !fixed_count && options_.join_by_shape &&
        !result_.started_invalid)
      shape_phase(build, false, true);
    result_.templates_after = build.classes.size();
    result_.target_reached =
        options_.target_templates == 0 || result_.templates_after == options_.target_templates;
    result_.polygon_clusters_after = build.polygons.count;
    result_.stats.contacts_evaluated =
        state_.contacts_evaluated() - evaluated_before_ + result_.stats.contacts_evaluated_by_shape;
    result_.stats.seconds = elapsed();
    return std::move(result_);
  }

 private:
  double elapsed() const {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  }

  void report(const char* stage, bool final) {
    if (!progress_) return;
    const MergeStats& stats = result_.stats;
    progress_->report(
        {stage, stats.trials, 0,
         fmt::format("K_S {} -> {}, {} accepted of {} tried; {}", result_.templates_before,
                     state_.template_count(), stats.accepted, stats.trials,
                     errors_text(state_.metrics().errors))},
        final);
  }

  void record(int modified_size) {
    ++result_.stats.accepted;
    result_.steps.push_back(
        step_of(state_.metrics(), state_.template_count(), modified_size, elapsed()));
  }

  bool out_of_budget() {
    if (elapsed() < options_.time_budget_seconds && result_.stats.trials < options_.trial_budget)
      return false;
    result_.stopped_by_budget = true;
    return true;
  }

  void count(MergeRejection r) {
    MergeStats& stats = result_.stats;
    switch (r) {
      case MergeRejection::kNone:
        break;
      case MergeRejection::kNoDecrease:
        ++stats.rejected_no_decrease;
        break;
      case MergeRejection::kViolatesEq3:
      case MergeRejection::kInvalidElement:
        ++stats.rejected_eq3;
        break;
      case MergeRejection::kUnstable:
        ++stats.rejected_unstable;
        break;
      case MergeRejection::kKnownFailure:
        ++stats.skipped_known_failures;
        return;
      default:
        ++stats.rejected_labels;
        break;
    }
    ++stats.trials;
  }

  /// Hands `visit` the target lists of the clusters worth modifying, in order (the m cheapest
  /// that have at least one feasible target, each with its n closest targets), each list made
  /// just before it is visited: a round that merges early does not pay for the lists after it.
  /// Stops when `visit` returns true.
  void visit_candidates(const std::function<bool(const std::vector<MergeCandidate>&)>& visit) {
    const int m = options_.modify_candidates > 0 ? options_.modify_candidates
                                                 : std::numeric_limits<int>::max();
    const int n = options_.target_candidates > 0 ? options_.target_candidates
                                                 : std::numeric_limits<int>::max();
    int lists = 0;
    for (int c : state_.modification_candidates(state_.template_count())) {
      if (lists >= m) break;
      const std::vector<MergeCandidate> targets = state_.target_candidates(c, n);
      if (targets.empty()) continue;
      ++lists;
      if (visit(targets)) return;
    }
  }

  /// All of visit_candidates' lists, made before any is tried.
  std::vector<std::vector<MergeCandidate>> candidates() {
    std::vector<std::vector<MergeCandidate>> out;
    visit_candidates([&](const std::vector<MergeCandidate>& targets) {
      out.push_back(targets);
      return false;
    });
    return out;
  }

  bool reached_target() const {
    return options_.target_templates > 0 && state_.template_count() <= options_.target_templates;
  }

  /// state_.try_merge, counted; in fixed-count mode a merge that would leave fewer templates
  /// than the target (one merge can join several clusters) is undone and counted with those
  /// that do not lower K_S as they should.
  MergeRejection try_merge(const MergeCandidate& c, bool check_eq3) {
    MergeRejection r = state_.try_merge(c, check_eq3);
    if (r == MergeRejection::kNone && options_.target_templates > 0 &&
        state_.template_count() < options_.target_templates) {
      state_.undo_last();
      r = MergeRejection::kNoDecrease;
    }
    count(r);
    return r;
  }

  /// One candidate, and if the instances alone would not lower K_S, with the neighbours'
  /// templates changing as a whole. True when it was applied.
  bool try_candidate(MergeCandidate c) {
    const int size = static_cast<int>(state_.members(c.modify).size());
    MergeRejection r = try_merge(c, true);
    if (r == MergeRejection::kNoDecrease || r == MergeRejection::kConflict) {
      c.propagate = true;
      r = try_merge(c, true);
    }
    if (r != MergeRejection::kNone) return false;
    record(size);
    return true;
  }

  /// Merges that keep Eq. 3 (§5.2), until a round finds none. A structure that breaks Eq. 3
  /// before merging cannot keep it: nothing to try (the fixed-count mode still goes on).
  void keep_eq3_phase() {
    result_.started_invalid = !result_.metrics_before.pass.all();
    bool keep_going = !result_.started_invalid && !reached_target();
    while (keep_going && !out_of_budget()) {
      bool merged = false;
      // Failed trials leave the state as it was, so a list made after them is the one that
      // would have been made before.
      visit_candidates([&](const std::vector<MergeCandidate>& targets) {
        for (const MergeCandidate& c : targets)
          if ((merged = try_candidate(c))) break;
        report("merge", false);
        return merged || out_of_budget();
      });
      keep_going = merged && !reached_target();
    }
  }

  /// The candidate (either way of propagating) whose merge has the lowest errors, Eq. 3 aside.
  std::optional<MergeCandidate> best_candidate() {
    std::optional<MergeCandidate> best;
    double best_score = std::numeric_limits<double>::infinity();
    for (const auto& targets : candidates())
      for (MergeCandidate c : targets)
        for (bool propagate : {false, true}) {
          c.propagate = propagate;
          if (try_merge(c, false) != MergeRejection::kNone) continue;
          const double score = error_score(state_.metrics());
          state_.undo_last();
          if (score < best_score) best_score = score, best = c;
        }
    return best;
  }

  /// Fixed-count mode: past the thresholds, the merge with the lowest errors each step.
  void fixed_count_phase() {
    while (options_.target_templates > 0 && state_.template_count() > options_.target_templates &&
           !out_of_budget()) {
      const std::optional<MergeCandidate> best = best_candidate();
      if (!best) break;
      const int size = static_cast<int>(state_.members(best->modify).size());
      if (state_.try_merge(*best, false) != MergeRejection::kNone)
        throw std::logic_error("merge: a merge that was valid a moment ago failed");
      record(size);
      report("merge (fixed count)", false);
    }
  }

  /// Joins by shape (merge_by_shape) until the target: from the build's classes, or from
  /// one class per element within them when `refine`; with `keep_eq3` (join_by_shape) while
  /// Eq. 3 holds. Its steps follow the angle merges'.
  void shape_phase(BuildResult& build, bool refine, bool keep_eq3) {
    ShapeMergeOptions o;
    o.target_templates =
        keep_eq3 ? smallest_template_count(build.base.mesh) : options_.target_templates;
    o.candidates = options_.shape_candidates;
    o.within_classes = refine;
    o.keep_eq3 = keep_eq3;
    o.keeps_standing = options_.keeps_standing;
    const int trials_before = result_.stats.trials;
    o.out_of_budget = [&](int trials) {
      result_.stats.trials = trials_before + trials;
      return out_of_budget();
    };
    const double offset = elapsed();
    const ShapeMergeResult shapes = merge_by_shape(build, o, progress_);
    result_.stats.trials = trials_before + shapes.trials;
    result_.stats.accepted += static_cast<int>(shapes.steps.size());
    result_.stats.rejected_eq3 += shapes.invalid + shapes.rejected_eq3;
    result_.stats.rejected_unstable += shapes.rejected_unstable;
    result_.stats.shape_joins = static_cast<int>(shapes.steps.size());
    result_.stats.contacts_evaluated_by_shape = shapes.contacts_evaluated;
    if (refine) result_.refined_from = shapes.metrics_before.errors;
    for (const ShapeMergeStep& s : shapes.steps)
      result_.steps.push_back({s.templates, s.joined_size, s.errors, offset + s.seconds, true});
  }

  /// The build now describes the merged structure, rebuilt from its angles exactly as
  /// build_shell would. Its metrics are the incremental ones: the tests check, after every
  /// step of long random merge sequences, that they equal evaluate() of this rebuild.
  void update_build(BuildResult& build) {
    const Metrics incremental = state_.metrics();
    build.polygons = compact_polygon_clusters(state_.polygons());
    build.angles = state_.angles();
    build.planes = state_.planes();
    build.seamless = seamless_structure(build.base, build.planes);
    build.classes = cluster_elements(build.base, build.polygons, build.angles);
    build.replacement = replace_by_templates(build.planes, build.classes);
    build.replaced = replaced_structure(build.base, build.replacement, build.classes);
    build.metrics = incremental;
    if (build.classes.size() != state_.template_count())
      throw std::logic_error(
          "merge: the incremental clusters differ from those rebuilt from the angles");
  }

  const MergeOptions& options_;
  Progress* progress_;
  const std::chrono::steady_clock::time_point start_;
  MergeState state_;
  MergeResult result_;
  std::size_t evaluated_before_ = 0;
};

}  // namespace

MergeResult merge_clusters(BuildResult& build, const MergeOptions& options, Progress* progress) {
  check_merge_options(options);
  if (options.target_templates > 0)
    check_target_templates(build.base.mesh, options.target_templates);
  return MergeLoop(build, options, progress).run(build);
}

}  // namespace voussoir
