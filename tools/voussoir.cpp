// voussoir: masonry shell structures with discrete equivalence classes.
#include <fmt/format.h>

#include <cstdio>
#include <exception>
#include <map>

#include "commands.h"
#include "voussoir/io/input_error.h"

namespace voussoir::cli {

void ensure_not_an_input(const std::filesystem::path& output,
                         const std::vector<std::filesystem::path>& inputs) {
  std::error_code ec;
  for (const auto& in : inputs) {
    if (std::filesystem::exists(output, ec) && std::filesystem::equivalent(output, in, ec))
      throw InputError(output.string(), 0, "refusing to overwrite an input file");
  }
}

}  // namespace voussoir::cli

int main(int argc, char** argv) {
  using namespace voussoir;
  CLI::App app{
      "voussoir — masonry shell structures with discrete equivalence classes.\n"
      "Builds and evaluates shells of convex elements that share few template shapes\n"
      "(Chen et al., SIGGRAPH 2023), with exact contact/gap/overlap metrics."};
  app.set_version_flag("--version", "voussoir 0.1.0");
  app.footer(
      "Exit status: 0 success, 1 a threshold failed (--check), 2 bad input or arguments, "
      "3 internal error.\nRun 'voussoir SUBCOMMAND --help' for the options of a subcommand.");
  app.require_subcommand(1);
  std::map<CLI::App*, cli::Runner> runners;
  for (auto add : {&cli::add_run_command, &cli::add_demo_command, &cli::add_evaluate_command,
                   &cli::add_optimize_mesh_command, &cli::add_build_command,
                   &cli::add_optimize_angles_command, &cli::add_tiling_command,
                   &cli::add_surface_command, &cli::add_export_command, &cli::add_report_command}) {
    const cli::Runner r = add(app);
    runners[app.get_subcommands({}).back()] = r;
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    // Bad arguments: one line, like every other input error.
    fmt::print(stderr, "voussoir: error: {} (see --help)\n", e.what());
    return cli::kBadInput;
  }
  try {
    for (auto* sub : app.get_subcommands())
      if (auto it = runners.find(sub); it != runners.end()) return it->second();
    return cli::kBadInput;
  } catch (const InputError& e) {
    fmt::print(stderr, "voussoir: error: {}\n", e.what());
    return cli::kBadInput;
  } catch (const std::exception& e) {
    fmt::print(stderr, "voussoir: internal error: {}\n", e.what());
    return cli::kInternalError;
  }
}
