// voussoir: masonry shell structures with discrete equivalence classes.
#include <fmt/format.h>

#include <algorithm>
#include <cstdio>
#include <exception>
#include <map>
#include <stdexcept>
#include <system_error>

#include "commands.h"
#include "voussoir/io/input_error.h"
#include "voussoir/mesh/base_mesh.h"
#include "voussoir/mesh/polygon.h"
#include "voussoir/mesh/topology.h"

namespace voussoir::cli {

namespace {

namespace fs = std::filesystem;

/// The path itself or the nearest of its parents that exists; empty when none does (a
/// relative path whose first component is missing: its parent is the working directory).
fs::path nearest_existing(const fs::path& path) {
  std::error_code ec;
  for (fs::path p = path; !p.empty(); p = p.parent_path()) {
    if (fs::symlink_status(p, ec).type() != fs::file_type::not_found && !ec) return p;
    if (p == p.parent_path()) break;
  }
  return {};
}

/// Throws when the nearest existing parent of `path` (the path itself excluded) is not a
/// directory, so that `path` cannot be made.
void check_parent_is_directory(const fs::path& path, const std::string& option) {
  const fs::path parent = nearest_existing(path.parent_path());
  std::error_code ec;
  if (!parent.empty() && !fs::is_directory(parent, ec))
    throw InputError(path.string(), 0,
                     fmt::format("cannot be written: {} is a file, not a directory; give {} "
                                 "a path in a directory",
                                 parent.string(), option));
}

}  // namespace

std::string unknown_command(CLI::App& app, int argc, char** argv) {
  if (argc < 2 || argv[1][0] == '-') return "";
  std::string names;
  for (const CLI::App* sub : app.get_subcommands({})) {
    if (sub->get_name() == argv[1]) return "";
    names += (names.empty() ? "" : ", ") + sub->get_name();
  }
  return fmt::format("unknown command '{}' (the commands: {}; see --help)", argv[1], names);
}

void check_output_directory(const fs::path& dir, const std::string& option) {
  std::error_code ec;
  if (fs::exists(dir, ec) && !fs::is_directory(dir, ec))
    throw InputError(dir.string(), 0,
                     fmt::format("is a file, not a directory: {} takes a directory to write "
                                 "into (give a new or existing directory)",
                                 option));
  check_parent_is_directory(dir, option);
}

void check_output_file(const fs::path& file, const std::string& option) {
  std::error_code ec;
  if (fs::is_directory(file, ec))
    throw InputError(file.string(), 0,
                     fmt::format("is a directory: {} takes the name of a file to write", option));
  check_parent_is_directory(file, option);
}

void check_thickness(double thickness, const PolyMesh& mesh, const std::string& what) {
  if (mesh.vertices.empty()) return;
  const auto [low, high] = bounding_box(mesh.vertices);
  const double size = norm(high - low);
  if (thickness > size)
    throw InputError("--thickness", 0,
                     fmt::format("{:g} is more than the size of the {} (its bounding box "
                                 "diagonal is {:.4g}); give the shell thickness in model units, "
                                 "a fraction of that",
                                 thickness, what, size));
}

void check_cluster_counts(const PolyMesh& mesh, int edge_clusters, int dihedral_clusters) {
  const MeshTopology topology = build_topology(mesh);
  const int edges = static_cast<int>(topology.edges.size());
  const int interior = topology.interior_edge_count;
  if (edge_clusters > edges)
    throw InputError("--ke", 0,
                     fmt::format("{} edge-length clusters, but the base mesh has {} edges: K_E "
                                 "may be at most {}",
                                 edge_clusters, edges, edges));
  if (dihedral_clusters > std::max(1, interior))
    throw InputError("--kd", 0,
                     fmt::format("{} dihedral-angle clusters, but the base mesh has {} interior "
                                 "edges: K_D may be at most {}",
                                 dihedral_clusters, interior, std::max(1, interior)));
}

void ensure_not_an_input(const std::filesystem::path& output,
                         const std::vector<std::filesystem::path>& inputs) {
  std::error_code ec;
  for (const auto& in : inputs) {
    if (std::filesystem::exists(output, ec) && std::filesystem::equivalent(output, in, ec))
      throw InputError(output.string(), 0,
                       "refusing to overwrite an input file; write the output elsewhere");
  }
}

}  // namespace voussoir::cli

int main(int argc, char** argv) {
  using namespace voussoir;
  CLI::App app{
      "voussoir — masonry shell structures with discrete equivalence classes.\n"
      "Builds and evaluates shells of convex elements that share few template shapes\n"
      "(Chen et al., SIGGRAPH 2023), with exact contact/gap/overlap metrics."};
  app.set_version_flag("--version", "voussoir " VOUSSOIR_VERSION);  // project() in CMakeLists.txt
  app.footer(
      "Exit status: 0 success, 1 a threshold failed (--check), 2 bad input or arguments, "
      "3 internal error.\nRun 'voussoir SUBCOMMAND --help' for the options of a subcommand.");
  app.require_subcommand(1);
  std::map<CLI::App*, cli::Runner> runners;
  for (auto add :
       {&cli::add_run_command, &cli::add_demo_command, &cli::add_evaluate_command,
        &cli::add_optimize_mesh_command, &cli::add_build_command, &cli::add_optimize_angles_command,
        &cli::add_tiling_command, &cli::add_surface_command, &cli::add_export_command,
        &cli::add_report_command, &cli::add_analyze_command, &cli::add_studio_command}) {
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
    if (const std::string unknown = cli::unknown_command(app, argc, argv); !unknown.empty())
      fmt::print(stderr, "voussoir: error: {}\n", unknown);
    else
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
