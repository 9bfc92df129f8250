// The options of the equilibrium analysis, shared by `voussoir analyze` and `voussoir run`.
#pragma once

#include <CLI/CLI.hpp>

#include <optional>
#include <string>
#include <vector>

#include "voussoir/analysis/analyze.h"
#include "voussoir/analysis/requirement.h"
#include "voussoir/merge/merge_clusters.h"

namespace voussoir::cli {

/// Registers --supports, --up, --density, --friction and --cone-sides on `cmd` (in `group` of the
/// help), storing into `options` and `supports` (the words of --supports), which must outlive
/// parsing.
void add_equilibrium_options(CLI::App& cmd, EquilibriumOptions& options,
                             std::vector<std::string>& supports, const std::string& group);

/// The supports that the words of --supports ask for ("boundary", "z-below H" or a file of
/// element numbers); none given: boundary with a base mesh. Throws InputError otherwise.
SupportChoice parse_support_choice(const std::vector<std::string>& words, bool have_base_mesh);

/// --require-stand and its margins, as given.
struct StandArgs {
  bool require = false;
  double min_safety_factor = 1;
  double min_load_factor = 0;
};

/// Registers --require-stand, --min-gsf K and --min-load-factor λ on `cmd` (in `group`), the
/// margins needing --require-stand.
void add_stand_options(CLI::App& cmd, StandArgs& args, const std::string& group);

/// The requirement that the args ask for, with these equilibrium options and supports
/// (nullopt without --require-stand).
std::optional<StandRequirement> stand_requirement(const StandArgs& args,
                                                  const EquilibriumOptions& equilibrium,
                                                  const SupportChoice& supports);

/// The equilibrium options, --supports and --require-stand with its margins of a command that
/// merges (`build --merge`, `optimize-angles`).
struct MergeStandArgs {
  EquilibriumOptions equilibrium;
  std::vector<std::string> supports;
  StandArgs stand;
};

/// Registers them on `cmd` in their own group of the help.
void add_merge_stand_options(CLI::App& cmd, MergeStandArgs& args);

/// The merge options with keeps_standing (and its description) set when --require-stand asks,
/// and the requirement (nullopt without).
std::pair<MergeOptions, std::optional<StandRequirement>> with_stand_requirement(
    MergeOptions merge, const MergeStandArgs& args);

/// "M' stands as required (...)" or "M' does not stand as required (...)", with a newline.
std::string stand_line(const Structure& structure, const StandRequirement& requirement);

}  // namespace voussoir::cli
