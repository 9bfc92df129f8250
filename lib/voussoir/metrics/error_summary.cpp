#include "voussoir/metrics/error_summary.h"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>
#include <type_traits>

#include "voussoir/metrics/detail/error_json.h"

namespace voussoir {

namespace {

/// Whether every row of kErrors sits at its kind's index, and points at a quantity.
constexpr bool table_in_order() {
  for (std::size_t k = 0; k < kErrors.size(); ++k)
    if (static_cast<std::size_t>(kErrors[k].kind) != k || kErrors[k].quantity < 0 ||
        kErrors[k].quantity >= static_cast<int>(kErrorQuantities.size()))
      return false;
  return true;
}
static_assert(table_in_order(), "kErrors must list the errors in the order of ErrorKind");

}  // namespace

bool ThresholdCheck::all() const {
  return std::all_of(kErrors.begin(), kErrors.end(),
                     [this](const ErrorDefinition& d) { return this->*d.pass; });
}

ThresholdCheck check_thresholds(const ErrorSummary& e, const Thresholds& t) {
  ThresholdCheck c;
  for (const ErrorDefinition& d : kErrors) c.*d.pass = e.*d.value < t.*d.threshold;
  return c;
}

double largest_threshold_ratio(const ErrorSummary& e, const Thresholds& t) {
  // The first largest, as std::max of a list.
  double largest = e.*kErrors[0].value / t.*kErrors[0].threshold;
  for (const ErrorDefinition& d : kErrors)
    if (largest < e.*d.value / t.*d.threshold) largest = e.*d.value / t.*d.threshold;
  return largest;
}

namespace detail {

namespace {

/// The six JSON keys, in order (for callers that want C strings).
constexpr std::array<const char*, kErrors.size()> kKeys = [] {
  std::array<const char*, kErrors.size()> keys{};
  for (std::size_t k = 0; k < kErrors.size(); ++k) keys[k] = kErrors[k].json_key.data();
  return keys;
}();

/// The member of `Six` (ErrorSummary, Thresholds or ThresholdCheck) that a row names.
template <class Six>
auto member(const ErrorDefinition& d) {
  if constexpr (std::is_same_v<Six, ErrorSummary>)
    return d.value;
  else if constexpr (std::is_same_v<Six, Thresholds>)
    return d.threshold;
  else
    return d.pass;
}

template <class Six>
nlohmann::ordered_json six_json(const Six& s) {
  nlohmann::ordered_json j = nlohmann::ordered_json::object();
  for (const ErrorDefinition& d : kErrors) j[kKeys[static_cast<int>(d.kind)]] = s.*member<Six>(d);
  return j;
}

/// The six numbers of `j`, each checked: finite, and >= 0 when `non_negative`. Messages name
/// the member as `where`.KEY.
template <class Six>
Six six_from_json(const nlohmann::json& j, std::string_view where, bool non_negative) {
  Six s;
  for (std::size_t k = 0; k < kErrors.size(); ++k) {
    if (!j.is_object() || !j.contains(kKeys[k]))
      throw std::invalid_argument(fmt::format("\"{}\" has no \"{}\"", where, kKeys[k]));
    const nlohmann::json& v = j[kKeys[k]];
    if (!v.is_number() || !std::isfinite(v.get<double>()) ||
        (non_negative && !(v.get<double>() >= 0)))
      throw std::invalid_argument(fmt::format("\"{}.{}\" must be a {}number, got {}", where,
                                              kKeys[k], non_negative ? "non-negative " : "finite ",
                                              v.dump()));
    s.*member<Six>(kErrors[k]) = v.get<double>();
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
  nlohmann::ordered_json j = six_json(c);
  j["eq3"] = c.all();
  return j;
}

const char* const* error_keys() { return kKeys.data(); }

}  // namespace detail
}  // namespace voussoir
