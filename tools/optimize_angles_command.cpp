// `voussoir optimize-angles`: the cluster merge of §5.2 on the output directory of
// `voussoir build` (rebuilt from its base_mesh.obj and the parameters in its build.json).
#include <fmt/format.h>

#include <cmath>
#include <limits>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <system_error>

#include "analysis_options.h"
#include "commands.h"
#include "merge_options.h"
#include "terminal_progress.h"
#include "voussoir/build/build.h"
#include "voussoir/io/detail/json_file.h"
#include "voussoir/io/input_error.h"
#include "voussoir/io/obj.h"
#include "voussoir/merge/merge_clusters.h"
#include "voussoir/merge/merge_report.h"
#include "voussoir/metrics/detail/error_json.h"
#include "voussoir/optimize/detail/fidelity_json.h"

namespace voussoir::cli {

namespace {

namespace fs = std::filesystem;
using nlohmann::json;

struct OptimizeAnglesArgs {
  fs::path build, out;
  MergeOptions merge{.join_by_shape = true};  // --no-join-shapes: the paper's rule
  MergeStandArgs stand;
  std::string definition;  ///< empty: the one recorded in build.json
  bool quiet = false;
  int threads = 0;
};

/// What `voussoir optimize-angles` needs from a build.json: the build's options and the
/// counts to check the rebuild against.
struct BuildRecord {
  BuildOptions options;
  int faces = 0;      ///< counts.N
  int templates = 0;  ///< counts.K_S
  /// The base mesh's fidelity, when the build knew the surface (carried to the merged build).
  std::optional<Fidelity> fidelity;
};

/// Reads the named members of a build.json, with messages that name the file and member.
class BuildJson {
 public:
  BuildJson(json j, fs::path path) : j_(std::move(j)), path_(std::move(path)) {
    if (!j_.is_object())
      fail("is not a JSON object (not a build.json written by `voussoir build`)");
  }

  bool has(const std::string& section, const std::string& key) const {
    return j_.contains(section) && j_[section].is_object() && j_[section].contains(key);
  }

  const json& at(const std::string& section, const std::string& key) const {
    if (!j_.contains(section) || !j_[section].is_object())
      fail(fmt::format("has no \"{}\" object (not a build.json written by `voussoir build`)",
                       section));
    if (!j_[section].contains(key))
      fail(
          fmt::format("has no \"{}.{}\" (written by an older version of voussoir?)", section, key));
    return j_[section][key];
  }

  double number(const std::string& section, const std::string& key, bool positive) const {
    const json& v = at(section, key);
    const double x = v.is_number() ? v.get<double>() : std::nan("");
    if (!std::isfinite(x) || (positive ? !(x > 0) : x < 0))
      fail(fmt::format("\"{}.{}\" must be a {} number, got {}", section, key,
                       positive ? "positive" : "non-negative", v.dump()));
    return x;
  }

  /// A number >= 0, or "inf" (how build.json writes an infinite polygon tolerance).
  double tolerance(const std::string& section, const std::string& key) const {
    const json& v = at(section, key);
    if (v.is_string() && v.get<std::string>() == "inf")
      return std::numeric_limits<double>::infinity();
    return number(section, key, false);
  }

  int positive_integer(const std::string& section, const std::string& key) const {
    const json& v = at(section, key);
    if (!v.is_number_integer() || v.get<long long>() < 1 || v.get<long long>() > 1'000'000'000)
      fail(
          fmt::format("\"{}.{}\" must be a positive whole number, got {}", section, key, v.dump()));
    return v.get<int>();
  }

  /// The "fidelity" section (null when absent), read as fidelity_json wrote it.
  std::optional<Fidelity> fidelity(std::size_t faces) const {
    if (!j_.contains("fidelity")) return std::nullopt;
    try {
      Fidelity f = detail::fidelity_from_json(j_["fidelity"]);
      if (f.face_distance.size() != faces)
        fail("\"fidelity.face_distance_h\" does not have one entry per face");
      return f;
    } catch (const std::invalid_argument& e) {
      fail(e.what());
    }
  }

  std::string string(const std::string& section, const std::string& key) const {
    const json& v = at(section, key);
    if (!v.is_string())
      fail(fmt::format("\"{}.{}\" must be a string, got {}", section, key, v.dump()));
    return v.get<std::string>();
  }

  [[noreturn]] void fail(const std::string& problem) const {
    throw InputError(path_.string(), 0, problem);
  }

 private:
  json j_;
  fs::path path_;
};

BuildRecord read_build_record(const fs::path& path) {
  const BuildJson j(
      detail::read_json_file(path, "--build takes an output directory of `voussoir build`"), path);
  BuildRecord r;
  BuildOptions& o = r.options;
  o.thickness = j.number("parameters", "thickness", true);
  o.edge_clusters = j.positive_integer("parameters", "K_E");
  o.dihedral_clusters = j.positive_integer("parameters", "K_D");
  o.beta_deg = j.number("parameters", "beta_deg", true);
  o.polygons.tolerance = j.tolerance("parameters", "polygon_tolerance");
  const std::string definition = j.string("parameters", "definition");
  const auto d = parse_metric_definition(definition);
  if (!d)
    j.fail(fmt::format("\"parameters.definition\" must be \"rigorous\" or \"upstream\", got \"{}\"",
                       definition));
  o.metrics.definition = *d;
  // The thresholds the build's Eq. 3 was checked against (recorded with its metrics).
  if (j.has("metrics", "thresholds")) {
    try {
      o.metrics.thresholds =
          detail::thresholds_from_json(j.at("metrics", "thresholds"), "metrics.thresholds");
    } catch (const std::invalid_argument& e) {
      j.fail(e.what());
    }
  }
  r.faces = j.positive_integer("counts", "N");
  r.templates = j.positive_integer("counts", "K_S");
  r.fidelity = j.fidelity(static_cast<std::size_t>(r.faces));
  return r;
}

// --build names an existing directory.
void check_build_directory(const fs::path& dir) {
  std::error_code ec;
  const fs::file_status status = fs::status(dir, ec);
  if (status.type() == fs::file_type::not_found)
    throw InputError(dir.string(), 0,
                     "no such directory (--build takes an output directory of `voussoir build`)");
  if (status.type() != fs::file_type::directory)
    throw InputError(dir.string(), 0,
                     "not a directory (--build takes an output directory of `voussoir build`)");
}

// The build of `dir` again, from its base_mesh.obj with the parameters of its build.json,
// checked against the recorded N and K_S.
BuildResult rebuild_recorded(const fs::path& dir, const BuildRecord& record) {
  const fs::path json_path = dir / "build.json", base_path = dir / "base_mesh.obj";
  const ObjData base = read_base_mesh(base_path);
  if (static_cast<int>(base.mesh.faces.size()) != record.faces)
    throw InputError(json_path.string(), 0,
                     fmt::format("records N {} but {} has {} faces: the build directory was "
                                 "edited or mixes two builds",
                                 record.faces, base_path.string(), base.mesh.faces.size()));
  BuildResult r;
  try {
    BuildOptions options = record.options;
    options.evaluate = false;  // the merge evaluates M' before and after
    r = build_shell(base.mesh, options);
  } catch (const std::invalid_argument& e) {
    throw InputError(base_path.string(), 0, e.what());
  }
  if (r.classes.size() != record.templates) {
    std::error_code merged_ec;
    const bool merged_before = fs::exists(dir / "merge.json", merged_ec);
    throw InputError(
        json_path.string(), 0,
        fmt::format(
            "records K_S {} but rebuilding {} with its parameters gives K_S {}: {}",
            record.templates, base_path.string(), r.classes.size(),
            merged_before
                ? "the directory holds a merged build (merge.json); optimize-angles starts from "
                  "the output of `voussoir build` without --merge"
                : "the build directory does not match this version of voussoir or was edited"));
  }
  return r;
}

// `voussoir optimize-angles`: rebuild, merge, write the merged build and merge.json.
int run_optimize_angles(const OptimizeAnglesArgs& args) {
  const auto limit = limit_threads(args.threads);
  const fs::path dir = args.build;
  check_build_directory(dir);
  const fs::path json_path = dir / "build.json", base_path = dir / "base_mesh.obj";
  BuildRecord record = read_build_record(json_path);
  if (!args.definition.empty())
    record.options.metrics.definition = *parse_metric_definition(args.definition);
  const fs::path out = args.out.empty() ? dir / "merged" : args.out;
  check_output_directory(out, "--out");
  ensure_not_an_input(out / "build.json", {json_path});
  ensure_not_an_input(out / "base_mesh.obj", {base_path});

  BuildResult r = rebuild_recorded(dir, record);
  r.fidelity = record.fidelity;
  if (!args.quiet)
    fmt::print("rebuilt {}: N {}  K_E {}  K_D {}  K_F {}  K_S {} (parameters of {})\n",
               dir.string(), record.faces, record.options.edge_clusters,
               record.options.dihedral_clusters, r.polygons.count, r.classes.size(),
               json_path.string());
  MergeResult merged;
  const auto [merge_options, requirement] = with_stand_requirement(args.merge, args.stand);
  {
    TerminalProgress progress(args.quiet);
    check_target_templates_option(r.base.mesh, args.merge);
    try {
      merged = merge_clusters(r, merge_options, &progress);
    } catch (const std::invalid_argument& e) {
      throw InputError("optimize-angles", 0, e.what());
    }
  }
  r.seconds.emplace_back("merge", merged.stats.seconds);
  write_build_outputs(r, out);
  write_merge_report(out, merged, merge_options, r.metrics);
  if (!args.quiet) {
    fmt::print("{}", merge_summary_table(merged, r.metrics));
    if (requirement) fmt::print("{}", stand_line(r.replaced, *requirement));
    fmt::print("  wrote {} and {}\n", (out / "build.json").string(), (out / "merge.json").string());
  }
  fmt::print("{}\n", build_summary_line(r));
  return kOk;
}

}  // namespace

Runner add_optimize_angles_command(CLI::App& app) {
  auto args = std::make_shared<OptimizeAnglesArgs>();
  CLI::App* cmd = app.add_subcommand(
      "optimize-angles",
      "Optimise the augmented angles of a build (§5.2): merge element clusters on the contact\n"
      "sharing graph, so that fewer templates (K_S) are needed, while Eq. 1 and 2 hold exactly "
      "and\n"
      "M' keeps Eq. 3 under the exact metrics. Reads --build DIR (an output directory of\n"
      "`voussoir build`: its build.json and base_mesh.obj), rebuilds it with the recorded\n"
      "parameters, merges, and writes the merged structure in the same layout (base_mesh.obj,\n"
      "structure_M.obj, structure_M_prime.obj, templates/, build.json) and merge.json into --out.");
  cmd->add_option("--build", args->build,
                  "output directory of `voussoir build` (holds build.json and base_mesh.obj)")
      ->required()
      ->type_name("DIR");
  cmd->add_option("--out", args->out,
                  "output directory (default DIR/merged); never one of the inputs")
      ->type_name("OUT");
  add_merge_options(*cmd, args->merge, "Merge options");
  add_merge_stand_options(*cmd, args->stand);
  add_definition_option(
      *cmd, args->definition,
      "metric definition of Eq. 3 during the merge and in the outputs: rigorous or upstream "
      "(default: the build's)");
  add_threads_option(*cmd, args->threads);
  add_quiet_flag(*cmd, args->quiet, "print only the summary line (no progress)");
  return [args]() -> int { return run_optimize_angles(*args); };
}

}  // namespace voussoir::cli
