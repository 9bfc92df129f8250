// Time to convergence of the base-mesh optimisation (E1, E2, planarize) on the authors'
// remeshed inputs of growing size, with their Table 1 K_E and K_D. Reports faces, vertices,
// iterations and the time per iteration as counters, so that growth with size can be read
// off the medians.
#include <benchmark/benchmark.h>

#include <cstdlib>
#include <filesystem>
#include <string>

#include "support/data_dirs.h"
#include "voussoir/io/obj.h"
#include "voussoir/optimize/optimize_mesh.h"

namespace fs = std::filesystem;

namespace {

fs::path data_dir() {
  return voussoir::support::data_dir_from_environment().value_or(
      voussoir::support::default_data_dir());
}

void BM_OptimizeMesh(benchmark::State& state, const char* file, int ke, int kd) {
  const fs::path path = data_dir() / "Model_remeshed" / file;
  if (!fs::exists(path)) {
    state.SkipWithError(
        ("missing " + path.string() + ": set VOUSSOIR_DATA_DIR to ../shared/data/upstream")
            .c_str());
    return;
  }
  const voussoir::ObjData obj = voussoir::read_obj(path);
  voussoir::MeshOptimizationOptions o;
  o.edge_clusters = ke;
  o.dihedral_clusters = kd;
  int iterations = 0;
  for (auto _ : state) {
    const voussoir::MeshOptimizationResult r = voussoir::optimize_mesh(obj.mesh, obj.mesh, o);
    iterations = r.iterations;
    benchmark::DoNotOptimize(r.mesh.vertices.data());
  }
  state.counters["faces"] = static_cast<double>(obj.mesh.faces.size());
  state.counters["vertices"] = static_cast<double>(obj.mesh.vertices.size());
  state.counters["iterations"] = iterations;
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

BENCHMARK_MAIN();
