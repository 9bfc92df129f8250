// Subcommands of the `voussoir` program. Each registers itself on the CLI11 app and runs
// when selected; errors are thrown (InputError for bad input) and turned into one line on
// stderr and an exit status by main().
#pragma once

#include <tbb/global_control.h>
#include <CLI/CLI.hpp>

#include <charconv>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "voussoir/io/base_mesh_file.h"
#include "voussoir/io/obj.h"
#include "voussoir/pipeline/outputs.h"

namespace voussoir::cli {

/// Exit statuses shared by all subcommands.
enum ExitStatus : int {
  kOk = 0,
  kCheckFailed = 1,  ///< --check given and a threshold failed
  kBadInput = 2,     ///< a bad file or argument
  kInternalError = 3,
};

/// A registered subcommand: returns the exit status.
using Runner = std::function<int()>;

/// Adds `evaluate` to the app; the returned runner executes it.
Runner add_evaluate_command(CLI::App& app);

/// Adds `build` to the app.
Runner add_build_command(CLI::App& app);

/// Adds `optimize-mesh` to the app.
Runner add_optimize_mesh_command(CLI::App& app);

/// Adds `optimize-angles` to the app.
Runner add_optimize_angles_command(CLI::App& app);

/// Adds `tiling` (write an Archimedean tiling as OBJ) to the app.
Runner add_tiling_command(CLI::App& app);

/// Adds `surface` (write a procedural guiding surface as OBJ) to the app.
Runner add_surface_command(CLI::App& app);

/// Adds `run` (the whole pipeline) to the app.
Runner add_run_command(CLI::App& app);

/// Adds `demo` (`run` on the built-in default input) to the app.
Runner add_demo_command(CLI::App& app);

/// Adds `export` (glTF, fabrication files, report of a build directory) to the app.
Runner add_export_command(CLI::App& app);

/// Adds `report` (DIR/report.html of a build directory) to the app.
Runner add_report_command(CLI::App& app);

/// Adds `analyze` (equilibrium, margin and assembly sequence of a structure) to the app.
Runner add_analyze_command(CLI::App& app);

/// Adds `studio` (the interactive design page and its local server) to the app.
Runner add_studio_command(CLI::App& app);

/// The line that says which glTF file was written ("" when none was).
std::string gltf_line(const std::optional<GltfWritten>& gltf);

/// Says on stderr that there is no report.html when the build has no three.js.
void note_if_no_report();

/// A validator for strictly positive, finite numbers with a short message (CLI11's own
/// PositiveNumber prints the whole range of double).
inline CLI::Validator positive_number() {
  return CLI::Validator(
      [](std::string& text) -> std::string {
        double v = 0;
        try {
          std::size_t used = 0;
          v = std::stod(text, &used);
          if (used != text.size()) return "'" + text + "' is not a number";
        } catch (...) {
          return "'" + text + "' is not a number";
        }
        return v > 0 && std::isfinite(v) ? "" : "must be a positive number, got " + text;
      },
      "POSITIVE");
}

/// The number `text` holds, whole (std::stod must use all of it), or nullopt.
inline std::optional<double> whole_text_number(const std::string& text) {
  try {
    std::size_t used = 0;
    const double v = std::stod(text, &used);
    if (used == text.size()) return v;
  } catch (const std::exception&) {
  }
  return std::nullopt;
}

/// A validator for finite numbers >= 0 (CLI11's NonNegativeNumber lets NaN through and prints
/// the whole range of double).
inline CLI::Validator non_negative_number() {
  return CLI::Validator(
      [](std::string& text) -> std::string {
        const auto v = whole_text_number(text);
        return v && *v >= 0 && std::isfinite(*v) ? "" : "must be a number >= 0, got '" + text + "'";
      },
      "NONNEGATIVE");
}

/// A validator for finite numbers (CLI11 takes nan and inf for a double).
inline CLI::Validator finite_number() {
  return CLI::Validator(
      [](std::string& text) -> std::string {
        const auto v = whole_text_number(text);
        return v && std::isfinite(*v) ? "" : "must be a finite number, got '" + text + "'";
      },
      "NUMBER");
}

/// A validator for numbers in the interval from `low` to `high`, each end open or closed
/// (CLI11's Range prints six decimals and no open ends).
inline CLI::Validator number_in(double low, double high, bool low_open, bool high_open) {
  const auto shortest = [](double x) {
    char text[32];
    std::snprintf(text, sizeof text, "%g", x);
    return std::string(text);
  };
  const std::string interval =
      (low_open ? "(" : "[") + shortest(low) + ", " + shortest(high) + (high_open ? ")" : "]");
  return CLI::Validator(
      [=](std::string& text) -> std::string {
        const auto v = whole_text_number(text);
        const bool ok =
            v && (low_open ? *v > low : *v >= low) && (high_open ? *v < high : *v <= high);
        return ok ? "" : "must be a number in " + interval + ", got '" + text + "'";
      },
      interval);
}

/// A validator for whole numbers from `low` to 10^9; `what` completes "must be a whole
/// number ..." in the message.
inline CLI::Validator whole_number_at_least(int low, std::string what) {
  return CLI::Validator(
      [low, what](std::string& text) -> std::string {
        long long v = 0;
        const char* end = text.data() + text.size();
        const auto [p, ec] = std::from_chars(text.data(), end, v);
        if (ec != std::errc() || p != end || v < low)
          return "must be a whole number " + what + ", got '" + text + "'";
        if (v > 1'000'000'000) return "must be a whole number up to 1000000000, got '" + text + "'";
        return "";
      },
      low == 0 ? "COUNT" : "POSITIVE");
}

/// --threads N: worker threads (0 or absent: all cores); see limit_threads().
inline CLI::Option* add_threads_option(CLI::App& cmd, int& threads) {
  return cmd.add_option("--threads", threads, "worker threads (default: all cores)")
      ->check(whole_number_at_least(0, ">= 0 (0 = all cores)"));
}

/// --quiet, with the command's own words for what it still prints.
inline CLI::Option* add_quiet_flag(CLI::App& cmd, bool& quiet,
                                   const std::string& help = "print only the summary line") {
  return cmd.add_flag("--quiet", quiet, help);
}

/// --definition rigorous|upstream (the metric definition), with the command's own help.
inline CLI::Option* add_definition_option(CLI::App& cmd, std::string& definition,
                                          const std::string& help) {
  return cmd.add_option("--definition", definition, help)
      ->check(CLI::IsMember({"rigorous", "upstream"}));
}

/// A number >= 0, or inf (CLI11's NonNegativeNumber stops at the largest double).
inline const CLI::Validator kNonNegativeOrInf(
    [](std::string& text) -> std::string {
      const std::optional<double> v = whole_text_number(text);
      if (v && *v >= 0) return "";
      return "must be a number >= 0 or inf, got '" + text + "'";
    },
    "NONNEGATIVE|inf");

/// A number > 0, or inf (a bound that can be turned off).
inline const CLI::Validator kPositiveOrInf(
    [](std::string& text) -> std::string {
      const std::optional<double> v = whole_text_number(text);
      if (v && *v > 0) return "";
      return "must be a positive number (or inf, no bound), got '" + text + "'";
    },
    "POSITIVE|inf");

/// --polygon-tolerance F >= 0 or inf (polygon clusters' fan-diagonal tolerance, a fraction of
/// the mean edge length; inf: edge-ID groups), with the command's own help.
inline CLI::Option* add_polygon_tolerance_option(CLI::App& cmd, double& tolerance,
                                                 const std::string& help) {
  return cmd.add_option("--polygon-tolerance", tolerance, help)->check(kNonNegativeOrInf);
}

/// Limits TBB to `threads` workers for the lifetime of the returned object (0: no limit).
inline std::unique_ptr<tbb::global_control> limit_threads(int threads) {
  if (threads <= 0) return nullptr;
  return std::make_unique<tbb::global_control>(tbb::global_control::max_allowed_parallelism,
                                               static_cast<std::size_t>(threads));
}

/// Throws InputError if `output` names the same file as one of `inputs` (inputs are never
/// overwritten).
void ensure_not_an_input(const std::filesystem::path& output,
                         const std::vector<std::filesystem::path>& inputs);

/// Throws InputError naming --ke or --kd when there are more clusters than values to cluster:
/// K_E above the number of edges of `mesh`, K_D above the number of its interior edges.
void check_cluster_counts(const PolyMesh& mesh, int edge_clusters, int dihedral_clusters);

/// Throws InputError naming --thickness when `thickness` is more than the size of `mesh`
/// (the diagonal of its bounding box); `what` names the mesh ("base mesh", "surface").
void check_thickness(double thickness, const PolyMesh& mesh, const std::string& what);

/// The message for a first argument that names no command ("" when it is an option or a
/// command).
std::string unknown_command(CLI::App& app, int argc, char** argv);

/// Throws InputError naming `option` when the output directory `dir` cannot be made: it, or
/// the nearest of its parents that exists, is not a directory. For a check before any work.
void check_output_directory(const std::filesystem::path& dir, const std::string& option);

/// Throws InputError naming `option` when the output file `file` cannot be written: it is a
/// directory, or the nearest of its parents that exists is not one.
void check_output_file(const std::filesystem::path& file, const std::string& option);

}  // namespace voussoir::cli
