// `voussoir run` (and `voussoir demo`): the whole pipeline from one command — surface + tiling
// (or a base mesh) -> remesh -> optimize mesh -> build -> merge -> evaluate.
#include <fmt/format.h>

#include <charconv>
#include <filesystem>
#include <memory>
#include <optional>
#include <sstream>
#include <system_error>

#include "analysis_options.h"
#include "commands.h"
#include "merge_options.h"
#include "terminal_progress.h"
#include "voussoir/export/report.h"
#include "voussoir/io/atomic_file.h"
#include "voussoir/io/input_error.h"
#include "voussoir/io/obj.h"
#include "voussoir/merge/merge_report.h"
#include "voussoir/metrics/report.h"
#include "voussoir/pipeline/run.h"
#include "voussoir/remesh/surfaces.h"
#include "voussoir/remesh/tilings.h"

namespace voussoir::cli {

namespace {

/// The built-in default input: a spherical dome (radius 10, 60° cap) tiled with squares of
/// edge 1.2, thickness 0.5 — 188 elements, done in seconds.
constexpr double kDefaultScale = 1.2, kDefaultThickness = 0.5;
constexpr const char* kDefaultTiling = "4^4";

struct RunArgs {
  std::filesystem::path surface, tiling_file, base_mesh, out = "voussoir-out", gltf;
  std::string repeat;
  std::string tiling;
  double scale = 0, rotate = 0, thickness = 0;
  std::string offset;
  int ke = 0, kd = 0;
  int max_attempts = 12;
  double max_surface_distance = RunOptions{}.max_surface_distance;
  double max_planarity = MeshOptimizationOptions{}.max_planarity;
  double time_budget = 0;
  double polygon_tolerance = PolygonClusterOptions{}.tolerance;
  std::string definition = "rigorous";
  bool no_optimize = false, no_merge = false, no_report = false, quiet = false;
  int threads = 0;
  MergeOptions merge{.join_by_shape = true};  // --no-join-shapes: the paper's rule
  bool no_analyze = false;
  EquilibriumOptions equilibrium;
  std::vector<std::string> supports;
  StandArgs stand;
};

std::array<double, 2> parse_offset(const std::string& text) {
  std::array<double, 2> v{0, 0};
  char comma = 0;
  std::istringstream in(text);
  if (!(in >> v[0] >> comma >> v[1]) || comma != ',' || !(in >> std::ws).eof() ||
      !std::isfinite(v[0]) || !std::isfinite(v[1]))
    throw InputError("--offset", 0, fmt::format("expected two numbers X,Y, got '{}'", text));
  return v;
}

/// The options of `run` that `demo` does not take (its input is fixed).
void add_input_and_stage_options(CLI::App& cmd, RunArgs& args) {
  cmd.add_option("--surface", args.surface,
                 "input surface: a mesh OBJ of genus 0 (a disk, possibly with holes); polygon "
                 "faces (a quad mesh) are split into triangles");
  auto* t = cmd.add_option(
      "--tiling", args.tiling,
      "an Archimedean tiling by vertex configuration (see `voussoir tiling --list`)");
  auto* tf = cmd.add_option("--tiling-file", args.tiling_file,
                            "a tiling OBJ in the xy plane (e.g. the authors' TilePattern files)");
  t->excludes(tf);
  cmd.add_option("--repeat", args.repeat,
                 "repeat the --tiling-file, a periodic unit cell, over the whole surface: by its "
                 "two translations X1,Y1,X2,Y2 (in the file's units), or 'auto' for the cell's "
                 "bounding box (a rectangular cell)")
      ->needs(tf);
  cmd.add_option("--base-mesh", args.base_mesh,
                 "start from this base mesh instead (no remeshing); --surface is then the surface "
                 "it stays close to")
      ->excludes(t)
      ->excludes(tf);
  cmd.add_option(
         "--scale", args.scale,
         "model units per tiling unit: the edge length for a --tiling (unit edges), a factor on a "
         "--tiling-file's coordinates (default 1.2 for the built-in input, else 1)")
      ->check(positive_number());
  cmd.add_option("--rotate", args.rotate, "rotation of the tiling in degrees (counter-clockwise)")
      ->check(finite_number());
  cmd.add_option("--offset", args.offset,
                 "shift of the tiling in the parameter domain, X,Y (model units)");
  cmd.add_option("--thickness", args.thickness,
                 "shell thickness τ (required with an input; default 0.5 for the built-in one)")
      ->check(positive_number());
  cmd.add_option("--ke", args.ke, "K_E (give with --kd; default: the outer loop chooses)")
      ->check(whole_number_at_least(1, ">= 1"));
  cmd.add_option("--kd", args.kd, "K_D (give with --ke)")->check(whole_number_at_least(1, ">= 1"));
  cmd.add_option("--max-surface-distance", args.max_surface_distance,
                 "the optimized mesh keeps every vertex within this many mean edge lengths of "
                 "the surface (boundary vertices: of the input's boundary), measured at the end; "
                 "the outer loop accepts an attempt only if it did (default 0.5; inf: none)")
      ->check(kPositiveOrInf);
  cmd.add_option("--max-planarity", args.max_planarity,
                 "and its faces are planar to this many mean edge lengths (worst corner to its "
                 "face's best-fit plane; default 0.02)")
      ->check(positive_number());
  cmd.add_option("--max-attempts", args.max_attempts,
                 "outer loop: at most this many (K_E, K_D) (default 12)")
      ->check(whole_number_at_least(1, ">= 1"));
  cmd.add_option("--loop-time-budget", args.time_budget,
                 "outer loop: start no new attempt after this many seconds; each mesh optimization "
                 "gets what is left of them (results then depend on the machine)")
      ->check(positive_number());
  add_polygon_tolerance_option(
      cmd, args.polygon_tolerance,
      "polygon clusters: largest fan-diagonal distance to the cluster centroid, as a fraction "
      "of the mean edge length (default inf: edge-ID groups, like the authors' K_F; 0.05 "
      "splits them by fan diagonals)");
  add_definition_option(cmd, args.definition, "metric definition: rigorous (default) or upstream");
  cmd.add_flag("--no-optimize", args.no_optimize,
               "build on the remeshed base mesh without optimizing it");
  cmd.add_flag("--no-merge", args.no_merge, "do not merge element clusters");
  add_merge_options(cmd, args.merge, "Merge options");
  cmd.add_flag("--no-analyze", args.no_analyze,
               "do not analyse M' for equilibrium (analysis.json; see voussoir analyze)");
  add_equilibrium_options(cmd, args.equilibrium, args.supports, "Equilibrium of M'");
  add_stand_options(cmd, args.stand, "Equilibrium of M'");
}

/// The input of the run: the built-in dome, or the files named (read and checked here), which
/// --repeat's X1,Y1,X2,Y2.
TilingPeriods parse_periods(const std::string& text) {
  std::vector<double> v;
  std::size_t at = 0;
  while (at <= text.size()) {
    const std::size_t comma = std::min(text.find(',', at), text.size());
    const std::string item = text.substr(at, comma - at);
    double x = 0;
    const auto [p, ec] = std::from_chars(item.data(), item.data() + item.size(), x);
    if (item.empty() || ec != std::errc() || p != item.data() + item.size() || !std::isfinite(x))
      throw InputError("--repeat", 0,
                       fmt::format("'{}' is not a number: give auto or X1,Y1,X2,Y2", item));
    v.push_back(x);
    at = comma + 1;
  }
  if (v.size() != 4)
    throw InputError(
        "--repeat", 0,
        fmt::format("{} numbers given: give auto or the two translations X1,Y1,X2,Y2", v.size()));
  return {{v[0], v[1]}, {v[2], v[3]}};
}

/// are appended to `inputs`.
void read_run_input(const RunArgs& args, bool builtin, RunOptions& o,
                    std::vector<std::filesystem::path>& inputs) {
  if (builtin) {
    if (!args.tiling.empty() || !args.tiling_file.empty())
      throw InputError("--tiling", 0, "a tiling needs a --surface");
    o.surface = dome_surface();
    o.tiling = NamedTiling{kDefaultTiling};
    o.placement.scale = args.scale > 0 ? args.scale : kDefaultScale;
    o.thickness = args.thickness > 0 ? args.thickness : kDefaultThickness;
    check_thickness(o.thickness, o.surface, "built-in dome");
    return;
  }
  if (!(args.thickness > 0))
    throw InputError("--thickness", 0, "give the shell thickness τ (model units)");
  o.thickness = args.thickness;
  o.placement.scale = args.scale > 0 ? args.scale : 1;
  if (!args.surface.empty()) {
    o.surface = read_obj(args.surface).mesh;
    inputs.push_back(args.surface);
  }
  if (!args.base_mesh.empty()) {
    o.base_mesh = read_base_mesh(args.base_mesh).mesh;
    inputs.push_back(args.base_mesh);
    check_thickness(o.thickness, *o.base_mesh, "base mesh");
  } else if (!args.tiling_file.empty()) {
    check_thickness(o.thickness, o.surface, "surface");
    PolyMesh tiling = read_tiling(args.tiling_file);
    inputs.push_back(args.tiling_file);
    if (args.repeat.empty()) {
      o.tiling = GivenTiling{std::move(tiling)};
    } else {
      o.tiling = RepeatedCell{std::move(tiling), args.repeat != "auto"
                                                     ? std::optional(parse_periods(args.repeat))
                                                     : std::nullopt};
    }
  } else if (!args.tiling.empty()) {
    try {
      find_archimedean_tiling(args.tiling);
    } catch (const std::invalid_argument& e) {
      throw InputError("--tiling", 0, e.what());
    }
    o.tiling = NamedTiling{args.tiling};
    check_thickness(o.thickness, o.surface, "surface");
  } else {
    throw InputError(
        "--surface", 0,
        "give a tiling (--tiling NAME or --tiling-file P.obj) to remesh the surface with");
  }
}

/// The stage options of the run from the arguments.
void set_stage_options(const RunArgs& args, RunOptions& o) {
  o.placement.rotation_deg = args.rotate;
  if (!args.offset.empty()) o.placement.offset = parse_offset(args.offset);
  if ((args.ke > 0) != (args.kd > 0))
    throw InputError("--ke", 0, "give both --ke and --kd, or neither");
  o.edge_clusters = args.ke;
  o.dihedral_clusters = args.kd;
  o.max_attempts = args.max_attempts;
  o.max_surface_distance = args.max_surface_distance;
  o.mesh.max_planarity = args.max_planarity;
  if (args.time_budget > 0) o.time_budget_seconds = args.time_budget;
  o.build.polygons.tolerance = args.polygon_tolerance;
  o.mesh.polygons.tolerance = args.polygon_tolerance;
  o.build.metrics.definition = *parse_metric_definition(args.definition);
  o.optimize_mesh = !args.no_optimize;
  o.merge_clusters = !args.no_merge;
  o.merge = args.merge;
  o.analyze = !args.no_analyze;
  o.analysis.equilibrium = args.equilibrium;
  if (o.analyze || args.stand.require)
    o.analysis.supports = parse_support_choice(args.supports, true);
  o.require_stand = stand_requirement(args.stand, args.equilibrium, o.analysis.supports);
}

/// Every file the run writes, checked against the inputs before anything runs (a re-run from
/// an earlier run's base_mesh_optimized.obj into the same --out must not overwrite it).
void check_outputs_are_not_inputs(const std::filesystem::path& out,
                                  const std::vector<std::filesystem::path>& inputs) {
  for (const char* name :
       {"surface.obj", "tiling_placed.obj", "base_mesh_remeshed.obj", "base_mesh_optimized.obj",
        "optimize_mesh.json", "base_mesh.obj", "structure_M.obj", "structure_M_prime.obj",
        "build.json", "merge.json", "analysis.json", "run.json"})
    ensure_not_an_input(out / name, inputs);
  for (const auto& in : inputs) {
    std::error_code ec;
    if (in.filename().string().rfind("template_", 0) == 0 &&
        std::filesystem::equivalent(in.parent_path().empty() ? "." : in.parent_path(),
                                    out / "templates", ec))
      throw InputError(in.string(), 0,
                       "refusing to overwrite an input file (it is in --out's templates/)");
  }
}

/// What the run did, stage by stage, on stdout (all but the summary line).
void print_run_report(const RunOptions& o, const RunResult& r, bool builtin,
                      const std::filesystem::path& out) {
  if (builtin)
    fmt::print(
        "input: the built-in dome (radius 10, 60° cap) with {} tiles of edge {}, thickness {}\n",
        kDefaultTiling, o.placement.scale, o.thickness);
  if (r.remeshed)
    fmt::print(
        "remesh: {} polygons ({} outside the surface,{} {} disconnected or pinched dropped); ARAP "
        "distortion σ {:.3f} .. {:.3f}, {} flipped triangles\n",
        r.remeshed->kept, r.remeshed->dropped_outside,
        r.surface_holes > 0
            ? fmt::format(" {} over its {} holes,", r.remeshed->dropped_holes, r.surface_holes)
            : "",
        r.remeshed->dropped_disconnected + r.remeshed->dropped_nonmanifold,
        r.parameterization->distortion.sigma_min, r.parameterization->distortion.sigma_max,
        r.parameterization->flipped_triangles.size());
  if (r.remeshed)
    fmt::print("  the placed tiling covers {:.1f}% of the surface's parameter domain\n",
               100 * (1 - r.remeshed->uncovered_fraction));
  for (std::size_t k = 0; k < r.attempts.size(); ++k) {
    const RunAttempt& a = r.attempts[k];
    if (!a.failure.empty()) {
      fmt::print("attempt {}: K_E {} K_D {}  cannot be built, skipped: {}  ({:.1f} s)\n", k + 1,
                 a.edge_clusters, a.dihedral_clusters, a.failure, a.seconds);
      continue;
    }
    fmt::print("attempt {}: K_E {} K_D {}  K_F {} K_S {}  {}  Eq. 3 {}  {}{}  ({:.1f} s)\n", k + 1,
               a.edge_clusters, a.dihedral_clusters, a.polygon_clusters, a.templates,
               errors_text(a.errors), a.errors.eq3 ? "holds" : "fails", fidelity_text(a.fidelity),
               a.close_to_surface ? "" : " (beyond the bound)", a.seconds);
  }
  const RunAttempt& result = r.attempts.at(r.result_attempt);
  if (r.result_attempt + 1 < static_cast<int>(r.attempts.size()))
    fmt::print("the result is attempt {}, the best that was built\n", r.result_attempt + 1);
  if (r.merge)
    fmt::print("{}", merge_summary_table(*r.merge, r.build.metrics));
  else
    fmt::print("M' {}", metrics_table(r.build.metrics));
  if (r.analysis)
    fmt::print("M' {}", analysis_summary(*r.analysis));
  else if (!r.analysis_failure.empty())
    fmt::print("M' could not be analysed for equilibrium: {}\n", r.analysis_failure);
  if (!result.close_to_surface)
    fmt::print(
        "the base mesh is {:.2f} mean edge lengths from the surface, planar to {:.3f} (at most {} "
        "and {} asked): raise --max-attempts or --max-surface-distance\n",
        result.fidelity.max_distance, result.fidelity.worst_planarity, o.max_surface_distance,
        o.mesh.max_planarity);
  if (!r.build.metrics.errors.eq3)
    fmt::print(
        "Eq. 3 does not hold{}: raise --max-attempts, give larger --ke/--kd, or a smaller "
        "--thickness\n",
        r.stopped_by_budget ? " (stopped by the time budget)" : "");
  fmt::print("  wrote {}\n", (out / "run.json").string());
}

/// Above this uncovered fraction of the surface's parameter domain, run warns.
constexpr double kUncoveredWarning = 0.02;

/// Runs the pipeline as the arguments say, writes its outputs and prints its report.
int run_command(const RunArgs& args) {
  const auto limit = limit_threads(args.threads);
  check_output_directory(args.out, "--out");
  if (!args.gltf.empty()) check_output_file(args.gltf, "--gltf");
  RunOptions o;
  const bool builtin = args.surface.empty() && args.base_mesh.empty();
  std::vector<std::filesystem::path> inputs;
  read_run_input(args, builtin, o, inputs);
  set_stage_options(args, o);
  check_outputs_are_not_inputs(args.out, inputs);
  TerminalProgress progress(args.quiet);
  RunResult r;
  try {
    r = run_pipeline(o, &progress);
  } catch (const std::invalid_argument& e) {
    throw InputError(builtin ? std::string("built-in input")
                             : (!args.base_mesh.empty() ? args.base_mesh : args.surface).string(),
                     0, e.what());
  }
  // Everything in --out is replaced in one step: a run killed at any moment leaves the
  // previous complete result or this one, never a mix.
  if (!args.no_report) note_if_no_report();
  const OutputsWritten written = write_run_directory(o, r, args.out, {args.gltf, !args.no_report});
  if (!args.quiet) print_run_report(o, r, builtin, args.out);
  if (r.remeshed && r.remeshed->uncovered_fraction > kUncoveredWarning)
    fmt::print(stderr,
               "voussoir: warning: the placed tiling leaves {:.1f}% of the surface uncovered (of "
               "its parameter domain); use a larger tiling patch, or a larger --scale\n",
               100 * r.remeshed->uncovered_fraction);
  if (!args.quiet) fmt::print("{}", gltf_line(written.gltf));
  if (written.report && !args.quiet)
    fmt::print("  wrote {}\n", (args.out / "report.html").string());
  fmt::print("{}\n", run_summary_line(r));
  return kOk;
}

Runner add_run(CLI::App& app, const char* name, bool demo) {
  auto args = std::make_shared<RunArgs>();
  CLI::App* cmd = app.add_subcommand(
      name, demo ? "Run the whole pipeline on the built-in default (a dome tiled with squares) "
                   "into ./voussoir-out;\n"
                   "the same as `voussoir run` without an input."
                 : "The whole pipeline from one command: remesh a surface with a tiling (ARAP "
                   "parameterization,\n"
                   "§3), optimize the base mesh (§5.1), build the shell, merge element clusters "
                   "(§5.2),\n"
                   "evaluate it exactly and analyse its equilibrium (voussoir analyze). Without "
                   "--ke/--kd the outer loop raises K_E and K_D from "
                   "1 until\n"
                   "Eq. 3 holds (an attempt that cannot be built is listed and skipped; the best "
                   "built one is\n"
                   "the result). Without an input it runs the built-in default (a dome tiled with "
                   "squares).\n"
                   "Writes into --out: surface.obj, tiling_placed.obj and tiling_fate.csv (when "
                   "remeshing),\n"
                   "base_mesh_remeshed.obj, base_mesh_optimized.obj and optimize_mesh.json "
                   "(unless --no-optimize),\n"
                   "the build outputs of the final structure, merge.json (when merged), "
                   "analysis.json (unless\n"
                   "--no-analyze), run.json and report.html\n"
                   "(unless --no-report). See docs/run.md.");
  if (!demo) add_input_and_stage_options(*cmd, *args);
  cmd->add_option("--out", args->out, "output directory (default voussoir-out)");
  cmd->add_option("--gltf", args->gltf,
                  "also write M' as binary glTF (.glb), as `voussoir export DIR --gltf` does");
  cmd->add_flag("--no-report", args->no_report,
                "do not write report.html (the HTML report, as `voussoir report DIR`)");
  add_quiet_flag(*cmd, args->quiet);
  add_threads_option(*cmd, args->threads);
  return [args]() -> int { return run_command(*args); };
}

}  // namespace

Runner add_run_command(CLI::App& app) { return add_run(app, "run", false); }

Runner add_demo_command(CLI::App& app) { return add_run(app, "demo", true); }

}  // namespace voussoir::cli
