// Subcommands of the `voussoir` program. Each registers itself on the CLI11 app and runs
// when selected; errors are thrown (InputError for bad input) and turned into one line on
// stderr and an exit status by main().
#pragma once

#include <tbb/global_control.h>
#include <CLI/CLI.hpp>

#include <cmath>
#include <filesystem>
#include <functional>
#include <memory>
#include <string>
#include <vector>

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

/// Writes M' of the shell in `dir` as glTF to `gltf` (or, when given, to `write_to`, e.g. its
/// place in a staging directory); returns the line that says so ("" when `gltf` is empty).
std::string write_gltf_export(const std::filesystem::path& dir, const std::filesystem::path& gltf,
                              const std::filesystem::path& write_to = {});

/// Where `file` goes in the staging directory `stage` of `out` (write_directory_atomically)
/// when it lies inside `out`, so that it is replaced with the rest; empty when it lies
/// elsewhere.
std::filesystem::path staged(const std::filesystem::path& file, const std::filesystem::path& out,
                             const std::filesystem::path& stage);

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

/// --threads N: worker threads (0 or absent: all cores); see limit_threads().
inline CLI::Option* add_threads_option(CLI::App& cmd, int& threads) {
  return cmd.add_option("--threads", threads, "worker threads (default: all cores)")
      ->check(CLI::NonNegativeNumber);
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
      try {
        std::size_t used = 0;
        const double v = std::stod(text, &used);
        if (used == text.size() && v >= 0) return "";
      } catch (const std::exception&) {
      }
      return "must be a number >= 0 or inf, got '" + text + "'";
    },
    "NONNEGATIVE|inf");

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

}  // namespace voussoir::cli
