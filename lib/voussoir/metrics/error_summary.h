// The six errors of the paper's Eq. 3 and its verdict: one type wherever they appear (the
// metrics, merge steps, run attempts, the Table 1 harness, the reports), and one table of them
// (kErrors, kErrorQuantities) that every reader and writer iterates. A seventh error is a
// member of the three structs, a row of each table and its computation (metrics.cpp).
#pragma once

#include <array>
#include <cstddef>
#include <string_view>

namespace voussoir {

/// Eq. 3 thresholds (the paper's defaults). Contact in degrees; gap and overlap as fractions
/// of the mean element volume.
struct Thresholds {
  /// The limits of C_avg, C_max, G_avg, G_max, O_avg and O_max.
  ///@{
  double c_avg = 2, c_max = 10, g_avg = 0.005, g_max = 0.05, o_avg = 0.005, o_max = 0.05;
  ///@}
};

/// Which Eq. 3 conditions hold (strict inequalities, as in the paper).
struct ThresholdCheck {
  /// Whether C_avg, C_max, G_avg, G_max, O_avg and O_max are below their limits.
  ///@{
  bool c_avg = false, c_max = false, g_avg = false, g_max = false, o_avg = false, o_max = false;
  ///@}
  /// Whether every condition holds.
  bool all() const;
};

/// Average and largest contact angle (degrees), gap and overlap (fractions of the mean element
/// volume) of a structure, and whether Eq. 3 holds for them.
struct ErrorSummary {
  /// C_avg, C_max, G_avg, G_max, O_avg and O_max.
  ///@{
  double c_avg = 0, c_max = 0, g_avg = 0, g_max = 0, o_avg = 0, o_max = 0;
  ///@}
  /// Whether Eq. 3 holds: every error below its threshold.
  bool eq3 = false;
};

/// The six errors, in the order of the members above.
enum class ErrorKind { kContactAvg, kContactMax, kGapAvg, kGapMax, kOverlapAvg, kOverlapMax };

/// One error of Eq. 3: its names, its quantity and where it lives in the three structs.
struct ErrorDefinition {
  /// Which error.
  ErrorKind kind;
  std::string_view name;          ///< as `--thresholds` names it: "c_avg"
  std::string_view json_key;      ///< its key in every JSON and CSV file: "C_avg_deg"
  int quantity;                   ///< index into kErrorQuantities
  double ErrorSummary::*value;    ///< its member of ErrorSummary
  double Thresholds::*threshold;  ///< its limit; `Thresholds{}.*threshold` is the paper's
  bool ThresholdCheck::*pass;     ///< its member of ThresholdCheck
};

/// The six errors, in order.
inline constexpr std::array<ErrorDefinition, 6> kErrors{{
    {ErrorKind::kContactAvg, "c_avg", "C_avg_deg", 0, &ErrorSummary::c_avg, &Thresholds::c_avg,
     &ThresholdCheck::c_avg},
    {ErrorKind::kContactMax, "c_max", "C_max_deg", 0, &ErrorSummary::c_max, &Thresholds::c_max,
     &ThresholdCheck::c_max},
    {ErrorKind::kGapAvg, "g_avg", "G_avg", 1, &ErrorSummary::g_avg, &Thresholds::g_avg,
     &ThresholdCheck::g_avg},
    {ErrorKind::kGapMax, "g_max", "G_max", 1, &ErrorSummary::g_max, &Thresholds::g_max,
     &ThresholdCheck::g_max},
    {ErrorKind::kOverlapAvg, "o_avg", "O_avg", 2, &ErrorSummary::o_avg, &Thresholds::o_avg,
     &ThresholdCheck::o_avg},
    {ErrorKind::kOverlapMax, "o_max", "O_max", 2, &ErrorSummary::o_max, &Thresholds::o_max,
     &ThresholdCheck::o_max},
}};

/// A measured quantity, of which Eq. 3 bounds the average and the largest value.
struct ErrorQuantity {
  std::string_view name;       ///< "contact"
  std::string_view symbol;     ///< the paper's letter: "C"
  std::string_view unit;       ///< in plain text: "deg", or "/V" (of the mean element volume)
  std::string_view html_unit;  ///< in the HTML report: "°" or "/V̄"
  int decimals;                ///< in compact lines and Table 1: 3 for degrees, 4 for volumes
  /// Its two errors: the average and the largest.
  ///@{
  ErrorKind average, largest;
  ///@}
};

/// Contact, gap and overlap, in order.
inline constexpr std::array<ErrorQuantity, 3> kErrorQuantities{{
    {"contact", "C", "deg", "°", 3, ErrorKind::kContactAvg, ErrorKind::kContactMax},
    {"gap", "G", "/V", "/V̄", 4, ErrorKind::kGapAvg, ErrorKind::kGapMax},
    {"overlap", "O", "/V", "/V̄", 4, ErrorKind::kOverlapAvg, ErrorKind::kOverlapMax},
}};

/// The row of kErrors for an error.
constexpr const ErrorDefinition& error_definition(ErrorKind kind) {
  return kErrors[static_cast<std::size_t>(kind)];
}

/// The six comparisons of Eq. 3 (each error strictly below its threshold).
ThresholdCheck check_thresholds(const ErrorSummary& errors, const Thresholds& thresholds);

/// The largest ratio of an error to its threshold: below 1 when Eq. 3 holds. The merges that
/// go past the thresholds pick the candidate for which it is lowest.
double largest_threshold_ratio(const ErrorSummary& errors, const Thresholds& thresholds);

}  // namespace voussoir
