// The options of the equilibrium analysis, shared by `voussoir analyze` and `voussoir run`.
#pragma once

#include <CLI/CLI.hpp>

#include <string>
#include <vector>

#include "voussoir/analysis/analyze.h"

namespace voussoir::cli {

/// Registers --supports, --up, --density, --friction and --cone-sides on `cmd` (in `group` of the
/// help), storing into `options` and `supports` (the words of --supports), which must outlive
/// parsing.
void add_equilibrium_options(CLI::App& cmd, EquilibriumOptions& options,
                             std::vector<std::string>& supports, const std::string& group);

/// The supports that the words of --supports ask for ("boundary", "z-below H" or a file of
/// element numbers); none given: boundary with a base mesh. Throws InputError otherwise.
SupportChoice parse_support_choice(const std::vector<std::string>& words, bool have_base_mesh);

}  // namespace voussoir::cli
