// `voussoir build`: from a base mesh to the structure M' with discrete equivalence classes
// (the hierarchy of §4 and the initial augmented angles of §5.2; no optimisation yet).
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "voussoir/cluster/kmeans1d.h"
#include "voussoir/cluster/polygon_clusters.h"
#include "voussoir/mesh/base_mesh.h"
#include "voussoir/metrics/metrics.h"
#include "voussoir/optimize/fidelity.h"
#include "voussoir/shell/augmented_angles.h"
#include "voussoir/shell/seamless.h"
#include "voussoir/shell/structure.h"
#include "voussoir/shell/templates.h"

namespace voussoir {

/// What build_shell() builds: the thickness, the cluster counts and the rules.
struct BuildOptions {
  double thickness = 0;            ///< τ, in model units (required)
  int edge_clusters = 1;           ///< K_E
  int dihedral_clusters = 1;       ///< K_D
  double beta_deg = 10;            ///< β of Eq. 2
  PolygonClusterOptions polygons;  ///< how polygons are clustered (K_F)
  MetricOptions metrics;           ///< how M' is evaluated
  /// Evaluate M' (false leaves BuildResult::metrics empty, for callers that evaluate it
  /// themselves, e.g. the cluster merge).
  bool evaluate = true;
};

/// Everything a build computes, stage by stage.
struct BuildResult {
  BuildOptions options;               ///< the options it was built with
  BaseMesh base;                      ///< the base mesh T, analysed
  Partition1D edges;                  ///< K_E clusters of edge lengths (E_edge = edges.energy)
  Partition1D dihedrals;              ///< K_D clusters of interior dihedral angles (E_dihed)
  PolygonClusters polygons;           ///< K_F clusters of the faces
  AugmentedAngles angles;             ///< θ on both sides of every edge
  std::vector<ElementPlanes> planes;  ///< the halfspaces of each element of M
  Structure seamless;                 ///< M
  ElementClasses classes;             ///< the element classes
  Replacement replacement;            ///< the templates and their placements
  Structure replaced;                 ///< M'
  Metrics metrics;                    ///< of M'
  /// How far the base mesh is from the surface it was made for, and how planar (set by the
  /// callers that know the surface: `run`, `build --surface`); build.json and the summary
  /// line carry it.
  std::optional<Fidelity> fidelity;
  /// Wall-clock seconds per stage: analyse, cluster, structure M, templates, evaluate.
  std::vector<std::pair<std::string, double>> seconds;
};

/// Runs the build. Throws std::invalid_argument for bad options or a base mesh that cannot be
/// used (non-manifold, non-orientable, degenerate faces, a thickness too large for a face).
BuildResult build_shell(const PolyMesh& base_mesh, const BuildOptions& options);

/// Writes the outputs into `dir` (created if needed): base_mesh.obj, structure_M.obj,
/// structure_M_prime.obj (one component per element, in base-face order), templates/
/// template_NNN.obj (canonical frames) and build.json (parameters, counts, element → class,
/// template and 4x4 placement transform, class → count, the metrics of M'). Every file is
/// written atomically.
void write_build_outputs(const BuildResult& result, const std::filesystem::path& dir);

/// One line in the shape of a Table 1 row: N, K_E, K_D, K_F, K_S, N/K_S, C/G/O avg and max, the
/// verdict of Eq. 3 and, when known, the fidelity (distance and planarity, mean/max in h).
std::string build_summary_line(const BuildResult& result);

}  // namespace voussoir
