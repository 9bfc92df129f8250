// The paper's Table 1 (datasets/paper/table1.csv), read once for the tests and the benchmarks.
#pragma once

#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "voussoir/metrics/error_summary.h"

namespace voussoir::support {

/// One row of Table 1: the published values, and every field as printed.
struct PaperRow {
  int index = 0;  ///< 1-based, in the order of table1.csv
  std::string fig, surface;
  double tau = 0;
  int n = 0, ke = 0, kd = 0, kf = 0, ks = 0;
  double n_over_ks = 0;
  ErrorSummary errors;  ///< Table 1's six errors (eq3 unused: it reports none)
  double optim_mesh_min = 0, optim_angle_min = 0;
  std::string input, result;                   ///< relative to the data directory; may be empty
  std::map<std::string, std::string> printed;  ///< every field as printed, by column name

  /// The input's file name without extension ("Dome_F45"), empty without an input.
  std::string input_stem() const;
  /// "#21 Dome (fig. 17, τ 0.18)".
  std::string label() const;
};

/// datasets/paper/table1.csv of the source tree.
std::filesystem::path table1_csv();

/// Reads Table 1. Throws std::runtime_error naming the file and line for a missing column, a
/// row with another number of fields, or a number that does not parse.
std::vector<PaperRow> read_table1(const std::filesystem::path& csv = table1_csv());

/// `s` split at every `sep` (a trailing separator gives an empty last field).
std::vector<std::string> split(const std::string& s, char sep);
/// `s` without leading and trailing white space.
std::string trim(std::string s);

}  // namespace voussoir::support
