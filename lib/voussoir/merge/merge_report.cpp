#include "voussoir/merge/merge_report.h"

#include <fmt/format.h>

#include <cmath>
#include <limits>
#include <nlohmann/json.hpp>

#include "voussoir/io/atomic_file.h"
#include "voussoir/io/detail/json_value.h"
#include "voussoir/metrics/detail/error_json.h"

namespace voussoir {

namespace {

using nlohmann::ordered_json;

/// K_S, the six errors and Eq. 3 of one state of the merge.
ordered_json state_json(int templates, const ErrorSummary& errors) {
  ordered_json j;
  j["K_S"] = templates;
  j.update(detail::error_json(errors));
  return j;
}

}  // namespace

std::string merge_to_json(const MergeResult& r, const MergeOptions& o, const Metrics& after) {
  const Thresholds& t = after.thresholds;
  ordered_json params;
  params["modify_candidates"] = o.modify_candidates;
  params["target_candidates"] = o.target_candidates;
  params["change_boundary_sides"] = o.change_boundary_sides;
  params["merge_polygon_clusters"] = o.merge_polygon_clusters;
  params["join_by_shape"] = o.join_by_shape;
  params["shape_candidates"] = o.shape_candidates;
  params["target_templates"] = o.target_templates;
  params["time_budget_seconds"] = detail::finite_or_null(o.time_budget_seconds);
  params["trial_budget"] = o.trial_budget < std::numeric_limits<int>::max()
                               ? ordered_json(o.trial_budget)
                               : ordered_json(nullptr);
  params["require_stand"] = o.keeps_standing ? ordered_json(o.stand_requirement) : nullptr;
  params["definition"] = std::string(to_string(after.definition));
  params["thresholds"] = detail::thresholds_json(t);
  ordered_json j;
  j["parameters"] = std::move(params);
  j["before"] = state_json(r.templates_before, r.metrics_before.errors);
  if (r.before_joins) {  // where the paper's rule ends, before the joins by shape
    j["before_joins"] = state_json(r.before_joins->templates, r.before_joins->metrics.errors);
    j["before_joins"]["K_F"] = r.before_joins->polygon_clusters;
  }
  j["after"] = state_json(r.templates_after, after.errors);
  const MergeStats& s = r.stats;
  j["stats"] = {{"trials", s.trials},
                {"accepted", s.accepted},
                {"rejected",
                 {{"labels", s.rejected_labels},
                  {"no_decrease", s.rejected_no_decrease},
                  {"eq3", s.rejected_eq3},
                  {"does_not_stand", s.rejected_unstable}}},
                {"skipped_known_failures", s.skipped_known_failures},
                {"shape_joins", s.shape_joins},
                {"contacts_evaluated", s.contacts_evaluated},
                {"seconds", s.seconds}};
  j["K_F"] = {{"before", r.polygon_clusters_before}, {"after", r.polygon_clusters_after}};
  j["stopped_by_budget"] = r.stopped_by_budget;
  j["started_invalid"] = r.started_invalid;
  j["target_reached"] = r.target_reached;
  j["refined_from"] =
      r.refined_from ? state_json(static_cast<int>(r.metrics_before.element_count), *r.refined_from)
                     : ordered_json(nullptr);
  ordered_json steps = ordered_json::array();
  for (const MergeStep& step : r.steps) {
    ordered_json e = state_json(step.templates, step.errors);
    e["modified_class_size"] = step.modified_class_size;
    e["kind"] = step.by_shape ? "shape" : "angles";
    e["seconds"] = step.seconds;
    steps.push_back(std::move(e));
  }
  j["steps"] = std::move(steps);
  return j.dump(1) + "\n";
}

std::string merge_summary_table(const MergeResult& r, const Metrics& after) {
  const MergeStats& s = r.stats;
  const Metrics& before = r.metrics_before;
  const Thresholds& t = after.thresholds;
  std::string out =
      fmt::format("merge: K_S {} -> {}, {} merge{} accepted of {} tried, {:.3f} s{}\n",
                  r.templates_before, r.templates_after, s.accepted, s.accepted == 1 ? "" : "s",
                  s.trials, s.seconds, r.stopped_by_budget ? " (stopped by the budget)" : "");
  if (s.rejected_unstable > 0)
    out += fmt::format("  {} merge{} kept Eq. 3 but left M' that does not stand as required\n",
                       s.rejected_unstable, s.rejected_unstable == 1 ? "" : "s");
  if (r.polygon_clusters_after != r.polygon_clusters_before)
    out += fmt::format("  K_F {} -> {} (clusters of different polygon clusters merged)\n",
                       r.polygon_clusters_before, r.polygon_clusters_after);
  if (!r.target_reached)
    out += fmt::format(
        "  the target template count was not reached: {}\n",
        r.stopped_by_budget ? "the budget ran out" : "no join left gives valid elements");
  if (r.before_joins)
    out += fmt::format(
        "  the angle merges (the paper's rule) reached K_S {}; then {} join{} by shape while Eq. 3 "
        "holds (--no-join-shapes stops before them; see docs/merge.md)\n",
        r.before_joins->templates, s.shape_joins, s.shape_joins == 1 ? "" : "s");
  else if (s.shape_joins > 0)
    out += fmt::format(
        "  {} of the merges joined classes by shape{} (fixed-count mode; see docs/merge.md)\n",
        s.shape_joins, r.refined_from ? ", refining the build's classes from one per element" : "");
  if (r.started_invalid)
    out +=
        "  M' broke Eq. 3 before merging, so no merge can keep it: nothing was tried that needs "
        "Eq. 3\n"
        "  (raise K_E / K_D, or use stricter polygon clusters, then merge)\n";
  out += fmt::format(
      "  rejected: {} by the angle labels (Eq. 1, Eq. 2, boundary sides, conflicts), {} K_S would "
      "not decrease, "
      "{} Eq. 3; {} known failure{} not retried; {} contacts evaluated\n",
      s.rejected_labels, s.rejected_no_decrease, s.rejected_eq3, s.skipped_known_failures,
      s.skipped_known_failures == 1 ? "" : "s", s.contacts_evaluated);
  auto verdict = [](bool a, bool b) { return a && b ? "pass" : "FAIL"; };
  out += fmt::format("  {:<16} {:>12} {:>12}   {:>12} {:>12}   {:>16}   {}\n",
                     fmt::format("{} metrics", to_string(after.definition)), "before avg", "max",
                     "after avg", "max", "threshold avg/max", "Eq. 3");
  auto row = [&](const std::string& name, double ba, double bm, double aa, double am, double ta,
                 double tm, bool bpa, bool bpm, bool apa, bool apm) {
    out += fmt::format("  {:<16} {:>12.6g} {:>12.6g}   {:>12.6g} {:>12.6g}   {:>16}   {} -> {}\n",
                       name, ba, bm, aa, am, fmt::format("{:g} / {:g}", ta, tm), verdict(bpa, bpm),
                       verdict(apa, apm));
  };
  for (const ErrorQuantity& q : kErrorQuantities) {
    const ErrorDefinition &avg = error_definition(q.average), &max = error_definition(q.largest);
    row(fmt::format("{} ({})", q.name, q.unit), before.errors.*avg.value, before.errors.*max.value,
        after.errors.*avg.value, after.errors.*max.value, t.*avg.threshold, t.*max.threshold,
        before.pass.*avg.pass, before.pass.*max.pass, after.pass.*avg.pass, after.pass.*max.pass);
  }
  auto eq3 = [](const Metrics& m) { return m.pass.all() ? "satisfied" : "NOT satisfied"; };
  out += fmt::format("  Eq. 3: {} -> {}\n", eq3(before), eq3(after));
  return out;
}

void write_merge_report(const std::filesystem::path& dir, const MergeResult& result,
                        const MergeOptions& options, const Metrics& after) {
  write_file_atomically(dir / "merge.json", merge_to_json(result, options, after));
}

}  // namespace voussoir
