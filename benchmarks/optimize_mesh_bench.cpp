// Time to convergence of the base-mesh optimisation (E1, E2, planarize) on the authors'
// remeshed inputs of growing size, with their Table 1 K_E and K_D. Reports faces, vertices,
// iterations and the time per iteration as counters, so that growth with size can be read
// off the medians.
#include <benchmark/benchmark.h>

#include <cstdlib>
#include <filesystem>
#include <map>
#include <string>

#include "support/data_dirs.h"
#include "voussoir/io/obj.h"
#include "voussoir/optimize/optimize_mesh.h"
#include "voussoir/pipeline/run.h"

namespace fs = std::filesystem;

namespace {

fs::path data_dir() {
  return voussoir::support::data_dir_from_environment().value_or(
      voussoir::support::default_data_dir());
}

// Times optimize_mesh(base, surface) with K_E, K_D and the default bounds, and records the
// mesh's size and the iterations as counters.
void time_optimization(benchmark::State& state, const voussoir::PolyMesh& base,
                       const voussoir::PolyMesh& surface, int ke, int kd) {
  voussoir::MeshOptimizationOptions o;
  o.edge_clusters = ke;
  o.dihedral_clusters = kd;
  int iterations = 0;
  for (auto _ : state) {
    const voussoir::MeshOptimizationResult r = voussoir::optimize_mesh(base, surface, o);
    iterations = r.iterations;
    benchmark::DoNotOptimize(r.mesh.vertices.data());
  }
  state.counters["faces"] = static_cast<double>(base.faces.size());
  state.counters["vertices"] = static_cast<double>(base.vertices.size());
  state.counters["iterations"] = iterations;
}

void BM_OptimizeMesh(benchmark::State& state, const char* file, int ke, int kd) {
  const fs::path path = data_dir() / "Model_remeshed" / file;
  if (!fs::exists(path)) {
    state.SkipWithError(
        ("missing " + path.string() + ": " + voussoir::support::kDataAbsentHint).c_str());
    return;
  }
  const voussoir::ObjData obj = voussoir::read_obj(path);
  time_optimization(state, obj.mesh, obj.mesh, ke, kd);
}

// Remeshes the authors' Model/Blob.obj with the 6^3 tiling at `scale` (as `voussoir run
// --surface Model/Blob.obj --tiling 6^3 --scale S`, without optimizing or merging).
struct BlobInput {
  voussoir::PolyMesh surface, base;
};

BlobInput remeshed_blob(double scale) {
  const fs::path path = data_dir() / "Model" / "Blob.obj";
  if (!fs::exists(path)) return {};
  voussoir::RunOptions o;
  o.surface = voussoir::read_obj(path).mesh;
  o.tiling = voussoir::NamedTiling{"6^3"};
  o.placement.scale = scale;
  o.thickness = 0.02;
  o.edge_clusters = 1;
  o.dihedral_clusters = 6;
  o.optimize_mesh = false;
  o.merge_clusters = false;
  o.analyze = false;
  const voussoir::RunResult r = voussoir::run_pipeline(o);
  return {o.surface, r.base_mesh};
}

// The optimize-mesh stage of `voussoir run` on Table 1's Fig. 16 Blob rows 17-20 (K_E 1,
// K_D 6, the run's bounds): the base mesh remeshed at the scale that gives the row's N, then
// optimize_mesh() alone timed, against the paper's optim. mesh time of the row (counter
// paper_s, Table 1's minutes x 60).
void BM_OptimizeBlobRun(benchmark::State& state, double scale, double paper_seconds) {
  static std::map<double, BlobInput> cache;
  if (!cache.count(scale)) cache[scale] = remeshed_blob(scale);
  const BlobInput& in = cache[scale];
  if (in.base.faces.empty()) {
    state.SkipWithError(
        (std::string("missing Model/Blob.obj: ") + voussoir::support::kDataAbsentHint).c_str());
    return;
  }
  time_optimization(state, in.base, in.surface, 1, 6);
  state.counters["paper_s"] = paper_seconds;
}

}  // namespace

// Table 1's K_E, K_D for the rows that have these inputs (Peanut has no row: 1, 6 like Blob).
BENCHMARK_CAPTURE(BM_OptimizeMesh, Dome_F45, "Dome_F45.obj", 4, 6)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1);
BENCHMARK_CAPTURE(BM_OptimizeMesh, Hyperbolic_F103, "Hyperbolic_3^2-4-3-4_F103.obj", 3, 7)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1);
BENCHMARK_CAPTURE(BM_OptimizeMesh, Roof_F198, "Roof_3^6_F198.obj", 2, 6)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1);
BENCHMARK_CAPTURE(BM_OptimizeMesh, Vouga_F444, "Vouga_3^6_F444.obj", 2, 12)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1);
BENCHMARK_CAPTURE(BM_OptimizeMesh, Igloo_F458, "Igloo_4^4_F458.obj", 8, 20)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1);
BENCHMARK_CAPTURE(BM_OptimizeMesh, Peanut_F1002, "Peanut_4^4_F1002.obj", 1, 6)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1);
BENCHMARK_CAPTURE(BM_OptimizeMesh, Blob_F10011, "Blob_6^3_F10011.obj", 1, 6)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1);

// Scales 0.059 sqrt(259 / N) for Table 1's N 251, 750, 2286, 5631 (as scripts/fig16
// --table1-blob); the paper's optim. mesh 0.012, 0.027, 0.263, 5.080 min.
BENCHMARK_CAPTURE(BM_OptimizeBlobRun, BlobRun_N251, 0.0599, 0.72)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1);
BENCHMARK_CAPTURE(BM_OptimizeBlobRun, BlobRun_N750, 0.0347, 1.62)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1);
BENCHMARK_CAPTURE(BM_OptimizeBlobRun, BlobRun_N2286, 0.0199, 15.78)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1);
BENCHMARK_CAPTURE(BM_OptimizeBlobRun, BlobRun_N5631, 0.0127, 304.8)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1);

BENCHMARK_MAIN();
