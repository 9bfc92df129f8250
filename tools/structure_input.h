// The options that read a structure (any block file, with or without its base mesh), shared by
// `evaluate` and `analyze`.
#pragma once

#include <CLI/CLI.hpp>

#include <filesystem>
#include <string>
#include <vector>

#include "voussoir/shell/assembly.h"
#include "voussoir/shell/structure.h"

namespace voussoir::cli {

struct StructureInput {
  std::filesystem::path structure, base_mesh;
  std::string blocks_by = "component";
  double max_concavity = StructureReadOptions{}.max_concavity;
  std::string elements = "auto";
  ContactSearchOptions contacts;
};

/// Adds --structure, --blocks-by, --base-mesh and the --contact-* options; returns
/// --base-mesh (for options that need or exclude it).
CLI::Option* add_structure_options(CLI::App& cmd, StructureInput& in);

/// Adds --elements and --max-concavity.
void add_element_options(CLI::App& cmd, StructureInput& in);

/// Reads the structure: matched to the base mesh's faces when one is given, else an assembly
/// whose contacts are found from the geometry. Throws InputError for bad files or options.
Structure read_structure_input(const StructureInput& in);

}  // namespace voussoir::cli
