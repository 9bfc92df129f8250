// voussoir_table1: the variants of one row (the authors' result evaluated, our pipeline, build +
// merge on their mesh).
#include <exception>
#include <stdexcept>
#include <system_error>
#include <utility>

#include "table1.h"
#include "voussoir/build/build.h"
#include "voussoir/io/obj.h"
#include "voussoir/merge/merge_clusters.h"
#include "voussoir/merge/merge_report.h"
#include "voussoir/metrics/metrics.h"
#include "voussoir/metrics/report.h"
#include "voussoir/optimize/fidelity.h"
#include "voussoir/pipeline/run.h"
#include "voussoir/progress.h"
#include "voussoir/shell/structure.h"

namespace voussoir::table1 {

/// The library's progress reports of one variant as log lines (--progress): the final report
/// of each stage, and at most one other every 10 s.
class VariantProgress : public voussoir::Progress {
 public:
  VariantProgress(Log* log, std::string prefix) : log_(log), prefix_(std::move(prefix)) {}
  void report(const voussoir::ProgressEvent& e, bool final) override {
    if (log_ == nullptr) return;
    const double t = since(start_);
    if (!final && t - last_ < 10) return;
    last_ = t;
    std::string step = e.total > 0 ? fmt::format(" [{}/{}]", e.step, e.total) : std::string();
    log_->line(fmt::format("{}: {}{}: {}", prefix_, e.stage, step, e.message));
  }

 private:
  Log* log_;
  std::string prefix_;
  Clock::time_point start_ = Clock::now();
  double last_ = -1e300;
};

std::string relative_to(const fs::path& p, const fs::path& base) {
  std::error_code ec;
  const fs::path rel = fs::relative(p, base, ec);
  if (ec || rel.empty() || *rel.begin() == "..") return p.string();
  return rel.string();
}

voussoir::PolyMesh read_base_mesh(const fs::path& path) {
  voussoir::ObjReadOptions read;
  read.require_manifold = true;
  return voussoir::read_obj(path, read).mesh;
}

voussoir::MergeOptions merge_options(const Options& o) {
  voussoir::MergeOptions mo;
  mo.modify_candidates = o.m;
  mo.target_candidates = o.n;
  mo.merge_polygon_clusters = o.merge_polygons;
  mo.join_by_shape = o.join_shapes;
  if (o.time_budget > 0) mo.time_budget_seconds = o.time_budget;
  if (o.trial_budget > 0) mo.trial_budget = o.trial_budget;
  return mo;
}

voussoir::MetricOptions upstream_metrics() {
  voussoir::MetricOptions mo;
  mo.definition = voussoir::MetricDefinition::kUpstream;
  return mo;
}

FidelityRecord record(const voussoir::Fidelity& f) {
  return {f.max_distance, f.mean_distance, f.worst_planarity, f.mean_planarity};
}

/// Where a variant's outputs go: --out/runs/<input>/<variant>.
fs::path run_directory(const PaperRow& row, const Options& o, const std::string& variant) {
  return o.out / "runs" / row.input_stem() / variant;
}

/// Fills the counts and errors of a merged build (ours and theirs-mesh); with joins by shape,
/// also those of the paper's rule in v.before_joins.
void take_build(VariantResult& v, const voussoir::BuildResult& b, const voussoir::MergeResult& m) {
  if (m.before_joins) {
    const voussoir::AngleMerged& a = *m.before_joins;
    VariantResult p;
    p.ks = a.templates;
    p.kf = a.polygon_clusters;
    p.rigorous = a.metrics.errors;
    p.t_merge = a.seconds;
    const auto t = Clock::now();
    p.upstream = voussoir::evaluate(a.replaced, upstream_metrics()).errors;
    p.t_eval_upstream = since(t);
    v.before_joins = std::make_shared<VariantResult>(std::move(p));
  }
  v.n = static_cast<int>(b.base.mesh.faces.size());
  v.ke = static_cast<int>(b.edges.centroid.size());
  v.kd = static_cast<int>(b.dihedrals.centroid.size());
  v.kf = b.polygons.count;
  v.ks = b.classes.size();
  v.ks_before = m.templates_before;
  v.kf_before = m.polygon_clusters_before;
  v.rigorous = b.metrics.errors;
  v.stopped_by_budget = m.stopped_by_budget;
  v.merge_trials = m.stats.trials;
  v.merge_accepted = m.stats.accepted;
  v.merge_contacts = static_cast<long long>(m.stats.contacts_evaluated);
  const auto t = Clock::now();
  v.upstream = voussoir::evaluate(b.replaced, upstream_metrics()).errors;
  v.t_eval_upstream = since(t);
}

VariantResult run_result(const PaperRow& row, const Options& o) {
  VariantResult v;
  v.variant = "result";
  const fs::path dir = o.data_dir / row.result;
  const fs::path shell = dir / "shell_structure_optimized.obj",
                 base = dir / "base_mesh_optimized.obj";
  v.input = relative_to(shell, o.data_dir);
  const auto t0 = Clock::now();
  const voussoir::Structure s = voussoir::read_structure(shell, base);
  v.n = static_cast<int>(s.elements.size());
  auto t = Clock::now();
  v.rigorous = voussoir::evaluate(s).errors;
  v.t_eval_rigorous = since(t);
  t = Clock::now();
  v.upstream = voussoir::evaluate(s, upstream_metrics()).errors;
  v.t_eval_upstream = since(t);
  v.t_total = since(t0);
  v.status = "ok";
  return v;
}

VariantResult run_ours(const PaperRow& row, const Options& o, const FidelityRecord& bounds,
                       voussoir::Progress* progress) {
  VariantResult v;
  v.variant = "ours";
  const fs::path input = o.data_dir / row.input;
  v.input = row.input;
  voussoir::RunOptions ro;
  ro.max_surface_distance = bounds.max_distance;
  ro.mesh.max_planarity = bounds.worst_planarity;
  ro.analyze = false;  // Table 1 measures the pipeline of the paper
  ro.base_mesh = read_base_mesh(input);
  ro.thickness = row.tau;
  ro.edge_clusters = row.ke;
  ro.dihedral_clusters = row.kd;
  ro.optimize_mesh = true;
  ro.merge_clusters = true;
  ro.build.polygons.tolerance = o.polygon_tolerance;
  ro.mesh.polygons.tolerance = o.polygon_tolerance;
  ro.merge = merge_options(o);
  if (o.time_budget > 0) ro.time_budget_seconds = o.time_budget;
  const voussoir::RunResult r = voussoir::run_pipeline(ro, progress);
  if (!r.merge) throw std::runtime_error("run_pipeline did not merge");
  take_build(v, r.build, *r.merge);
  auto stage = [&](const char* name) {
    for (const auto& [s, sec] : r.seconds)
      if (s == name) return sec;
    return 0.0;
  };
  v.t_optimize = stage("optimize mesh");
  v.t_build = stage("build");
  v.t_merge = stage("merge");
  v.t_total = v.t_optimize + v.t_build + v.t_merge;
  v.stopped_by_budget = v.stopped_by_budget || r.stopped_by_budget;
  v.distance_bound = bounds.max_distance;
  v.planarity_bound = bounds.worst_planarity;
  if (r.build.fidelity) v.fidelity = record(*r.build.fidelity);
  v.faithful = r.attempts.at(r.result_attempt).close_to_surface;
  voussoir::write_run_outputs(ro, r, run_directory(row, o, v.variant));
  v.status = "ok";
  return v;
}

/// The authors' optimized base mesh for a row, if any: upstream-run/<case>/ or result/.../.
std::optional<fs::path> their_mesh(const PaperRow& row, const Options& o) {
  std::optional<fs::path> run, result;
  if (!row.input.empty()) {
    const fs::path p = o.run_dir / row.input_stem() / "base_mesh_optimized.obj";
    if (fs::is_regular_file(p)) run = p;
  }
  if (!row.result.empty()) {
    const fs::path p = o.data_dir / row.result / "base_mesh_optimized.obj";
    if (fs::is_regular_file(p)) result = p;
  }
  if (o.their_mesh == "result") return result ? result : run;
  return run ? run : result;
}

/// The authors' optimized mesh against the row's input (boundary vertices to its boundary
/// when the two have the same faces; Hyperbolic 423's has two more, then to the surface).
FidelityRecord measure_authors(const fs::path& theirs, const fs::path& input) {
  const voussoir::PolyMesh mesh = read_base_mesh(theirs), in = read_base_mesh(input);
  const bool same_faces = mesh.faces == in.faces && mesh.vertices.size() == in.vertices.size();
  return record(voussoir::measure_fidelity(mesh, in, same_faces ? &in : nullptr));
}

VariantResult run_theirs(const PaperRow& row, const Options& o, const fs::path& mesh_path,
                         voussoir::Progress* progress) {
  VariantResult v;
  v.variant = "theirs-mesh";
  // Named as in the data: upstream-run/<case>/... or result/... (whatever the folders are called
  // here).
  const std::string in_run = relative_to(mesh_path, o.run_dir);
  v.input =
      in_run != mesh_path.string() ? "upstream-run/" + in_run : relative_to(mesh_path, o.data_dir);
  const voussoir::PolyMesh mesh = read_base_mesh(mesh_path);
  if (!row.input.empty() && fs::is_regular_file(o.data_dir / row.input))
    v.fidelity = measure_authors(mesh_path, o.data_dir / row.input);
  voussoir::BuildOptions bo;
  bo.thickness = row.tau;
  bo.edge_clusters = row.ke;
  bo.dihedral_clusters = row.kd;
  bo.polygons.tolerance = o.polygon_tolerance;
  auto t = Clock::now();
  voussoir::BuildResult b = voussoir::build_shell(mesh, bo);
  v.t_build = since(t);
  t = Clock::now();
  const voussoir::MergeResult m = voussoir::merge_clusters(b, merge_options(o), progress);
  v.t_merge = since(t);
  v.t_optimize = 0;
  v.t_total = v.t_build + v.t_merge;
  take_build(v, b, m);
  const fs::path dir = run_directory(row, o, v.variant);
  voussoir::write_build_outputs(b, dir);
  voussoir::write_merge_report(dir, m, merge_options(o), b.metrics);
  v.status = "ok";
  return v;
}

/// The authors' fidelity for a row: measured on their published mesh (result/) or on their
/// code's run here (upstream-run/), else the anchor (Options::anchors).
void authors_fidelity(RowResult& rr, const Options& o, bool has_input) {
  Options prefer_result = o;
  prefer_result.their_mesh = "result";
  const std::optional<fs::path> mesh = their_mesh(rr.paper, prefer_result);
  if (mesh && has_input) {
    rr.authors = measure_authors(*mesh, o.data_dir / rr.paper.input);
    rr.authors_source = "measured";
    return;
  }
  const auto it = o.anchors.find(rr.paper.input_stem());
  if (it == o.anchors.end()) return;
  rr.authors = it->second;
  rr.authors_source = "anchor";
}

std::string variant_line(const PaperRow& p, const VariantResult& v) {
  if (!v.ok()) return fmt::format("#{} {} {}: FAILED: {}", p.index, p.surface, v.variant, v.error);
  std::string s = fmt::format("#{} {} {}: N {}", p.index, p.surface, v.variant, v.n);
  if (v.ks > 0)
    s += fmt::format("  K_F {} K_S {} -> {} (Table 1: {})", v.kf, v.ks_before, v.ks, p.ks);
  if (v.rigorous)
    s += fmt::format("  {} Eq. 3 {}", voussoir::errors_text(*v.rigorous),
                     v.rigorous->eq3 ? "pass" : "FAIL");
  if (v.fidelity.known())
    s += fmt::format("  distance {:.2f}/{:.2f} h{}", v.fidelity.mean_distance,
                     v.fidelity.max_distance, v.faithful ? "" : " (bound not kept)");
  if (base_variant(v.variant) == "ours")
    s += fmt::format("  [optimize mesh {} s, build {} s, merge {} s{}]", secs(v.t_optimize),
                     secs(v.t_build), secs(v.t_merge),
                     v.stopped_by_budget ? ", stopped by the budget" : "");
  else if (base_variant(v.variant) == "theirs-mesh")
    s += fmt::format("  [build {} s, merge {} s{}]", secs(v.t_build), secs(v.t_merge),
                     v.stopped_by_budget ? ", stopped by the budget" : "");
  else
    s += fmt::format("  [read + evaluate {} s]", secs(v.t_total));
  return s;
}

/// A variant merged with joins by shape as two: its paper's-rule result under its own name
/// (the state before the first join, with the same mesh, input and times but the merge's),
/// and the joined one as "<name>+joins". Others as they are.
std::vector<VariantResult> split_joins(VariantResult v) {
  if (!v.before_joins) return {std::move(v)};
  VariantResult paper = v;
  const VariantResult& p = *v.before_joins;
  paper.ks = p.ks, paper.kf = p.kf, paper.rigorous = p.rigorous, paper.upstream = p.upstream;
  paper.t_merge = p.t_merge;
  paper.t_total = v.t_total - v.t_merge + p.t_merge;
  paper.t_eval_upstream = p.t_eval_upstream;
  paper.before_joins.reset();
  v.variant += "+joins";
  v.before_joins.reset();
  return {std::move(paper), std::move(v)};
}

RowResult run_row(const PaperRow& row, const Options& o, const std::set<std::string>& variants,
                  Log& log) {
  RowResult rr;
  rr.paper = row;
  const auto t0 = Clock::now();
  const bool has_input = !row.input.empty() && fs::is_regular_file(o.data_dir / row.input);
  const bool has_result =
      !row.result.empty() &&
      fs::is_regular_file(o.data_dir / row.result / "shell_structure_optimized.obj") &&
      fs::is_regular_file(o.data_dir / row.result / "base_mesh_optimized.obj");
  const std::optional<fs::path> mesh = their_mesh(row, o);
  if (!has_input && !has_result && !mesh) {
    rr.skipped = row.input.empty()
                     ? "no input in the authors' data (Table 1 names none for this row)"
                     : fmt::format("input {} not found under {}", row.input, o.data_dir.string());
    return rr;
  }
  auto attempt = [&](const std::string& name, auto&& fn) {
    if (!variants.count(name)) return;
    VariantResult v;
    VariantProgress progress(o.progress ? &log : nullptr,
                             fmt::format("#{} {} {}", row.index, row.surface, name));
    try {
      v = fn(&progress);
    } catch (const std::exception& e) {
      v = VariantResult{};
      v.variant = name;
      v.status = "failed";
      v.error = e.what();
    }
    // A merge with joins by shape gives the paper's rule too: two lines, two variants.
    std::vector<VariantResult> both = split_joins(std::move(v));
    for (VariantResult& x : both) {
      log.line(variant_line(row, x));
      rr.variants.push_back(std::move(x));
    }
  };
  // The bounds of ours: the options', or the authors' where theirs is farther or less planar.
  authors_fidelity(rr, o, has_input);
  FidelityRecord bounds;
  bounds.max_distance = o.max_surface_distance;
  bounds.worst_planarity = o.max_planarity;
  if (!o.fixed_bound && rr.authors.known())
    bounds.max_distance = std::max(bounds.max_distance, rr.authors.max_distance);
  if (!std::isnan(rr.authors.worst_planarity))
    bounds.worst_planarity = std::max(bounds.worst_planarity, rr.authors.worst_planarity);
  if (has_result) attempt("result", [&](voussoir::Progress*) { return run_result(row, o); });
  if (has_input)
    attempt("ours", [&](voussoir::Progress* p) { return run_ours(row, o, bounds, p); });
  if (mesh)
    attempt("theirs-mesh", [&](voussoir::Progress* p) { return run_theirs(row, o, *mesh, p); });
  if (rr.variants.empty()) rr.skipped = "none of the selected variants has its input for this row";
  rr.seconds = since(t0);
  return rr;
}

}  // namespace voussoir::table1
