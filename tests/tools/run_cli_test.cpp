// `voussoir run` and `voussoir demo`: the built-in default meets Eq. 3 and writes every output
// docs/run.md promises, the evaluator reproduces its metrics, demo is the same run, runs from
// the authors' Model_remeshed/ base mesh and from a Model/ surface with a TilePattern/ tiling
// complete (skipped without the data directory), and every kind of bad input is one error line
// with exit status 2.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include <nlohmann/json.hpp>

#include "cli_fixtures.h"
#include "fixtures.h"
#include "test_data.h"
#include "voussoir/io/obj.h"
#include "voussoir/remesh/surfaces.h"

namespace voussoir {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using testing::expect_bad_input;
using testing::quote;
using testing::read_text;
using testing::RunResult;
using testing::TempDir;
using testing::write_text;

using testing::last_line;

const char* const kMetricKeys[] = {"C_avg_deg", "C_max_deg", "G_avg", "G_max", "O_avg", "O_max"};

/// The files every run writes (base_mesh_optimized.obj and optimize_mesh.json unless
/// --no-optimize, merge.json unless the merge did not run).
const char* const kRunFiles[] = {"base_mesh_remeshed.obj",
                                 "base_mesh_optimized.obj",
                                 "optimize_mesh.json",
                                 "base_mesh.obj",
                                 "structure_M.obj",
                                 "structure_M_prime.obj",
                                 "build.json",
                                 "merge.json",
                                 "analysis.json",
                                 "run.json",
                                 "templates/template_001.obj"};

int template_files(const fs::path& dir) {
  int n = 0;
  for (const auto& entry : fs::directory_iterator(dir / "templates")) n += entry.is_regular_file();
  return n;
}

/// run.json without its timings.
json without_seconds(json j) {
  j.erase("seconds");
  for (json& a : j["attempts"]) a.erase("seconds");
  return j;
}

/// The default run (`voussoir run --out DIR`), made once per test program.
struct DefaultRun {
  TempDir tmp{"voussoir_run_cli_test_default"};
  fs::path out = tmp / "out";
  RunResult result;
  DefaultRun() { result = testing::run_cli(tmp, "run --out " + quote(out)); }
};
const DefaultRun& default_run() {
  static const DefaultRun run;
  return run;
}

/// A small disk surface (a coarse dome) written into `dir`.
fs::path small_surface(const TempDir& dir) {
  const fs::path p = dir / "dome.obj";
  write_obj(p, dome_surface(10, 60, 6));
  return p;
}

TEST(RunCli, DefaultMeetsEq3AndWritesEveryOutput) {
  const DefaultRun& d = default_run();
  ASSERT_EQ(d.result.status, 0) << d.result.err;
  for (const char* name : kRunFiles) EXPECT_TRUE(fs::is_regular_file(d.out / name)) << name;
  for (const char* name : {"surface.obj", "tiling_placed.obj"})
    EXPECT_TRUE(fs::is_regular_file(d.out / name)) << name << " (remeshed)";

  const json run = json::parse(read_text(d.out / "run.json"));
  const json build = json::parse(read_text(d.out / "build.json"));
  const json merge = json::parse(read_text(d.out / "merge.json"));
  const json& result = run.at("result");
  EXPECT_TRUE(result.at("eq3").get<bool>());
  EXPECT_EQ(result.at("definition").get<std::string>(), "rigorous");
  EXPECT_EQ(run.at("thickness").get<double>(), 0.5);
  EXPECT_TRUE(run.at("outer_loop").get<bool>());
  EXPECT_FALSE(run.at("stopped_by_budget").get<bool>());
  EXPECT_EQ(run.at("remesh").at("placement").at("scale").get<double>(), 1.2);
  EXPECT_EQ(run.at("remesh").at("flipped_triangles").get<int>(), 0);
  const int n = result.at("N").get<int>(), ks = result.at("K_S").get<int>();
  EXPECT_EQ(run.at("remesh").at("polygons_kept").get<int>(), n);
  for (const char* stage : {"remesh", "optimize mesh", "build", "merge"})
    EXPECT_TRUE(run.at("seconds").contains(stage)) << stage;

  // The attempts of the outer loop: (1, 1), (1, 2), ..., the last one meets Eq. 3.
  const json& attempts = run.at("attempts");
  ASSERT_GE(attempts.size(), 1u);
  EXPECT_EQ(attempts[0].at("K_E").get<int>(), 1);
  EXPECT_EQ(attempts[0].at("K_D").get<int>(), 1);
  EXPECT_TRUE(attempts.back().at("eq3").get<bool>());
  EXPECT_EQ(attempts.back().at("K_E"), result.at("K_E"));
  EXPECT_EQ(attempts.back().at("K_D"), result.at("K_D"));

  // run.json, build.json and merge.json describe the same merged structure.
  EXPECT_EQ(build.at("counts").at("N").get<int>(), n);
  EXPECT_EQ(build.at("counts").at("K_S").get<int>(), ks);
  EXPECT_EQ(build.at("counts").at("K_F"), result.at("K_F"));
  EXPECT_EQ(template_files(d.out), ks);
  EXPECT_EQ(merge.at("before").at("K_S"), attempts.back().at("K_S"));
  EXPECT_EQ(merge.at("after").at("K_S").get<int>(), ks);
  EXPECT_LE(ks, attempts.back().at("K_S").get<int>());
  for (const char* key : kMetricKeys) {
    EXPECT_EQ(result.at(key), build.at("metrics").at("summary").at(key)) << key;
    EXPECT_EQ(result.at(key), merge.at("after").at(key)) << key;
  }

  // It says what the input was and ends with the Table 1-shaped line.
  EXPECT_NE(d.result.out.find("input: the built-in dome"), std::string::npos) << d.result.out;
  EXPECT_EQ(last_line(d.result.out).rfind("N " + std::to_string(n) + "  K_E ", 0), 0u)
      << d.result.out;
  EXPECT_NE(last_line(d.result.out).find("K_S " + std::to_string(ks) + "  "), std::string::npos)
      << d.result.out;
  EXPECT_NE(last_line(d.result.out).find("Eq. 3 satisfied"), std::string::npos) << d.result.out;
}

TEST(RunCli, DefaultAnalysesMPrimeAndAnalyzeReproducesIt) {
  const DefaultRun& d = default_run();
  ASSERT_EQ(d.result.status, 0) << d.result.err;
  const json run = json::parse(read_text(d.out / "run.json"));
  const json a = json::parse(read_text(d.out / "analysis.json"));
  const json& eq = run.at("equilibrium");
  EXPECT_TRUE(eq.at("stands").get<bool>());
  EXPECT_EQ(eq.at("supports").get<std::string>(), "boundary");
  EXPECT_GT(eq.at("load_factor").get<double>(), 0);
  EXPECT_EQ(eq.at("load_factor"), a.at("load_factor").at("least"));
  EXPECT_EQ(eq.at("courses").get<std::size_t>(), a.at("sequence").at("steps").size());
  EXPECT_TRUE(run.at("seconds").contains("analyze"));
  EXPECT_EQ(a.at("elements"), run.at("result").at("N"));
  // One resultant per interface with a free element (two supports exchange no known force).
  EXPECT_GT(a.at("resultants").size(), 0u);
  EXPECT_LT(a.at("resultants").size(), a.at("interfaces").get<std::size_t>());
  int placed = static_cast<int>(a.at("supports").size());
  for (const json& step : a.at("sequence").at("steps")) placed += step.at("placed").size();
  EXPECT_EQ(placed, a.at("elements").get<int>());  // every element placed once
  EXPECT_NE(d.result.out.find("M' equilibrium under self-weight"), std::string::npos);
  EXPECT_NE(read_text(d.out / "report.html").find("Will it stand"), std::string::npos);

  // `voussoir analyze` on the written M' gives the same analysis, to the byte.
  const TempDir tmp("voussoir_analyze_cli_test");
  const std::string structure = "--structure " + quote(d.out / "structure_M_prime.obj") +
                                " --base-mesh " + quote(d.out / "base_mesh.obj");
  const RunResult again =
      testing::run_cli(tmp, "analyze " + structure + " --json " + quote(tmp / "a.json"));
  ASSERT_EQ(again.status, 0) << again.err;
  EXPECT_EQ(read_text(tmp / "a.json"), read_text(d.out / "analysis.json"));

  // Upside down (gravity along +z) the dome would hang from its supports: no tension, so it
  // does not stand, and --check says so.
  const RunResult hanging = testing::run_cli(tmp, "analyze " + structure + " --up -z --check");
  EXPECT_EQ(hanging.status, 1) << hanging.err;
  EXPECT_NE(hanging.out.find("stands: no"), std::string::npos) << hanging.out;
  EXPECT_NE(hanging.out.find("never self-supporting"), std::string::npos) << hanging.out;

  // On an abutment, the boundary sides carry it; the abutment is element -1 in the JSON.
  const RunResult abut =
      testing::run_cli(tmp, "analyze " + structure + " --supports abutment --no-sequence --json " +
                                quote(tmp / "b.json"));
  ASSERT_EQ(abut.status, 0) << abut.err;
  const json b = json::parse(read_text(tmp / "b.json"));
  EXPECT_TRUE(b.at("supports").empty());
  EXPECT_GT(b.at("abutment_sides").get<int>(), 0);
  EXPECT_FALSE(b.contains("sequence"));
  int on_abutment = 0;
  for (const json& r : b.at("resultants")) on_abutment += r.at("elements")[0].get<int>() == -1;
  EXPECT_EQ(on_abutment, b.at("abutment_sides").get<int>());
}

TEST(RunCli, EvaluateReproducesTheMetrics) {
  const DefaultRun& d = default_run();
  ASSERT_EQ(d.result.status, 0) << d.result.err;
  TempDir tmp{"voussoir_run_cli_test"};
  const fs::path x = tmp / "evaluation.json";
  const RunResult e = testing::run_cli(
      tmp, "evaluate --structure " + quote(d.out / "structure_M_prime.obj") + " --base-mesh " +
               quote(d.out / "base_mesh.obj") + " --quiet --json " + quote(x));
  ASSERT_EQ(e.status, 0) << e.err;
  const json evaluated = json::parse(read_text(x));
  const json result = json::parse(read_text(d.out / "run.json")).at("result");
  for (const char* key : kMetricKeys)
    EXPECT_EQ(evaluated.at("summary").at(key), result.at(key)) << key;
  EXPECT_EQ(evaluated.at("pass").at("eq3"), result.at("eq3"));
  // M' is written losslessly: the same metrics, bit for bit. Only the diagnostics of how
  // many contacts needed the refined or exact path may differ: the elements read back are
  // given by their rounded vertices, not by the planes they were built from.
  json built = json::parse(read_text(d.out / "build.json")).at("metrics");
  json read_back = evaluated;
  for (json* j : {&built, &read_back}) j->erase("refined_contacts"), j->erase("exact_contacts");
  EXPECT_EQ(read_back, built) << "M' is written losslessly: the same metrics, bit for bit";
}

TEST(RunCli, DemoIsTheDefaultRun) {
  const DefaultRun& d = default_run();
  ASSERT_EQ(d.result.status, 0) << d.result.err;
  TempDir tmp{"voussoir_run_cli_test"};
  const fs::path out = tmp / "demo";
  const RunResult r = testing::run_cli(tmp, "demo --quiet --out " + quote(out));
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(r.err, "") << "no progress with --quiet";
  EXPECT_EQ(testing::line_count(r.out), 1) << r.out;
  const json a = json::parse(read_text(d.out / "run.json")),
             b = json::parse(read_text(out / "run.json"));
  EXPECT_EQ(b.at("result").at("K_S"), a.at("result").at("K_S"));
  for (const char* key : kMetricKeys)
    EXPECT_EQ(b.at("result").at(key), a.at("result").at(key)) << key;
  EXPECT_EQ(without_seconds(b), without_seconds(a))
      << "deterministic: the same run.json apart from the timings";
  EXPECT_EQ(read_text(out / "structure_M_prime.obj"), read_text(d.out / "structure_M_prime.obj"));
}

TEST(RunCli, RunsFromAModelRemeshedBaseMesh) {
  VOUSSOIR_REQUIRE_UPSTREAM_DATA(data);
  TempDir tmp{"voussoir_run_cli_test"};
  const fs::path base = data / "Model_remeshed/Dome_F45.obj", out = tmp / "out";
  ASSERT_TRUE(fs::is_regular_file(base)) << base;
  const RunResult r =
      testing::run_cli(tmp, "run --base-mesh " + quote(base) +
                                " --thickness 0.18 --ke 4 --kd 6 --quiet --out " + quote(out));
  ASSERT_EQ(r.status, 0) << r.err;
  const json run = json::parse(read_text(out / "run.json"));
  EXPECT_FALSE(run.contains("remesh"));
  EXPECT_FALSE(run.at("outer_loop").get<bool>());
  EXPECT_FALSE(run.at("seconds").contains("remesh"));
  ASSERT_EQ(run.at("attempts").size(), 1u);
  const json& result = run.at("result");
  EXPECT_EQ(result.at("N").get<int>(), 45);
  EXPECT_EQ(result.at("K_E").get<int>(), 4);
  EXPECT_EQ(result.at("K_D").get<int>(), 6);
  EXPECT_TRUE(result.at("eq3").get<bool>());
  EXPECT_LE(result.at("K_S").get<int>(), run.at("attempts")[0].at("K_S").get<int>());
  // The optimization's record names the options it ran with (the attempt's K_E and K_D).
  const json optimized = json::parse(read_text(out / "optimize_mesh.json")).at("parameters");
  EXPECT_EQ(optimized.at("K_E").get<int>(), 4);
  EXPECT_EQ(optimized.at("K_D").get<int>(), 6);
  EXPECT_EQ(optimized.at("max_surface_distance_h").get<double>(), 0.5);
  for (const char* name : kRunFiles) EXPECT_TRUE(fs::is_regular_file(out / name)) << name;
  EXPECT_FALSE(fs::exists(out / "surface.obj")) << "not remeshed";
  EXPECT_FALSE(fs::exists(out / "tiling_placed.obj")) << "not remeshed";
  EXPECT_EQ(read_obj(out / "base_mesh_remeshed.obj").mesh.faces.size(), 45u)
      << "the input base mesh";
}

TEST(RunCli, AnAttemptThatCannotBeBuiltIsListedAndSkipped) {
  // The first face is 0.05 long: with K_D = 1 its element loses its bottom cap at thickness 1
  // (see RunPipeline.AnAttemptThatCannotBeBuiltIsRecordedAndSkipped); with K_D = 2 it is built.
  TempDir tmp{"voussoir_run_cli_test"};
  const fs::path base = tmp / "strip.obj", out = tmp / "out";
  write_obj(base, testing::folded_strip({0, 0, -36, -36}, 1, {0.05, 3, 3, 3, 3}));
  const RunResult r = testing::run_cli(
      tmp, "run --base-mesh " + quote(base) + " --no-optimize --thickness 1 --out " + quote(out));
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("attempt 1: K_E 1 K_D 1  cannot be built, skipped: the element of base "
                       "face 1 has no bottom cap"),
            std::string::npos)
      << r.out;
  const json run = json::parse(read_text(out / "run.json"));
  ASSERT_EQ(run.at("attempts").size(), 2u);
  EXPECT_EQ(run["attempts"][0].at("failure").get<std::string>().find("the element of base face 1"),
            0u);
  EXPECT_FALSE(run["attempts"][0].contains("K_S"));
  EXPECT_FALSE(run["attempts"][1].contains("failure"));
  EXPECT_EQ(run.at("result_attempt").get<int>(), 2);
  EXPECT_EQ(run.at("result").at("K_D").get<int>(), 2);
  const std::string report = read_text(out / "report.html");
  EXPECT_NE(report.find("<th>failure</th>"), std::string::npos);
  EXPECT_NE(report.find("<td>the element of base face 1 has no bottom cap"), std::string::npos);
}

TEST(RunCli, RunsFromAModelSurfaceAndATilePattern) {
  VOUSSOIR_REQUIRE_UPSTREAM_DATA(data);
  TempDir tmp{"voussoir_run_cli_test"};
  const fs::path surface = data / "Model/Roof.obj", tiling = data / "TilePattern/3^6_11100.obj",
                 out = tmp / "out";
  ASSERT_TRUE(fs::is_regular_file(surface)) << surface;
  ASSERT_TRUE(fs::is_regular_file(tiling)) << tiling;
  const RunResult r =
      testing::run_cli(tmp, "run --surface " + quote(surface) + " --tiling-file " + quote(tiling) +
                                " --scale 7.2 --thickness 0.04 --quiet --out " + quote(out));
  ASSERT_EQ(r.status, 0) << r.err;
  const json run = json::parse(read_text(out / "run.json"));
  EXPECT_TRUE(run.at("outer_loop").get<bool>());
  const json& remesh = run.at("remesh");
  EXPECT_EQ(remesh.at("placement").at("scale").get<double>(), 7.2);
  EXPECT_EQ(remesh.at("flipped_triangles").get<int>(), 0);
  const int n = run.at("result").at("N").get<int>();
  EXPECT_EQ(remesh.at("polygons_kept").get<int>(), n);
  EXPECT_GT(n, 50);
  EXPECT_TRUE(run.at("result").at("eq3").get<bool>());
  for (const char* name : kRunFiles) EXPECT_TRUE(fs::is_regular_file(out / name)) << name;
  for (const char* name : {"surface.obj", "tiling_placed.obj"})
    EXPECT_TRUE(fs::is_regular_file(out / name)) << name;
  EXPECT_EQ(read_obj(out / "base_mesh_remeshed.obj").mesh.faces.size(), std::size_t(n));
  EXPECT_EQ(last_line(r.out).rfind("N " + std::to_string(n) + "  K_E ", 0), 0u) << r.out;
}

// --- bad input ------------------------------------------------------------------------------

TEST(RunCli, SurfaceWithoutTilingIsBadInput) {
  TempDir tmp{"voussoir_run_cli_test"};
  const fs::path s = small_surface(tmp);
  expect_bad_input(testing::run_cli(tmp, "run --surface " + quote(s) + " --thickness 0.5 --out " +
                                             quote(tmp / "out")),
                   "--surface: give a tiling (--tiling NAME or --tiling-file P.obj)");
  EXPECT_FALSE(fs::exists(tmp / "out"));
}

TEST(RunCli, TilingWithoutSurfaceIsBadInput) {
  TempDir tmp{"voussoir_run_cli_test"};
  expect_bad_input(testing::run_cli(tmp, "run --tiling 4^4 --out " + quote(tmp / "out")),
                   "--tiling: a tiling needs a --surface");
  write_text(tmp / "tiling.obj", "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf 1 2 3 4\n");
  expect_bad_input(testing::run_cli(tmp, "run --tiling-file " + quote(tmp / "tiling.obj") +
                                             " --thickness 0.5 --out " + quote(tmp / "out")),
                   "a tiling needs a --surface");
  EXPECT_FALSE(fs::exists(tmp / "out"));
}

TEST(RunCli, KeWithoutKdIsBadInput) {
  TempDir tmp{"voussoir_run_cli_test"};
  expect_bad_input(testing::run_cli(tmp, "run --ke 2 --out " + quote(tmp / "out")),
                   "--ke: give both --ke and --kd, or neither");
  expect_bad_input(
      testing::run_cli(tmp, "run --surface " + quote(small_surface(tmp)) +
                                " --tiling 4^4 --thickness 0.5 --kd 3 --out " + quote(tmp / "out")),
      "give both --ke and --kd");
  EXPECT_FALSE(fs::exists(tmp / "out"));
}

TEST(RunCli, TemplateCountAboveNIsBadInput) {
  // The built-in dome has 188 elements: 189 templates are refused after remeshing, before the
  // mesh optimization.
  TempDir tmp{"voussoir_run_cli_test"};
  expect_bad_input(
      testing::run_cli(tmp, "run --quiet --target-templates 189 --out " + quote(tmp / "out")),
      "built-in input: the target template count 189 is above N = 188");
  EXPECT_FALSE(fs::exists(tmp / "out"));
}

TEST(RunCli, InputWithoutThicknessIsBadInput) {
  TempDir tmp{"voussoir_run_cli_test"};
  expect_bad_input(testing::run_cli(tmp, "run --surface " + quote(small_surface(tmp)) +
                                             " --tiling 4^4 --out " + quote(tmp / "out")),
                   "--thickness: give the shell thickness");
  expect_bad_input(testing::run_cli(tmp, "run --base-mesh " +
                                             quote(testing::project_datasets_dir() /
                                                   "elliptic-vault/base_mesh.obj") +
                                             " --out " + quote(tmp / "out")),
                   "--thickness: give the shell thickness");
  EXPECT_FALSE(fs::exists(tmp / "out"));
}

TEST(RunCli, UnknownTilingIsBadInput) {
  TempDir tmp{"voussoir_run_cli_test"};
  const RunResult r =
      testing::run_cli(tmp, "run --surface " + quote(small_surface(tmp)) +
                                " --tiling 5^5 --thickness 0.5 --out " + quote(tmp / "out"));
  expect_bad_input(r, "--tiling: unknown tiling '5^5'");
  EXPECT_NE(r.err.find("4.8^2"), std::string::npos) << "lists the supported tilings: " << r.err;
  EXPECT_FALSE(fs::exists(tmp / "out"));
}

TEST(RunCli, NonDiskSurfaceIsBadInput) {
  TempDir tmp{"voussoir_run_cli_test"};
  // A closed tetrahedron, outward: no boundary loop.
  const fs::path s = tmp / "tetrahedron.obj";
  write_text(s, "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 3 2\nf 1 2 4\nf 2 3 4\nf 1 4 3\n");
  const RunResult r =
      testing::run_cli(tmp, "run --surface " + quote(s) + " --tiling 4^4 --thickness 0.5 --out " +
                                quote(tmp / "out"));
  expect_bad_input(r, "tetrahedron.obj: the surface is not a topological disk");
  EXPECT_NE(r.err.find("0 boundary loops and genus 0"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(tmp / "out"));
}

TEST(RunCli, MissingFileIsBadInput) {
  TempDir tmp{"voussoir_run_cli_test"};
  const fs::path s = small_surface(tmp);
  expect_bad_input(
      testing::run_cli(tmp, "run --surface " + quote(tmp / "nowhere.obj") +
                                " --tiling 4^4 --thickness 0.5 --out " + quote(tmp / "out")),
      "nowhere.obj: file not found");
  expect_bad_input(testing::run_cli(tmp, "run --surface " + quote(s) + " --tiling-file " +
                                             quote(tmp / "none.obj") + " --thickness 0.5 --out " +
                                             quote(tmp / "out")),
                   "none.obj: file not found");
  expect_bad_input(testing::run_cli(tmp, "run --base-mesh " + quote(tmp / "missing.obj") +
                                             " --thickness 0.5 --out " + quote(tmp / "out")),
                   "missing.obj: file not found");
  EXPECT_FALSE(fs::exists(tmp / "out"));
}

TEST(RunCli, OutputOverTheInputIsBadInput) {
  // A re-run from an earlier run's optimized base mesh into the same directory must not
  // overwrite it.
  TempDir tmp{"voussoir_run_cli_test"};
  const fs::path out = tmp / "out";
  fs::create_directories(out);
  fs::copy_file(testing::project_datasets_dir() / "elliptic-vault/base_mesh.obj",
                out / "base_mesh_optimized.obj");
  const std::string before = read_text(out / "base_mesh_optimized.obj");
  expect_bad_input(
      testing::run_cli(tmp, "run --base-mesh " + quote(out / "base_mesh_optimized.obj") +
                                " --thickness 0.08 --ke 1 --kd 3 --out " + quote(out)),
      "base_mesh_optimized.obj: refusing to overwrite an input file");
  EXPECT_EQ(read_text(out / "base_mesh_optimized.obj"), before);
  EXPECT_FALSE(fs::exists(out / "run.json"));
}

}  // namespace
}  // namespace voussoir
