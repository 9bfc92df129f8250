// The options of the cluster merge (§5.2), shared by `voussoir build --merge` and
// `voussoir optimize-angles`.
#pragma once

#include <CLI/CLI.hpp>

#include <string>

#include "commands.h"
#include "voussoir/io/input_error.h"
#include "voussoir/merge/merge_by_shape.h"
#include "voussoir/merge/merge_clusters.h"

namespace voussoir::cli {

/// Registers the merge options on `cmd`, in their own group of the help, storing into
/// `options` (which must outlive parsing):
///   --modify-candidates M   m, the clusters to modify tried per round (default 10, 0 = all)
///   --target-candidates N   n, the targets tried per cluster to modify (default 10, 0 = all)
///   --exhaustive            m = n = 0 (excludes the two above)
///   --target-templates K    fixed-count mode: exactly K templates (docs/merge.md)
///   --fixed-boundary        keep boundary sides at 90° (change_boundary_sides = false)
///   --merge-polygons        also merge across polygon clusters with the same edge IDs
///   --join-shapes           then join classes by shape while Eq. 3 holds (the default)
///   --no-join-shapes        the paper's rule: no joins by shape
///   --shape-candidates N    pairs evaluated exactly per join by shape (default 10, 0 = all)
///   --time-budget SECONDS   stop after this long (the structure is valid at every stop)
///   --trial-budget N        stop after N merge trials (the same result on every machine)
/// With `needs` (e.g. build's --merge flag), each of them requires that option.
inline void add_merge_options(CLI::App& cmd, MergeOptions& options, const std::string& group,
                              CLI::Option* needs = nullptr) {
  std::vector<CLI::Option*> added;
  CLI::Option* m =
      cmd.add_option("--modify-candidates", options.modify_candidates,
                     "m: how many clusters to modify are tried per round, the cheapest on the "
                     "contact sharing graph (default 10; 0 = all)")
          ->check(whole_number_at_least(0, ">= 0 (0 = all)"));
  CLI::Option* n =
      cmd.add_option("--target-candidates", options.target_candidates,
                     "n: how many target clusters are tried for each cluster to modify, the "
                     "closest first (default 10; 0 = all)")
          ->check(whole_number_at_least(0, ">= 0 (0 = all)"));
  CLI::Option* exhaustive = cmd.add_flag_callback(
      "--exhaustive",
      [&options] {
        options.modify_candidates = 0;
        options.target_candidates = 0;
      },
      "try every cluster to modify and every target (m = n = 0; slow on large meshes)");
  exhaustive->excludes(m)->excludes(n);
  added = {m, n, exhaustive};
  added.push_back(
      cmd.add_option(
             "--target-templates", options.target_templates,
             "fixed-count mode (Fig. 15): exactly K templates, any K from the number of "
             "polygon side counts to N. After the merges that keep Eq. 3, merge angles past "
             "the thresholds, then join classes by shape, the lowest errors first; a K above "
             "the build's K_S refines its classes by shape")
          ->type_name("K")
          ->check(whole_number_at_least(1, ">= 1")));
  added.push_back(cmd.add_flag_callback(
      "--fixed-boundary", [&options] { options.change_boundary_sides = false; },
      "keep the boundary side faces at 90° (default: they may take any augmented angle)"));
  added.push_back(cmd.add_flag_callback(
      "--merge-polygons", [&options] { options.merge_polygon_clusters = true; },
      "beyond the paper: also merge clusters whose polygons have the same edge-cluster IDs but "
      "different fan diagonals (different polygon clusters), when Eq. 3 allows; K_F can drop"));
  CLI::Option* join = cmd.add_flag_callback(
      "--join-shapes", [&options] { options.join_by_shape = true; },
      "after the angle merges, join element classes by shape (one template averaged over "
      "both) while Eq. 3 holds, the lowest errors first (the default; beyond the paper)");
  added.push_back(join);
  added.push_back(cmd.add_flag_callback(
                         "--no-join-shapes", [&options] { options.join_by_shape = false; },
                         "the paper's merge rule: angle merges only, no joins by shape (to "
                         "reproduce Table 1)")
                      ->excludes(join));
  added.push_back(
      cmd.add_option("--shape-candidates", options.shape_candidates,
                     "joins by shape: how many of the pairs of classes closest in shape are "
                     "evaluated exactly per join (default 10; 0 = all, quadratic in K_S)")
          ->check(whole_number_at_least(0, ">= 0 (0 = all)")));
  added.push_back(
      cmd.add_option("--time-budget", options.time_budget_seconds,
                     "stop merging after this many seconds (default: no limit); the result is "
                     "valid at every stop")
          ->type_name("SECONDS")
          ->check(positive_number()));
  added.push_back(
      cmd.add_option("--trial-budget", options.trial_budget,
                     "stop merging after this many merge trials (default: no limit); unlike "
                     "--time-budget, the result is the same on every machine")
          ->type_name("N")
          ->check(whole_number_at_least(1, ">= 1")));
  m->type_name("M");
  n->type_name("N");
  for (CLI::Option* o : added) {
    o->group(group);
    if (needs) o->needs(needs);
  }
}

/// Refuses, as --target-templates bad input, a fixed template count that no structure on
/// this base mesh has (check_target_templates); nothing when the mode is off.
inline void check_target_templates_option(const PolyMesh& base_mesh, const MergeOptions& options) {
  if (options.target_templates == 0) return;
  try {
    check_target_templates(base_mesh, options.target_templates);
  } catch (const std::invalid_argument& e) {
    throw InputError("--target-templates", 0, e.what());
  }
}

}  // namespace voussoir::cli
