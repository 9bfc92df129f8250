// Which blocks of a structure are supports (fixed) for the equilibrium analysis.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "voussoir/shell/structure.h"

namespace voussoir {

enum class SupportRule {
  kBoundary,  ///< the elements of base faces on the base mesh's boundary
  kBelow,     ///< the elements with a vertex at or below a height
  kList,      ///< the elements listed (numbered from 1)
};

struct SupportChoice {
  SupportRule rule = SupportRule::kBoundary;
  double height = 0;          ///< kBelow: z at or below which an element is a support
  std::vector<int> elements;  ///< kList: element numbers, from 1
  std::string source;         ///< kList: the file they came from, for messages
};

/// One flag per element: 1 for a support. Throws InputError (naming "--supports", or the
/// list's file) when the rule needs a base mesh the structure has not, when it picks no
/// element, or for a listed number that is not an element's.
std::vector<char> choose_supports(const Structure& structure, const SupportChoice& choice);

/// Reads a supports file: element numbers (from 1) separated by white space or commas; `#`
/// starts a comment. Throws InputError with the file and line for anything else.
SupportChoice read_support_list(const std::filesystem::path& path);

/// "boundary", "z-below H" or "file F".
std::string describe(const SupportChoice& choice);

}  // namespace voussoir
