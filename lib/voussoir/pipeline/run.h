// `voussoir run`: the whole pipeline from a surface and a tiling (or a base mesh) to a merged
// shell — remesh, optimize the base mesh, build, merge, evaluate — with the outer loop of §6
// that raises K_E and K_D until Eq. 3 holds.
#pragma once

#include <filesystem>
#include <limits>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "voussoir/analysis/analyze.h"
#include "voussoir/analysis/requirement.h"
#include "voussoir/build/build.h"
#include "voussoir/merge/merge_clusters.h"
#include "voussoir/mesh/poly_mesh.h"
#include "voussoir/optimize/optimize_mesh.h"
#include "voussoir/progress.h"
#include "voussoir/remesh/map_tiling.h"
#include "voussoir/remesh/parameterize.h"
#include "voussoir/remesh/tiling_source.h"
#include "voussoir/remesh/tilings.h"

namespace voussoir {

/// What run_pipeline() runs: the input, the outer loop's bounds and each stage's options.
struct RunOptions {
  /// The input: a triangle surface and a tiling (remeshed through ARAP), or a base mesh
  /// (remeshing skipped; then `surface` is optional and, if empty, the base mesh itself is the
  /// surface the optimisation stays close to).
  PolyMesh surface;
  /// The tiling (remesh/tiling_source.h): an Archimedean tiling by name, generated large
  /// enough to cover the parameter domain at any rotation and offset; a given tiling (e.g.
  /// read_tiling()); or a periodic unit cell repeated over the domain.
  TilingSource tiling;
  /// The base mesh, instead of a surface and a tiling.
  std::optional<PolyMesh> base_mesh;
  /// Where the tiling goes in the parameter domain: its bounding box is first centred on the
  /// domain's, then scaled, rotated about its centre and moved by the offset (map_tiling).
  TilingPlacement placement;
  double thickness = 0;  ///< τ (required)
  /// K_E and K_D; 0 for both: the outer loop chooses them.
  ///@{
  int edge_clusters = 0, dihedral_clusters = 0;
  ///@}
  /// The optimised base mesh keeps every vertex within this many of its mean edge lengths h of
  /// the surface (boundary vertices: of the input's boundary), with its faces planar to
  /// mesh.max_planarity h: the mesh optimisation holds it, and the outer loop accepts an attempt
  /// only when M' meets Eq. 3 and the mesh met both (a shell that left the surface to make its
  /// elements alike would not follow the design).
  double max_surface_distance = 0.5;
  /// Outer loop: at most this many attempts and this much time (seconds, all stages): no
  /// attempt starts after it, and each mesh optimisation gets what is left of it.
  ///@{
  int max_attempts = 12;
  double time_budget_seconds = std::numeric_limits<double>::infinity();
  ///@}
  /// Stage options. The K_E/K_D fields inside them are set per attempt.
  ///@{
  MeshOptimizationOptions mesh;
  BuildOptions build;
  ///@}
  /// The merge: the paper's §5.2, then joins by shape while Eq. 3 holds (beyond the paper:
  /// fewer templates on every Table 1 row, within the same fidelity; join_by_shape = false
  /// is the paper's rule).
  MergeOptions merge{.join_by_shape = true};
  bool optimize_mesh = true;  ///< false: build on the remeshed base mesh directly
  /// false: no merge.
  bool merge_clusters = true;
  /// The equilibrium of the final M' (analysis/analyze.h), supports by default on the base
  /// mesh's boundary.
  ///@{
  bool analyze = true;
  AnalysisOptions analysis;
  ///@}
  /// Beyond the paper: shells that stand by design. The outer loop accepts only an attempt
  /// whose M' meets it (besides Eq. 3 and the surface), and the merge keeps only merges after
  /// which M' still does (MergeOptions::keeps_standing).
  std::optional<StandRequirement> require_stand;
};

/// One (K_E, K_D) tried by the outer loop.
struct RunAttempt {
  /// K_E and K_D.
  ///@{
  int edge_clusters = 0, dihedral_clusters = 0;
  ///@}
  /// K_F and K_S of the build (before merging).
  ///@{
  int polygon_clusters = 0, templates = 0;  ///< K_F, K_S of the build (before merging)
  ///@}
  ErrorSummary errors;  ///< of the build (before merging)
  /// The base mesh's distance to the surface and planarity, in its mean edge length h, and
  /// whether it kept RunOptions::max_surface_distance and mesh.max_planarity (an optimised
  /// mesh: MeshOptimizationResult::valid(), also with no corner folded).
  ///@{
  Fidelity fidelity;
  bool close_to_surface = true;
  ///@}
  /// With RunOptions::require_stand: whether the build's M' meets it.
  std::optional<bool> stands;
  /// Wall-clock time of the attempt.
  double seconds = 0;
  /// Why the attempt could not be built (its mesh optimisation or build threw on the mesh it
  /// made, e.g. a face too small for the thickness); empty when it was built. A failed attempt
  /// is skipped: the loop goes on.
  std::string failure;
};

/// Everything run_pipeline() made: the remeshing, the attempts and the chosen attempt's stages.
struct RunResult {
  std::optional<Parameterization> parameterization;  ///< when remeshed (of the filled surface)
  /// Holes of the surface closed for the parameterization (fill_holes()); their polygons are
  /// dropped (remeshed->dropped_holes).
  int surface_holes = 0;
  std::optional<MappedBaseMesh> remeshed;  ///< when remeshed
  PolyMesh tiling_placed;                  ///< the tiling in the uv plane, when remeshed
  PolyMesh base_mesh;                      ///< the base mesh the attempts start from
  /// Every (K_E, K_D) tried, in order.
  std::vector<RunAttempt> attempts;
  /// The attempt whose stages follow (index into attempts): the first that met Eq. 3 close to
  /// the surface; otherwise the best built one (run_pipeline).
  int result_attempt = -1;
  /// That attempt's stages.
  std::optional<MeshOptimizationResult> optimized;
  BuildResult build;  ///< merged when a merge ran; build.metrics.errors.eq3: the final verdict
  /// The merge, when one ran.
  std::optional<MergeResult> merge;
  /// The equilibrium of the final M', when RunOptions::analyze; or why it could not be
  /// analysed (e.g. supports the options pick none of), which does not fail the run.
  ///@{
  std::optional<Analysis> analysis;
  std::string analysis_failure;
  ///@}
  /// The outer loop or a mesh optimisation stopped at time_budget_seconds.
  bool stopped_by_budget = false;
  /// Wall-clock seconds per stage, summed over attempts: remesh, optimize mesh, build, merge,
  /// analyze.
  std::vector<std::pair<std::string, double>> seconds;
};

/// Runs the pipeline. With edge_clusters = dihedral_clusters = 0 the outer loop tries (K_E,
/// K_D) = (1, 1), (1, 2), (2, 2), (2, 3), (2, 4), (3, 4), ... (K_D raised twice as often as
/// K_E) until the built M' meets Eq. 3 with the optimised mesh close to the surface (see
/// max_surface_distance) (and, with require_stand, stands as required), then merges; otherwise
/// one attempt with the given values. An attempt that cannot be built is recorded
/// (RunAttempt::failure) and skipped. When no attempt is accepted, the result is the best built
/// one: Eq. 3 before standing before closeness, the later attempt among equals, except that of
/// attempts failing only the stand requirement the first is kept (as without it). Throws
/// std::invalid_argument for bad options or unusable inputs, and when no attempt could be built
/// (with the last one's reason).
RunResult run_pipeline(const RunOptions& options, Progress* progress = nullptr);

/// Writes everything into `dir`: surface.obj (when remeshed), tiling_placed.obj (the tiling in
/// the parameter domain), base_mesh_remeshed.obj, the optimisation outputs
/// (base_mesh_optimized.obj, optimize_mesh.json), the build outputs of the final structure
/// (see write_build_outputs), merge.json, analysis.json (the equilibrium) and run.json
/// (options, attempts, the final row in the shape of Table 1, the equilibrium's verdict and
/// the time of each stage).
void write_run_outputs(const RunOptions& options, const RunResult& result,
                       const std::filesystem::path& dir);

/// The final row in the shape of Table 1: N, K_E, K_D, K_F, K_S, N/K_S, C/G/O avg and max,
/// Eq. 3, and the time of each stage.
std::string run_summary_line(const RunResult& result);

/// The (K_E, K_D) of the outer loop's attempt k (0-based).
std::pair<int, int> outer_loop_clusters(int attempt);

}  // namespace voussoir
