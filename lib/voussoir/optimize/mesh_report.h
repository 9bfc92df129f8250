// The base-mesh optimisation as files and text: the optimised mesh, a JSON report, a table.
#pragma once

#include <filesystem>
#include <string>

#include "voussoir/optimize/optimize_mesh.h"

namespace voussoir {

/// JSON with the options, the quality before and after (every energy term, worst planarity
/// and distances, K_F), the clusters' centroids, every solve of the schedule and the time.
std::string mesh_optimization_to_json(const MeshOptimizationResult& result,
                                      const MeshOptimizationOptions& options);

/// A readable before/after table (several lines, ends with a newline).
std::string mesh_optimization_table(const MeshOptimizationResult& result);

/// Writes `dir`/base_mesh_optimized.obj and `dir`/optimize_mesh.json, each atomically.
void write_mesh_optimization_outputs(const MeshOptimizationResult& result,
                                     const MeshOptimizationOptions& options,
                                     const std::filesystem::path& dir);

}  // namespace voussoir
