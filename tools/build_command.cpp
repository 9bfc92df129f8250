// `voussoir build`: base mesh -> seamless structure M -> templates -> structure M'.
#include <fmt/format.h>

#include <memory>
#include <optional>

#include "analysis_options.h"
#include "commands.h"
#include "merge_options.h"
#include "terminal_progress.h"
#include "voussoir/build/build.h"
#include "voussoir/io/atomic_file.h"
#include "voussoir/io/input_error.h"
#include "voussoir/io/obj.h"
#include "voussoir/merge/merge_clusters.h"
#include "voussoir/merge/merge_report.h"
#include "voussoir/metrics/report.h"
#include "voussoir/optimize/fidelity.h"

namespace voussoir::cli {

namespace {

struct BuildArgs {
  std::filesystem::path base_mesh, surface, input_mesh, out = "voussoir-out", gltf;
  double thickness = 0;
  int ke = 1, kd = 1;
  double beta = 10;
  double polygon_tolerance = PolygonClusterOptions{}.tolerance;
  std::string definition = "rigorous";
  bool quiet = false;
  int threads = 0;
  bool merge = false;
  MergeOptions merge_options{.join_by_shape = true};  // --no-join-shapes: the paper's rule
  MergeStandArgs stand;
};

// The base mesh's fidelity to --surface (or to --input-mesh without it; boundary vertices
// also to --input-mesh's boundary), none without either.
std::optional<Fidelity> fidelity_from_args(const BuildArgs& args, const PolyMesh& base) {
  if (args.surface.empty() && args.input_mesh.empty()) return std::nullopt;
  std::optional<ObjData> input;
  if (!args.input_mesh.empty()) {
    input = read_obj(args.input_mesh);
    if (input->mesh.vertices.size() != base.vertices.size() || input->mesh.faces != base.faces)
      throw InputError(args.input_mesh.string(), 0,
                       fmt::format("has {} vertices and {} faces, the base mesh {} and {}, or "
                                   "other faces: --input-mesh is the mesh the base mesh was "
                                   "optimized from (the same faces)",
                                   input->mesh.vertices.size(), input->mesh.faces.size(),
                                   base.vertices.size(), base.faces.size()));
  }
  const std::filesystem::path& from = args.surface.empty() ? args.input_mesh : args.surface;
  const ObjData surface = args.surface.empty() ? *input : read_obj(args.surface);
  try {
    return measure_fidelity(base, surface.mesh, input ? &input->mesh : nullptr);
  } catch (const std::invalid_argument& e) {
    throw InputError(from.string(), 0, e.what());
  }
}

// The base mesh read, and built with the options of `args`.
BuildResult build_from_args(const BuildArgs& args) {
  const ObjData base = read_base_mesh(args.base_mesh);
  check_thickness(args.thickness, base.mesh, "base mesh");
  check_cluster_counts(base.mesh, args.ke, args.kd);
  BuildOptions options;
  options.thickness = args.thickness;
  options.edge_clusters = args.ke;
  options.dihedral_clusters = args.kd;
  options.beta_deg = args.beta;
  options.polygons.tolerance = args.polygon_tolerance;
  options.metrics.definition = *parse_metric_definition(args.definition);
  options.evaluate = !args.merge;  // the merge evaluates M' before and after
  BuildResult r;
  try {
    r = build_shell(base.mesh, options);
  } catch (const std::invalid_argument& e) {
    throw InputError(args.base_mesh.string(), 0, e.what());
  }
  r.fidelity = fidelity_from_args(args, base.mesh);
  return r;
}

// What `build` prints without --quiet: the base mesh, the clusters, M' (or the merge), times.
void print_build_report(const BuildArgs& args, const BuildResult& r,
                        const std::optional<MergeResult>& merged) {
  const BaseMesh& b = r.base;
  fmt::print(
      "base mesh: {} faces, {} edges ({} flipped faces); worst planarity {:.3g} ({:.3g} of the "
      "mean edge length, face {}); worst convexity {:.3g} (face {})\n",
      b.mesh.faces.size(), b.topology.edges.size(), b.flipped_faces,
      b.planarity[b.least_planar_face], b.planarity[b.least_planar_face] / b.mean_edge_length,
      b.least_planar_face + 1, b.convexity[b.least_convex_face], b.least_convex_face + 1);
  fmt::print("clusters: E_edge {:.3g}, E_dihed {:.3g}, {} unclustered edges (Eq. 2)\n",
             r.edges.energy, r.dihedrals.energy, r.angles.unclustered_edges);
  if (merged) {
    fmt::print("{}", merge_summary_table(*merged, r.metrics));
  } else {
    fmt::print("M' ");
    fmt::print("{}", metrics_table(r.metrics));
  }
  std::string times;
  for (const auto& [stage, s] : r.seconds)
    times += fmt::format("{}{} {:.3f} s", times.empty() ? "" : ", ", stage, s);
  fmt::print("  time: {}\n", times);
  if (merged)
    fmt::print("  wrote {} and {}\n", (args.out / "build.json").string(),
               (args.out / "merge.json").string());
  else
    fmt::print("  wrote {}\n", (args.out / "build.json").string());
}

// `voussoir build`: build, merge with --merge, write the outputs, report.
int run_build(const BuildArgs& args) {
  const auto limit = limit_threads(args.threads);
  check_output_directory(args.out, "--out");
  if (!args.gltf.empty()) check_output_file(args.gltf, "--gltf");
  BuildResult r = build_from_args(args);
  ensure_not_an_input(args.out / "base_mesh.obj", {args.base_mesh});
  std::optional<MergeResult> merged;
  std::string stand_text;
  if (args.stand.stand.require && !args.merge)
    throw InputError("--require-stand", 0,
                     "keeps only merges after which M' stands: it needs --merge");
  const auto [merge_options, requirement] = with_stand_requirement(args.merge_options, args.stand);
  if (args.merge) {
    TerminalProgress progress(args.quiet);
    check_target_templates_option(r.base.mesh, args.merge_options);
    try {
      merged = merge_clusters(r, merge_options, &progress);
    } catch (const std::invalid_argument& e) {
      throw InputError("--merge", 0, e.what());
    }
    r.seconds.emplace_back("merge", merged->stats.seconds);
    if (requirement && !args.quiet) stand_text = stand_line(r.replaced, *requirement);
  }
  // Everything in --out is replaced in one step (a kill leaves the old result or the new).
  const OutputsWritten written = write_build_directory(r, merged ? &*merged : nullptr,
                                                       merge_options, args.out, {args.gltf, false});
  if (!args.quiet) print_build_report(args, r, merged);
  fmt::print("{}", stand_text);
  if (!args.quiet) fmt::print("{}", gltf_line(written.gltf));
  fmt::print("{}\n", build_summary_line(r));
  return kOk;
}

}  // namespace

Runner add_build_command(CLI::App& app) {
  auto args = std::make_shared<BuildArgs>();
  CLI::App* cmd = app.add_subcommand(
      "build",
      "Build a shell from a base mesh: cluster edges (K_E), dihedral angles (K_D) and polygons\n"
      "(K_F), build the seamless structure M of exact elements, cluster the elements (K_S),\n"
      "replace each by its template (M') and evaluate M'. With --merge, then merge element\n"
      "clusters (§5.2, as `voussoir optimize-angles`). Writes into --out: base_mesh.obj,\n"
      "structure_M.obj, structure_M_prime.obj, templates/template_NNN.obj, build.json and, with\n"
      "--merge, merge.json.");
  cmd->add_option("--base-mesh", args->base_mesh,
                  "base mesh OBJ (manifold, orientable polygon mesh)")
      ->required();
  cmd->add_option("--surface", args->surface,
                  "the surface the base mesh was made for: the build reports its distance to "
                  "it and its planarity (fidelity, in mean edge lengths)");
  cmd->add_option("--input-mesh", args->input_mesh,
                  "the mesh the base mesh was optimized from (same faces): the distance is "
                  "measured to it without --surface, and its boundary vertices to its boundary");
  cmd->add_option("--thickness", args->thickness, "shell thickness τ (model units)")
      ->required()
      ->check(positive_number());
  cmd->add_option("--ke", args->ke, "number of edge-length clusters K_E (default 1)")
      ->check(whole_number_at_least(1, ">= 1"));
  cmd->add_option("--kd", args->kd, "number of dihedral-angle clusters K_D (default 1)")
      ->check(whole_number_at_least(1, ">= 1"));
  cmd->add_option("--out", args->out,
                  "output directory (default voussoir-out); existing files are "
                  "replaced only when the whole build succeeded");
  cmd->add_option("--beta", args->beta, "β of Eq. 2 in degrees (default 10)")
      ->check(number_in(0, 180, true, true));
  add_polygon_tolerance_option(
      *cmd, args->polygon_tolerance,
      "largest distance of a polygon's fan diagonals from its cluster's centroid, as a "
      "fraction of the mean edge length (default inf: edge-ID groups, like the authors' K_F; "
      "0.05 splits them by fan diagonals)");
  add_definition_option(*cmd, args->definition,
                        "metric definition for M': rigorous (default) or upstream");
  CLI::Option* merge =
      cmd->add_flag("--merge", args->merge,
                    "then merge element clusters (§5.2; see `voussoir optimize-angles`); "
                    "the outputs describe the merged structure");
  add_merge_options(*cmd, args->merge_options, "Merge options (with --merge)", merge);
  add_merge_stand_options(*cmd, args->stand);
  cmd->add_option("--gltf", args->gltf,
                  "also write M' as binary glTF (.glb), as `voussoir export DIR --gltf` does");
  add_quiet_flag(*cmd, args->quiet);
  add_threads_option(*cmd, args->threads);
  return [args]() -> int { return run_build(*args); };
}

}  // namespace voussoir::cli
