// voussoir_table1: reproduces Table 1 of Chen et al. 2023 (Masonry Shell Structures with
// Discrete Equivalence Classes) on the authors' data. A plain program (not a Google Benchmark);
// run it through `scripts/bench table1 [options]`.
//
// For each row of datasets/paper/table1.csv (the published values) whose input exists under
// the data directory (VOUSSOIR_DATA_DIR, default ../shared/data/upstream beside the repository),
// up to three variants:
//   result       the authors' result shell (upstream_result column: shell_structure_optimized.obj
//                on base_mesh_optimized.obj), evaluated under both metric definitions;
//   ours         the whole pipeline from the row's Model_remeshed input: run_pipeline with
//                base_mesh set, the row's τ, K_E, K_D, mesh optimisation and merge on;
//   theirs-mesh  build + merge from the authors' optimized base mesh: upstream-run/<case>/
//                base_mesh_optimized.obj when that directory exists (their code run on our
//                machines), else result/.../base_mesh_optimized.obj (--their-mesh result
//                prefers the latter).
// Merge: exhaustive (m = n = 0) with merges across polygon clusters, polygon tolerance 0.05, by
// default (--m, --n, --merge-polygons/--no-merge-polygons, --polygon-tolerance). The final
// structure M' of every variant is evaluated exactly under the rigorous definition (Eq. 3 is
// decided by it) and the upstream one (the rules of the authors' code, which Table 1 uses).
//
// Writes table1.csv (one line per row and variant, all values at full precision, with the
// paper's values and the ratios), table1_times.csv (the times of the same lines and the
// speedups over the paper's), table1.md (Markdown tables and a summary) and table1.json (times
// under "seconds") into --out (default build/table1). --write-reference / --check-reference
// store and compare K_S and the six rigorous errors of every row and variant
// (benchmarks/table1_reference.json).
#include <CLI/CLI.hpp>
#include <fmt/format.h>
#include <tbb/global_control.h>
#include <tbb/info.h>
#include <tbb/task_arena.h>

#include <sys/utsname.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cctype>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <exception>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <memory>
#include <mutex>
#include <nlohmann/json.hpp>
#include <optional>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "voussoir/io/atomic_file.h"
#include "voussoir/io/obj.h"
#include "voussoir/metrics/detail/error_json.h"
#include "voussoir/metrics/metrics.h"
#include "voussoir/metrics/report.h"
#include "voussoir/build/merge_clusters.h"
#include "voussoir/build/build.h"
#include "voussoir/pipeline/run.h"
#include "voussoir/shell/structure.h"

namespace fs = std::filesystem;
using nlohmann::ordered_json;

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();
/// The merge's default work budget per variant (--trial-budget): about ten minutes of this
/// 2-core machine on the slowest row (#17 Blob 250, 7.5 ms a trial); every other row needs
/// fewer (at most 64 121, Vouga on the authors' mesh).
constexpr int kDefaultTrialBudget = 80'000;
using Clock = std::chrono::steady_clock;

double since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

/// The --quick rows (input basenames): the four fig. 17 rows, 45 to 133 faces, each with the
/// authors' result shell and their optimized mesh.
const std::vector<std::string> kQuickRows = {"Dome_F45", "Arch_4-8^2_F81", "Hyperbolic_3^2-4-3-4_F103",
                                             "Roof_6^3_F133"};
const std::vector<std::string> kVariants = {"result", "ours", "theirs-mesh"};

enum Exit : int { kOk = 0, kCheckFailed = 1, kBadInput = 2, kInternal = 3 };

// ---------------------------------------------------------------------------------------------
// Table 1 (the published values)

using voussoir::ErrorSummary;

struct PaperRow {
  int index = 0;  ///< 1-based, in the order of table1.csv
  std::string fig, surface;
  double tau = 0;
  int n = 0, ke = 0, kd = 0, kf = 0, ks = 0;
  double n_over_ks = 0;
  ErrorSummary errors;  ///< Table 1's six errors (eq3 unused: it reports none)
  double optim_mesh_min = 0, optim_angle_min = 0;
  std::string input, result;  ///< relative to the data directory; may be empty

  std::string input_stem() const { return input.empty() ? "" : fs::path(input).stem().string(); }
  std::string label() const { return fmt::format("#{} {} (fig. {}, τ {})", index, surface, fig, tau); }
};

std::vector<std::string> split(const std::string& s, char sep) {
  std::vector<std::string> out;
  std::string field;
  std::istringstream in(s);
  while (std::getline(in, field, sep)) out.push_back(field);
  if (!s.empty() && s.back() == sep) out.emplace_back();
  return out;
}

std::string trim(std::string s) {
  while (!s.empty() && std::isspace(static_cast<unsigned char>(s.back()))) s.pop_back();
  std::size_t i = 0;
  while (i < s.size() && std::isspace(static_cast<unsigned char>(s[i]))) ++i;
  return s.substr(i);
}

std::vector<PaperRow> read_table1(const fs::path& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path.string() + ": cannot read Table 1");
  std::string line;
  if (!std::getline(in, line)) throw std::runtime_error(path.string() + ": empty file");
  const std::vector<std::string> header = split(trim(line), ',');
  auto column = [&](const std::string& name) {
    for (std::size_t i = 0; i < header.size(); ++i)
      if (header[i] == name) return i;
    throw std::runtime_error(fmt::format("{}:1: no column '{}'", path.string(), name));
  };
  const std::size_t c_fig = column("fig"), c_surface = column("surface"), c_tau = column("tau"), c_n = column("N"),
                    c_ke = column("K_E"), c_kd = column("K_D"), c_kf = column("K_F"), c_ks = column("K_S"),
                    c_nks = column("N_over_K_S"), c_cavg = column("C_avg_deg"), c_cmax = column("C_max_deg"),
                    c_gavg = column("G_avg"), c_gmax = column("G_max"), c_oavg = column("O_avg"),
                    c_omax = column("O_max"), c_tm = column("optim_mesh_min"), c_ta = column("optim_angle_min"),
                    c_in = column("upstream_input"), c_res = column("upstream_result");
  std::vector<PaperRow> rows;
  int line_no = 1;
  while (std::getline(in, line)) {
    ++line_no;
    line = trim(line);
    if (line.empty()) continue;
    const std::vector<std::string> f = split(line, ',');
    if (f.size() != header.size())
      throw std::runtime_error(
          fmt::format("{}:{}: {} fields, the header has {}", path.string(), line_no, f.size(), header.size()));
    PaperRow r;
    r.index = static_cast<int>(rows.size()) + 1;
    try {
      r.fig = f[c_fig];
      r.surface = f[c_surface];
      r.tau = std::stod(f[c_tau]);
      r.n = std::stoi(f[c_n]);
      r.ke = std::stoi(f[c_ke]);
      r.kd = std::stoi(f[c_kd]);
      r.kf = std::stoi(f[c_kf]);
      r.ks = std::stoi(f[c_ks]);
      r.n_over_ks = std::stod(f[c_nks]);
      r.errors.c_avg = std::stod(f[c_cavg]);
      r.errors.c_max = std::stod(f[c_cmax]);
      r.errors.g_avg = std::stod(f[c_gavg]);
      r.errors.g_max = std::stod(f[c_gmax]);
      r.errors.o_avg = std::stod(f[c_oavg]);
      r.errors.o_max = std::stod(f[c_omax]);
      r.optim_mesh_min = std::stod(f[c_tm]);
      r.optim_angle_min = std::stod(f[c_ta]);
    } catch (const std::exception&) {
      throw std::runtime_error(fmt::format("{}:{}: a number field does not parse", path.string(), line_no));
    }
    r.input = f[c_in];
    r.result = f[c_res];
    rows.push_back(std::move(r));
  }
  return rows;
}

// ---------------------------------------------------------------------------------------------
// Options and results

struct Options {
  fs::path data_dir, run_dir, table, out = "build/table1", reference;
  std::string rows, variants = "result,ours,theirs-mesh", their_mesh = "run";
  bool quick = false, list = false, write_reference = false, check_reference = false, quiet = false,
       progress = false;
  int m = 0, n = 0, jobs = 1, threads = 0;
  bool merge_polygons = true;
  double polygon_tolerance = voussoir::PolygonClusterOptions{}.tolerance;
  double time_budget = 0;  ///< seconds per variant for the merge; 0: none
  /// Merge trials per variant; 0: none. A work budget rather than a time budget, so that a
  /// row it stops gives the same result on every machine.
  int trial_budget = kDefaultTrialBudget;
  double check_rel_tol = 1e-9;
  std::string command;  ///< how the run was started (for the Markdown)
};

struct VariantResult {
  std::string variant;
  std::string input;  ///< the file it starts from, relative to the data directory when inside it
  std::string status = "not run";  ///< "ok" or "failed"
  std::string error;
  int n = -1, ke = -1, kd = -1, kf = -1, ks = -1, ks_before = -1, kf_before = -1;
  std::optional<ErrorSummary> rigorous, upstream;
  double t_optimize = kNaN, t_build = kNaN, t_merge = kNaN, t_eval_rigorous = kNaN, t_eval_upstream = kNaN;
  double t_total = kNaN;  ///< optimize mesh + build + merge (result: reading + both evaluations)
  bool stopped_by_budget = false;
  int merge_trials = -1, merge_accepted = -1;
  long long merge_contacts = -1;  ///< contact evaluations of the merge
  /// ours: the optimised base mesh's worst vertex distance to the surface (here: the input
  /// mesh) and worst planarity, in mean edge lengths.
  double surface_distance = kNaN, worst_planarity = kNaN;

  bool ok() const { return status == "ok"; }
};

struct RowResult {
  PaperRow paper;
  std::string skipped;  ///< non-empty: why nothing ran
  std::vector<VariantResult> variants;
  double seconds = 0;
};

// ---------------------------------------------------------------------------------------------
// Logging

class Log {
 public:
  explicit Log(bool quiet) : quiet_(quiet), start_(Clock::now()) {}
  void line(const std::string& s) {
    if (quiet_) return;
    std::lock_guard<std::mutex> lock(mutex_);
    std::fprintf(stderr, "[%7.1f s] %s\n", since(start_), s.c_str());
    std::fflush(stderr);
  }

 private:
  bool quiet_;
  Clock::time_point start_;
  std::mutex mutex_;
};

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

// ---------------------------------------------------------------------------------------------
// Running the variants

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
  if (o.time_budget > 0) mo.time_budget_seconds = o.time_budget;
  if (o.trial_budget > 0) mo.trial_budget = o.trial_budget;
  return mo;
}

voussoir::MetricOptions upstream_metrics() {
  voussoir::MetricOptions mo;
  mo.definition = voussoir::MetricDefinition::kUpstream;
  return mo;
}

/// Fills the counts and errors of a merged build (ours and theirs-mesh).
void take_build(VariantResult& v, const voussoir::BuildResult& b, const voussoir::MergeResult& m) {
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
  const fs::path shell = dir / "shell_structure_optimized.obj", base = dir / "base_mesh_optimized.obj";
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

VariantResult run_ours(const PaperRow& row, const Options& o, voussoir::Progress* progress) {
  VariantResult v;
  v.variant = "ours";
  const fs::path input = o.data_dir / row.input;
  v.input = row.input;
  voussoir::RunOptions ro;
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
  if (!r.attempts.empty()) v.surface_distance = r.attempts.back().surface_distance;
  if (r.optimized && r.optimized->after.mean_edge_length > 0)
    v.worst_planarity = r.optimized->after.worst_planarity / r.optimized->after.mean_edge_length;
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

VariantResult run_theirs(const PaperRow& row, const Options& o, const fs::path& mesh_path,
                         voussoir::Progress* progress) {
  VariantResult v;
  v.variant = "theirs-mesh";
  // Named as in the data: upstream-run/<case>/... or result/... (whatever the folders are called here).
  const std::string in_run = relative_to(mesh_path, o.run_dir);
  v.input = in_run != mesh_path.string() ? "upstream-run/" + in_run : relative_to(mesh_path, o.data_dir);
  const voussoir::PolyMesh mesh = read_base_mesh(mesh_path);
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
  v.status = "ok";
  return v;
}

// ---------------------------------------------------------------------------------------------
// Formatting

std::string num(double v) {  // shortest round-trip form, empty for NaN
  if (std::isnan(v)) return "";
  return fmt::format("{}", v);
}
std::string num(int v) { return v < 0 ? "" : std::to_string(v); }

std::string fixed(double v, int digits) { return std::isnan(v) ? "–" : fmt::format("{:.{}f}", v, digits); }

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
  return v.variant == "ours" ? div(paper_seconds_mesh(p), v.t_optimize) : kNaN;
}
double speedup_angle(const PaperRow& p, const VariantResult& v) {
  return v.variant == "result" ? kNaN : div(paper_seconds_angle(p), v.t_merge);
}
double paper_total_for(const PaperRow& p, const VariantResult& v) {
  if (v.variant == "ours") return paper_seconds_mesh(p) + paper_seconds_angle(p);
  if (v.variant == "theirs-mesh") return paper_seconds_angle(p);
  return kNaN;
}
double speedup_total(const PaperRow& p, const VariantResult& v) { return div(paper_total_for(p, v), v.t_total); }
double ks_ratio(const PaperRow& p, const VariantResult& v) { return v.ks > 0 ? div(v.ks, p.ks) : kNaN; }
bool beats_paper(const PaperRow& p, const VariantResult& v) {
  return v.ok() && v.ks > 0 && v.ks <= p.ks && v.rigorous && v.rigorous->eq3;
}

// table1.csv holds the results, table1_times.csv the times (and what is derived from them),
// so that two runs can be compared file by file (scripts/compare-outputs).
const std::vector<std::string> kCsvColumns = {
    "row", "fig", "surface", "tau", "variant", "status", "input", "N", "K_E", "K_D", "K_F", "K_S",
    "K_F_before_merge", "K_S_before_merge", "N_over_K_S", "C_avg_deg", "C_max_deg", "G_avg", "G_max", "O_avg",
    "O_max", "eq3", "upstream_C_avg_deg", "upstream_C_max_deg", "upstream_G_avg", "upstream_G_max",
    "upstream_O_avg", "upstream_O_max", "upstream_eq3", "surface_distance_h", "worst_planarity_h",
    "stopped_by_budget", "merge_trials", "merge_accepted", "merge_contacts", "paper_N", "paper_K_E", "paper_K_D", "paper_K_F",
    "paper_K_S", "paper_N_over_K_S", "paper_C_avg_deg", "paper_C_max_deg", "paper_G_avg", "paper_G_max",
    "paper_O_avg", "paper_O_max", "K_S_ours_over_paper", "note"};
const std::vector<std::string> kTimeCsvColumns = {
    "row", "surface", "variant", "optimize_mesh_s", "build_s", "merge_s", "total_s", "evaluate_rigorous_s",
    "evaluate_upstream_s", "paper_optim_mesh_min", "paper_optim_angle_min", "speedup_mesh_paper_over_ours",
    "speedup_angle_paper_over_ours", "speedup_total_paper_over_ours"};

std::string csv_line(const std::map<std::string, std::string>& f, const std::vector<std::string>& columns) {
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
        {"row", num(p.index)}, {"fig", p.fig}, {"surface", p.surface}, {"tau", num(p.tau)},
        {"paper_N", num(p.n)}, {"paper_K_E", num(p.ke)}, {"paper_K_D", num(p.kd)}, {"paper_K_F", num(p.kf)},
        {"paper_K_S", num(p.ks)}, {"paper_N_over_K_S", num(p.n_over_ks)}, {"paper_C_avg_deg", num(p.errors.c_avg)},
        {"paper_C_max_deg", num(p.errors.c_max)}, {"paper_G_avg", num(p.errors.g_avg)}, {"paper_G_max", num(p.errors.g_max)},
        {"paper_O_avg", num(p.errors.o_avg)}, {"paper_O_max", num(p.errors.o_max)},
        {"paper_optim_mesh_min", num(p.optim_mesh_min)}, {"paper_optim_angle_min", num(p.optim_angle_min)}};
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
          f[prefix + "C_avg_deg"] = num(e->c_avg);
          f[prefix + "C_max_deg"] = num(e->c_max);
          f[prefix + "G_avg"] = num(e->g_avg);
          f[prefix + "G_max"] = num(e->g_max);
          f[prefix + "O_avg"] = num(e->o_avg);
          f[prefix + "O_max"] = num(e->o_max);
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
        f["surface_distance_h"] = num(v.surface_distance);
        f["worst_planarity_h"] = num(v.worst_planarity);
        if (v.variant != "result") f["stopped_by_budget"] = v.stopped_by_budget ? "1" : "0";
        f["merge_trials"] = num(v.merge_trials);
        f["merge_accepted"] = num(v.merge_accepted);
        f["merge_contacts"] = v.merge_contacts >= 0 ? std::to_string(v.merge_contacts) : std::string();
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
  int ours_rows = 0, ours_beats = 0, theirs_rows = 0, theirs_beats = 0;
  std::vector<std::string> ours_beats_names, ours_worse_names;
  double ours_total = 0, ours_opt = 0, ours_build = 0, ours_merge = 0, paper_total = 0, paper_mesh = 0,
         paper_angle = 0;
  double theirs_total = 0, theirs_paper = 0;
  int ran = 0, skipped = 0, failed = 0;
};

Summary summarize(const std::vector<RowResult>& rows) {
  Summary s;
  for (const RowResult& r : rows) {
    if (!r.skipped.empty()) {
      ++s.skipped;
      continue;
    }
    ++s.ran;
    for (const VariantResult& v : r.variants) {
      if (!v.ok()) {
        ++s.failed;
        continue;
      }
      const std::string name = fmt::format("#{} {}", r.paper.index, r.paper.surface);
      if (v.variant == "ours") {
        ++s.ours_rows;
        if (beats_paper(r.paper, v)) {
          ++s.ours_beats;
          s.ours_beats_names.push_back(name);
        } else {
          s.ours_worse_names.push_back(name);
        }
        s.ours_total += v.t_total;
        s.ours_opt += v.t_optimize;
        s.ours_build += v.t_build;
        s.ours_merge += v.t_merge;
        s.paper_mesh += paper_seconds_mesh(r.paper);
        s.paper_angle += paper_seconds_angle(r.paper);
        s.paper_total += paper_seconds_mesh(r.paper) + paper_seconds_angle(r.paper);
      } else if (v.variant == "theirs-mesh") {
        ++s.theirs_rows;
        if (beats_paper(r.paper, v)) ++s.theirs_beats;
        s.theirs_total += v.t_total;
        s.theirs_paper += paper_seconds_angle(r.paper);
      }
    }
  }
  return s;
}

std::string summary_text(const Summary& s, double wall) {
  std::string t;
  t += fmt::format("ours: K_S ≤ Table 1's with Eq. 3 met on {} of {} rows", s.ours_beats, s.ours_rows);
  if (!s.ours_worse_names.empty()) {
    std::string names;
    for (const auto& n : s.ours_worse_names) names += (names.empty() ? "" : ", ") + n;
    t += fmt::format(" (not on {})", names);
  }
  t += fmt::format("; theirs-mesh: on {} of {} rows.\n", s.theirs_beats, s.theirs_rows);
  t += fmt::format(
      "time, ours: {} s (optimize mesh {} s, build {} s, merge {} s) against Table 1's {} s (optim. mesh {} s, "
      "optim. angle {} s) on the same rows: paper / ours = {}",
      secs(s.ours_total), secs(s.ours_opt), secs(s.ours_build), secs(s.ours_merge), secs(s.paper_total),
      secs(s.paper_mesh), secs(s.paper_angle), ratio(div(s.paper_total, s.ours_total)));
  t += fmt::format("; theirs-mesh: build + merge {} s against optim. angle {} s ({}).\n", secs(s.theirs_total),
                   secs(s.theirs_paper), ratio(div(s.theirs_paper, s.theirs_total)));
  t += fmt::format("{} rows run, {} skipped, {} variants failed; wall-clock {} s.", s.ran, s.skipped, s.failed,
                   secs(wall));
  return t;
}

std::string machine_line(const Options& o, double wall) {
  double load[3] = {0, 0, 0};
  const int nl = getloadavg(load, 3);
  char date[64] = "";
  const std::time_t now = std::time(nullptr);
  std::strftime(date, sizeof date, "%Y-%m-%d %H:%M", std::localtime(&now));
  return fmt::format("{}, {} hardware threads, TBB concurrency {}, --jobs {}; load average at the end {}; "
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
      "Merge: m = {}, n = {} (0 = all), merges across polygon clusters {}, polygon tolerance {}{}. "
      "Variants: *authors' result* = their result shell evaluated by voussoir; *ours* = voussoir's whole "
      "pipeline from the Model_remeshed input (optimize mesh, build, merge); *theirs-mesh* = voussoir's build + "
      "merge on the authors' optimized base mesh. Table 1's errors are under the authors' (upstream) rules; "
      "Eq. 3 is decided by the rigorous ones.\n\n",
      o.m, o.n, o.merge_polygons ? "on" : "off", o.polygon_tolerance,
      budget_text(o));

  auto err = [](const std::optional<ErrorSummary>& e, int which) -> std::string {
    if (!e) return "–";
    if (which == 0) return fixed(e->c_avg, 3) + " / " + fixed(e->c_max, 3);
    if (which == 1) return fixed(e->g_avg, 4) + " / " + fixed(e->g_max, 4);
    return fixed(e->o_avg, 4) + " / " + fixed(e->o_max, 4);
  };
  auto paper_err = [](const PaperRow& p, int which) -> std::string {
    if (which == 0) return fixed(p.errors.c_avg, 3) + " / " + fixed(p.errors.c_max, 3);
    if (which == 1) return fixed(p.errors.g_avg, 4) + " / " + fixed(p.errors.g_max, 4);
    return fixed(p.errors.o_avg, 4) + " / " + fixed(p.errors.o_max, 4);
  };
  auto row_name = [](const PaperRow& p) { return fmt::format("{} {} ({}, τ {})", p.index, p.surface, p.fig, p.tau); };

  md += "## Overview\n\n";
  md += "| # | row (fig., τ) | N | K_E, K_D | K_S Table 1 | K_S ours | K_S theirs-mesh | Eq. 3: authors' result / ours / "
        "theirs-mesh | time Table 1 (s) | time ours (s) | paper / ours |\n";
  md += "| ---: | --- | ---: | ---: | ---: | ---: | ---: | :---: | ---: | ---: | ---: |\n";
  for (const RowResult& r : rows) {
    if (!r.skipped.empty()) continue;
    const PaperRow& p = r.paper;
    const VariantResult* by[3] = {nullptr, nullptr, nullptr};
    for (const VariantResult& v : r.variants)
      for (int k = 0; k < 3; ++k)
        if (v.variant == kVariants[k]) by[k] = &v;
    auto ks = [&](const VariantResult* v) -> std::string {
      if (v == nullptr) return "";
      if (!v->ok()) return "failed";
      return beats_paper(p, *v) ? fmt::format("**{}**", v->ks) : num(v->ks);
    };
    auto eq3 = [](const VariantResult* v) -> std::string {
      if (v == nullptr) return "–";
      if (!v->ok() || !v->rigorous) return "?";
      return v->rigorous->eq3 ? "pass" : "fail";
    };
    const VariantResult* ours = by[1] != nullptr && by[1]->ok() ? by[1] : nullptr;
    md += fmt::format("| {} | {} ({}, τ {}) | {} | {}, {} | {} | {} | {} | {} / {} / {} | {} | {}{} | {} |\n", p.index,
                      p.surface, p.fig, p.tau, p.n, p.ke, p.kd, p.ks, ks(by[1]), ks(by[2]), eq3(by[0]), eq3(by[1]),
                      eq3(by[2]), secs(paper_seconds_mesh(p) + paper_seconds_angle(p)),
                      ours ? secs(ours->t_total) : "–", ours && ours->stopped_by_budget ? " (budget)" : "",
                      ours ? ratio(speedup_total(p, *ours)) : "–");
  }
  md += "\nK_S in bold: at most Table 1's with Eq. 3 (rigorous) met. Time: Table 1's optim. mesh + optim. angle "
        "minutes × 60; ours: optimize mesh + build + merge. \"(budget)\": the merge stopped at the time budget.\n\n";

  md += "## Counts and errors (rigorous metrics of the final M′)\n\n";
  md += "| # row | source | N | K_E | K_D | K_F | K_S | K_S / paper | N/K_S | C avg / max (°) | G avg / max | "
        "O avg / max | Eq. 3 | surface dist. (h) |\n";
  md += "| --- | --- | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: | :---: | ---: |\n";
  for (const RowResult& r : rows) {
    if (!r.skipped.empty()) continue;
    const PaperRow& p = r.paper;
    md += fmt::format("| {} | Table 1 | {} | {} | {} | {} | {} | | {:.1f} | {} | {} | {} | (upstream) | |\n",
                      row_name(p), p.n, p.ke, p.kd, p.kf, p.ks, p.n_over_ks, paper_err(p, 0), paper_err(p, 1),
                      paper_err(p, 2));
    for (const VariantResult& v : r.variants) {
      if (!v.ok()) {
        md += fmt::format("| | {} | failed: {} | | | | | | | | | | | |\n", variant_name(v), md_cell(v.error));
        continue;
      }
      const bool counts = v.ks > 0;
      md += fmt::format("| | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} |\n", variant_name(v), v.n,
                        counts ? num(v.ke) : "–", counts ? num(v.kd) : "–", counts ? num(v.kf) : "–",
                        counts ? (beats_paper(p, v) ? fmt::format("**{}**", v.ks) : num(v.ks)) : "–",
                        counts ? fixed(ks_ratio(p, v), 2) : "–",
                        counts ? fixed(static_cast<double>(v.n) / v.ks, 1) : "–", err(v.rigorous, 0),
                        err(v.rigorous, 1), err(v.rigorous, 2),
                        v.rigorous ? (v.rigorous->eq3 ? "pass" : "**fail**") : "–",
                        std::isnan(v.surface_distance) ? "" : fixed(v.surface_distance, 2));
    }
  }
  md += "\nK_S in bold: at most Table 1's with Eq. 3 met. K_S and K_F are after the merge (K_F drops when "
        "merges across polygon clusters empty one). Surface dist.: ours, the optimized base mesh's worst vertex "
        "distance to the input mesh in mean edge lengths h (`voussoir run` accepts up to 0.5 h in its outer loop; "
        "with the row's K_E, K_D fixed it is reported, not enforced).\n\n";

  md += "## Errors under the authors' (upstream) rules, as Table 1 computes them\n\n";
  md += "| # row | source | C avg / max (°) | G avg / max | O avg / max | Eq. 3 (upstream) |\n";
  md += "| --- | --- | ---: | ---: | ---: | :---: |\n";
  for (const RowResult& r : rows) {
    if (!r.skipped.empty()) continue;
    const PaperRow& p = r.paper;
    md += fmt::format("| {} | Table 1 | {} | {} | {} | |\n", row_name(p), paper_err(p, 0), paper_err(p, 1),
                      paper_err(p, 2));
    for (const VariantResult& v : r.variants) {
      if (!v.ok()) continue;
      md += fmt::format("| | {} | {} | {} | {} | {} |\n", variant_name(v), err(v.upstream, 0), err(v.upstream, 1),
                        err(v.upstream, 2), v.upstream ? (v.upstream->eq3 ? "pass" : "fail") : "–");
    }
  }

  md += "\n## Times (seconds; Table 1's minutes × 60)\n\n";
  md += "| # row | source | optimize mesh | build | merge | total | Table 1 optim. mesh | Table 1 optim. angle | "
        "paper / ours: mesh | angle | total |\n";
  md += "| --- | --- | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: |\n";
  for (const RowResult& r : rows) {
    if (!r.skipped.empty()) continue;
    const PaperRow& p = r.paper;
    bool first = true;
    for (const VariantResult& v : r.variants) {
      if (!v.ok() || v.variant == "result") continue;
      md += fmt::format("| {} | {} | {} | {} | {}{} | {} | {} | {} | {} | {} | {} |\n", first ? row_name(p) : "",
                        v.variant, v.variant == "ours" ? secs(v.t_optimize) : "–", secs(v.t_build), secs(v.t_merge),
                        v.stopped_by_budget ? " (budget)" : "", secs(v.t_total), secs(paper_seconds_mesh(p)),
                        secs(paper_seconds_angle(p)), ratio(speedup_mesh(p, v)), ratio(speedup_angle(p, v)),
                        ratio(speedup_total(p, v)));
      first = false;
    }
  }
  md += "\nTotal = optimize mesh + build + merge (theirs-mesh: build + merge, against Table 1's optim. angle "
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
  return {{"m", o.m},
          {"n", o.n},
          {"merge_polygons", o.merge_polygons},
          {"polygon_tolerance", o.polygon_tolerance},
          {"their_mesh", o.their_mesh}};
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
    ordered_json row = {{"row", r.paper.index}, {"fig", r.paper.fig}, {"surface", r.paper.surface},
                        {"tau", r.paper.tau},   {"input", r.paper.input}};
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
        x["seconds"] = {{"optimize_mesh", t(v.t_optimize)}, {"build", t(v.t_build)},       {"merge", t(v.t_merge)},
                        {"total", t(v.t_total)},            {"evaluate_rigorous", t(v.t_eval_rigorous)},
                        {"evaluate_upstream", t(v.t_eval_upstream)}};
        if (!std::isnan(v.surface_distance))
          x["mesh"] = {{"surface_distance_h", v.surface_distance}, {"worst_planarity_h", v.worst_planarity}};
        x["stopped_by_budget"] = v.stopped_by_budget;
        if (v.merge_trials >= 0)
          x["merge"] = {{"trials", v.merge_trials}, {"accepted", v.merge_accepted}, {"contacts", v.merge_contacts}};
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

// ---------------------------------------------------------------------------------------------
// The reference (regression check)

ordered_json make_reference(const std::vector<RowResult>& rows, const Options& o) {
  ordered_json j;
  j["about"] =
      "Reference values of voussoir_table1 (scripts/bench table1): K_S and the six rigorous errors of the final "
      "structure per row and variant, produced by this project. `scripts/bench table1 --quick --check-reference` "
      "fails when K_S grows, Eq. 3 breaks, or (at the same K_S) an error grows by more than the relative "
      "tolerance; regenerate with `scripts/bench table1 --quick --write-reference`.";
  j["options"] = options_json(o);
  ordered_json list = ordered_json::array();
  for (const RowResult& r : rows) {
    if (!r.skipped.empty()) continue;
    ordered_json vs = ordered_json::object();
    for (const VariantResult& v : r.variants) {
      if (!v.ok()) continue;
      ordered_json x;
      x["input"] = v.input;
      x["K_S"] = v.ks > 0 ? ordered_json(v.ks) : ordered_json(nullptr);
      x.update(errors_json(v.rigorous));
      vs[v.variant] = std::move(x);
    }
    list.push_back({{"row", r.paper.index}, {"surface", r.paper.surface}, {"input", r.paper.input_stem()},
                    {"variants", std::move(vs)}});
  }
  j["rows"] = std::move(list);
  return j;
}

/// Compares the run with the reference. Returns true when nothing got worse.
bool check_reference(const std::vector<RowResult>& rows, const ordered_json& ref, const Options& o) {
  if (ref.contains("options") && ref["options"] != options_json(o)) {
    std::fprintf(stderr, "table1: the reference was made with options %s, this run uses %s: not comparable\n",
                 ref["options"].dump().c_str(), options_json(o).dump().c_str());
    return false;
  }
  std::map<std::string, const ordered_json*> by_input;
  for (const auto& r : ref.at("rows")) by_input[r.at("input").get<std::string>()] = &r;
  int compared = 0, worse = 0, better = 0;
  std::vector<std::string> notes;
  for (const RowResult& r : rows) {
    const std::string name = fmt::format("#{} {} ({})", r.paper.index, r.paper.surface, r.paper.input_stem());
    const auto it = by_input.find(r.paper.input_stem());
    if (!r.skipped.empty()) {
      if (it != by_input.end()) notes.push_back(fmt::format("{}: skipped ({}), not compared", name, r.skipped));
      continue;
    }
    if (it == by_input.end()) {
      notes.push_back(fmt::format("{}: not in the reference", name));
      continue;
    }
    const ordered_json& rv = it->second->at("variants");
    for (const VariantResult& v : r.variants) {
      const std::string what = name + " " + v.variant;
      if (!rv.contains(v.variant)) {
        notes.push_back(what + ": not in the reference");
        continue;
      }
      const ordered_json& x = rv[v.variant];
      if (x.contains("input") && x["input"].get<std::string>() != v.input) {
        notes.push_back(fmt::format("{}: input {}, the reference's is {}: not compared", what, v.input,
                                    x["input"].get<std::string>()));
        continue;
      }
      if (!v.ok()) {
        std::fprintf(stderr, "  WORSE  %s: failed (%s); the reference has values\n", what.c_str(), v.error.c_str());
        ++worse;
        continue;
      }
      ++compared;
      int ks_change = 0;  // -1 better, +1 worse
      if (!x["K_S"].is_null()) {
        const int ref_ks = x["K_S"].get<int>();
        if (v.ks > ref_ks) {
          std::fprintf(stderr, "  WORSE  %s: K_S %d, reference %d\n", what.c_str(), v.ks, ref_ks);
          ++worse;
          ks_change = 1;
        } else if (v.ks < ref_ks) {
          std::fprintf(stderr, "  better %s: K_S %d, reference %d\n", what.c_str(), v.ks, ref_ks);
          ++better;
          ks_change = -1;
        }
      }
      if (x.value("eq3", false) && !v.rigorous->eq3) {
        std::fprintf(stderr, "  WORSE  %s: Eq. 3 fails; it holds in the reference\n", what.c_str());
        ++worse;
      }
      if (ks_change < 0) continue;  // fewer templates: the errors describe another structure
      const ordered_json now_json = errors_json(v.rigorous);
      for (int i = 0; i < 6; ++i) {
        const char* k = voussoir::detail::error_keys()[i];
        if (x[k].is_null()) continue;
        const double ref_v = x[k].get<double>(), now = now_json[k].get<double>();
        const double slack = o.check_rel_tol * std::abs(ref_v) + 1e-300;
        if (now > ref_v + slack || std::isnan(now)) {
          std::fprintf(stderr, "  WORSE  %s: %s %.17g, reference %.17g (+%.3g relative)\n", what.c_str(), k, now,
                       ref_v, ref_v != 0 ? (now - ref_v) / std::abs(ref_v) : kInf);
          ++worse;
        } else if (now < ref_v - slack) {
          std::fprintf(stderr, "  better %s: %s %.17g, reference %.17g\n", what.c_str(), k, now, ref_v);
          ++better;
        }
      }
    }
  }
  for (const auto& n : notes) std::fprintf(stderr, "  note   %s\n", n.c_str());
  if (worse > 0) {
    std::fprintf(stderr,
                 "table1: reference check FAILED: %d value(s) worse than %s (%d row-variants compared, relative "
                 "tolerance %g)\n",
                 worse, o.reference.string().c_str(), compared, o.check_rel_tol);
    return false;
  }
  std::fprintf(stderr, "table1: reference check passed (%d row-variants compared against %s)\n", compared,
               o.reference.string().c_str());
  if (better > 0)
    std::fprintf(stderr,
                 "table1: %d value(s) improved on the reference: regenerate it with `scripts/bench table1 --quick "
                 "--write-reference` and commit benchmarks/table1_reference.json\n",
                 better);
  return true;
}

// ---------------------------------------------------------------------------------------------
// Row selection

std::string lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}
std::string squash(const std::string& s) {  // lower case, no spaces, dashes or underscores
  std::string out;
  for (char c : lower(s))
    if (c != ' ' && c != '-' && c != '_') out += c;
  return out;
}

/// The rows selected by a comma-separated list of 1-based indices, surface names (any case,
/// spaces optional: "monkey saddle", "MonkeySaddle") or input basenames ("Dome_F45",
/// "Dome_F45.obj"). Throws for a selector that matches nothing.
std::vector<int> select_rows(const std::vector<PaperRow>& rows, const std::vector<std::string>& selectors) {
  std::set<int> chosen;
  for (std::string sel : selectors) {
    sel = trim(sel);
    if (sel.empty()) continue;
    bool matched = false;
    if (std::all_of(sel.begin(), sel.end(), [](char c) { return std::isdigit(static_cast<unsigned char>(c)); })) {
      const int k = std::stoi(sel);
      if (k < 1 || k > static_cast<int>(rows.size()))
        throw std::invalid_argument(fmt::format("--rows: no row {} (Table 1 has rows 1 to {})", k, rows.size()));
      chosen.insert(k);
      continue;
    }
    const std::string stem = fs::path(sel).extension() == ".obj" ? fs::path(sel).stem().string() : sel;
    for (const PaperRow& r : rows)
      if (squash(r.surface) == squash(sel) || (!r.input.empty() && lower(r.input_stem()) == lower(stem))) {
        chosen.insert(r.index);
        matched = true;
      }
    if (!matched)
      throw std::invalid_argument(fmt::format(
          "--rows: '{}' matches no row (give 1-based row numbers, surface names or input basenames; see --list)", sel));
  }
  return {chosen.begin(), chosen.end()};
}

// ---------------------------------------------------------------------------------------------

std::string variant_line(const PaperRow& p, const VariantResult& v) {
  if (!v.ok()) return fmt::format("#{} {} {}: FAILED: {}", p.index, p.surface, v.variant, v.error);
  std::string s = fmt::format("#{} {} {}: N {}", p.index, p.surface, v.variant, v.n);
  if (v.ks > 0) s += fmt::format("  K_F {} K_S {} -> {} (Table 1: {})", v.kf, v.ks_before, v.ks, p.ks);
  if (v.rigorous)
    s += fmt::format("  {} Eq. 3 {}", voussoir::errors_text(*v.rigorous), v.rigorous->eq3 ? "pass" : "FAIL");
  if (v.variant == "ours")
    s += fmt::format("  [optimize mesh {} s, build {} s, merge {} s{}]", secs(v.t_optimize), secs(v.t_build),
                     secs(v.t_merge), v.stopped_by_budget ? ", stopped by the budget" : "");
  else if (v.variant == "theirs-mesh")
    s += fmt::format("  [build {} s, merge {} s{}]", secs(v.t_build), secs(v.t_merge),
                     v.stopped_by_budget ? ", stopped by the budget" : "");
  else
    s += fmt::format("  [read + evaluate {} s]", secs(v.t_total));
  return s;
}

RowResult run_row(const PaperRow& row, const Options& o, const std::set<std::string>& variants, Log& log) {
  RowResult rr;
  rr.paper = row;
  const auto t0 = Clock::now();
  const bool has_input = !row.input.empty() && fs::is_regular_file(o.data_dir / row.input);
  const bool has_result =
      !row.result.empty() && fs::is_regular_file(o.data_dir / row.result / "shell_structure_optimized.obj") &&
      fs::is_regular_file(o.data_dir / row.result / "base_mesh_optimized.obj");
  const std::optional<fs::path> mesh = their_mesh(row, o);
  if (!has_input && !has_result && !mesh) {
    rr.skipped = row.input.empty() ? "no input in the authors' data (Table 1 names none for this row)"
                                   : fmt::format("input {} not found under {}", row.input, o.data_dir.string());
    return rr;
  }
  auto attempt = [&](const std::string& name, auto&& fn) {
    if (!variants.count(name)) return;
    VariantResult v;
    VariantProgress progress(o.progress ? &log : nullptr, fmt::format("#{} {} {}", row.index, row.surface, name));
    try {
      v = fn(&progress);
    } catch (const std::exception& e) {
      v = VariantResult{};
      v.variant = name;
      v.status = "failed";
      v.error = e.what();
    }
    log.line(variant_line(row, v));
    rr.variants.push_back(std::move(v));
  };
  if (has_result) attempt("result", [&](voussoir::Progress*) { return run_result(row, o); });
  if (has_input) attempt("ours", [&](voussoir::Progress* p) { return run_ours(row, o, p); });
  if (mesh) attempt("theirs-mesh", [&](voussoir::Progress* p) { return run_theirs(row, o, *mesh, p); });
  if (rr.variants.empty()) rr.skipped = "none of the selected variants has its input for this row";
  rr.seconds = since(t0);
  return rr;
}

fs::path env_path(const char* name, const fs::path& fallback) {
  const char* v = std::getenv(name);
  return v != nullptr && *v != '\0' ? fs::path(v) : fallback;
}

int run(Options& o) {
  const std::vector<PaperRow> table = read_table1(o.table);
  if (o.list) {
    for (const PaperRow& r : table) {
      const bool in = !r.input.empty() && fs::is_regular_file(o.data_dir / r.input);
      const bool res = !r.result.empty() && fs::is_directory(o.data_dir / r.result);
      const auto mesh = their_mesh(r, o);
      std::string have;
      if (res) have += " result";
      if (in) have += " ours";
      if (mesh) have += " theirs-mesh";
      fmt::print("{:>2}  fig {:<2}  {:<15} τ {:<5}  N {:>4}  {:<32} {}\n", r.index, r.fig, r.surface, r.tau, r.n,
                 r.input.empty() ? "(no input)" : r.input_stem(), have.empty() ? "skipped" : trim(have));
    }
    return kOk;
  }
  if (!fs::is_directory(o.data_dir)) {
    const std::string msg = fmt::format(
        "table1: data directory '{}' not found: set VOUSSOIR_DATA_DIR to the authors' data (../shared/data/upstream)",
        o.data_dir.string());
    if (o.check_reference) {
      std::printf("%s; reference check skipped\n", msg.c_str());
      return kOk;
    }
    std::fprintf(stderr, "%s\n", msg.c_str());
    return kBadInput;
  }

  std::vector<std::string> selectors = split(o.rows, ',');
  if (o.quick) selectors.insert(selectors.end(), kQuickRows.begin(), kQuickRows.end());
  std::vector<int> chosen;
  if (selectors.empty()) {
    for (const PaperRow& r : table) chosen.push_back(r.index);
  } else {
    chosen = select_rows(table, selectors);
  }
  std::set<std::string> variants;
  for (const std::string& v : split(o.variants, ',')) {
    const std::string t = trim(v);
    if (t.empty()) continue;
    if (std::find(kVariants.begin(), kVariants.end(), t) == kVariants.end())
      throw std::invalid_argument(fmt::format("--variants: unknown variant '{}' (result, ours, theirs-mesh)", t));
    variants.insert(t);
  }

  std::unique_ptr<tbb::global_control> limit;
  if (o.threads > 0)
    limit = std::make_unique<tbb::global_control>(tbb::global_control::max_allowed_parallelism,
                                                  static_cast<std::size_t>(o.threads));
  Log log(o.quiet);
  log.line(fmt::format("table1: {} rows, --jobs {}, TBB concurrency {}, data {}", chosen.size(), o.jobs,
                       tbb::info::default_concurrency(), o.data_dir.string()));

  // Rows are handed to --jobs worker threads, each with its own TBB arena of all cores; when
  // parallel, the rows that took the authors longest (Table 1's minutes) go first, so that the
  // long ones do not come last.
  std::vector<int> order = chosen;
  auto paper_minutes = [&](int k) { return table[k - 1].optim_mesh_min + table[k - 1].optim_angle_min; };
  if (o.jobs > 1)
    std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return paper_minutes(a) > paper_minutes(b); });
  std::vector<std::optional<RowResult>> results(table.size() + 1);
  std::atomic<std::size_t> next{0};
  std::exception_ptr fatal;
  std::mutex fatal_mutex, results_mutex;
  const auto start = Clock::now();
  fs::create_directories(o.out);
  // The outputs so far, after every row (under results_mutex), so that an interrupted run
  // leaves the rows it finished.
  auto write_partial = [&] {
    std::vector<RowResult> done;
    for (int k : chosen)
      if (results[k]) done.push_back(*results[k]);
    const double wall = since(start);
    voussoir::write_file_atomically(o.out / "table1.csv", make_csv(done, kCsvColumns));
    voussoir::write_file_atomically(o.out / "table1_times.csv", make_csv(done, kTimeCsvColumns));
    std::string md = make_markdown(done, o, wall);
    md.insert(md.find('\n') + 1, fmt::format("\n*In progress: {} of {} rows done.*\n", done.size(), chosen.size()));
    voussoir::write_file_atomically(o.out / "table1.md", md);
    voussoir::write_file_atomically(o.out / "table1.json", make_json(done, o, wall).dump(1) + "\n");
  };
  auto worker = [&] {
    tbb::task_arena arena;
    for (;;) {
      const std::size_t k = next++;
      if (k >= order.size()) return;
      const PaperRow& row = table[order[k] - 1];
      try {
        RowResult rr = arena.execute([&] { return run_row(row, o, variants, log); });
        std::lock_guard<std::mutex> lock(results_mutex);
        results[row.index] = std::move(rr);
        write_partial();
      } catch (...) {
        std::lock_guard<std::mutex> lock(fatal_mutex);
        if (!fatal) fatal = std::current_exception();
        return;
      }
    }
  };
  const int jobs = std::max(1, std::min<int>(o.jobs, static_cast<int>(order.size())));
  if (jobs == 1) {
    worker();
  } else {
    std::vector<std::thread> pool;
    for (int j = 0; j < jobs; ++j) pool.emplace_back(worker);
    for (auto& t : pool) t.join();
  }
  if (fatal) std::rethrow_exception(fatal);
  const double wall = since(start);

  std::vector<RowResult> rows;
  for (int k : chosen) rows.push_back(std::move(*results[k]));
  for (const RowResult& r : rows)
    if (!r.skipped.empty()) log.line(fmt::format("{}: skipped: {}", r.paper.label(), r.skipped));

  voussoir::write_file_atomically(o.out / "table1.csv", make_csv(rows, kCsvColumns));
  voussoir::write_file_atomically(o.out / "table1_times.csv", make_csv(rows, kTimeCsvColumns));
  const std::string md = make_markdown(rows, o, wall);
  voussoir::write_file_atomically(o.out / "table1.md", md);
  voussoir::write_file_atomically(o.out / "table1.json", make_json(rows, o, wall).dump(1) + "\n");
  if (!o.quiet)
    std::printf("%s\n", md.c_str());
  else
    std::printf("%s\n", summary_text(summarize(rows), wall).c_str());
  std::printf("wrote %s, %s, %s and %s\n", (o.out / "table1.md").string().c_str(),
              (o.out / "table1.csv").string().c_str(), (o.out / "table1_times.csv").string().c_str(),
              (o.out / "table1.json").string().c_str());

  std::fflush(stdout);  // before the reference messages on stderr
  int status = kOk;
  if (o.write_reference) {
    for (const RowResult& r : rows)
      for (const VariantResult& v : r.variants)
        if (v.stopped_by_budget)
          throw std::runtime_error(fmt::format(
              "#{} {} {}: the merge stopped at the time budget, so its values depend on the machine: not "
              "writing the reference (give a larger --time-budget, or 0)",
              r.paper.index, r.paper.surface, v.variant));
    voussoir::write_file_atomically(o.reference, make_reference(rows, o).dump(1) + "\n");
    std::printf("wrote the reference %s\n", o.reference.string().c_str());
  }
  if (o.check_reference) {
    std::ifstream in(o.reference);
    if (!in) throw std::runtime_error(o.reference.string() + ": cannot read the reference");
    ordered_json ref;
    try {
      ref = ordered_json::parse(in);
    } catch (const std::exception& e) {
      throw std::runtime_error(o.reference.string() + ": " + e.what());
    }
    if (!check_reference(rows, ref, o)) status = kCheckFailed;
  }
  return status;
}

}  // namespace

int main(int argc, char** argv) {
  Options o;
  o.data_dir = env_path("VOUSSOIR_DATA_DIR", fs::path(VOUSSOIR_SOURCE_DIR) / ".." / "shared" / "data" / "upstream");
  o.table = fs::path(VOUSSOIR_SOURCE_DIR) / "datasets" / "paper" / "table1.csv";
  o.reference = fs::path(VOUSSOIR_SOURCE_DIR) / "benchmarks" / "table1_reference.json";
  bool no_merge_polygons = false;
  std::string run_dir;

  CLI::App app{
      "Reproduces Table 1 of Chen et al. 2023 on the authors' data: for each row with an input, evaluates the\n"
      "authors' result shell (variant result), runs voussoir's whole pipeline from the remeshed input (ours)\n"
      "and build + merge on the authors' optimized base mesh (theirs-mesh); writes table1.csv, table1_times.csv,\n"
      "table1.json into --out with Table 1's values, times and ratios beside ours.",
      "voussoir_table1"};
  app.get_formatter()->column_width(34);
  app.add_option("--rows", o.rows,
                 "comma-separated subset: 1-based row numbers of table1.csv, surface names or input basenames "
                 "(e.g. 21,Cylinder,Roof_6^3_F133; default: all rows)");
  app.add_flag("--quick", o.quick, "the quick subset: Dome_F45, Arch_4-8^2_F81, Hyperbolic_3^2-4-3-4_F103, Roof_6^3_F133");
  app.add_option("--variants", o.variants, "comma-separated: result, ours, theirs-mesh (default: all three)");
  app.add_option("--m", o.m, "merge: m, clusters to modify tried per round (default 0 = all)")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--n", o.n, "merge: n, targets tried per cluster to modify (default 0 = all)")
      ->check(CLI::NonNegativeNumber);
  auto* mp = app.add_flag("--merge-polygons", o.merge_polygons,
                          "merge: also merge across polygon clusters with the same edge IDs (default on)");
  app.add_flag("--no-merge-polygons", no_merge_polygons, "merge: only within polygon clusters (the paper's rule)")
      ->excludes(mp);
  app.add_option("--polygon-tolerance", o.polygon_tolerance,
                 "polygon clusters: largest fan-diagonal distance to the centroid, fraction of the mean edge length "
                 "(default 0.05; inf = edge-ID groups, like the authors' K_F)")
      ->check(CLI::Validator(
          [](std::string& text) -> std::string {
            try {
              std::size_t used = 0;
              const double v = std::stod(text, &used);
              if (used == text.size() && v >= 0) return "";
            } catch (...) {
            }
            return "must be a number >= 0 or inf, got '" + text + "'";
          },
          "TOLERANCE"));
  app.add_option("--their-mesh", o.their_mesh,
                 "theirs-mesh input: run = upstream-run/<case>/ when it exists, else result/ (default); result = the "
                 "other way round")
      ->check(CLI::IsMember({"run", "result"}));
  app.add_option("--time-budget", o.time_budget,
                 "seconds per variant given to the merge, which stops (valid) when they run out; where it is "
                 "reached, the result depends on the machine's speed (default 0 = none)")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--trial-budget", o.trial_budget,
                 fmt::format("merge trials per variant, after which the merge stops (valid): the same result on "
                             "every machine; the mesh optimisation has no budget (default {}; 0 = none)",
                             kDefaultTrialBudget))
      ->check(CLI::NonNegativeNumber);
  app.add_option("--jobs", o.jobs, "rows run in parallel, each on its own thread with a TBB arena (default 1)")
      ->check(CLI::PositiveNumber);
  app.add_option("--threads", o.threads, "TBB threads in total (default: all cores)")->check(CLI::NonNegativeNumber);
  app.add_option("--out", o.out, "output directory (default build/table1)");
  app.add_option("--data-dir", o.data_dir, "the authors' data (default $VOUSSOIR_DATA_DIR, else ../shared/data/upstream)");
  app.add_option("--upstream-run-dir", run_dir,
                 "their code's runs on our machines (default $VOUSSOIR_UPSTREAM_RUN_DIR, else DATA_DIR/../upstream-run)");
  app.add_option("--table", o.table, "Table 1 CSV (default datasets/paper/table1.csv)");
  auto* wr = app.add_flag("--write-reference", o.write_reference,
                          "write K_S and the six rigorous errors of every row and variant to --reference");
  app.add_flag("--check-reference", o.check_reference,
               "compare with --reference: exit 1 if K_S grows, Eq. 3 breaks or (same K_S) an error grows by more "
               "than --check-tolerance; exit 0 with a message when the data directory is absent")
      ->excludes(wr);
  app.add_option("--reference", o.reference, "reference file (default benchmarks/table1_reference.json)");
  app.add_option("--check-tolerance", o.check_rel_tol, "relative tolerance of --check-reference (default 1e-9)")
      ->check(CLI::NonNegativeNumber);
  app.add_flag("--list", o.list, "list Table 1's rows and which variants have inputs, and exit");
  app.add_flag("--progress", o.progress, "also the stages' own progress reports (at most one per 10 s per variant)");
  app.add_flag("--quiet", o.quiet, "no progress lines and no Markdown on stdout (only the summary)");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? kOk : kBadInput;
  }
  if (no_merge_polygons) o.merge_polygons = false;
  o.run_dir = !run_dir.empty() ? fs::path(run_dir) : env_path("VOUSSOIR_UPSTREAM_RUN_DIR", o.data_dir / ".." / "upstream-run");
  if (const char* c = std::getenv("VOUSSOIR_TABLE1_COMMAND"); c != nullptr && *c != '\0') {
    o.command = c;
  } else {
    o.command = "voussoir_table1";
    for (int i = 1; i < argc; ++i) o.command += std::string(" ") + argv[i];
  }
  try {
    return run(o);
  } catch (const std::invalid_argument& e) {
    std::fprintf(stderr, "voussoir_table1: error: %s\n", e.what());
    return kBadInput;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "voussoir_table1: error: %s\n", e.what());
    return kInternal;
  }
}
