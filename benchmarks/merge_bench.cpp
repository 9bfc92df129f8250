// The cluster merge of §5.2 ("Optim. Angle" in Table 1) against the paper authors' code.
//
// Cases: every directory of $VOUSSOIR_UPSTREAM_RUN_DIR (default:
// $VOUSSOIR_DATA_DIR/../upstream-run, the authors' code run on this project's machines). Each holds
// base_mesh_optimized.obj (their optimized base mesh) and reported_metrics.json (what their code
// reported: params.thickness τ, params.edgeK K_E, params.dihedralK K_D, K_S_blockClusterNum, and
// time_wall_s.opt_cutting_plane, the wall-clock seconds of their merge step).
//
// Per case, build_shell(τ, K_E, K_D) runs once, outside the timed region; each iteration merges
// a fresh copy of that build (merge_clusters works in place) and only merge_clusters itself is
// timed (manual wall-clock time: the merge runs on all TBB threads, and the authors' times are
// wall-clock times too). Four benchmarks per case:
//   merge/<case>/{mn10,exhaustive}/{tol_inf,tol_0.05}
// mn10: the paper's m = n = 10 (MergeOptions defaults); exhaustive: m = n = 0 (all of them).
// tol_inf: polygon clusters = groups of equal edge-ID sequences, like the authors' K_F
// (PolygonClusterOptions::tolerance = infinity); tol_0.05: voussoir's default tolerance.
//
// Counters: N, K_F (ours, theirs), K_S before/after the merge, their K_S, Table 1's K_S, Eq. 3
// before/after (1/0, under the build's rigorous metrics), merge seconds (ours, per iteration:
// merge_s wall-clock, the benchmark's time; merge_cpu_s CPU time of the calling thread, less
// sensitive to other load on a shared machine),
// their opt_cutting_plane seconds and the speedup theirs / ours, trials, accepted merges,
// contacts evaluated, and Table 1's optim_angle_min (minutes) of the row whose upstream_input
// is this case's input (datasets/paper/table1.csv; Table 1's K_S is for the authors' own
// optimized mesh, not the one in upstream-run) with the speedup against it.
//
// With --large (consumed before Google Benchmark sees the arguments) one more benchmark is
// registered, merge_large/Blob10k: build + merge (m = n = 10, tolerance infinity, no time
// budget) of the raw, unoptimized 10 011-face Model_remeshed/Blob_6^3_F10011.obj with
// Table 1's Blob K_E = 1, K_D = 6 and the smallest τ of its Blob rows, 0.003 (the 5 631-face
// row; no row has this input); one iteration, one repetition, progress on stderr.
//
// Missing data: the benchmarks are registered as placeholders that skip with an error message.
// Run through `scripts/bench merge` (medians of 5 repetitions and a Markdown table).
#include <benchmark/benchmark.h>
#include <tbb/info.h>

#include <time.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "support/data_dirs.h"
#include "support/table1_csv.h"
#include "voussoir/build/build.h"
#include "voussoir/io/obj.h"
#include "voussoir/merge/merge_clusters.h"
#include "voussoir/progress.h"

namespace fs = std::filesystem;

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

fs::path data_dir() {
  return voussoir::support::data_dir_from_environment().value_or(
      voussoir::support::default_data_dir());
}

fs::path upstream_run_dir() { return *voussoir::support::upstream_run_dir(data_dir()); }

/// What Table 1 says about one input.
struct Table1Row {
  int ks = 0;
  double optim_angle_min = 0;
};

/// Table 1's rows by the stem of their upstream_input (e.g. "Vouga_3^6_F444"); empty when the
/// file cannot be read (the counters are then left out).
std::map<std::string, Table1Row> read_table1() {
  std::map<std::string, Table1Row> rows;
  try {
    for (const voussoir::support::PaperRow& r : voussoir::support::read_table1())
      if (!r.input.empty()) rows[r.input_stem()] = {r.ks, r.optim_angle_min};
  } catch (const std::exception& e) {
    std::fprintf(stderr, "merge_bench: %s: Table 1 columns left out\n", e.what());
  }
  return rows;
}

/// One directory of upstream-run, read lazily (at the first run of one of its benchmarks).
struct Case {
  std::string name;
  fs::path dir;
  std::optional<Table1Row> table1;

  // Filled by load(); `error` non-empty when the case cannot run.
  bool loaded = false;
  std::string error;
  voussoir::PolyMesh mesh;
  double tau = 0;
  int ke = 0, kd = 0, their_ks = 0, their_kf = 0;
  double their_seconds = 0;
  std::map<double, std::shared_ptr<const voussoir::BuildResult>> builds;  ///< by polygon tolerance

  void load() {
    if (loaded) return;
    loaded = true;
    const fs::path obj = dir / "base_mesh_optimized.obj", json = dir / "reported_metrics.json";
    for (const fs::path& p : {obj, json})
      if (!fs::exists(p)) {
        error = "missing " + p.string() +
                " (set VOUSSOIR_UPSTREAM_RUN_DIR to ../shared/data/upstream-run)";
        return;
      }
    try {
      std::ifstream in(json);
      const nlohmann::json j = nlohmann::json::parse(in);
      const nlohmann::json& params = j.at("params");
      tau = params.at("thickness").get<double>();
      ke = params.at("edgeK").get<int>();
      kd = params.at("dihedralK").get<int>();
      their_ks = j.at("K_S_blockClusterNum").get<int>();
      their_kf = j.value("K_F_polygonClusterNum", 0);
      their_seconds = j.at("time_wall_s").at("opt_cutting_plane").get<double>();
      voussoir::ObjReadOptions read;
      read.require_manifold = true;
      mesh = voussoir::read_obj(obj, read).mesh;
    } catch (const std::exception& e) {
      error = json.string() + " / " + obj.string() + ": " + e.what();
    }
  }

  /// The build for one polygon tolerance, made once (outside any timed region).
  std::shared_ptr<const voussoir::BuildResult> build(double tolerance) {
    auto& b = builds[tolerance];
    if (!b) {
      voussoir::BuildOptions o;
      o.thickness = tau;
      o.edge_clusters = ke;
      o.dihedral_clusters = kd;
      o.polygons.tolerance = tolerance;
      b = std::make_shared<const voussoir::BuildResult>(voussoir::build_shell(mesh, o));
    }
    return b;
  }
};

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

/// CPU seconds of the calling thread so far. (Not of the process: idle TBB workers spin, so the
/// process's CPU time says little about the work; the merge loop runs on the calling thread,
/// only some of its steps fan out to TBB.)
double thread_cpu_seconds() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

void set_merge_counters(benchmark::State& state, const voussoir::BuildResult& before,
                        bool eq3_after, const voussoir::MergeResult& r) {
  state.counters["N"] = static_cast<double>(before.base.mesh.faces.size());
  state.counters["KF"] = before.polygons.count;
  state.counters["KS_before"] = r.templates_before;
  state.counters["KS_after"] = r.templates_after;
  state.counters["eq3_before"] = before.metrics.pass.all() ? 1 : 0;
  state.counters["eq3_after"] = eq3_after ? 1 : 0;
  state.counters["trials"] = r.stats.trials;
  state.counters["accepted"] = r.stats.accepted;
  state.counters["contacts_evaluated"] = static_cast<double>(r.stats.contacts_evaluated);
  state.counters["stopped_by_budget"] = r.stopped_by_budget ? 1 : 0;
  state.counters["tbb_threads"] = tbb::info::default_concurrency();
}

void BM_Merge(benchmark::State& state, Case* c, voussoir::MergeOptions options, double tolerance) {
  c->load();
  if (!c->error.empty()) return state.SkipWithError(c->error.c_str());
  std::shared_ptr<const voussoir::BuildResult> base;
  try {
    base = c->build(tolerance);
  } catch (const std::exception& e) {
    return state.SkipWithError(("build_shell on " + c->name + ": " + e.what()).c_str());
  }
  double total = 0, total_cpu = 0;
  std::optional<voussoir::MergeResult> last;
  bool eq3_after = false;
  std::string failure;
  for (auto _ : state) {
    voussoir::BuildResult b = *base;  // merge_clusters modifies its build in place
    const double cpu0 = thread_cpu_seconds();
    const auto t0 = std::chrono::steady_clock::now();
    try {
      last = voussoir::merge_clusters(b, options, nullptr);
    } catch (const std::exception& e) {
      failure = std::string("merge_clusters: ") + e.what();
    }
    const double dt = seconds_since(t0);
    total_cpu += thread_cpu_seconds() - cpu0;
    if (!failure.empty()) {
      state.SkipWithError(failure.c_str());
      break;
    }
    state.SetIterationTime(dt);
    total += dt;
    eq3_after = b.metrics.pass.all();
  }  // the merged copy is destroyed outside the timed region
  if (!last || !failure.empty()) return;
  set_merge_counters(state, *base, eq3_after, *last);
  const double ours = total / static_cast<double>(state.iterations());
  state.counters["KF_theirs"] = c->their_kf;
  state.counters["KS_theirs"] = c->their_ks;
  state.counters["merge_s"] = ours;
  state.counters["merge_cpu_s"] = total_cpu / static_cast<double>(state.iterations());
  state.counters["theirs_s"] = c->their_seconds;
  state.counters["speedup"] = c->their_seconds / ours;
  if (c->table1) {
    state.counters["KS_table1"] = c->table1->ks;
    state.counters["table1_min"] = c->table1->optim_angle_min;
    state.counters["speedup_table1"] = c->table1->optim_angle_min * 60 / ours;
  }
}

/// Progress lines on stderr, at most one every 10 s (and the final one), with the time since
/// the benchmark started.
class StderrProgress : public voussoir::Progress {
 public:
  explicit StderrProgress(std::chrono::steady_clock::time_point start) : start_(start) {}
  void report(const voussoir::ProgressEvent& e, bool final) override {
    const double t = seconds_since(start_);
    if (!final && t - last_ < 10) return;
    last_ = t;
    std::fprintf(stderr, "  [%7.1f s] %s: %s%s\n", t, e.stage.c_str(), e.message.c_str(),
                 final ? " (done)" : "");
    std::fflush(stderr);
  }

 private:
  std::chrono::steady_clock::time_point start_;
  double last_ = -1e300;
};

/// Build + merge of the raw 10 011-face Blob (opt-in: --large).
void BM_Blob10k(benchmark::State& state) {
  const fs::path path = data_dir() / "Model_remeshed" / "Blob_6^3_F10011.obj";
  if (!fs::exists(path))
    return state.SkipWithError(
        ("missing " + path.string() + ": run scripts/get-data or set VOUSSOIR_DATA_DIR").c_str());
  voussoir::ObjReadOptions read;
  read.require_manifold = true;
  voussoir::PolyMesh mesh;
  try {
    mesh = voussoir::read_obj(path, read).mesh;
  } catch (const std::exception& e) {
    return state.SkipWithError(e.what());
  }
  voussoir::BuildOptions o;
  o.thickness =
      0.003;  // Table 1, fig. 15: Blob rows have K_E 1, K_D 6; τ 0.003 is the 5 631-face row's
  o.edge_clusters = 1;
  o.dihedral_clusters = 6;
  o.polygons.tolerance = kInf;
  voussoir::MergeOptions mo;  // m = n = 10, no time budget
  for (auto _ : state) {
    const double cpu0 = thread_cpu_seconds();
    const auto t0 = std::chrono::steady_clock::now();
    std::fprintf(stderr, "merge_large/Blob10k: build_shell (%zu faces, tau %g, K_E %d, K_D %d)\n",
                 mesh.faces.size(), o.thickness, o.edge_clusters, o.dihedral_clusters);
    std::optional<voussoir::BuildResult> b;
    try {
      b = voussoir::build_shell(mesh, o);
    } catch (const std::exception& e) {
      state.SkipWithError((std::string("build_shell: ") + e.what()).c_str());
      break;
    }
    const double build_s = seconds_since(t0);
    state.counters["build_cpu_s"] = thread_cpu_seconds() - cpu0;
    std::string stages;
    for (const auto& [stage, s] : b->seconds)
      stages += " " + stage + " " + std::to_string(s) + " s;";
    std::fprintf(stderr, "  [%7.1f s] built: K_F %d, K_S %d, Eq. 3 %s;%s\n", build_s,
                 b->polygons.count, static_cast<int>(b->classes.size()),
                 b->metrics.pass.all() ? "holds" : "FAILS", stages.c_str());
    const bool eq3_before = b->metrics.pass.all();
    const double cpu1 = thread_cpu_seconds();
    const auto t1 = std::chrono::steady_clock::now();
    StderrProgress progress(t0);
    voussoir::MergeResult r;
    try {
      r = voussoir::merge_clusters(*b, mo, &progress);
    } catch (const std::exception& e) {
      state.SkipWithError((std::string("merge_clusters: ") + e.what()).c_str());
      break;
    }
    const double merge_s = seconds_since(t1);
    state.counters["merge_cpu_s"] = thread_cpu_seconds() - cpu1;
    state.SetIterationTime(build_s + merge_s);
    set_merge_counters(state, *b, b->metrics.pass.all(), r);  // (base mesh and K_F unchanged)
    state.counters["eq3_before"] = eq3_before ? 1 : 0;        // (b's metrics are M' after merge)
    state.counters["build_s"] = build_s;
    state.counters["merge_s"] = merge_s;
    state.counters["total_s"] = build_s + merge_s;
  }
}

std::vector<std::unique_ptr<Case>>& cases() {
  static std::vector<std::unique_ptr<Case>> all;
  return all;
}

void register_benchmarks(bool large) {
  const fs::path run_dir = upstream_run_dir();
  std::vector<fs::path> dirs;
  std::error_code ec;
  if (fs::is_directory(run_dir, ec))
    for (const auto& entry : fs::directory_iterator(run_dir, ec))
      if (entry.is_directory()) dirs.push_back(entry.path());
  if (dirs.empty()) {
    const std::string message =
        "no case directories in " + run_dir.string() +
        ": set VOUSSOIR_UPSTREAM_RUN_DIR (default: $VOUSSOIR_DATA_DIR/../upstream-run)";
    std::fprintf(stderr, "merge_bench: %s\n", message.c_str());
    benchmark::RegisterBenchmark("merge/missing_data", [message](benchmark::State& state) {
      state.SkipWithError(message.c_str());
    });
  }
  // Smallest inputs first: by face count (the number after the last "_F"), then by name.
  auto faces = [](const fs::path& p) {
    const std::string s = p.filename().string();
    const auto at = s.rfind("_F");
    return at == std::string::npos ? 0 : std::atoi(s.c_str() + at + 2);
  };
  std::sort(dirs.begin(), dirs.end(), [&](const fs::path& a, const fs::path& b) {
    return std::pair(faces(a), a.filename()) < std::pair(faces(b), b.filename());
  });
  const std::map<std::string, Table1Row> table1 = read_table1();
  voussoir::MergeOptions paper, exhaustive;  // paper: m = n = 10
  exhaustive.modify_candidates = 0;
  exhaustive.target_candidates = 0;
  for (const fs::path& dir : dirs) {
    auto c = std::make_unique<Case>();
    c->name = dir.filename().string();
    c->dir = dir;
    if (const auto it = table1.find(c->name); it != table1.end()) c->table1 = it->second;
    for (const auto& [tol_name, tol] : {std::pair{"tol_inf", kInf}, std::pair{"tol_0.05", 0.05}})
      for (const auto& [variant, options] :
           {std::pair{"mn10", paper}, std::pair{"exhaustive", exhaustive}}) {
        const std::string name = "merge/" + c->name + "/" + variant + "/" + tol_name;
        benchmark::RegisterBenchmark(name.c_str(), BM_Merge, c.get(), options, tol)
            ->UseManualTime()
            ->Unit(benchmark::kMillisecond);
      }
    cases().push_back(std::move(c));
  }
  if (large)
    benchmark::RegisterBenchmark("merge_large/Blob10k", BM_Blob10k)
        ->UseManualTime()
        ->Unit(benchmark::kSecond)
        ->Iterations(1)
        ->Repetitions(1);
}

}  // namespace

int main(int argc, char** argv) {
  bool large = false;
  int kept = 1;
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--large") == 0)
      large = true;
    else
      argv[kept++] = argv[i];
  }
  argc = kept;
  register_benchmarks(large);
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
