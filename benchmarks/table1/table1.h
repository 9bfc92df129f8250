// voussoir_table1 (scripts/bench table1): the parts' shared types. See main.cpp for what the
// program does; runners.cpp runs the variants of a row, writers.cpp writes table1.{csv,md,json},
// reference.cpp writes and checks benchmarks/table1_reference.json.
#pragma once

#include <fmt/format.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <map>
#include <memory>
#include <mutex>
#include <nlohmann/json.hpp>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "support/table1_csv.h"
#include "voussoir/cluster/polygon_clusters.h"
#include "voussoir/metrics/error_summary.h"

namespace voussoir::table1 {

namespace fs = std::filesystem;
using nlohmann::ordered_json;
using support::PaperRow;
using voussoir::ErrorSummary;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();
/// The merge's default work budget per variant (--trial-budget): about ten minutes of this
/// 2-core machine on the slowest row (#17 Blob 250, 7.5 ms a trial); every other row needs
/// fewer (at most 64 121, Vouga on the authors' mesh).
constexpr int kDefaultTrialBudget = 80'000;
using Clock = std::chrono::steady_clock;

inline double since(Clock::time_point t) {
  return std::chrono::duration<double>(Clock::now() - t).count();
}

/// The --quick rows (input basenames): the four fig. 17 rows, 45 to 133 faces, each with the
/// authors' result shell and their optimized mesh.
const std::vector<std::string> kQuickRows = {"Dome_F45", "Arch_4-8^2_F81",
                                             "Hyperbolic_3^2-4-3-4_F103", "Roof_6^3_F133"};
const std::vector<std::string> kVariants = {"result", "ours", "theirs-mesh"};
/// The suffix of the variants merged with joins by shape ("ours+joins", "theirs-mesh+joins").
constexpr const char* kJoins = "+joins";

/// A variant's name without kJoins: what it ran ("result", "ours" or "theirs-mesh").
inline std::string base_variant(const std::string& name) {
  const std::string suffix = kJoins;
  return name.size() > suffix.size() && name.ends_with(suffix)
             ? name.substr(0, name.size() - suffix.size())
             : name;
}

enum Exit : int { kOk = 0, kCheckFailed = 1, kBadInput = 2, kInternal = 3 };

/// A base mesh's fidelity in h (voussoir/optimize/fidelity.h); NaN where not measured.
struct FidelityRecord {
  double max_distance = kNaN, mean_distance = kNaN, worst_planarity = kNaN, mean_planarity = kNaN;
  bool known() const { return !std::isnan(max_distance); }
};

struct Options {
  fs::path data_dir, run_dir, table, out = "build/table1", reference, anchors_csv;
  std::string rows, variants = "result,ours,theirs-mesh", their_mesh = "run";
  bool quick = false, list = false, write_reference = false, check_reference = false, quiet = false,
       progress = false;
  int m = 0, n = 0, jobs = 1, threads = 0;
  bool merge_polygons = true;
  /// merge: then join classes by shape while Eq. 3 holds; the paper's rule is reported too (the
  /// state before the first join), as variant ours (theirs-mesh) beside ours+joins.
  bool join_shapes = true;
  /// Polygon clusters are edge-ID groups (inf), as the authors count K_F: the same K_F as the
  /// table's, and lower K_S on most rows (voussoir build's default too).
  double polygon_tolerance = std::numeric_limits<double>::infinity();
  double time_budget = 0;  ///< seconds per variant for the merge; 0: none
  /// Merge trials per variant; 0: none. A work budget rather than a time budget, so that a
  /// row it stops gives the same result on every machine.
  int trial_budget = kDefaultTrialBudget;
  double check_rel_tol = 1e-9;
  /// The bounds of `ours` in h: the distance to the surface and the worst planarity, each
  /// raised on a row to the authors' own mesh's where theirs is farther or less planar.
  double max_surface_distance = 0.5, max_planarity = 0.02;
  /// The distance bound is max_surface_distance on every row (not raised to the authors').
  bool fixed_bound = false;
  /// The authors' fidelity per input basename (read from anchors_csv), for rows without
  /// their mesh here.
  std::map<std::string, FidelityRecord> anchors;
  std::string command;  ///< how the run was started (for the Markdown)
};

struct VariantResult {
  std::string variant;
  std::string input;  ///< the file it starts from, relative to the data directory when inside it
  std::string status = "not run";  ///< "ok" or "failed"
  std::string error;
  int n = -1, ke = -1, kd = -1, kf = -1, ks = -1, ks_before = -1, kf_before = -1;
  std::optional<ErrorSummary> rigorous, upstream;
  double t_optimize = kNaN, t_build = kNaN, t_merge = kNaN, t_eval_rigorous = kNaN,
         t_eval_upstream = kNaN;
  double t_total = kNaN;  ///< optimize mesh + build + merge (result: reading + both evaluations)
  bool stopped_by_budget = false;
  int merge_trials = -1, merge_accepted = -1;
  long long merge_contacts = -1;  ///< contact evaluations of the merge
  /// ours and theirs-mesh: the optimised base mesh's distance to the input mesh (boundary
  /// vertices to its boundary) and planarity, in its mean edge length h.
  FidelityRecord fidelity;
  /// ours: the bounds it was given (distance and planarity, in h), and whether its mesh kept
  /// them (a reuse figure counts only then).
  double distance_bound = kNaN, planarity_bound = kNaN;
  bool faithful = true;
  /// A merge with joins by shape: the paper's rule's counts, errors and merge time (the state
  /// before the first join), which run_row makes a variant of its own.
  std::shared_ptr<VariantResult> before_joins;

  bool ok() const { return status == "ok"; }
};

struct RowResult {
  PaperRow paper;
  /// The authors' optimized mesh against the row's input: measured on their mesh when it is
  /// here, else the anchor of datasets/paper/authors_fidelity.csv (unknown without either).
  FidelityRecord authors;
  std::string authors_source;  ///< "measured", "anchor" or empty
  std::string skipped;         ///< non-empty: why nothing ran
  std::vector<VariantResult> variants;
  double seconds = 0;
};

class Log {
 public:
  explicit Log(bool quiet) : quiet_(quiet), start_(Clock::now()) {}
  void line(const std::string& s) {
    if (quiet_) return;
    std::lock_guard<std::mutex> lock(mutex_);
    std::fprintf(stderr, "[%7.1f s] %s\n", since(start_), s.c_str());
    std::fflush(stderr);
  }

 private:
  bool quiet_;
  Clock::time_point start_;
  std::mutex mutex_;
};

// runners.cpp

/// The authors' optimized base mesh for a row, if any: upstream-run/<case>/ or result/.../.
std::optional<fs::path> their_mesh(const PaperRow& row, const Options& o);

/// Runs the selected variants of one row that have their inputs (a failing variant is
/// recorded as failed, not thrown), logging a line per variant.
RowResult run_row(const PaperRow& row, const Options& o, const std::set<std::string>& variants,
                  Log& log);

// writers.cpp

/// The columns of table1.csv (results) and of table1_times.csv (times and speedups).
extern const std::vector<std::string> kCsvColumns, kTimeCsvColumns;
/// The CSV of `columns`, one line per row and variant.
std::string make_csv(const std::vector<RowResult>& rows, const std::vector<std::string>& columns);
/// table1.md: the overview, counts and errors under both definitions, times, skipped rows and a
/// summary.
std::string make_markdown(const std::vector<RowResult>& rows, const Options& o, double wall);
/// The summary paragraph (rows at or below Table 1's K_S, times against the paper's).
std::string summary(const std::vector<RowResult>& rows, double wall);
/// table1.json (times under "seconds").
ordered_json make_json(const std::vector<RowResult>& rows, const Options& o, double wall);
/// The six errors and Eq. 3 (null without them).
ordered_json errors_json(const std::optional<ErrorSummary>& e);
/// The options that decide results (the reference records them).
ordered_json options_json(const Options& o);
/// Seconds for people: "0.123", "12.3", "123".
std::string secs(double s);

// reference.cpp

/// K_S and the six rigorous errors of every row and variant.
ordered_json make_reference(const std::vector<RowResult>& rows, const Options& o);
/// Compares the run with the reference; prints every change on stderr. True when nothing
/// got worse.
bool check_reference(const std::vector<RowResult>& rows, const ordered_json& ref, const Options& o);

}  // namespace voussoir::table1
