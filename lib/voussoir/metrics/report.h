// Metrics as text: a readable table, JSON and CSV.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "voussoir/metrics/metrics.h"

namespace voussoir {

/// JSON with the definition, thresholds, counts, summary (averages, maxima, pass/fail per
/// threshold), every contact and, when given, the elements' names ("element_names"). Doubles
/// are written in shortest round-trip form.
std::string metrics_to_json(const Metrics& m, const std::vector<std::string>& element_names = {});

/// CSV with one row per contact: base_edge, element_i, element_j, contact_deg, gap, overlap,
/// component_i, component_j (the elements' connected components in the file), face_i, face_j
/// (the facing faces), x, y, z (where it is); 0-based indices, as in the JSON.
std::string contacts_to_csv(const Metrics& m);

/// The n worst contacts of each metric, largest first: value, elements (and their file
/// components, 1-based like OBJ lines, and names when given), facing faces, base edge and
/// position.
std::string worst_contacts_table(const Metrics& m, int n,
                                 const std::vector<std::string>& element_names = {});

/// A readable summary table (several lines, ends with a newline).
std::string metrics_table(const Metrics& m);

/// "C 1.230/4.177 G 0.0039/0.0166 O 0.0035/0.0152" (averages / maxima; contact to 3 decimals,
/// gap and overlap to 4), the three parts joined by `separator`.
std::string errors_text(const ErrorSummary& errors, std::string_view separator = " ");

}  // namespace voussoir
