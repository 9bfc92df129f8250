// voussoir_table1: reproduces Table 1 of Chen et al. 2023 (Masonry Shell Structures with
// Discrete Equivalence Classes) on the authors' data. A plain program (not a Google Benchmark);
// run it through `scripts/bench table1 [options]`.
//
// For each row of datasets/paper/table1.csv (the published values) whose input exists under
// the data directory (VOUSSOIR_DATA_DIR, else data/upstream from scripts/get-data, else
// ../shared/data/upstream beside the repository),
// up to three variants:
//   result       the authors' result shell (upstream_result column: shell_structure_optimized.obj
//                on base_mesh_optimized.obj), evaluated under both metric definitions;
//   ours         the whole pipeline from the row's Model_remeshed input: run_pipeline with
//                base_mesh set, the row's τ, K_E, K_D, mesh optimisation and merge on;
//   theirs-mesh  build + merge from the authors' optimized base mesh: upstream-run/<case>/
//                base_mesh_optimized.obj when that directory exists (their code run on our
//                machines), else result/.../base_mesh_optimized.obj (--their-mesh result
//                prefers the latter).
// Merge: exhaustive (m = n = 0) with merges across polygon clusters, polygon tolerance inf
// (edge-ID groups, the authors' K_F), by default (--m, --n, --merge-polygons /
// --no-merge-polygons, --polygon-tolerance). The final structure M' of every variant is
// evaluated exactly under the rigorous definition (Eq. 3 is decided by it) and the upstream one
// (the rules of the authors' code, which Table 1 uses).
//
// Writes table1.csv (one line per row and variant, all values at full precision, with the
// paper's values and the ratios), table1_times.csv (the times of the same lines and the
// speedups over the paper's), table1.md (Markdown tables and a summary) and table1.json (times
// under "seconds") into --out (default build/table1). --write-reference / --check-reference
// store and compare K_S and the six rigorous errors of every row and variant
// (benchmarks/table1_reference.json).
#include <tbb/global_control.h>
#include <tbb/info.h>
#include <tbb/task_arena.h>
#include <CLI/CLI.hpp>

#include <algorithm>
#include <atomic>
#include <cctype>
#include <cstdlib>
#include <exception>
#include <fstream>
#include <memory>
#include <stdexcept>
#include <thread>

#include "commands.h"
#include "support/data_dirs.h"
#include "table1.h"
#include "voussoir/io/atomic_file.h"

namespace voussoir::table1 {
namespace {

using support::read_table1;
using support::split;
using support::trim;

std::string lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}
std::string squash(const std::string& s) {  // lower case, no spaces, dashes or underscores
  std::string out;
  for (char c : lower(s))
    if (c != ' ' && c != '-' && c != '_') out += c;
  return out;
}

/// The rows selected by a comma-separated list of 1-based indices, surface names (any case,
/// spaces optional: "monkey saddle", "MonkeySaddle") or input basenames ("Dome_F45",
/// "Dome_F45.obj"). Throws for a selector that matches nothing.
std::vector<int> select_rows(const std::vector<PaperRow>& rows,
                             const std::vector<std::string>& selectors) {
  std::set<int> chosen;
  for (std::string sel : selectors) {
    sel = trim(sel);
    if (sel.empty()) continue;
    bool matched = false;
    if (std::all_of(sel.begin(), sel.end(),
                    [](char c) { return std::isdigit(static_cast<unsigned char>(c)); })) {
      const int k = std::stoi(sel);
      if (k < 1 || k > static_cast<int>(rows.size()))
        throw std::invalid_argument(
            fmt::format("--rows: no row {} (Table 1 has rows 1 to {})", k, rows.size()));
      chosen.insert(k);
      continue;
    }
    const std::string stem =
        fs::path(sel).extension() == ".obj" ? fs::path(sel).stem().string() : sel;
    for (const PaperRow& r : rows)
      if (squash(r.surface) == squash(sel) ||
          (!r.input.empty() && lower(r.input_stem()) == lower(stem))) {
        chosen.insert(r.index);
        matched = true;
      }
    if (!matched)
      throw std::invalid_argument(
          fmt::format("--rows: '{}' matches no row (give 1-based row numbers, surface names or "
                      "input basenames; see --list)",
                      sel));
  }
  return {chosen.begin(), chosen.end()};
}

/// datasets/paper/authors_fidelity.csv: input basename, largest and mean distance in h. Throws
/// std::invalid_argument naming the file and line for a malformed line.
std::map<std::string, FidelityRecord> read_anchors(const fs::path& csv) {
  std::ifstream in(csv);
  if (!in) throw std::invalid_argument(fmt::format("{}: cannot be read", csv.string()));
  std::map<std::string, FidelityRecord> out;
  std::string line;
  for (int number = 1; std::getline(in, line); ++number) {
    if (number == 1 || trim(line).empty()) continue;  // the header
    const std::vector<std::string> f = split(line, ',');
    try {
      if (f.size() != 3) throw std::invalid_argument("three fields");
      FidelityRecord r;
      r.max_distance = std::stod(f[1]);
      r.mean_distance = std::stod(f[2]);
      out[trim(f[0])] = r;
    } catch (const std::exception&) {
      throw std::invalid_argument(fmt::format(
          "{}:{}: expected input,max_distance_h,mean_distance_h", csv.string(), number));
    }
  }
  return out;
}

int run(Options& o) {
  const std::vector<PaperRow> table = read_table1(o.table);
  o.anchors = read_anchors(o.anchors_csv);
  if (o.list) {
    for (const PaperRow& r : table) {
      const bool in = !r.input.empty() && fs::is_regular_file(o.data_dir / r.input);
      const bool res = !r.result.empty() && fs::is_directory(o.data_dir / r.result);
      const auto mesh = their_mesh(r, o);
      std::string have;
      if (res) have += " result";
      if (in) have += " ours";
      if (mesh) have += " theirs-mesh";
      fmt::print("{:>2}  fig {:<2}  {:<15} τ {:<5}  N {:>4}  {:<32} {}\n", r.index, r.fig,
                 r.surface, r.tau, r.n, r.input.empty() ? "(no input)" : r.input_stem(),
                 have.empty() ? "skipped" : trim(have));
    }
    return kOk;
  }
  if (!fs::is_directory(o.data_dir)) {
    const std::string msg = fmt::format("table1: data directory '{}' not found: {}",
                                        o.data_dir.string(), voussoir::support::kDataAbsentHint);
    if (o.check_reference) {
      std::printf("%s; reference check skipped\n", msg.c_str());
      return kOk;
    }
    std::fprintf(stderr, "%s\n", msg.c_str());
    return kBadInput;
  }

  std::vector<std::string> selectors = split(o.rows, ',');
  if (o.quick) selectors.insert(selectors.end(), kQuickRows.begin(), kQuickRows.end());
  std::vector<int> chosen;
  if (selectors.empty()) {
    for (const PaperRow& r : table) chosen.push_back(r.index);
  } else {
    chosen = select_rows(table, selectors);
  }
  std::set<std::string> variants;
  for (const std::string& v : split(o.variants, ',')) {
    const std::string t = trim(v);
    if (t.empty()) continue;
    if (std::find(kVariants.begin(), kVariants.end(), t) == kVariants.end())
      throw std::invalid_argument(
          fmt::format("--variants: unknown variant '{}' (result, ours, theirs-mesh)", t));
    variants.insert(t);
  }

  std::unique_ptr<tbb::global_control> limit;
  if (o.threads > 0)
    limit = std::make_unique<tbb::global_control>(tbb::global_control::max_allowed_parallelism,
                                                  static_cast<std::size_t>(o.threads));
  Log log(o.quiet);
  log.line(fmt::format("table1: {} rows, --jobs {}, TBB concurrency {}, data {}", chosen.size(),
                       o.jobs, tbb::info::default_concurrency(), o.data_dir.string()));

  // Rows are handed to --jobs worker threads, each with its own TBB arena of all cores; when
  // parallel, the rows that took the authors longest (Table 1's minutes) go first, so that the
  // long ones do not come last.
  std::vector<int> order = chosen;
  auto paper_minutes = [&](int k) {
    return table[k - 1].optim_mesh_min + table[k - 1].optim_angle_min;
  };
  if (o.jobs > 1)
    std::stable_sort(order.begin(), order.end(),
                     [&](int a, int b) { return paper_minutes(a) > paper_minutes(b); });
  std::vector<std::optional<RowResult>> results(table.size() + 1);
  std::atomic<std::size_t> next{0};
  std::exception_ptr fatal;
  std::mutex fatal_mutex, results_mutex;
  const auto start = Clock::now();
  fs::create_directories(o.out);
  // The outputs so far, after every row (under results_mutex), so that an interrupted run
  // leaves the rows it finished.
  auto write_partial = [&] {
    std::vector<RowResult> done;
    for (int k : chosen)
      if (results[k]) done.push_back(*results[k]);
    const double wall = since(start);
    voussoir::write_file_atomically(o.out / "table1.csv", make_csv(done, kCsvColumns));
    voussoir::write_file_atomically(o.out / "table1_times.csv", make_csv(done, kTimeCsvColumns));
    std::string md = make_markdown(done, o, wall);
    md.insert(md.find('\n') + 1,
              fmt::format("\n*In progress: {} of {} rows done.*\n", done.size(), chosen.size()));
    voussoir::write_file_atomically(o.out / "table1.md", md);
    voussoir::write_file_atomically(o.out / "table1.json", make_json(done, o, wall).dump(1) + "\n");
  };
  auto worker = [&] {
    tbb::task_arena arena;
    for (;;) {
      const std::size_t k = next++;
      if (k >= order.size()) return;
      const PaperRow& row = table[order[k] - 1];
      try {
        RowResult rr = arena.execute([&] { return run_row(row, o, variants, log); });
        std::lock_guard<std::mutex> lock(results_mutex);
        results[row.index] = std::move(rr);
        write_partial();
      } catch (...) {
        std::lock_guard<std::mutex> lock(fatal_mutex);
        if (!fatal) fatal = std::current_exception();
        return;
      }
    }
  };
  const int jobs = std::max(1, std::min<int>(o.jobs, static_cast<int>(order.size())));
  if (jobs == 1) {
    worker();
  } else {
    std::vector<std::thread> pool;
    for (int j = 0; j < jobs; ++j) pool.emplace_back(worker);
    for (auto& t : pool) t.join();
  }
  if (fatal) std::rethrow_exception(fatal);
  const double wall = since(start);

  std::vector<RowResult> rows;
  for (int k : chosen) rows.push_back(std::move(*results[k]));
  for (const RowResult& r : rows)
    if (!r.skipped.empty()) log.line(fmt::format("{}: skipped: {}", r.paper.label(), r.skipped));

  voussoir::write_file_atomically(o.out / "table1.csv", make_csv(rows, kCsvColumns));
  voussoir::write_file_atomically(o.out / "table1_times.csv", make_csv(rows, kTimeCsvColumns));
  const std::string md = make_markdown(rows, o, wall);
  voussoir::write_file_atomically(o.out / "table1.md", md);
  voussoir::write_file_atomically(o.out / "table1.json", make_json(rows, o, wall).dump(1) + "\n");
  if (!o.quiet)
    std::printf("%s\n", md.c_str());
  else
    std::printf("%s\n", summary(rows, wall).c_str());
  std::printf("wrote %s, %s, %s and %s\n", (o.out / "table1.md").string().c_str(),
              (o.out / "table1.csv").string().c_str(),
              (o.out / "table1_times.csv").string().c_str(),
              (o.out / "table1.json").string().c_str());

  std::fflush(stdout);  // before the reference messages on stderr
  int status = kOk;
  if (o.write_reference) {
    for (const RowResult& r : rows)
      for (const VariantResult& v : r.variants)
        if (v.stopped_by_budget &&
            o.time_budget > 0)  // (a trial budget stops the same way everywhere)
          throw std::runtime_error(
              fmt::format("#{} {} {}: the merge may have stopped at the time budget, so its values "
                          "would depend on the "
                          "machine: not writing the reference (give --time-budget 0)",
                          r.paper.index, r.paper.surface, v.variant));
    voussoir::write_file_atomically(o.reference, make_reference(rows, o).dump(1) + "\n");
    std::printf("wrote the reference %s\n", o.reference.string().c_str());
  }
  if (o.check_reference) {
    std::ifstream in(o.reference);
    if (!in) throw std::runtime_error(o.reference.string() + ": cannot read the reference");
    ordered_json ref;
    try {
      ref = ordered_json::parse(in);
    } catch (const std::exception& e) {
      throw std::runtime_error(o.reference.string() + ": " + e.what());
    }
    if (!check_reference(rows, ref, o)) status = kCheckFailed;
  }
  return status;
}

}  // namespace
}  // namespace voussoir::table1

int main(int argc, char** argv) {
  using namespace voussoir::table1;
  namespace support = voussoir::support;
  Options o;
  o.data_dir = support::data_dir_from_environment().value_or(support::default_data_dir());
  o.table = fs::path(VOUSSOIR_SOURCE_DIR) / "datasets" / "paper" / "table1.csv";
  o.reference = fs::path(VOUSSOIR_SOURCE_DIR) / "benchmarks" / "table1_reference.json";
  o.anchors_csv = fs::path(VOUSSOIR_SOURCE_DIR) / "datasets" / "paper" / "authors_fidelity.csv";
  bool no_merge_polygons = false, no_join_shapes = false;
  std::string run_dir;

  CLI::App app{
      "Reproduces Table 1 of Chen et al. 2023 on the authors' data: for each row with an input, "
      "evaluates the\n"
      "authors' result shell (variant result), runs voussoir's whole pipeline from the remeshed "
      "input (ours)\n"
      "and build + merge on the authors' optimized base mesh (theirs-mesh); writes table1.csv, "
      "table1_times.csv,\n"
      "table1.json into --out with Table 1's values, times and ratios beside ours.",
      "voussoir_table1"};
  app.get_formatter()->column_width(34);
  app.add_option(
      "--rows", o.rows,
      "comma-separated subset: 1-based row numbers of table1.csv, surface names or input basenames "
      "(e.g. 21,Cylinder,Roof_6^3_F133; default: all rows)");
  app.add_flag(
      "--quick", o.quick,
      "the quick subset: Dome_F45, Arch_4-8^2_F81, Hyperbolic_3^2-4-3-4_F103, Roof_6^3_F133");
  app.add_option("--variants", o.variants,
                 "comma-separated: result, ours, theirs-mesh (default: all three)");
  app.add_option("--m", o.m, "merge: m, clusters to modify tried per round (default 0 = all)")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--n", o.n, "merge: n, targets tried per cluster to modify (default 0 = all)")
      ->check(CLI::NonNegativeNumber);
  auto* mp =
      app.add_flag("--merge-polygons", o.merge_polygons,
                   "merge: also merge across polygon clusters with the same edge IDs (default on)");
  app.add_flag("--no-merge-polygons", no_merge_polygons,
               "merge: only within polygon clusters (the paper's rule)")
      ->excludes(mp);
  app.add_flag("--no-join-shapes", no_join_shapes,
               "merge: the paper's rule only (by default the merge goes on to join classes by "
               "shape while Eq. 3 holds, and both results are reported: ours and ours+joins)");
  app.add_option(
         "--polygon-tolerance", o.polygon_tolerance,
         "polygon clusters: largest fan-diagonal distance to the centroid, fraction of the "
         "mean edge length "
         "(default inf = edge-ID groups, like the authors' K_F, as voussoir build's; 0.05 splits "
         "them by fan diagonals)")
      ->check(voussoir::cli::kNonNegativeOrInf);
  app.add_option("--max-surface-distance", o.max_surface_distance,
                 "ours: the optimized mesh's distance bound in mean edge lengths h, raised on a "
                 "row to the authors' own mesh's largest distance where that is farther "
                 "(default 0.5)")
      ->check(CLI::PositiveNumber);
  app.add_flag("--fixed-bound", o.fixed_bound,
               "ours: --max-surface-distance on every row, not raised to the authors' distance "
               "(the planarity bound still is)");
  app.add_option("--max-planarity", o.max_planarity,
                 "ours: the worst planarity a valid optimized mesh may have, in h (default 0.02)")
      ->check(CLI::PositiveNumber);
  app.add_option("--anchors", o.anchors_csv,
                 "the authors' fidelity for rows without their mesh here (default "
                 "datasets/paper/authors_fidelity.csv)");
  app.add_option("--their-mesh", o.their_mesh,
                 "theirs-mesh input: run = upstream-run/<case>/ when it exists, else result/ "
                 "(default); result = the "
                 "other way round")
      ->check(CLI::IsMember({"run", "result"}));
  app.add_option("--time-budget", o.time_budget,
                 "seconds per variant given to the mesh optimization (ours) and to the merge, "
                 "each of which stops (valid) when they run out; where it is reached, the "
                 "result depends on the machine's speed (default 0 = none)")
      ->check(CLI::NonNegativeNumber);
  app.add_option(
         "--trial-budget", o.trial_budget,
         fmt::format(
             "merge trials per variant, after which the merge stops (valid): the same result on "
             "every machine (default {}; 0 = none)",
             kDefaultTrialBudget))
      ->check(CLI::NonNegativeNumber);
  app.add_option("--jobs", o.jobs,
                 "rows run in parallel, each on its own thread with a TBB arena (default 1)")
      ->check(CLI::PositiveNumber);
  app.add_option("--threads", o.threads, "TBB threads in total (default: all cores)")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--out", o.out, "output directory (default build/table1)");
  app.add_option("--data-dir", o.data_dir,
                 "the authors' data (default $VOUSSOIR_DATA_DIR, else data/upstream from "
                 "scripts/get-data, else ../shared/data/upstream)");
  app.add_option("--upstream-run-dir", run_dir,
                 "their code's runs on our machines (default $VOUSSOIR_UPSTREAM_RUN_DIR, else "
                 "DATA_DIR/../upstream-run)");
  app.add_option("--table", o.table, "Table 1 CSV (default datasets/paper/table1.csv)");
  auto* wr =
      app.add_flag("--write-reference", o.write_reference,
                   "write K_S and the six rigorous errors of every row and variant to --reference");
  app.add_flag("--check-reference", o.check_reference,
               "compare with --reference: exit 1 if K_S grows, Eq. 3 breaks or (same K_S) an error "
               "grows by more "
               "than --check-tolerance; exit 0 with a message when the data directory is absent")
      ->excludes(wr);
  app.add_option("--reference", o.reference,
                 "reference file (default benchmarks/table1_reference.json)");
  app.add_option("--check-tolerance", o.check_rel_tol,
                 "relative tolerance of --check-reference (default 1e-9)")
      ->check(CLI::NonNegativeNumber);
  app.add_flag("--list", o.list, "list Table 1's rows and which variants have inputs, and exit");
  app.add_flag("--progress", o.progress,
               "also the stages' own progress reports (at most one per 10 s per variant)");
  app.add_flag("--quiet", o.quiet,
               "no progress lines and no Markdown on stdout (only the summary)");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? kOk : kBadInput;
  }
  if (no_merge_polygons) o.merge_polygons = false;
  if (no_join_shapes) o.join_shapes = false;
  o.run_dir = !run_dir.empty() ? fs::path(run_dir) : *support::upstream_run_dir(o.data_dir);
  if (const char* c = std::getenv("VOUSSOIR_TABLE1_COMMAND"); c != nullptr && *c != '\0') {
    o.command = c;
  } else {
    o.command = "voussoir_table1";
    for (int i = 1; i < argc; ++i) o.command += std::string(" ") + argv[i];
  }
  try {
    return run(o);
  } catch (const std::invalid_argument& e) {
    std::fprintf(stderr, "voussoir_table1: error: %s\n", e.what());
    return kBadInput;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "voussoir_table1: error: %s\n", e.what());
    return kInternal;
  }
}
