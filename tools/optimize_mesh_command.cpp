// `voussoir optimize-mesh`: the base-mesh optimisation of §5.1 (E1, then E2).
#include <fmt/format.h>

#include <memory>

#include "commands.h"
#include "terminal_progress.h"
#include "voussoir/io/input_error.h"
#include "voussoir/io/obj.h"
#include "voussoir/optimize/mesh_report.h"

namespace voussoir::cli {

namespace {

struct OptimizeMeshArgs {
  std::filesystem::path base_mesh, surface, out = "voussoir-out";
  MeshOptimizationOptions options;
  std::vector<double> lambda;
  bool no_e2 = false, e2_diagonals = false, quiet = false;
  int threads = 0;
};

// The optimisation's options: the parsed ones with the flags and --lambda applied.
MeshOptimizationOptions options_from_args(const OptimizeMeshArgs& args) {
  MeshOptimizationOptions options = args.options;
  options.polygon_stage = !args.no_e2;
  options.e2_shape = !args.e2_diagonals;
  if (!args.lambda.empty()) {
    for (double l : args.lambda)
      if (!(l >= 0) || !std::isfinite(l))
        throw InputError("--lambda", 0, "weights must be finite and non-negative");
    MeshEnergyWeights& w = options.weights;
    w.edge = args.lambda[0], w.dihedral = args.lambda[1], w.planarity = args.lambda[2];
    w.surface = args.lambda[3], w.smoothness = args.lambda[4], w.polygon = args.lambda[5];
    if (!(w.surface > 0)) throw InputError("--lambda", 0, "the surface weight λ4 must be positive");
  }
  return options;
}

// One line on stderr when the optimised mesh could not keep the distance bound or planarity,
// or kept them only by falling back toward the input.
void print_bound_warning(const MeshOptimizationResult& r, const MeshOptimizationOptions& o) {
  const Fidelity& f = r.after.fidelity;
  if (!r.valid())
    fmt::print(stderr,
               "voussoir: warning: the optimized mesh is {:.3g} h from the surface, planar to "
               "{:.3g} h, with {} corners folded; the bounds asked are {:g} h and {:g} h, "
               "convex: no mesh that keeps them was found\n",
               f.max_distance, f.worst_planarity, r.folded_corners, o.max_surface_distance,
               o.max_planarity);
  else if (r.fell_back)
    fmt::print(stderr,
               "voussoir: warning: the clustered mesh broke the distance bound or the planarity; "
               "the result is the valid mesh {:.0f}% of the way from the input to it, less "
               "clustered\n",
               100 * r.kept_fraction);
}

// `voussoir optimize-mesh`: read, optimise, write, report.
int run_optimize_mesh(const OptimizeMeshArgs& args) {
  const auto limit = limit_threads(args.threads);
  const MeshOptimizationOptions options = options_from_args(args);
  check_output_directory(args.out, "--out");
  const ObjData base = read_base_mesh(args.base_mesh);
  check_cluster_counts(base.mesh, options.edge_clusters, options.dihedral_clusters);
  const ObjData surface = args.surface.empty() ? base : read_obj(args.surface);
  TerminalProgress progress(args.quiet);
  MeshOptimizationResult r;
  try {
    r = optimize_mesh(base.mesh, surface.mesh, options, &progress);
  } catch (const std::invalid_argument& e) {
    throw InputError(args.base_mesh.string(), 0, e.what());
  }
  ensure_not_an_input(args.out / "base_mesh_optimized.obj", {args.base_mesh, args.surface});
  write_mesh_optimization_outputs(r, options, args.out);
  if (!args.quiet) {
    fmt::print("{}", mesh_optimization_table(r));
    fmt::print("  wrote {} and {}\n", (args.out / "base_mesh_optimized.obj").string(),
               (args.out / "optimize_mesh.json").string());
  }
  print_bound_warning(r, options);
  fmt::print(
      "K_E {}  K_D {}  K_F {} -> {} (by edge IDs {} -> {})  E_edge {:.3g}  E_dihed {:.3g}  {}  "
      "{} iterations  {:.2f} s\n",
      options.edge_clusters, options.dihedral_clusters, r.before.polygon_clusters,
      r.after.polygon_clusters, r.before.edge_id_groups, r.after.edge_id_groups, r.after.terms.edge,
      r.after.terms.dihedral, fidelity_text(r.after.fidelity), r.iterations, r.seconds);
  return kOk;
}

}  // namespace

Runner add_optimize_mesh_command(CLI::App& app) {
  auto args = std::make_shared<OptimizeMeshArgs>();
  MeshOptimizationOptions& o = args->options;
  CLI::App* cmd = app.add_subcommand(
      "optimize-mesh",
      "Optimise a base mesh (§5.1): move its vertices so that edge lengths fall into K_E tight\n"
      "clusters and dihedral angles into K_D (E1, alternating with optimal re-clustering), then\n"
      "pull the polygons of each cluster onto rigid copies of their template (E2; the paper's\n"
      "fan diagonals with --e2-diagonals), keeping the faces planar and the vertices on the\n"
      "surface (boundary vertices on the boundary). Writes\n"
      "--out/base_mesh_optimized.obj (same faces and vertex order as the input; feed it to\n"
      "`voussoir build`) and --out/optimize_mesh.json.");
  cmd->add_option("--base-mesh", args->base_mesh,
                  "base mesh OBJ (manifold, orientable polygon mesh)")
      ->required();
  cmd->add_option("--surface", args->surface,
                  "surface OBJ the vertices stay on (default: the base mesh itself)");
  cmd->add_option("--ke", o.edge_clusters, "number of edge-length clusters K_E")
      ->required()
      ->check(whole_number_at_least(1, ">= 1"));
  cmd->add_option("--kd", o.dihedral_clusters, "number of dihedral-angle clusters K_D")
      ->required()
      ->check(whole_number_at_least(1, ">= 1"));
  cmd->add_option("--out", args->out, "output directory (default voussoir-out)");
  cmd->add_option("--lambda", args->lambda,
                  "the six weights λ1..λ6: edge, dihedral, planarity, surface, smoothness, polygon "
                  "(default 1 2 1 1 1 1, the paper's)")
      ->expected(6);
  cmd->add_option("--tolerance", o.relative_tolerance,
                  "stop a planarizing solve when the energy decreases by less than this fraction "
                  "(default 1e-6)")
      ->check(non_negative_number());
  cmd->add_option("--max-iterations", o.max_iterations,
                  "iteration cap of each planarizing solve (default 500)")
      ->check(whole_number_at_least(1, ">= 1"));
  cmd->add_option("--round-tolerance", o.round_relative_tolerance,
                  "the same for the solve of each E1 and E2 round (default 1e-6; 1e-4 with "
                  "--round-iterations 100 is 2-3 times faster, less clustered)")
      ->check(non_negative_number());
  cmd->add_option("--round-iterations", o.round_max_iterations,
                  "iteration cap of each E1 and E2 round's solve (default 500)")
      ->check(whole_number_at_least(1, ">= 1"));
  cmd->add_option("--max-rounds", o.max_rounds,
                  "re-clustering rounds per stage at most (default 10)")
      ->check(whole_number_at_least(1, ">= 1"));
  cmd->add_option("--max-surface-distance", o.max_surface_distance,
                  "bound on every vertex's distance to the surface (boundary vertices: to the "
                  "input's boundary), in mean edge lengths, held by the solver and measured on "
                  "the result; when the clustered mesh cannot keep it, the result is the valid "
                  "mesh nearest to it from the input, with a warning (default 0.5, as `voussoir "
                  "run`; inf: none)")
      ->check(kPositiveOrInf)
      ->type_name("H");
  cmd->add_option("--max-planarity", o.max_planarity,
                  "a valid result's faces are planar to this many mean edge lengths (worst "
                  "corner to its face's best-fit plane; default 0.02)")
      ->check(positive_number());
  cmd->add_option("--time-budget", o.time_budget_seconds,
                  "stop optimising after this many seconds and return the best valid mesh so "
                  "far (the planarizing solve still runs); results then depend on the machine "
                  "(default: no limit)")
      ->check(positive_number())
      ->type_name("SECONDS");
  cmd->add_option("--planarize", o.planarize_factor,
                  "planarity weight factor of the first planarizing solve, raised tenfold while a "
                  "face is beyond 0.8 of --max-planarity (default 10; 1 skips it)")
      ->check(number_in(1, 1e12, false, false));
  add_polygon_tolerance_option(
      *cmd, o.polygons.tolerance,
      "fan-diagonal tolerance of the polygon clusters that report K_F, as a fraction of "
      "the mean edge length (default inf, edge-ID groups, as in `voussoir build`)");
  cmd->add_option(
         "--e2-polygon-tolerance", o.e2_polygon_tolerance,
         "fan-diagonal tolerance of the polygon clusters E2 pulls together, as a fraction of "
         "the mean edge length (default inf: group by edge-cluster IDs alone, as the authors' "
         "code)")
      ->check(kNonNegativeOrInf);
  cmd->add_flag("--no-e2", args->no_e2, "stop after E1 (no polygon stage)");
  cmd->add_flag("--e2-diagonals", args->e2_diagonals,
                "E2 as in the paper: pull fan diagonals to their group's mean lengths (default: "
                "each polygon onto a rigid copy of its group's template, congruent polygons)");
  add_quiet_flag(*cmd, args->quiet);
  add_threads_option(*cmd, args->threads);
  return [args]() -> int { return run_optimize_mesh(*args); };
}

}  // namespace voussoir::cli
