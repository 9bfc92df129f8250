// Small helpers for the JSON reports (nlohmann-json; internal, not installed).
#pragma once

#include <cmath>

#include <nlohmann/json.hpp>

namespace voussoir::detail {

/// The value, or null where it is infinite (an option that is off: no budget, no bound).
inline nlohmann::ordered_json finite_or_null(double value) {
  return std::isfinite(value) ? nlohmann::ordered_json(value) : nlohmann::ordered_json(nullptr);
}

/// The value, or the string "inf" where it is +infinity (a tolerance that groups everything).
inline nlohmann::ordered_json number_or_inf(double value) {
  return std::isinf(value) && value > 0 ? nlohmann::ordered_json("inf")
                                        : nlohmann::ordered_json(value);
}

}  // namespace voussoir::detail
