// The cluster merge (§5.2) as files and text: merge.json and a readable before/after summary.
#pragma once

#include <filesystem>
#include <string>

#include "voussoir/merge/merge_clusters.h"
#include "voussoir/metrics/metrics.h"

namespace voussoir {

/// merge.json: the options ("parameters": modify_candidates m and target_candidates n, 0 =
/// all; change_boundary_sides; target_templates, 0 = off; time_budget_seconds, null = none;
/// the metric definition and thresholds), K_S and the six errors with Eq. 3 before
/// (result.metrics_before) and after (`after`, the merged build's metrics), the counts of
/// what the merge loop did (trials, accepted, rejected by reason, known failures skipped,
/// contacts evaluated, seconds), whether the time budget stopped it, and every accepted
/// merge (K_S, errors, Eq. 3, seconds since the start). Doubles in shortest round-trip form.
std::string merge_to_json(const MergeResult& result, const MergeOptions& options,
                          const Metrics& after);

/// A readable summary (several lines, ends with a newline): K_S before -> after, merges
/// accepted of those tried, rejections by reason, contacts evaluated, time, and a table of
/// the six errors before and after with their thresholds and Eq. 3.
std::string merge_summary_table(const MergeResult& result, const Metrics& after);

/// Writes `dir`/merge.json (merge_to_json) atomically, creating `dir` if needed.
void write_merge_report(const std::filesystem::path& dir, const MergeResult& result,
                        const MergeOptions& options, const Metrics& after);

}  // namespace voussoir
