// A realistic block assembly read, evaluated and analysed through the fast exact path
// (non-convex blocks as signed convex pieces) against the CGAL Nef path, in the same run.
//
// Case: datasets/stone-dome/blocks.obj (tools/make_datasets.cpp: 404 non-convex cut-stone
// blocks in 12 staggered courses, 2 383 non-planar faces). Benchmarks, each one whole call:
//   assembly/stone-dome/<path>/read      read_assembly (reading, the solids, the contacts)
//   assembly/stone-dome/<path>/evaluate  read_assembly + the rigorous evaluate()
//   assembly/stone-dome/<path>/analyze   read_assembly + analyze() (the verdict and the four
//                                        load factors; the bottom course on the ground)
// with <path> pieces (the default reading) or nef (StructureReadOptions::convex_pieces =
// false: every block a Nef polyhedron). The pieces runs check that their numbers are the Nef
// path's (the six errors, V̄ and every contact) and count ratio = nef seconds / pieces
// seconds (the Nef run of the same benchmark, timed once before).
// Run through `scripts/bench assembly`.
#include <benchmark/benchmark.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <functional>
#include <map>
#include <string>

#include "voussoir/analysis/analyze.h"
#include "voussoir/metrics/metrics.h"
#include "voussoir/shell/assembly.h"

namespace {

using namespace voussoir;
using Clock = std::chrono::steady_clock;

const std::filesystem::path kDome =
    std::filesystem::path(VOUSSOIR_SOURCE_DIR) / "datasets" / "stone-dome" / "blocks.obj";

Structure read_dome(bool pieces) {
  StructureReadOptions o;
  o.convex_pieces = pieces;
  return read_assembly(kDome, BlocksBy::kComponent, o);
}

/// What a stage returns for the comparison of the two paths (empty when nothing to compare).
using Stage = std::function<std::string(bool pieces)>;

std::string evaluate_stage(bool pieces) {
  const Metrics m = evaluate(read_dome(pieces));
  std::string out = std::to_string(m.mean_element_volume);
  char buf[64];
  for (const ErrorDefinition& d : kErrors) {
    std::snprintf(buf, sizeof buf, " %a", m.errors.*d.value);
    out += buf;
  }
  std::snprintf(buf, sizeof buf, " %a", m.mean_element_volume);
  out += buf;
  for (const ContactMetrics& c : m.contacts) {
    std::snprintf(buf, sizeof buf, " %a %a %a", c.contact_deg, c.gap, c.overlap);
    out += buf;
  }
  return out;
}

std::string analyze_stage(bool pieces) {
  AnalysisOptions o;
  o.supports.rule = SupportRule::kGround;
  o.sequence = false;
  const Analysis a = analyze(read_dome(pieces), o);
  char buf[64];
  std::snprintf(buf, sizeof buf, "%d %a", a.state.stands ? 1 : 0, margin(a).first);
  return buf;
}

std::string read_stage(bool pieces) { return std::to_string(read_dome(pieces).contacts.size()); }

/// Seconds and result of the Nef run of each stage, measured once.
std::map<std::string, std::pair<double, std::string>>& nef_runs() {
  static std::map<std::string, std::pair<double, std::string>> runs;
  return runs;
}

void run(benchmark::State& state, const std::string& name, const Stage& stage, bool pieces) {
  std::string result;
  double seconds = 0;
  for (auto _ : state) {
    const auto t = Clock::now();
    result = stage(pieces);
    const double s = std::chrono::duration<double>(Clock::now() - t).count();
    state.SetIterationTime(s);
    seconds += s;
  }
  seconds /= static_cast<double>(state.iterations());
  auto& nef = nef_runs();
  if (!pieces) {
    nef[name] = {seconds, result};
    return;
  }
  if (const auto it = nef.find(name); it != nef.end()) {
    if (it->second.second != result) {
      state.SkipWithError("the pieces path's numbers differ from the Nef path's");
      return;
    }
    state.counters["nef_s"] = it->second.first;
    state.counters["ratio"] = it->second.first / seconds;
  }
}

void register_stage(const std::string& name, const Stage& stage) {
  for (const bool pieces : {false, true}) {
    const std::string full =
        "assembly/stone-dome/" + std::string(pieces ? "pieces/" : "nef/") + name;
    auto* b = benchmark::RegisterBenchmark(
        full.c_str(), [name, stage, pieces](benchmark::State& s) { run(s, name, stage, pieces); });
    b->UseManualTime()->Unit(benchmark::kSecond)->Iterations(1);
    if (!pieces) b->Repetitions(1);  // minutes per run
  }
}

}  // namespace

int main(int argc, char** argv) {
  register_stage("read", read_stage);
  register_stage("evaluate", evaluate_stage);
  register_stage("analyze", analyze_stage);
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
}
