#include "voussoir/optimize/mesh_report.h"

#include <fmt/format.h>

#include <nlohmann/json.hpp>

#include "voussoir/io/atomic_file.h"
#include "voussoir/io/detail/json_value.h"
#include "voussoir/io/obj.h"
#include "voussoir/optimize/detail/fidelity_json.h"

namespace voussoir {

namespace {

using nlohmann::ordered_json;

ordered_json quality_json(const MeshQuality& q) {
  ordered_json j;
  j["E_edge"] = q.terms.edge;
  j["E_dihed_deg2"] = q.terms.dihedral;
  j["E_planar"] = q.terms.planarity;
  j["E_surf"] = q.terms.surface;
  j["E_smth"] = q.terms.smoothness;
  j["E_polygon"] = q.terms.polygon;
  j["mean_edge_length"] = q.mean_edge_length;
  j["worst_planarity"] = q.worst_planarity;
  j["worst_planarity_relative"] = q.worst_planarity / q.mean_edge_length;
  j["worst_surface_distance"] = q.worst_surface_distance;
  j["worst_boundary_distance"] = q.worst_boundary_distance;
  j["K_F"] = q.polygon_clusters;
  j["K_F_edge_id_groups"] = q.edge_id_groups;
  j["fidelity"] = detail::fidelity_json(q.fidelity);
  return j;
}

ordered_json partition_json(const Partition1D& p) {
  ordered_json j;
  j["centroids"] = p.centroid;
  j["sizes"] = p.size;
  j["energy"] = p.energy;
  return j;
}

}  // namespace

std::string mesh_optimization_to_json(const MeshOptimizationResult& r,
                                      const MeshOptimizationOptions& o) {
  ordered_json j;
  ordered_json params;
  params["K_E"] = o.edge_clusters;
  params["K_D"] = o.dihedral_clusters;
  params["lambda"] = {o.weights.edge,    o.weights.dihedral,   o.weights.planarity,
                      o.weights.surface, o.weights.smoothness, o.weights.polygon};
  params["relative_tolerance"] = o.relative_tolerance;
  params["max_iterations"] = o.max_iterations;
  params["round_relative_tolerance"] = o.round_relative_tolerance;
  params["round_max_iterations"] = o.round_max_iterations;
  params["max_rounds"] = o.max_rounds;
  params["target_tolerance"] = o.target_tolerance;
  params["e2_polygon_tolerance"] = detail::number_or_inf(o.e2_polygon_tolerance);
  params["polygon_tolerance"] = detail::number_or_inf(o.polygons.tolerance);
  params["polygon_stage"] = o.polygon_stage;
  params["e2_shape"] = o.e2_shape;
  params["planarize_factor"] = o.planarize_factor;
  params["min_corner_turn_deg"] = o.min_corner_turn_deg;
  params["tangential_smoothing"] = o.tangential_smoothing;
  params["max_surface_distance_h"] = detail::finite_or_null(o.max_surface_distance);
  params["bound_weight"] = o.bound_weight;
  params["max_planarity_h"] = o.max_planarity;
  params["time_budget_seconds"] = detail::finite_or_null(o.time_budget_seconds);
  j["parameters"] = params;
  j["before"] = quality_json(r.before);
  j["after"] = quality_json(r.after);
  j["edge_clusters"] = partition_json(r.edges);
  j["dihedral_clusters_deg"] = partition_json(r.dihedrals);
  ordered_json solves = ordered_json::array();
  for (const MeshSolveRecord& s : r.solves)
    solves.push_back({{"stage", s.stage},
                      {"round", s.round},
                      {"iterations", s.iterations},
                      {"converged", s.converged},
                      {"energy_start", s.energy_start},
                      {"energy_end", s.energy_end},
                      {"cluster_changes", s.label_changes},
                      {"convexity_added", s.convexity_added},
                      {"beyond_bound", s.beyond_bound},
                      {"target_shift", s.target_shift}});
  j["solves"] = solves;
  j["iterations"] = r.iterations;
  j["convexity_constraints"] = r.convexity_constraints;
  j["surface_bound_met"] = r.surface_bound_met;
  j["planarity_met"] = r.planarity_met;
  j["folded_corners"] = r.folded_corners;
  j["fell_back"] = r.fell_back;
  j["kept_fraction"] = r.kept_fraction;
  j["stopped_by_time_budget"] = r.stopped_by_time_budget;
  j["energy_per_iteration"] = r.energy_trace;
  j["seconds"] = r.seconds;
  return j.dump(1) + "\n";
}

std::string mesh_optimization_table(const MeshOptimizationResult& r) {
  const MeshQuality &a = r.before, &b = r.after;
  std::string out = fmt::format("{:<28}{:>14}{:>14}\n", "", "before", "after");
  auto row = [&](const char* name, double x, double y) {
    out += fmt::format("{:<28}{:>14.4g}{:>14.4g}\n", name, x, y);
  };
  row("E_edge", a.terms.edge, b.terms.edge);
  row("E_dihed (deg^2)", a.terms.dihedral, b.terms.dihedral);
  row("E_planar", a.terms.planarity, b.terms.planarity);
  row("E_surf", a.terms.surface, b.terms.surface);
  row("E_smth", a.terms.smoothness, b.terms.smoothness);
  row("E_polygon", a.terms.polygon, b.terms.polygon);
  row("worst planarity / mean edge", a.worst_planarity / a.mean_edge_length,
      b.worst_planarity / b.mean_edge_length);
  row("worst distance to surface", a.worst_surface_distance, b.worst_surface_distance);
  row("worst boundary distance", a.worst_boundary_distance, b.worst_boundary_distance);
  row("distance / h, mean", a.fidelity.mean_distance, b.fidelity.mean_distance);
  row("distance / h, max", a.fidelity.max_distance, b.fidelity.max_distance);
  row("planarity / h, mean", a.fidelity.mean_planarity, b.fidelity.mean_planarity);
  out += fmt::format("{:<28}{:>14}{:>14}\n", "K_F", a.polygon_clusters, b.polygon_clusters);
  out += fmt::format("{:<28}{:>14}{:>14}\n", "K_F by edge IDs (authors')", a.edge_id_groups,
                     b.edge_id_groups);
  int e1 = 0, e2 = 0;
  for (const MeshSolveRecord& s : r.solves) (s.stage == "E1" ? e1 : e2) += s.iterations;
  out += fmt::format("iterations {} (E1 {}, E2 and planarize {}), {} solves, {:.3f} s\n",
                     r.iterations, e1, e2, r.solves.size(), r.seconds);
  return out;
}

void write_mesh_optimization_outputs(const MeshOptimizationResult& r,
                                     const MeshOptimizationOptions& o,
                                     const std::filesystem::path& dir) {
  write_file_atomically(dir / "base_mesh_optimized.obj", format_obj(r.mesh));
  write_file_atomically(dir / "optimize_mesh.json", mesh_optimization_to_json(r, o));
}

}  // namespace voussoir
