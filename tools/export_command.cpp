// `voussoir export DIR`: the built shell in DIR (from `build` or `run`) as glTF, fabrication
// files and the HTML report.
#include <fmt/format.h>

#include <memory>

#include "commands.h"
#include "compas_export.h"
#include "voussoir/export/fabrication.h"
#include "voussoir/export/gltf.h"
#include "voussoir/export/report.h"
#include "voussoir/export/shell_files.h"
#include "voussoir/io/input_error.h"

namespace voussoir::cli {

namespace {

struct ExportArgs {
  std::filesystem::path dir, gltf, fabrication, compas;
  std::string units = "model";
  double mm_per_unit = FabricationUnits{}.mm_per_unit;
  bool quiet = false;
};

}  // namespace

std::string gltf_line(const std::optional<GltfWritten>& gltf) {
  if (!gltf) return "";
  return fmt::format(
      "wrote {} ({} elements, {} template{}; scenes by template and by worst contact error)\n",
      gltf->path.string(), gltf->elements, gltf->templates, gltf->templates == 1 ? "" : "s");
}

void note_if_no_report() {
  if (!report_available())
    fmt::print(stderr,
               "voussoir: note: no report.html: built without three.js (run "
               "scripts/setup, which installs it with npm, and rebuild)\n");
}

Runner add_export_command(CLI::App& app) {
  auto args = std::make_shared<ExportArgs>();
  CLI::App* cmd = app.add_subcommand(
      "export", "Export the shell that `build` or `run` wrote into DIR (build.json, templates/)");
  cmd->add_option("dir", args->dir, "the output directory of build or run")->required();
  cmd->add_option("--gltf", args->gltf,
                  "write M' as binary glTF 2.0 (.glb): one node per element coloured by "
                  "template, and a second scene coloured by its worst contact error");
  cmd->add_option("--fabrication", args->fabrication,
                  "write into this directory, per template, a binary STL and an OBJ "
                  "(templates/template_NNN.*), the fabrication sheet (fabrication_sheet.csv and "
                  ".md: count, size, volume, side-face angles) and placements.csv (element, "
                  "template, 4x4 transform)");
  cmd->add_option("--compas", args->compas,
                  "write M' as a COMPAS assembly (compas_assembly's Assembly JSON: blocks, "
                  "supports by the boundary rule, interfaces)");
  cmd->add_option("--units", args->units, "lengths of the fabrication files: model (default) or mm")
      ->check(CLI::IsMember({"model", "mm"}));
  cmd->add_option("--mm-per-unit", args->mm_per_unit,
                  "millimetres per model unit for --units mm (default 1000: the model is in "
                  "metres)")
      ->check(positive_number());
  add_quiet_flag(*cmd, args->quiet, "print nothing on success");
  return [args]() -> int {
    if (args->gltf.empty() && args->fabrication.empty() && args->compas.empty())
      throw InputError("export", 0,
                       "nothing to export: give --gltf FILE, --fabrication DIR or --compas FILE");
    if (!args->gltf.empty()) check_output_file(args->gltf, "--gltf");
    if (!args->compas.empty()) check_output_file(args->compas, "--compas");
    if (!args->fabrication.empty()) check_output_directory(args->fabrication, "--fabrication");
    const std::string line =
        args->gltf.empty() ? "" : gltf_line(write_directory_gltf(args->dir, args->gltf));
    if (!args->quiet) fmt::print("{}", line);
    if (!args->fabrication.empty()) {
      const FabricationUnits units{args->units == "mm", args->mm_per_unit};
      const auto files = write_fabrication(read_shell_files(args->dir), args->fabrication, units);
      if (!args->quiet)
        fmt::print("wrote {} fabrication files into {} ({})\n", files.size(),
                   args->fabrication.string(), units.name());
    }
    if (!args->compas.empty()) {
      const std::string compas = write_compas_export(args->dir, args->compas);
      if (!args->quiet) fmt::print("{}", compas);
    }
    return kOk;
  };
}

Runner add_report_command(CLI::App& app) {
  auto dir = std::make_shared<std::filesystem::path>();
  auto quiet = std::make_shared<bool>(false);
  CLI::App* cmd = app.add_subcommand(
      "report",
      "Write DIR/report.html for the shell that `build` or `run` wrote into DIR: a 3-D view "
      "(colour by template or by worst contact error, details on hover), the Table 1-shaped "
      "row, the thresholds, box plots of the per-contact errors and run's attempts. "
      "Self-contained (three.js inlined): open it from disk, no network needed");
  cmd->add_option("dir", *dir, "the output directory of build or run")->required();
  add_quiet_flag(*cmd, *quiet, "print nothing on success");
  return [dir, quiet]() -> int {
    const auto path = write_report(*dir);
    if (!*quiet) fmt::print("wrote {}\n", path.string());
    return kOk;
  };
}

}  // namespace voussoir::cli
