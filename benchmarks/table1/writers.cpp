// voussoir_table1: table1.csv, table1_times.csv, table1.md and table1.json.
#include <sys/utsname.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <ctime>
#include <map>
#include <thread>

#include <tbb/info.h>

#include "table1.h"
#include "voussoir/io/detail/json_value.h"
#include "voussoir/metrics/detail/error_json.h"

namespace voussoir::table1 {

std::string num(double v) {  // shortest round-trip form, empty for NaN
  if (std::isnan(v)) return "";
  return fmt::format("{}", v);
}
std::string num(int v) { return v < 0 ? "" : std::to_string(v); }

std::string fixed(double v, int digits) {
  return std::isnan(v) ? "–" : fmt::format("{:.{}f}", v, digits);
}

std::string secs(double s) {
  if (std::isnan(s)) return "–";
  if (s >= 100) return fmt::format("{:.0f}", s);
  if (s >= 10) return fmt::format("{:.1f}", s);
  if (s >= 0.1) return fmt::format("{:.2f}", s);
  return fmt::format("{:.3f}", s);
}

std::string ratio(double r) {
  if (std::isnan(r) || std::isinf(r)) return "–";
  if (r >= 100) return fmt::format("{:.0f}×", r);
  if (r >= 10) return fmt::format("{:.1f}×", r);
  return fmt::format("{:.2f}×", r);
}

double div(double a, double b) { return b > 0 && !std::isnan(a) ? a / b : kNaN; }

std::string csv_field(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string q = "\"";
  for (char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c);
  return q + "\"";
}

std::string md_cell(std::string s) {  // no pipes or newlines inside a Markdown cell
  for (char& c : s)
    if (c == '|' || c == '\n') c = c == '|' ? '/' : ' ';
  return s;
}

double paper_seconds_mesh(const PaperRow& p) { return p.optim_mesh_min * 60; }
double paper_seconds_angle(const PaperRow& p) { return p.optim_angle_min * 60; }

/// Paper / ours, for the stages a variant runs (theirs-mesh: no mesh optimisation).
double speedup_mesh(const PaperRow& p, const VariantResult& v) {
  return base_variant(v.variant) == "ours" ? div(paper_seconds_mesh(p), v.t_optimize) : kNaN;
}
double speedup_angle(const PaperRow& p, const VariantResult& v) {
  return v.variant == "result" ? kNaN : div(paper_seconds_angle(p), v.t_merge);
}
double paper_total_for(const PaperRow& p, const VariantResult& v) {
  if (base_variant(v.variant) == "ours") return paper_seconds_mesh(p) + paper_seconds_angle(p);
  if (base_variant(v.variant) == "theirs-mesh") return paper_seconds_angle(p);
  return kNaN;
}
double speedup_total(const PaperRow& p, const VariantResult& v) {
  return div(paper_total_for(p, v), v.t_total);
}
double ks_ratio(const PaperRow& p, const VariantResult& v) {
  return v.ks > 0 ? div(v.ks, p.ks) : kNaN;
}
/// K_S at most Table 1's with Eq. 3, and (ours) on a mesh that kept its bounds: a reuse figure
/// bought by leaving the surface does not count.
bool beats_paper(const PaperRow& p, const VariantResult& v) {
  return v.ok() && v.ks > 0 && v.ks <= p.ks && v.rigorous && v.rigorous->eq3 && v.faithful;
}

/// "0.12 / 0.45": mean / max distance in h ("" when unknown).
std::string distance_cell(const FidelityRecord& f) {
  if (!f.known()) return "";
  return fmt::format("{:.2f} / {:.2f}", f.mean_distance, f.max_distance);
}
/// "0.004 / 0.018": mean / worst planarity in h ("" when unknown).
std::string planarity_cell(const FidelityRecord& f) {
  if (std::isnan(f.worst_planarity)) return "";
  return fmt::format("{:.3f} / {:.3f}", f.mean_planarity, f.worst_planarity);
}

// table1.csv holds the results, table1_times.csv the times (and what is derived from them),
// so that two runs can be compared file by file (scripts/compare-outputs).
/// The six error columns under a prefix ("", "upstream_", "paper_"), then its verdict.
std::vector<std::string> error_columns(const std::string& prefix, bool with_verdict) {
  std::vector<std::string> out;
  for (const ErrorDefinition& d : kErrors) out.push_back(prefix + std::string(d.json_key));
  if (with_verdict) out.push_back(prefix + "eq3");
  return out;
}

const std::vector<std::string> kCsvColumns = [] {
  std::vector<std::string> c;
  const auto add = [&c](const std::vector<std::string>& more) {
    c.insert(c.end(), more.begin(), more.end());
  };
  add({"row", "fig", "surface", "tau", "variant", "status", "input", "N", "K_E", "K_D", "K_F",
       "K_S", "K_F_before_merge", "K_S_before_merge", "N_over_K_S"});
  add(error_columns("", true));
  add(error_columns("upstream_", true));
  add({"distance_bound_h",
       "planarity_bound_h",
       "max_distance_h",
       "mean_distance_h",
       "worst_planarity_h",
       "mean_planarity_h",
       "faithful",
       "authors_max_distance_h",
       "authors_mean_distance_h",
       "authors_fidelity_source",
       "stopped_by_budget",
       "merge_trials",
       "merge_accepted",
       "merge_contacts",
       "paper_N",
       "paper_K_E",
       "paper_K_D",
       "paper_K_F",
       "paper_K_S",
       "paper_N_over_K_S"});
  add(error_columns("paper_", false));
  add({"K_S_ours_over_paper", "note"});
  return c;
}();

const std::vector<std::string> kTimeCsvColumns = {"row",
                                                  "surface",
                                                  "variant",
                                                  "optimize_mesh_s",
                                                  "build_s",
                                                  "merge_s",
                                                  "total_s",
                                                  "evaluate_rigorous_s",
                                                  "evaluate_upstream_s",
                                                  "paper_optim_mesh_min",
                                                  "paper_optim_angle_min",
                                                  "speedup_mesh_paper_over_ours",
                                                  "speedup_angle_paper_over_ours",
                                                  "speedup_total_paper_over_ours"};

std::string csv_line(const std::map<std::string, std::string>& f,
                     const std::vector<std::string>& columns) {
  std::string line;
  for (std::size_t i = 0; i < columns.size(); ++i) {
    if (i > 0) line += ',';
    const auto it = f.find(columns[i]);
    if (it != f.end()) line += csv_field(it->second);
  }
  return line + "\n";
}

/// The CSV of `columns` (kCsvColumns or kTimeCsvColumns), one line per row and variant.
std::string make_csv(const std::vector<RowResult>& rows, const std::vector<std::string>& columns) {
  std::string out;
  for (std::size_t i = 0; i < columns.size(); ++i) out += (i > 0 ? "," : "") + columns[i];
  out += "\n";
  for (const RowResult& r : rows) {
    const PaperRow& p = r.paper;
    std::map<std::string, std::string> base = {
        {"row", num(p.index)},
        {"fig", p.fig},
        {"surface", p.surface},
        {"tau", num(p.tau)},
        {"paper_N", num(p.n)},
        {"paper_K_E", num(p.ke)},
        {"paper_K_D", num(p.kd)},
        {"paper_K_F", num(p.kf)},
        {"paper_K_S", num(p.ks)},
        {"paper_N_over_K_S", num(p.n_over_ks)},
        {"paper_optim_mesh_min", num(p.optim_mesh_min)},
        {"paper_optim_angle_min", num(p.optim_angle_min)},
        {"authors_max_distance_h", num(r.authors.max_distance)},
        {"authors_mean_distance_h", num(r.authors.mean_distance)},
        {"authors_fidelity_source", r.authors_source}};
    for (const ErrorDefinition& d : kErrors)
      base["paper_" + std::string(d.json_key)] = num(p.errors.*d.value);
    if (!r.skipped.empty()) {
      auto f = base;
      f["status"] = "skipped";
      f["input"] = p.input;
      f["note"] = r.skipped;
      out += csv_line(f, columns);
      continue;
    }
    for (const VariantResult& v : r.variants) {
      auto f = base;
      f["variant"] = v.variant;
      f["status"] = v.status;
      f["input"] = v.input;
      f["note"] = v.error;
      if (v.ok()) {
        f["N"] = num(v.n);
        f["K_E"] = num(v.ke);
        f["K_D"] = num(v.kd);
        f["K_F"] = num(v.kf);
        f["K_S"] = num(v.ks);
        f["K_F_before_merge"] = num(v.kf_before);
        f["K_S_before_merge"] = num(v.ks_before);
        if (v.ks > 0) f["N_over_K_S"] = num(static_cast<double>(v.n) / v.ks);
        auto put = [&](const std::string& prefix, const std::optional<ErrorSummary>& e) {
          if (!e) return;
          for (const ErrorDefinition& d : kErrors)
            f[prefix + std::string(d.json_key)] = num((*e).*d.value);
          f[prefix + "eq3"] = e->eq3 ? "1" : "0";
        };
        put("", v.rigorous);
        put("upstream_", v.upstream);
        f["optimize_mesh_s"] = num(v.t_optimize);
        f["build_s"] = num(v.t_build);
        f["merge_s"] = num(v.t_merge);
        f["total_s"] = num(v.t_total);
        f["evaluate_rigorous_s"] = num(v.t_eval_rigorous);
        f["evaluate_upstream_s"] = num(v.t_eval_upstream);
        f["distance_bound_h"] = num(v.distance_bound);
        f["planarity_bound_h"] = num(v.planarity_bound);
        f["max_distance_h"] = num(v.fidelity.max_distance);
        f["mean_distance_h"] = num(v.fidelity.mean_distance);
        f["worst_planarity_h"] = num(v.fidelity.worst_planarity);
        f["mean_planarity_h"] = num(v.fidelity.mean_planarity);
        if (base_variant(v.variant) == "ours") f["faithful"] = v.faithful ? "1" : "0";
        if (v.variant != "result") f["stopped_by_budget"] = v.stopped_by_budget ? "1" : "0";
        f["merge_trials"] = num(v.merge_trials);
        f["merge_accepted"] = num(v.merge_accepted);
        f["merge_contacts"] =
            v.merge_contacts >= 0 ? std::to_string(v.merge_contacts) : std::string();
        f["K_S_ours_over_paper"] = num(ks_ratio(p, v));
        f["speedup_mesh_paper_over_ours"] = num(speedup_mesh(p, v));
        f["speedup_angle_paper_over_ours"] = num(speedup_angle(p, v));
        f["speedup_total_paper_over_ours"] = num(speedup_total(p, v));
      }
      out += csv_line(f, columns);
    }
  }
  return out;
}

std::string variant_name(const VariantResult& v) {
  if (v.variant == "result") return "authors' result";
  return v.variant;
}

struct Summary {
  int ours_rows = 0, ours_beats = 0, ours_faithful = 0, theirs_rows = 0, theirs_beats = 0;
  int ours_templates = 0, paper_templates = 0;  ///< K_S summed over the rows ours ran
  /// The same with joins by shape (ours+joins, theirs-mesh+joins), when they ran.
  int joins_rows = 0, joins_beats = 0, joins_templates = 0, joins_paper_templates = 0;
  int theirs_joins_rows = 0, theirs_joins_beats = 0;
  std::vector<std::string> ours_beats_names, ours_worse_names, joins_worse_names;
  double ours_total = 0, ours_opt = 0, ours_build = 0, ours_merge = 0, paper_total = 0,
         paper_mesh = 0, paper_angle = 0;
  double theirs_total = 0, theirs_paper = 0;
  int ran = 0, skipped = 0, failed = 0;
};

/// The variant named `name` of a row, or null.
const VariantResult* find_variant(const RowResult& r, const std::string& name) {
  for (const VariantResult& v : r.variants)
    if (v.variant == name && v.ok()) return &v;
  return nullptr;
}

Summary summarize(const std::vector<RowResult>& rows) {
  Summary s;
  for (const RowResult& r : rows) {
    if (!r.skipped.empty()) {
      ++s.skipped;
      continue;
    }
    ++s.ran;
    for (const VariantResult& v : r.variants) s.failed += v.ok() ? 0 : 1;
    const std::string name = fmt::format("#{} {}", r.paper.index, r.paper.surface);
    const VariantResult* ours = find_variant(r, "ours");
    const VariantResult* joins = find_variant(r, std::string("ours") + kJoins);
    if (ours) {
      ++s.ours_rows;
      s.ours_faithful += ours->faithful ? 1 : 0;
      s.ours_templates += std::max(ours->ks, 0);
      s.paper_templates += r.paper.ks;
      if (beats_paper(r.paper, *ours)) {
        ++s.ours_beats;
        s.ours_beats_names.push_back(name);
      } else {
        s.ours_worse_names.push_back(name);
      }
      const VariantResult& run = joins ? *joins : *ours;  // the times of the whole run
      s.ours_total += run.t_total;
      s.ours_opt += run.t_optimize;
      s.ours_build += run.t_build;
      s.ours_merge += run.t_merge;
      s.paper_mesh += paper_seconds_mesh(r.paper);
      s.paper_angle += paper_seconds_angle(r.paper);
      s.paper_total += paper_seconds_mesh(r.paper) + paper_seconds_angle(r.paper);
    }
    if (joins) {
      ++s.joins_rows;
      s.joins_templates += std::max(joins->ks, 0);
      s.joins_paper_templates += r.paper.ks;
      if (beats_paper(r.paper, *joins))
        ++s.joins_beats;
      else
        s.joins_worse_names.push_back(name);
    }
    const VariantResult* theirs = find_variant(r, "theirs-mesh");
    const VariantResult* theirs_joins = find_variant(r, std::string("theirs-mesh") + kJoins);
    if (theirs) {
      ++s.theirs_rows;
      if (beats_paper(r.paper, *theirs)) ++s.theirs_beats;
      const VariantResult& run = theirs_joins ? *theirs_joins : *theirs;
      s.theirs_total += run.t_total;
      s.theirs_paper += paper_seconds_angle(r.paper);
    }
    if (theirs_joins) {
      ++s.theirs_joins_rows;
      if (beats_paper(r.paper, *theirs_joins)) ++s.theirs_joins_beats;
    }
  }
  return s;
}

/// ", not on #3 Curved Surface, #17 Blob" (empty when none).
std::string names_text(const std::vector<std::string>& names) {
  std::string out;
  for (const auto& n : names) out += (out.empty() ? "" : ", ") + n;
  return out.empty() ? out : " (not on " + out + ")";
}

std::string summary_text(const Summary& s, double wall) {
  std::string t;
  t += fmt::format(
      "ours: K_S ≤ Table 1's with Eq. 3 met, on an optimized mesh within its distance bound "
      "and planarity, on {} of {} rows{}",
      s.ours_beats, s.ours_rows, names_text(s.ours_worse_names));
  t += fmt::format("; {} of {} optimized meshes kept their bounds; K_S in all {} against {}",
                   s.ours_faithful, s.ours_rows, s.ours_templates, s.paper_templates);
  t += fmt::format("; theirs-mesh: on {} of {} rows.\n", s.theirs_beats, s.theirs_rows);
  if (s.joins_rows > 0)
    t += fmt::format(
        "ours+joins (joins by shape after the merge): on {} of {} rows{}; K_S in all {} against "
        "{}; theirs-mesh+joins: on {} of {} rows.\n",
        s.joins_beats, s.joins_rows, names_text(s.joins_worse_names), s.joins_templates,
        s.joins_paper_templates, s.theirs_joins_beats, s.theirs_joins_rows);
  t += fmt::format(
      "time, ours: {} s (optimize mesh {} s, build {} s, merge {} s) against Table 1's {} s "
      "(optim. mesh {} s, "
      "optim. angle {} s) on the same rows: paper / ours = {}",
      secs(s.ours_total), secs(s.ours_opt), secs(s.ours_build), secs(s.ours_merge),
      secs(s.paper_total), secs(s.paper_mesh), secs(s.paper_angle),
      ratio(div(s.paper_total, s.ours_total)));
  t += fmt::format("; theirs-mesh: build + merge {} s against optim. angle {} s ({}).\n",
                   secs(s.theirs_total), secs(s.theirs_paper),
                   ratio(div(s.theirs_paper, s.theirs_total)));
  t += fmt::format("{} rows run, {} skipped, {} variants failed; wall-clock {} s.", s.ran,
                   s.skipped, s.failed, secs(wall));
  return t;
}

std::string machine_line(const Options& o, double wall) {
  double load[3] = {0, 0, 0};
  const int nl = getloadavg(load, 3);
  char date[64] = "";
  const std::time_t now = std::time(nullptr);
  std::strftime(date, sizeof date, "%Y-%m-%d %H:%M", std::localtime(&now));
  return fmt::format(
      "{}, {} hardware threads, TBB concurrency {}, --jobs {}; load average at the end {}; "
      "wall-clock {} s",
      date, std::thread::hardware_concurrency(), tbb::info::default_concurrency(), o.jobs,
      nl == 3 ? fmt::format("{:.2f}, {:.2f}, {:.2f}", load[0], load[1], load[2]) : "?", secs(wall));
}

/// ", trial budget N per variant" and ", time budget S s per variant", as set.
std::string budget_text(const Options& o) {
  std::string out;
  if (o.trial_budget > 0) out += fmt::format(", trial budget {} per variant", o.trial_budget);
  if (o.time_budget > 0) out += fmt::format(", time budget {} s per variant", o.time_budget);
  return out;
}

std::string make_markdown(const std::vector<RowResult>& rows, const Options& o, double wall) {
  std::string md;
  md += "# Table 1, reproduced\n\n";
  md += fmt::format("Made by `{}` ({}).\n\n", o.command, machine_line(o, wall));
  md += fmt::format(
      "Merge: m = {}, n = {} (0 = all), merges across polygon clusters {}, joins by shape {}, "
      "polygon tolerance {}{}. "
      "Variants: *authors' result* = their result shell evaluated by voussoir; *ours* = voussoir's "
      "whole "
      "pipeline from the Model_remeshed input (optimize mesh, build, merge); *theirs-mesh* = "
      "voussoir's build + "
      "merge on the authors' optimized base mesh. Table 1's errors are under the authors' "
      "(upstream) rules; "
      "Eq. 3 is decided by the rigorous ones.\n\n",
      o.m, o.n, o.merge_polygons ? "on" : "off", o.join_shapes ? "on" : "off", o.polygon_tolerance,
      budget_text(o));

  auto err = [](const std::optional<ErrorSummary>& e, int which) -> std::string {
    if (!e) return "–";
    const ErrorQuantity& q = kErrorQuantities[which];
    return fixed((*e).*error_definition(q.average).value, q.decimals) + " / " +
           fixed((*e).*error_definition(q.largest).value, q.decimals);
  };
  auto paper_err = [&err](const PaperRow& p, int which) { return err(p.errors, which); };
  auto row_name = [](const PaperRow& p) {
    return fmt::format("{} {} ({}, τ {})", p.index, p.surface, p.fig, p.tau);
  };

  md += "## Overview\n\n";
  md +=
      "| # | row (fig., τ) | N | K_E, K_D | K_S Table 1 | K_S ours | K_S theirs-mesh | Eq. 3: "
      "authors' result / ours / "
      "theirs-mesh | distance max, ours / authors' (h) | time Table 1 (s) | time ours (s) | "
      "paper / ours |\n";
  md += "| ---: | --- | ---: | ---: | ---: | ---: | ---: | :---: | ---: | ---: | ---: | ---: |\n";
  for (const RowResult& r : rows) {
    if (!r.skipped.empty()) continue;
    const PaperRow& p = r.paper;
    const VariantResult* by[3] = {nullptr, nullptr, nullptr};
    for (const VariantResult& v : r.variants)
      for (int k = 0; k < 3; ++k)
        if (v.variant == kVariants[k]) by[k] = &v;
    auto ks_one = [&](const VariantResult* v) -> std::string {
      if (v == nullptr) return "";
      if (!v->ok()) return "failed";
      return beats_paper(p, *v) ? fmt::format("**{}**", v->ks) : num(v->ks);
    };
    // "paper rule / with joins" when the merge went on to join by shape.
    auto ks = [&](const VariantResult* v) -> std::string {
      if (v == nullptr) return "";
      const VariantResult* joined = find_variant(r, v->variant + kJoins);
      return joined ? ks_one(v) + " / " + ks_one(joined) : ks_one(v);
    };
    auto eq3 = [](const VariantResult* v) -> std::string {
      if (v == nullptr) return "–";
      if (!v->ok() || !v->rigorous) return "?";
      return v->rigorous->eq3 ? "pass" : "fail";
    };
    const VariantResult* ours = by[1] != nullptr && by[1]->ok() ? by[1] : nullptr;
    const VariantResult* run = ours ? find_variant(r, std::string("ours") + kJoins) : nullptr;
    if (run == nullptr) run = ours;  // the whole run's time
    const std::string distances = fmt::format(
        "{} / {}", ours && ours->fidelity.known() ? fixed(ours->fidelity.max_distance, 2) : "–",
        r.authors.known() ? fixed(r.authors.max_distance, 2) : "–");
    md += fmt::format(
        "| {} | {} ({}, τ {}) | {} | {}, {} | {} | {} | {} | {} / {} / {} | {} | {} | {}{} | {} "
        "|\n",
        p.index, p.surface, p.fig, p.tau, p.n, p.ke, p.kd, p.ks, ks(by[1]), ks(by[2]), eq3(by[0]),
        eq3(by[1]), eq3(by[2]), distances, secs(paper_seconds_mesh(p) + paper_seconds_angle(p)),
        run ? secs(run->t_total) : "–", run && run->stopped_by_budget ? " (budget)" : "",
        run ? ratio(speedup_total(p, *run)) : "–");
  }
  md +=
      "\nK_S in bold: at most Table 1's with Eq. 3 (rigorous) met, ours on a mesh within its "
      "bounds "
      "(below); \"a / b\": the paper's merge rule / then joins by shape. Time: Table 1's optim. "
      "mesh + "
      "optim. angle "
      "minutes × 60; ours: optimize mesh + build + merge. \"(budget)\": the merge stopped at the "
      "time budget.\n\n";

  md += "## Counts and errors (rigorous metrics of the final M′)\n\n";
  md +=
      "| # row | source | N | K_E | K_D | K_F | K_S | K_S / paper | N/K_S | C avg / max (°) | G "
      "avg / max | "
      "O avg / max | Eq. 3 | distance avg / max (h) | planarity avg / max (h) |\n";
  md +=
      "| --- | --- | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: | :---: | "
      "---: | ---: |\n";
  for (const RowResult& r : rows) {
    if (!r.skipped.empty()) continue;
    const PaperRow& p = r.paper;
    md += fmt::format(
        "| {} | Table 1 | {} | {} | {} | {} | {} | | {:.1f} | {} | {} | {} | (upstream) | {} | |\n",
        row_name(p), p.n, p.ke, p.kd, p.kf, p.ks, p.n_over_ks, paper_err(p, 0), paper_err(p, 1),
        paper_err(p, 2),
        r.authors.known() ? distance_cell(r.authors) + " (authors', " + r.authors_source + ")"
                          : "");
    for (const VariantResult& v : r.variants) {
      if (!v.ok()) {
        md += fmt::format("| | {} | failed: {} | | | | | | | | | | | | |\n", variant_name(v),
                          md_cell(v.error));
        continue;
      }
      const bool counts = v.ks > 0;
      std::string distance = distance_cell(v.fidelity);
      if (base_variant(v.variant) == "ours" && !std::isnan(v.distance_bound))
        distance +=
            fmt::format(" (≤ {:.2f}{})", v.distance_bound, v.faithful ? "" : ", **not kept**");
      std::string planarity = planarity_cell(v.fidelity);
      if (base_variant(v.variant) == "ours" && !std::isnan(v.planarity_bound))
        planarity += fmt::format(" (≤ {:.3f})", v.planarity_bound);
      md += fmt::format(
          "| | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} |\n",
          variant_name(v), v.n, counts ? num(v.ke) : "–", counts ? num(v.kd) : "–",
          counts ? num(v.kf) : "–",
          counts ? (beats_paper(p, v) ? fmt::format("**{}**", v.ks) : num(v.ks)) : "–",
          counts ? fixed(ks_ratio(p, v), 2) : "–",
          counts ? fixed(static_cast<double>(v.n) / v.ks, 1) : "–", err(v.rigorous, 0),
          err(v.rigorous, 1), err(v.rigorous, 2),
          v.rigorous ? (v.rigorous->eq3 ? "pass" : "**fail**") : "–", distance, planarity);
    }
  }
  md +=
      "\nK_S in bold: at most Table 1's with Eq. 3 met (ours: on a mesh within its bounds). K_S "
      "and K_F are after the merge (K_F drops when merges across polygon clusters empty one). "
      "Distance: the optimized base mesh's vertices to the input mesh (boundary vertices to its "
      "boundary), in its mean edge length h; ours with its bound, 0.5 h or the authors' largest "
      "where that is farther (theirs-mesh: their mesh, measured here; on rows without it, the "
      "anchor of datasets/paper/authors_fidelity.csv beside Table 1). Planarity: each face's "
      "worst corner to its best-fit plane, in h; ours with its bound, 0.02 h or the authors' "
      "where theirs is less planar (Roof 133: 0.035 h).\n\n";

  md += "## Errors under the authors' (upstream) rules, as Table 1 computes them\n\n";
  md += "| # row | source | C avg / max (°) | G avg / max | O avg / max | Eq. 3 (upstream) |\n";
  md += "| --- | --- | ---: | ---: | ---: | :---: |\n";
  for (const RowResult& r : rows) {
    if (!r.skipped.empty()) continue;
    const PaperRow& p = r.paper;
    md += fmt::format("| {} | Table 1 | {} | {} | {} | |\n", row_name(p), paper_err(p, 0),
                      paper_err(p, 1), paper_err(p, 2));
    for (const VariantResult& v : r.variants) {
      if (!v.ok()) continue;
      md += fmt::format("| | {} | {} | {} | {} | {} |\n", variant_name(v), err(v.upstream, 0),
                        err(v.upstream, 1), err(v.upstream, 2),
                        v.upstream ? (v.upstream->eq3 ? "pass" : "fail") : "–");
    }
  }

  md += "\n## Times (seconds; Table 1's minutes × 60)\n\n";
  md +=
      "| # row | source | optimize mesh | build | merge | total | Table 1 optim. mesh | Table 1 "
      "optim. angle | "
      "paper / ours: mesh | angle | total |\n";
  md += "| --- | --- | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: |\n";
  for (const RowResult& r : rows) {
    if (!r.skipped.empty()) continue;
    const PaperRow& p = r.paper;
    bool first = true;
    for (const VariantResult& v : r.variants) {
      if (!v.ok() || v.variant == "result") continue;
      md += fmt::format(
          "| {} | {} | {} | {} | {}{} | {} | {} | {} | {} | {} | {} |\n", first ? row_name(p) : "",
          v.variant, base_variant(v.variant) == "ours" ? secs(v.t_optimize) : "–", secs(v.t_build),
          secs(v.t_merge), v.stopped_by_budget ? " (budget)" : "", secs(v.t_total),
          secs(paper_seconds_mesh(p)), secs(paper_seconds_angle(p)), ratio(speedup_mesh(p, v)),
          ratio(speedup_angle(p, v)), ratio(speedup_total(p, v)));
      first = false;
    }
  }
  md +=
      "\nTotal = optimize mesh + build + merge (theirs-mesh: build + merge, against Table 1's "
      "optim. angle "
      "alone). The upstream evaluation of M′ is not included.\n";

  std::string skipped;
  for (const RowResult& r : rows)
    if (!r.skipped.empty()) skipped += fmt::format("- {}: {}\n", r.paper.label(), r.skipped);
  if (!skipped.empty()) md += "\n## Skipped rows\n\n" + skipped;

  md += "\n## Summary\n\n" + summary_text(summarize(rows), wall) + "\n";
  return md;
}

ordered_json errors_json(const std::optional<ErrorSummary>& e) {
  return e ? voussoir::detail::error_json(*e) : ordered_json(nullptr);
}

ordered_json options_json(const Options& o) {
  ordered_json j = {{"m", o.m},
                    {"n", o.n},
                    {"merge_polygons", o.merge_polygons},
                    {"polygon_tolerance", voussoir::detail::number_or_inf(o.polygon_tolerance)},
                    {"their_mesh", o.their_mesh}};
  // Only when on, so that references made before the option existed stay comparable.
  if (o.join_shapes) j["join_shapes"] = true;
  j["max_surface_distance_h"] = o.max_surface_distance;
  j["max_planarity_h"] = o.max_planarity;
  if (o.fixed_bound) j["fixed_bound"] = true;
  return j;
}

ordered_json make_json(const std::vector<RowResult>& rows, const Options& o, double wall) {
  ordered_json j;
  // The command line (with its output directory) is in table1.md; here only what decides results.
  j["options"] = options_json(o);
  j["time_budget_s"] = o.time_budget > 0 ? ordered_json(o.time_budget) : ordered_json(nullptr);
  j["trial_budget"] = o.trial_budget > 0 ? ordered_json(o.trial_budget) : ordered_json(nullptr);
  j["jobs"] = o.jobs;
  j["seconds"] = {{"wall", wall}};
  ordered_json list = ordered_json::array();
  for (const RowResult& r : rows) {
    ordered_json row = {{"row", r.paper.index},
                        {"fig", r.paper.fig},
                        {"surface", r.paper.surface},
                        {"tau", r.paper.tau},
                        {"input", r.paper.input}};
    if (r.authors.known())
      row["authors_mesh"] = {{"max_distance_h", r.authors.max_distance},
                             {"mean_distance_h", r.authors.mean_distance},
                             {"source", r.authors_source}};
    if (!r.skipped.empty()) {
      row["skipped"] = r.skipped;
      list.push_back(std::move(row));
      continue;
    }
    ordered_json vs = ordered_json::object();
    for (const VariantResult& v : r.variants) {
      ordered_json x = {{"status", v.status}, {"input", v.input}};
      if (!v.ok()) {
        x["error"] = v.error;
      } else {
        auto opt = [](int k) { return k < 0 ? ordered_json(nullptr) : ordered_json(k); };
        x["N"] = v.n;
        x["K_E"] = opt(v.ke);
        x["K_D"] = opt(v.kd);
        x["K_F"] = opt(v.kf);
        x["K_S"] = opt(v.ks);
        x["K_S_before_merge"] = opt(v.ks_before);
        x["rigorous"] = errors_json(v.rigorous);
        x["upstream"] = errors_json(v.upstream);
        auto t = [](double s) { return std::isnan(s) ? ordered_json(nullptr) : ordered_json(s); };
        x["seconds"] = {{"optimize_mesh", t(v.t_optimize)},
                        {"build", t(v.t_build)},
                        {"merge", t(v.t_merge)},
                        {"total", t(v.t_total)},
                        {"evaluate_rigorous", t(v.t_eval_rigorous)},
                        {"evaluate_upstream", t(v.t_eval_upstream)}};
        if (v.fidelity.known()) {
          x["mesh"] = {{"max_distance_h", v.fidelity.max_distance},
                       {"mean_distance_h", v.fidelity.mean_distance},
                       {"worst_planarity_h", v.fidelity.worst_planarity},
                       {"mean_planarity_h", v.fidelity.mean_planarity}};
          if (base_variant(v.variant) == "ours") {
            x["mesh"]["distance_bound_h"] = v.distance_bound;
            x["mesh"]["planarity_bound_h"] = v.planarity_bound;
            x["mesh"]["faithful"] = v.faithful;
          }
        }
        x["stopped_by_budget"] = v.stopped_by_budget;
        if (v.merge_trials >= 0)
          x["merge"] = {{"trials", v.merge_trials},
                        {"accepted", v.merge_accepted},
                        {"contacts", v.merge_contacts}};
      }
      vs[v.variant] = std::move(x);
    }
    row["variants"] = std::move(vs);
    row["seconds"] = r.seconds;
    list.push_back(std::move(row));
  }
  j["rows"] = std::move(list);
  return j;
}

std::string summary(const std::vector<RowResult>& rows, double wall) {
  return summary_text(summarize(rows), wall);
}

}  // namespace voussoir::table1
