// The one JSON form of ErrorSummary, Thresholds and ThresholdCheck: the members "C_avg_deg",
// "C_max_deg", "G_avg", "G_max", "O_avg", "O_max" (and "eq3"), in that order. Internal: the
// library's reports, the voussoir program and the Table 1 harness write and read them here.
#pragma once

#include <nlohmann/json.hpp>

#include <string_view>

#include "voussoir/metrics/error_summary.h"

namespace voussoir::detail {

/// The six errors, then "eq3" unless `with_verdict` is false.
nlohmann::ordered_json error_json(const ErrorSummary& errors, bool with_verdict = true);
/// Reads what error_json wrote (with the verdict). Throws std::invalid_argument naming the
/// member (as `where`.KEY) when one is missing, not a number, negative or not finite.
ErrorSummary error_summary_from_json(const nlohmann::json& j, std::string_view where = "errors");
/// The six thresholds.
nlohmann::ordered_json thresholds_json(const Thresholds& thresholds);
/// Reads what thresholds_json wrote; throws as error_summary_from_json.
Thresholds thresholds_from_json(const nlohmann::json& j, std::string_view where = "thresholds");
/// The six comparisons, then "eq3" (all of them).
nlohmann::ordered_json threshold_check_json(const ThresholdCheck& check);
/// The six keys, in order.
const char* const* error_keys();

}  // namespace voussoir::detail
