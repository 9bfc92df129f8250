// Shells that stand by design: what `--require-stand` asks of a structure, decided with one
// program per margin rather than the whole analysis, so that the merge can ask it of every
// merge it keeps (docs/analysis.md, "Stands by design").
#pragma once

#include <functional>
#include <string>

#include "voussoir/analysis/analyze.h"
#include "voussoir/merge/merge_clusters.h"

namespace voussoir {

/// What --require-stand asks: that the structure stands under self-weight with these supports
/// and options, with a geometric safety factor of at least min_safety_factor and a horizontal
/// load factor of at least min_load_factor along each of load_directions(up).
struct StandRequirement {
  EquilibriumOptions equilibrium;  ///< the options of the equilibrium
  SupportChoice supports;          ///< the supports
  double min_safety_factor = 1;    ///< the least geometric safety factor
  double min_load_factor = 0;      ///< the least horizontal load factor
};

/// Throws std::invalid_argument for margins out of range (a factor below 1 or not finite, a
/// negative load factor) and equilibrium options out of range.
void check_requirement(const StandRequirement& requirement);

/// Whether the structure meets the requirement: one program with every interface shrunk by
/// 1/min_safety_factor (geometric_safety_factor() >= K exactly when it stands so), and one per
/// load direction when min_load_factor > 0. Throws InputError when the supports do not fit it.
bool meets(const Structure& structure, const StandRequirement& requirement);

/// The requirement as a predicate on structures (for MergeOptions::keeps_standing).
std::function<bool(const Structure&)> stand_predicate(const StandRequirement& requirement);

/// `merge` asking the requirement of every merge it keeps: keeps_standing is stand_predicate(),
/// stand_requirement its description.
MergeOptions requiring(MergeOptions merge, const StandRequirement& requirement);

/// "stands (supports boundary, μ 0.6)", with "geometric safety factor >= K" and
/// "horizontal load factor >= λ" when asked.
std::string describe(const StandRequirement& requirement);

}  // namespace voussoir
