// `voussoir optimize-angles` and `voussoir build --merge`: the merged outputs in the layout of
// `voussoir build` plus merge.json, the evaluator reproduces the merged metrics, both commands
// give the same structure, options reach merge.json, and every kind of bad input is one error
// line with exit status 2 that leaves the inputs untouched.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "cli_fixtures.h"
#include "test_data.h"

namespace voussoir {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using testing::expect_bad_input;
using testing::line_count;
using testing::quote;
using testing::read_text;
using testing::RunResult;
using testing::TempDir;
using testing::write_text;

using testing::last_line;

/// The first line optimize-angles and build --merge print about the merge.
std::string fmt_k_s(int before, int after) {
  return "merge: K_S " + std::to_string(before) + " -> " + std::to_string(after) + ", ";
}

fs::path vault() { return testing::project_datasets_dir() / "elliptic-vault/base_mesh.obj"; }

/// K_E 1, K_D 3 on the vault: 10 element classes that the merge brings down to a few.
std::string build_args(const fs::path& out) {
  return "build --base-mesh " + quote(vault()) + " --thickness 0.08 --ke 1 --kd 3 --out " +
         quote(out);
}

/// Runs `voussoir build` into `out` and returns its build.json.
json make_build(const TempDir& tmp, const fs::path& out) {
  const RunResult r = testing::run_cli(tmp, build_args(out) + " --quiet");
  EXPECT_EQ(r.status, 0) << r.err;
  return json::parse(read_text(out / "build.json"));
}

std::string optimize_args(const fs::path& build, const std::string& extra = "") {
  return "optimize-angles --build " + quote(build) + extra;
}

int template_files(const fs::path& dir) {
  int n = 0;
  for (const auto& entry : fs::directory_iterator(dir / "templates")) n += entry.is_regular_file();
  return n;
}

/// merge.json without its timings (they differ from run to run).
json without_seconds(json j) {
  j["stats"].erase("seconds");
  for (json& step : j["steps"]) step.erase("seconds");
  return j;
}

TEST(OptimizeAnglesCli, WritesTheMergedBuild) {
  TempDir tmp{"voussoir_optimize_angles_cli_test"};
  const fs::path dir = tmp / "build", out = dir / "merged";
  const json input = make_build(tmp, dir);
  const std::string input_text = read_text(dir / "build.json"),
                    input_mp = read_text(dir / "structure_M_prime.obj");
  const int ks_before = input.at("counts").at("K_S").get<int>();
  ASSERT_EQ(ks_before, 10);

  const RunResult r = testing::run_cli(tmp, optimize_args(dir));  // --out defaults to DIR/merged
  ASSERT_EQ(r.status, 0) << r.err;
  for (const char* name : {"base_mesh.obj", "structure_M.obj", "structure_M_prime.obj",
                           "build.json", "merge.json", "templates/template_001.obj"})
    EXPECT_TRUE(fs::is_regular_file(out / name)) << name;

  const json merge = json::parse(read_text(out / "merge.json"));
  const json built = json::parse(read_text(out / "build.json"));
  const int ks_after = merge.at("after").at("K_S").get<int>();
  EXPECT_EQ(merge.at("before").at("K_S").get<int>(), ks_before);
  EXPECT_LT(ks_after, ks_before) << "this input merges";
  EXPECT_EQ(built.at("counts").at("K_S").get<int>(), ks_after);
  EXPECT_EQ(built.at("counts").at("N").get<int>(), 72);
  EXPECT_EQ(built.at("templates").size(), std::size_t(ks_after));
  EXPECT_EQ(template_files(out), ks_after);
  EXPECT_EQ(built.at("parameters"), input.at("parameters"));
  EXPECT_TRUE(built.at("seconds").contains("merge"));

  // The defaults, and the counts and steps of the loop.
  const json& p = merge.at("parameters");
  EXPECT_EQ(p.at("modify_candidates").get<int>(), 10);
  EXPECT_EQ(p.at("target_candidates").get<int>(), 10);
  EXPECT_EQ(p.at("change_boundary_sides").get<bool>(), true);
  EXPECT_EQ(p.at("target_templates").get<int>(), 0);
  EXPECT_TRUE(p.at("time_budget_seconds").is_null());
  EXPECT_EQ(p.at("definition").get<std::string>(), "rigorous");
  EXPECT_EQ(p.at("thresholds"), input.at("metrics").at("thresholds"));
  const json& stats = merge.at("stats");
  const json& steps = merge.at("steps");
  EXPECT_EQ(stats.at("accepted").get<std::size_t>(), steps.size());
  EXPECT_GE(stats.at("trials").get<int>(), stats.at("accepted").get<int>());
  EXPECT_GT(stats.at("contacts_evaluated").get<int>(), 0);
  EXPECT_FALSE(merge.at("stopped_by_budget").get<bool>());
  int previous = ks_before;
  for (const json& step : steps) {
    EXPECT_LT(step.at("K_S").get<int>(), previous);
    EXPECT_TRUE(step.at("eq3").get<bool>()) << "without --target-templates every merge keeps Eq. 3";
    previous = step.at("K_S").get<int>();
  }
  EXPECT_EQ(previous, ks_after);

  // Before is the input build's M', after the output's.
  const json& before = merge.at("before");
  const json& after = merge.at("after");
  const json& in_summary = input.at("metrics").at("summary");
  const json& out_summary = built.at("metrics").at("summary");
  for (const char* key : {"C_avg_deg", "C_max_deg", "G_avg", "G_max", "O_avg", "O_max"}) {
    EXPECT_EQ(before.at(key), in_summary.at(key)) << key;
    EXPECT_EQ(after.at(key), out_summary.at(key)) << key;
  }
  EXPECT_EQ(before.at("eq3"), input.at("metrics").at("pass").at("eq3"));
  EXPECT_EQ(after.at("eq3"), built.at("metrics").at("pass").at("eq3"));
  EXPECT_TRUE(after.at("eq3").get<bool>());

  // What it prints: K_S before and after, the errors, and the summary line last.
  EXPECT_NE(r.out.find(fmt_k_s(ks_before, ks_after)), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("accepted of " + std::to_string(stats.at("trials").get<int>()) + " tried"),
            std::string::npos)
      << r.out;
  for (const char* row :
       {"contact (deg)", "gap (/V)", "overlap (/V)", "Eq. 3: satisfied -> satisfied"})
    EXPECT_NE(r.out.find(row), std::string::npos) << row << "\n" << r.out;
  EXPECT_EQ(last_line(r.out).rfind(
                "N 72  K_E 1  K_D 3  K_F 1  K_S " + std::to_string(ks_after) + "  ", 0),
            0u)
      << r.out;

  // The input directory is left as it was.
  EXPECT_EQ(read_text(dir / "build.json"), input_text);
  EXPECT_EQ(read_text(dir / "structure_M_prime.obj"), input_mp);
  EXPECT_FALSE(fs::exists(dir / "merge.json"));
}

TEST(OptimizeAnglesCli, EvaluateReproducesTheMergedMetrics) {
  TempDir tmp{"voussoir_optimize_angles_cli_test"};
  for (const std::string definition : {"rigorous", "upstream"}) {
    SCOPED_TRACE(definition);
    const fs::path dir = tmp / ("build_" + definition), out = tmp / ("merged_" + definition),
                   x = tmp / ("x_" + definition + ".json");
    make_build(tmp, dir);
    const RunResult m = testing::run_cli(
        tmp, optimize_args(dir, " --quiet --out " + quote(out) + " --definition " + definition));
    ASSERT_EQ(m.status, 0) << m.err;
    const RunResult e =
        testing::run_cli(tmp, "evaluate --structure " + quote(out / "structure_M_prime.obj") +
                                  " --base-mesh " + quote(out / "base_mesh.obj") +
                                  " --quiet --definition " + definition + " --json " + quote(x));
    ASSERT_EQ(e.status, 0) << e.err;
    const json built = json::parse(read_text(out / "build.json")).at("metrics");
    EXPECT_EQ(built.at("definition").get<std::string>(), definition);
    json evaluated = json::parse(read_text(x));
    // (build.json leaves out the diagnostics of which contacts needed wider arithmetic.)
    evaluated.erase("refined_contacts"), evaluated.erase("exact_contacts");
    EXPECT_EQ(evaluated, built)
        << "the merged M' is written losslessly: the same metrics, bit for bit";
    EXPECT_EQ(json::parse(read_text(out / "merge.json"))
                  .at("parameters")
                  .at("definition")
                  .get<std::string>(),
              definition);
  }
}

TEST(OptimizeAnglesCli, BuildMergeGivesTheSameStructure) {
  TempDir tmp{"voussoir_optimize_angles_cli_test"};
  const fs::path dir = tmp / "build", out = tmp / "merged", direct = tmp / "direct";
  make_build(tmp, dir);
  ASSERT_EQ(testing::run_cli(tmp, optimize_args(dir, " --quiet --out " + quote(out))).status, 0);
  const RunResult b = testing::run_cli(tmp, build_args(direct) + " --merge");
  ASSERT_EQ(b.status, 0) << b.err;

  json a = json::parse(read_text(out / "build.json")),
       c = json::parse(read_text(direct / "build.json"));
  EXPECT_EQ(c.at("counts").at("K_S"), a.at("counts").at("K_S"));
  EXPECT_LT(c.at("counts").at("K_S").get<int>(), 10);
  a.erase("seconds"), c.erase("seconds");
  EXPECT_EQ(c, a) << "the same build.json apart from the timings";
  EXPECT_EQ(read_text(direct / "structure_M_prime.obj"), read_text(out / "structure_M_prime.obj"));
  EXPECT_EQ(read_text(direct / "structure_M.obj"), read_text(out / "structure_M.obj"));
  EXPECT_EQ(template_files(direct), c.at("counts").at("K_S").get<int>());
  const json merge_a = json::parse(read_text(out / "merge.json")),
             merge_c = json::parse(read_text(direct / "merge.json"));
  EXPECT_EQ(without_seconds(merge_c), without_seconds(merge_a));

  // build --merge prints the merge summary and ends with the merged summary line.
  const int ks = c.at("counts").at("K_S").get<int>();
  EXPECT_NE(b.out.find(fmt_k_s(10, ks)), std::string::npos) << b.out;
  EXPECT_NE(b.out.find("merge.json"), std::string::npos) << b.out;
  EXPECT_EQ(
      last_line(b.out).rfind("N 72  K_E 1  K_D 3  K_F 1  K_S " + std::to_string(ks) + "  ", 0), 0u)
      << b.out;
}

TEST(OptimizeAnglesCli, InfinitePolygonToleranceRoundTripsThroughBuildJson) {
  // inf groups polygons by edge IDs alone (the authors' K_F): build.json writes it as "inf",
  // and optimize-angles rebuilds with it, as build --merge does.
  TempDir tmp{"voussoir_optimize_angles_cli_test"};
  const fs::path dir = tmp / "build", out = tmp / "merged", direct = tmp / "direct";
  const std::string inf = " --polygon-tolerance inf";
  ASSERT_EQ(testing::run_cli(tmp, build_args(dir) + inf + " --quiet").status, 0);
  EXPECT_EQ(json::parse(read_text(dir / "build.json"))["parameters"]["polygon_tolerance"], "inf");
  const RunResult a = testing::run_cli(tmp, optimize_args(dir, " --quiet --out " + quote(out)));
  ASSERT_EQ(a.status, 0) << a.err;
  ASSERT_EQ(testing::run_cli(tmp, build_args(direct) + inf + " --merge --quiet").status, 0);
  EXPECT_EQ(read_text(direct / "structure_M_prime.obj"), read_text(out / "structure_M_prime.obj"));
  EXPECT_EQ(json::parse(read_text(out / "build.json"))["parameters"]["polygon_tolerance"], "inf");
  for (const std::string bad : {"-1", "abc", "nan"})
    expect_bad_input(testing::run_cli(tmp, build_args(tmp / "bad") + " --polygon-tolerance " + bad),
                     "--polygon-tolerance: must be a number >= 0 or inf, got '" + bad + "'");
}

TEST(OptimizeAnglesCli, QuietPrintsOnlyTheSummaryLine) {
  TempDir tmp{"voussoir_optimize_angles_cli_test"};
  const fs::path dir = tmp / "build";
  make_build(tmp, dir);
  const RunResult r = testing::run_cli(tmp, optimize_args(dir, " --quiet"));
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(line_count(r.out), 1) << r.out;
  EXPECT_EQ(r.err, "") << "no progress with --quiet";
  // Without --quiet and without a terminal, progress is plain log lines on stderr.
  const RunResult loud = testing::run_cli(tmp, optimize_args(dir, " --out " + quote(tmp / "loud")));
  ASSERT_EQ(loud.status, 0) << loud.err;
  EXPECT_EQ(loud.err.rfind("[merge] ", 0), 0u) << loud.err;
}

TEST(OptimizeAnglesCli, OptionsReachMergeJson) {
  TempDir tmp{"voussoir_optimize_angles_cli_test"};
  const fs::path dir = tmp / "build";
  make_build(tmp, dir);
  {
    const fs::path out = tmp / "exhaustive";
    const RunResult r = testing::run_cli(
        tmp, optimize_args(dir, " --quiet --exhaustive --fixed-boundary --time-budget 60 --out " +
                                    quote(out)));
    ASSERT_EQ(r.status, 0) << r.err;
    const json p = json::parse(read_text(out / "merge.json")).at("parameters");
    EXPECT_EQ(p.at("modify_candidates").get<int>(), 0);
    EXPECT_EQ(p.at("target_candidates").get<int>(), 0);
    EXPECT_EQ(p.at("change_boundary_sides").get<bool>(), false);
    EXPECT_EQ(p.at("time_budget_seconds").get<double>(), 60.0);
    EXPECT_EQ(p.at("target_templates").get<int>(), 0);
  }
  {
    // Fixed-count mode goes past Eq. 3 when it must.
    const fs::path out = tmp / "fixed";
    const RunResult r = testing::run_cli(
        tmp,
        optimize_args(
            dir,
            " --quiet --modify-candidates 3 --target-candidates 2 --target-templates 2 --out " +
                quote(out)));
    ASSERT_EQ(r.status, 0) << r.err;
    const json merge = json::parse(read_text(out / "merge.json"));
    const json& p = merge.at("parameters");
    EXPECT_EQ(p.at("modify_candidates").get<int>(), 3);
    EXPECT_EQ(p.at("target_candidates").get<int>(), 2);
    EXPECT_EQ(p.at("target_templates").get<int>(), 2);
    const int ks = merge.at("after").at("K_S").get<int>();
    EXPECT_EQ(ks, 2) << "exactly the asked count";
    EXPECT_EQ(json::parse(read_text(out / "build.json")).at("counts").at("K_S").get<int>(), ks);
    int previous = merge.at("before").at("K_S").get<int>();
    for (const json& step : merge.at("steps")) {
      const std::string kind = step.at("kind").get<std::string>();
      EXPECT_TRUE(kind == "angles" || kind == "shape") << kind;
      EXPECT_LT(step.at("K_S").get<int>(), previous);
      previous = step.at("K_S").get<int>();
    }
    EXPECT_EQ(merge.at("stats").at("shape_joins").get<int>() > 0,
              merge.at("steps").back().at("kind") == "shape");
  }
}

TEST(BuildMergeCli, TemplateCountsNoStructureHasAreBadInput) {
  TempDir tmp{"voussoir_optimize_angles_cli_test"};
  const RunResult r =
      testing::run_cli(tmp, build_args(tmp / "out") + " --merge --target-templates 100000");
  expect_bad_input(r, "--target-templates: the target template count 100000 is above N = ");
  EXPECT_FALSE(fs::exists(tmp / "out" / "merge.json"));
  expect_bad_input(
      testing::run_cli(tmp, build_args(tmp / "out") + " --merge --shape-candidates -1"),
      "--shape-candidates");
}

// --- bad input ------------------------------------------------------------------------------

TEST(OptimizeAnglesCli, MissingDirectoryIsBadInput) {
  TempDir tmp{"voussoir_optimize_angles_cli_test"};
  expect_bad_input(testing::run_cli(tmp, optimize_args(tmp / "nowhere")),
                   "nowhere: no such directory");
  expect_bad_input(testing::run_cli(tmp, "optimize-angles"), "--build");
  write_text(tmp / "file", "x\n");
  expect_bad_input(testing::run_cli(tmp, optimize_args(tmp / "file")), "not a directory");
}

TEST(OptimizeAnglesCli, MissingBuildJsonIsBadInput) {
  TempDir tmp{"voussoir_optimize_angles_cli_test"};
  fs::create_directories(tmp / "empty");
  expect_bad_input(testing::run_cli(tmp, optimize_args(tmp / "empty")),
                   "build.json: file not found");
  EXPECT_FALSE(fs::exists(tmp / "empty/merged"));
}

TEST(OptimizeAnglesCli, CorruptBuildJsonIsBadInput) {
  TempDir tmp{"voussoir_optimize_angles_cli_test"};
  const fs::path dir = tmp / "build";
  const json good = make_build(tmp, dir);
  const fs::path file = dir / "build.json";
  write_text(file, "{\n \"parameters\": {\n  \"thickness\": 0.08,\n");
  expect_bad_input(testing::run_cli(tmp, optimize_args(dir)), "build.json:4: not valid JSON");
  write_text(file, "not json\n");
  expect_bad_input(testing::run_cli(tmp, optimize_args(dir)), "build.json:1: not valid JSON");
  write_text(file, "[1, 2]\n");
  expect_bad_input(testing::run_cli(tmp, optimize_args(dir)), "build.json: is not a JSON object");
  struct Edit {
    const char* section;
    const char* key;
    json value;  // null: remove the member
    const char* fragment;
  };
  const std::vector<Edit> edits = {
      {"parameters", "thickness", nullptr, "has no \"parameters.thickness\""},
      {"parameters", "thickness", -0.08,
       "\"parameters.thickness\" must be a positive number, got -0.08"},
      {"parameters", "K_D", "3", "\"parameters.K_D\" must be a positive whole number, got \"3\""},
      {"parameters", "K_E", 1.5, "\"parameters.K_E\" must be a positive whole number, got 1.5"},
      {"parameters", "polygon_tolerance", nullptr, "has no \"parameters.polygon_tolerance\""},
      {"parameters", "definition", "exact",
       "\"parameters.definition\" must be \"rigorous\" or \"upstream\""},
      {"counts", "K_S", nullptr, "has no \"counts.K_S\""},
  };
  for (const Edit& e : edits) {
    SCOPED_TRACE(e.fragment);
    json j = good;
    if (e.value.is_null())
      j[e.section].erase(e.key);
    else
      j[e.section][e.key] = e.value;
    write_text(file, j.dump(1));
    expect_bad_input(testing::run_cli(tmp, optimize_args(dir)),
                     std::string("build.json: ") + e.fragment);
  }
  EXPECT_FALSE(fs::exists(dir / "merged"));
}

TEST(OptimizeAnglesCli, MissingBaseMeshIsBadInput) {
  TempDir tmp{"voussoir_optimize_angles_cli_test"};
  const fs::path dir = tmp / "build";
  make_build(tmp, dir);
  fs::remove(dir / "base_mesh.obj");
  expect_bad_input(testing::run_cli(tmp, optimize_args(dir)), "base_mesh.obj: file not found");
  EXPECT_FALSE(fs::exists(dir / "merged"));
}

TEST(OptimizeAnglesCli, EditedBuildDirectoryIsBadInput) {
  TempDir tmp{"voussoir_optimize_angles_cli_test"};
  const fs::path dir = tmp / "build";
  const json good = make_build(tmp, dir);
  json j = good;
  j["counts"]["K_S"] = 9;
  write_text(dir / "build.json", j.dump(1));
  const RunResult r = testing::run_cli(tmp, optimize_args(dir));
  expect_bad_input(r, "build.json: records K_S 9 but rebuilding ");
  EXPECT_NE(r.err.find("gives K_S 10: the build directory does not match this version of voussoir "
                       "or was edited"),
            std::string::npos)
      << r.err;
  // A base mesh of another build.
  write_text(dir / "build.json", good.dump(1));
  write_text(dir / "base_mesh.obj",
             "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 2 0 0\nv 2 1 0\nf 1 2 3 4\nf 2 5 6 3\n");
  expect_bad_input(testing::run_cli(tmp, optimize_args(dir)), "build.json: records N 72 but ");
  EXPECT_FALSE(fs::exists(dir / "merged"));
}

TEST(OptimizeAnglesCli, MergedBuildDirectoryIsBadInput) {
  TempDir tmp{"voussoir_optimize_angles_cli_test"};
  const fs::path dir = tmp / "direct";
  const RunResult b = testing::run_cli(tmp, build_args(dir) + " --merge --quiet");
  ASSERT_EQ(b.status, 0) << b.err;
  EXPECT_EQ(line_count(b.out), 1) << "build --merge --quiet prints only the summary line: "
                                  << b.out;
  EXPECT_EQ(b.err, "") << "no progress with --quiet";
  expect_bad_input(
      testing::run_cli(tmp, optimize_args(dir)),
      "the directory holds a merged build (merge.json); optimize-angles starts from the output of "
      "`voussoir build` without --merge");
}

TEST(OptimizeAnglesCli, InvalidOptionValuesAreBadInput) {
  TempDir tmp{"voussoir_optimize_angles_cli_test"};
  const fs::path dir = tmp / "build";
  make_build(tmp, dir);
  const std::vector<std::pair<std::string, std::string>> cases = {
      {" --modify-candidates -1",
       "--modify-candidates: must be a whole number >= 0 (0 = all), got '-1'"},
      {" --target-candidates 2.5",
       "--target-candidates: must be a whole number >= 0 (0 = all), got '2.5'"},
      {" --target-candidates many", "--target-candidates: must be a whole number"},
      {" --target-templates 0", "--target-templates: must be a whole number >= 1, got '0'"},
      {" --time-budget 0", "--time-budget: must be a positive number, got 0"},
      {" --time-budget=-5", "--time-budget: must be a positive number"},
      {" --exhaustive --modify-candidates 3", "excludes"},
      {" --definition exact", "--definition"},
      {" --threads -2", "--threads"},
  };
  for (const auto& [option, fragment] : cases) {
    SCOPED_TRACE(option);
    expect_bad_input(testing::run_cli(tmp, optimize_args(dir, option)), fragment);
  }
  EXPECT_FALSE(fs::exists(dir / "merged"));
}

TEST(OptimizeAnglesCli, OutputOverTheInputIsBadInput) {
  TempDir tmp{"voussoir_optimize_angles_cli_test"};
  const fs::path dir = tmp / "build";
  make_build(tmp, dir);
  const std::string before = read_text(dir / "build.json");
  expect_bad_input(testing::run_cli(tmp, optimize_args(dir, " --out " + quote(dir))),
                   "refusing to overwrite an input file");
  expect_bad_input(testing::run_cli(tmp, optimize_args(dir, " --out " + quote(dir / "."))),
                   "refusing to overwrite");
  EXPECT_EQ(read_text(dir / "build.json"), before);
  EXPECT_FALSE(fs::exists(dir / "merge.json"));
}

TEST(BuildMergeCli, MergeOptionsNeedMerge) {
  TempDir tmp{"voussoir_optimize_angles_cli_test"};
  for (const std::string option : {"--modify-candidates 3", "--exhaustive", "--fixed-boundary",
                                   "--target-templates 2", "--time-budget 1"}) {
    SCOPED_TRACE(option);
    expect_bad_input(testing::run_cli(tmp, build_args(tmp / "out") + " " + option),
                     "requires --merge");
  }
  expect_bad_input(testing::run_cli(tmp, build_args(tmp / "out") + " --merge --target-templates 0"),
                   "--target-templates");
  EXPECT_FALSE(fs::exists(tmp / "out"));
}

}  // namespace
}  // namespace voussoir
