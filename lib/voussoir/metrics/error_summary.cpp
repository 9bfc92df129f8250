#include "voussoir/metrics/error_summary.h"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>

#include "voussoir/metrics/detail/error_json.h"

namespace voussoir {

ThresholdCheck check_thresholds(const ErrorSummary& e, const Thresholds& t) {
  return {e.c_avg < t.c_avg, e.c_max < t.c_max, e.g_avg < t.g_avg,
          e.g_max < t.g_max, e.o_avg < t.o_avg, e.o_max < t.o_max};
}

double largest_threshold_ratio(const ErrorSummary& e, const Thresholds& t) {
  return std::max({e.c_avg / t.c_avg, e.c_max / t.c_max, e.g_avg / t.g_avg, e.g_max / t.g_max,
                   e.o_avg / t.o_avg, e.o_max / t.o_max});
}

namespace detail {

namespace {

/// The six JSON keys, in the order of the members of ErrorSummary and Thresholds.
constexpr const char* kKeys[6] = {"C_avg_deg", "C_max_deg", "G_avg", "G_max", "O_avg", "O_max"};

template <class Six>
auto members(Six& s) {
  return std::array{&s.c_avg, &s.c_max, &s.g_avg, &s.g_max, &s.o_avg, &s.o_max};
}

template <class Six>
nlohmann::ordered_json six_json(const Six& s) {
  nlohmann::ordered_json j = nlohmann::ordered_json::object();
  const auto values = members(s);
  for (int k = 0; k < 6; ++k) j[kKeys[k]] = *values[k];
  return j;
}

/// The six numbers of `j`, each checked: finite, and >= 0 when `non_negative`. Messages name
/// the member as `where`.KEY.
template <class Six>
Six six_from_json(const nlohmann::json& j, std::string_view where, bool non_negative) {
  Six s;
  const auto values = members(s);
  for (int k = 0; k < 6; ++k) {
    if (!j.is_object() || !j.contains(kKeys[k]))
      throw std::invalid_argument(fmt::format("\"{}\" has no \"{}\"", where, kKeys[k]));
    const nlohmann::json& v = j[kKeys[k]];
    if (!v.is_number() || !std::isfinite(v.get<double>()) ||
        (non_negative && !(v.get<double>() >= 0)))
      throw std::invalid_argument(fmt::format("\"{}.{}\" must be a {}number, got {}", where,
                                              kKeys[k], non_negative ? "non-negative " : "finite ",
                                              v.dump()));
    *values[k] = v.get<double>();
  }
  return s;
}

}  // namespace

nlohmann::ordered_json error_json(const ErrorSummary& e, bool with_verdict) {
  nlohmann::ordered_json j = six_json(e);
  if (with_verdict) j["eq3"] = e.eq3;
  return j;
}

ErrorSummary error_summary_from_json(const nlohmann::json& j, std::string_view where) {
  ErrorSummary e = six_from_json<ErrorSummary>(j, where, true);
  if (!j.contains("eq3") || !j["eq3"].is_boolean())
    throw std::invalid_argument(fmt::format("\"{}.eq3\" must be true or false", where));
  e.eq3 = j["eq3"].get<bool>();
  return e;
}

nlohmann::ordered_json thresholds_json(const Thresholds& t) { return six_json(t); }

Thresholds thresholds_from_json(const nlohmann::json& j, std::string_view where) {
  return six_from_json<Thresholds>(j, where, true);
}

nlohmann::ordered_json threshold_check_json(const ThresholdCheck& c) {
  const bool values[6] = {c.c_avg, c.c_max, c.g_avg, c.g_max, c.o_avg, c.o_max};
  nlohmann::ordered_json j = nlohmann::ordered_json::object();
  for (int k = 0; k < 6; ++k) j[kKeys[k]] = values[k];
  j["eq3"] = c.all();
  return j;
}

const char* const* error_keys() { return kKeys; }

}  // namespace detail
}  // namespace voussoir
