// Which blocks of a structure are supports (fixed) for the equilibrium analysis.
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "voussoir/analysis/equilibrium.h"
#include "voussoir/shell/structure.h"

namespace voussoir {

/// How the supports (the fixed blocks) are chosen.
enum class SupportRule {
  kBoundary,  ///< the elements of base faces on the base mesh's boundary
  kBelow,     ///< the elements with a vertex at or below a height (along up)
  kGround,    ///< the elements with a vertex within 2 % of the structure's height of its lowest
  kList,      ///< the elements listed (numbered from 1)
  /// No element is fixed: the side faces on the base mesh's boundary rest on a fixed abutment
  /// (as the paper's prototypes stand in "a large boundary part"), through contacts that
  /// carry compression and friction only.
  kAbutment,
  /// The shell resting on the ground: the side faces on the base mesh's boundary that touch
  /// the lowest level (a corner within kFootingLevel of the structure's height above its
  /// lowest point) rest on a fixed footing, as with kAbutment; the other boundary sides are
  /// free.
  kFooting,
};

/// kFooting's level: this fraction of the structure's height above its lowest point.
inline constexpr double kFootingLevel = 0.05;

/// The supports: a rule and what it needs.
struct SupportChoice {
  /// The rule.
  SupportRule rule = SupportRule::kBoundary;
  double height = 0;          ///< kBelow: the height (along up) at or below which
  std::vector<int> elements;  ///< kList: element numbers, from 1
  std::string source;         ///< kList: the file they came from, for messages
};

/// One flag per element: 1 for a support. Throws InputError (naming "--supports", or the
/// list's file) when the rule needs a base mesh the structure has not, when it picks no
/// element, or for a listed number that is not an element's.
/// Heights are along `up`.
std::vector<char> choose_supports(const Structure& structure, const SupportChoice& choice,
                                  Vec3 up = {0, 0, 1});

/// Reads a supports file: element numbers (from 1) separated by white space or commas; `#`
/// starts a comment. Throws InputError with the file and line for anything else.
SupportChoice read_support_list(const std::filesystem::path& path);

/// The abutment of SupportRule::kAbutment added to a model of `structure`'s elements: a fixed
/// block (index model.blocks.size() before the call, no volume) and an interface on each side
/// face that lies on the base mesh's boundary; with `footing` (the up axis, for
/// SupportRule::kFooting) only on those that lie on the lowest level. Throws InputError when
/// the structure has no base mesh or no such side. Returns the abutment's index.
int add_abutment(EquilibriumModel& model, const Structure& structure,
                 std::optional<Vec3> footing = std::nullopt);

/// "boundary", "z-below H", "ground", "abutment", "footing" or "file F".
std::string describe(const SupportChoice& choice);

}  // namespace voussoir
