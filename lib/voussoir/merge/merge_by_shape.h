// Beyond the paper: element classes joined by shape, so that any template count can be asked
// for (the fixed-count mode below what angle merges reach, and above what the build gives).
#pragma once

#include <functional>
#include <limits>
#include <vector>

#include "voussoir/build/build.h"
#include "voussoir/metrics/metrics.h"
#include "voussoir/progress.h"

namespace voussoir {

/// How merge_by_shape() joins classes of congruent elements: the target count and the rules.
struct ShapeMergeOptions {
  /// Stop when this many templates remain (at least 1).
  int target_templates = 1;
  /// How many of the pairs closest in shape (Ward's criterion on the aligned template
  /// corners) are evaluated exactly each step; the one with the lowest errors is applied.
  /// 0: all pairs.
  int candidates = 10;
  /// false: start from the build's classes and join any two whose polygons have the same
  /// number of sides. true: start from one class per element and join only elements of the
  /// same build class, so that every step refines the build's classes (K_S above the build's).
  bool within_classes = false;
  /// Accept only joins after which Eq. 3 still holds (the lowest errors among those that
  /// keep it), and stop when none of the evaluated joins does: the normal merge's rule.
  bool keep_eq3 = false;
  /// Called before each step with the joins evaluated so far; returning true stops (the
  /// structure is valid at every stop).
  std::function<bool(int trials)> out_of_budget;
  /// When set, a join is applied only if the joined M' passes it too (MergeOptions::
  /// keeps_standing): of the evaluated joins that qualify, the lowest errors first.
  std::function<bool(const Structure&)> keeps_standing;
};

/// One applied join.
struct ShapeMergeStep {
  int templates = 0;        ///< K_S after the join
  int joined_size = 0;      ///< members of the smaller of the two joined classes
  ErrorSummary errors;      ///< of M' after the join
  int pairs_evaluated = 0;  ///< pairs whose join was evaluated exactly this step
  double seconds = 0;       ///< since merge_by_shape started
};

/// What merge_by_shape() did: the joins applied and what the evaluated ones gave.
struct ShapeMergeResult {
  /// K_S at the start.
  int templates_before = 0;
  Metrics metrics_before;  ///< the starting classes' M' (one element per class: within_classes)
  /// The joins applied, in order.
  std::vector<ShapeMergeStep> steps;
  int trials = 0;             ///< joins evaluated exactly, applied or not
  int invalid = 0;            ///< of those, joins whose placed template was not a valid element
  int rejected_eq3 = 0;       ///< of those, joins that broke Eq. 3 (keep_eq3 only)
  int rejected_unstable = 0;  ///< of those, joins that failed keeps_standing
  /// out_of_budget stopped it.
  bool stopped_by_budget = false;
  std::size_t contacts_evaluated = 0;  ///< by the exact evaluator, the start's included
};

/// The smallest template count any join can reach: the number of distinct polygon side
/// counts in the base mesh (a template fits only polygons of its own number of sides).
int smallest_template_count(const PolyMesh& base_mesh);

/// Throws std::invalid_argument, with a message saying why, unless some structure on this
/// base mesh has exactly `target` templates: from smallest_template_count(base) to N.
void check_target_templates(const PolyMesh& base_mesh, int target);

/// Joins element classes of a build until `target_templates` remain, and updates the build in
/// place (classes, templates, placements, M' and its metrics, as replace_by_templates and
/// evaluate would give them). Each step ranks the pairs of classes that may be joined by
/// Ward's criterion on their templates' corners under the best rotation of the polygon
/// correspondence, evaluates the `candidates` closest exactly (the joined class's template is
/// the average of all its aligned members, like every template; only the contacts of its
/// members are evaluated again) and applies the one whose largest error/threshold ratio is
/// lowest. Eq. 1, 2 and 3 are not required: the labels no longer decide the classes. Throws
/// what check_target_templates throws.
ShapeMergeResult merge_by_shape(BuildResult& build, const ShapeMergeOptions& options,
                                Progress* progress = nullptr);

}  // namespace voussoir
