// The six errors of the paper's Eq. 3 and its verdict: one type wherever they appear (the
// metrics, merge steps, run attempts, the Table 1 harness, the reports).
#pragma once

namespace voussoir {

/// Eq. 3 thresholds (the paper's defaults). Contact in degrees; gap and overlap as fractions
/// of the mean element volume.
struct Thresholds {
  double c_avg = 2, c_max = 10, g_avg = 0.005, g_max = 0.05, o_avg = 0.005, o_max = 0.05;
};

/// Which Eq. 3 conditions hold (strict inequalities, as in the paper).
struct ThresholdCheck {
  bool c_avg = false, c_max = false, g_avg = false, g_max = false, o_avg = false, o_max = false;
  bool all() const { return c_avg && c_max && g_avg && g_max && o_avg && o_max; }
};

/// Average and largest contact angle (degrees), gap and overlap (fractions of the mean element
/// volume) of a structure, and whether Eq. 3 holds for them.
struct ErrorSummary {
  double c_avg = 0, c_max = 0, g_avg = 0, g_max = 0, o_avg = 0, o_max = 0;
  bool eq3 = false;
};

/// The six comparisons of Eq. 3 (each error strictly below its threshold).
ThresholdCheck check_thresholds(const ErrorSummary& errors, const Thresholds& thresholds);

/// The largest ratio of an error to its threshold: below 1 when Eq. 3 holds. The merges that
/// go past the thresholds pick the candidate for which it is lowest.
double largest_threshold_ratio(const ErrorSummary& errors, const Thresholds& thresholds);

}  // namespace voussoir
