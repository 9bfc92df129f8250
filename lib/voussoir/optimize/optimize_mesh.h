// Base-mesh optimisation (§5.1 of the paper): move the vertices of the base mesh so that its
// edge lengths (K_E clusters), dihedral angles (K_D clusters) and then its polygons (K_F
// clusters) become tight clusters, while its faces stay planar and it stays on the surface.
#pragma once

#include <limits>
#include <string>
#include <vector>

#include "voussoir/cluster/kmeans1d.h"
#include "voussoir/cluster/polygon_clusters.h"
#include "voussoir/mesh/poly_mesh.h"
#include "voussoir/optimize/fidelity.h"
#include "voussoir/progress.h"

namespace voussoir {

/// Weights of the energy terms of Eq. 8 and 9 (the paper's λ1 … λ6). The terms they weigh are
/// dimensionless, so that a weight means the same at any model scale: edge and diagonal length
/// errors as strains, dihedral errors in radians, planarity in units of the mean edge length,
/// distances to the surface (and boundary) and the smoothness term in units of the surface's
/// bounding-box diagonal. Closeness is a penalty: vertices drift from the surface where the
/// clustering asks for it (the report gives the worst distance).
struct MeshEnergyWeights {
  double edge = 1;       ///< λ1, E_edge: edge length → its cluster's centroid
  double dihedral = 2;   ///< λ2, E_dihed: dihedral angle → its cluster's centroid
  double planarity = 1;  ///< λ3, E_planar: faces planar
  double surface = 1;  ///< λ4, E_surf: vertices on the surface (boundary vertices on the boundary)
  double smoothness = 1;  ///< λ5, E_smth: uniform Laplacian → 0
  double polygon = 1;     ///< λ6, E_polygon (E2 only): polygons → their group template
};

/// How optimize_mesh() runs the schedule of §5.1: cluster counts, weights, stopping rules, bounds.
struct MeshOptimizationOptions {
  int edge_clusters = 1;      ///< K_E
  int dihedral_clusters = 1;  ///< K_D
  MeshEnergyWeights weights;  ///< λ1 .. λ6
  /// Stopping rule of the planarizing (and fallback) solves: relative energy decrease per
  /// iteration, and an iteration cap.
  ///@{
  double relative_tolerance = 1e-6;
  int max_iterations = 500;
  ///@}
  /// The same for each E1 and E2 round. Looser rounds (1e-4, 100: 2-3 times fewer
  /// iterations) cluster less tightly: on Table 1's inputs the paper's merge rule gives about
  /// the same K_S, but joins by shape find fewer congruent elements (docs/optimize-mesh.md).
  ///@{
  double round_relative_tolerance = 1e-6;
  int round_max_iterations = 500;
  ///@}
  /// Largest number of re-clustering rounds in each stage (E1, then E2). A stage ends when a
  /// round changes no cluster assignment and moves no centroid by more than target_tolerance
  /// (edge lengths as a fraction of the mean edge length, dihedral angles in degrees).
  ///@{
  int max_rounds = 10;
  double target_tolerance = 1e-3;
  ///@}
  /// Polygon clusters that E2 pulls together. The default (infinity) groups polygons by their
  /// edge-cluster IDs alone, as the authors' code does; a finite value also splits each group
  /// by fan diagonals within that fraction of the mean edge length, as `voussoir build` does.
  /// (Measured on the Table 1 inputs, the coarse groups give fewer strict clusters after E2.)
  double e2_polygon_tolerance = std::numeric_limits<double>::infinity();
  /// The form of E_polygon in E2: false pulls each fan diagonal to its group's mean length (as
  /// the paper); true pulls each polygon onto a rigid copy of its group's template, the mean of
  /// the members aligned, flattened (congruent polygons, not only equal diagonals; planar in
  /// the same solve).
  bool e2_shape = true;
  /// The clustering that reports K_F after optimisation (the same as `voussoir build` uses).
  PolygonClusterOptions polygons;
  /// Smooth only the tangential part of each vertex's Laplacian (the default; keeps the
  /// surface's curvature). false penalises the whole Laplacian, as E_smth is written in the
  /// paper, which pulls curved surfaces inward.
  bool tangential_smoothing = true;
  /// Polygons stay convex: a corner whose turn falls below twice this (or below its initial
  /// turn, for corners that start nearly straight) gets a constraint that keeps its turn at or
  /// above this many degrees (half its initial turn if that is less). Without it, edge and
  /// dihedral clustering can fold a corner of an irregular boundary polygon inward.
  double min_corner_turn_deg = 5;
  /// Run E2 after E1 (§5.1); false stops after E1.
  bool polygon_stage = true;
  /// A bound on the distance of every vertex to its target (the surface; the original
  /// boundary for boundary vertices), in mean edge lengths h; infinity turns it off. A
  /// constraint holds the vertices within 0.8 of it in E1 and E2 and 0.9 while planarizing: it
  /// costs nothing inside that radius, and beyond it weighs bound_weight for a vertex that went
  /// beyond, ten times more after every solve that leaves it there. The final mesh is measured;
  /// one that breaks the bound or max_planarity is replaced by the valid mesh nearest to it
  /// from the input (MeshOptimizationResult::fell_back).
  double max_surface_distance = 0.5;
  /// The distance bound's weight on a vertex found beyond its radius, relative to the
  /// planarity weight λ3 (both are multiplied by the planarizing factor while planarizing).
  double bound_weight = 1;
  /// A valid final mesh has every face planar to this many h (its worst corner's distance to
  /// the face's best-fit plane); the planarizing solves aim at 0.8 of it.
  double max_planarity = 0.02;
  /// Wall-clock budget in seconds (infinity: none). When it runs out, the solve under way
  /// ends and no further E1 or E2 round starts; the planarize solve still runs (once), so that
  /// the faces come out planar: the result is the best valid mesh so far, and may overrun the
  /// budget by that solve. With a budget, results depend on the machine's speed.
  double time_budget_seconds = std::numeric_limits<double>::infinity();
  /// The planarizing solves after E2: the planarity weight multiplied by this factor, ten
  /// times more after every solve that leaves a face beyond 0.8 of max_planarity (or a vertex
  /// beyond the bound); none when E2 left the mesh valid. 1 skips them. (The authors' meshes
  /// are planar to 0.001–0.057 h; the build takes each face's best-fit plane.)
  double planarize_factor = 10;
};

/// The measured terms of Eq. 8 and 9 on one mesh (unweighted, in the paper's units: lengths
/// squared, E_dihed in degrees squared), with the clusters of that mesh.
struct MeshEnergyTerms {
  /// E_edge, E_dihed, E_planar, E_surf, E_smth and E_polygon.
  ///@{
  double edge = 0, dihedral = 0, planarity = 0, surface = 0, smoothness = 0, polygon = 0;
  ///@}
};

/// Quality measurements of one mesh.
struct MeshQuality {
  MeshEnergyTerms terms;              ///< the energy terms
  double mean_edge_length = 0;        ///< h, in model units
  double worst_planarity = 0;         ///< largest vertex distance to its face's best-fit plane
  double worst_surface_distance = 0;  ///< largest vertex distance to the surface
  double worst_boundary_distance =
      0;                     ///< largest boundary-vertex distance to the original boundary
  int polygon_clusters = 0;  ///< K_F (edge-cluster IDs, then fan diagonals within tolerance)
  /// Groups of polygons with the same cyclic edge-cluster IDs, without the diagonal split: the
  /// authors' code reports this number as K_F.
  int edge_id_groups = 0;
  /// Distance to the targets (the surface; boundary vertices: the original boundary) and
  /// planarity, in mean edge lengths.
  Fidelity fidelity;
};

/// One solve of the schedule.
struct MeshSolveRecord {
  std::string stage;       ///< "E1", "E2", "planarize" or "fallback"
  int round = 0;           ///< the round of its stage, from 0
  int iterations = 0;      ///< local/global iterations
  bool converged = false;  ///< the relative-decrease rule stopped it (not the iteration cap)
  /// The solver energy at its start and end.
  ///@{
  double energy_start = 0, energy_end = 0;
  ///@}
  int label_changes = 0;    ///< edges and dihedrals whose cluster changed after this solve
  int beyond_bound = 0;     ///< vertices beyond max_surface_distance given a larger weight after it
  int convexity_added = 0;  ///< corners given a convexity constraint after this solve
  double target_shift = 0;  ///< largest centroid change after this solve (see target_tolerance)
};

/// What optimize_mesh() returns: the optimised mesh, its quality before and after, the solves.
struct MeshOptimizationResult {
  /// The optimised mesh: the input's faces (same vertex order and orientation), new positions.
  PolyMesh mesh;
  /// The quality of the input and of the optimised mesh.
  ///@{
  MeshQuality before, after;
  ///@}
  /// The edge and dihedral clusters of the optimised mesh.
  ///@{
  Partition1D edges, dihedrals;
  ///@}
  PolygonClusters polygons;             ///< polygon clusters of the optimised mesh (K_F)
  std::vector<MeshSolveRecord> solves;  ///< every solve, in order
  /// Solver energy after every iteration, all solves concatenated.
  std::vector<double> energy_trace;
  int iterations = 0;                   ///< total local/global iterations
  int convexity_constraints = 0;        ///< corners that needed a convexity constraint
  bool stopped_by_time_budget = false;  ///< time_budget_seconds ran out
  /// Every vertex within max_surface_distance of its target at the end (true when off), and
  /// every face within max_planarity of its best-fit plane.
  ///@{
  bool surface_bound_met = true;
  bool planarity_met = true;
  ///@}
  /// Corners that turn the wrong way at the end (every corner's turn is positive on a valid
  /// mesh, but for corners that started nearly straight).
  int folded_corners = 0;
  /// Whether the result is valid: within the bound, planar to max_planarity, no corner folded.
  bool valid() const { return surface_bound_met && planarity_met && folded_corners == 0; }
  /// The schedule's mesh broke one of them, and the result is the valid mesh nearest to it
  /// found from the input: the input moved kept_fraction of the way to the schedule's mesh,
  /// then planarized without the clustering terms (0: the input planarized). When no valid
  /// mesh was found, fell_back is false, the result is the schedule's mesh and the _met flags
  /// say what it breaks.
  ///@{
  bool fell_back = false;
  double kept_fraction = 1;
  ///@}
  double seconds = 0;  ///< wall-clock time of the optimisation
};

/// Optimises `base` (a manifold, orientable polygon mesh) toward `surface` (a polygon mesh,
/// fan-triangulated; pass `base` itself to stay near the input). Throws std::invalid_argument
/// for bad options or a base mesh that cannot be analysed.
MeshOptimizationResult optimize_mesh(const PolyMesh& base, const PolyMesh& surface,
                                     const MeshOptimizationOptions& options,
                                     Progress* progress = nullptr);

/// The quality of `mesh` with respect to `surface` and the original boundary of `reference`
/// (whose boundary vertices are the same vertices as mesh's), clustered with K_E, K_D.
MeshQuality measure_mesh_quality(const PolyMesh& mesh, const PolyMesh& surface,
                                 const PolyMesh& reference, int edge_clusters,
                                 int dihedral_clusters, const PolygonClusterOptions& polygons);

}  // namespace voussoir
