// `voussoir build`: output files, build.json, the summary line, M' written losslessly (the
// evaluator reproduces the build's metrics), one-line errors with exit status 2, and no
// partial replacement of an earlier build on failure.
#include <gtest/gtest.h>

#include <sys/wait.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "cli_fixtures.h"
#include "test_data.h"
#include "voussoir/io/obj.h"

namespace voussoir {
namespace {

namespace fs = std::filesystem;
using testing::expect_bad_input;
using testing::line_count;
using testing::quote;
using testing::read_text;
using testing::RunResult;
using testing::TempDir;
using testing::write_text;

using testing::last_line;

fs::path vault() { return testing::project_datasets_dir() / "elliptic-vault/base_mesh.obj"; }

std::string build_args(const fs::path& base, const std::string& thickness, const fs::path& out) {
  return "build --base-mesh " + quote(base) + " --thickness " + thickness +
         " --ke 1 --kd 2 --out " + quote(out);
}

TEST(BuildCli, WritesEveryOutput) {
  TempDir tmp{"voussoir_build_cli_test"};
  const fs::path out = tmp / "out";
  const RunResult r = testing::run_cli(tmp, build_args(vault(), "0.08", out));
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(r.err, "");
  EXPECT_EQ(last_line(r.out).rfind("N 72  K_E 1  K_D 2", 0), 0u) << r.out;

  for (const char* name : {"base_mesh.obj", "structure_M.obj", "structure_M_prime.obj",
                           "build.json", "templates/template_001.obj"})
    EXPECT_TRUE(fs::is_regular_file(out / name)) << name;

  const nlohmann::json j = nlohmann::json::parse(read_text(out / "build.json"));
  const auto& counts = j.at("counts");
  EXPECT_EQ(counts.at("N").get<int>(), 72);
  EXPECT_EQ(counts.at("K_E").get<int>(), 1);
  EXPECT_EQ(counts.at("K_D").get<int>(), 2);
  const int kf = counts.at("K_F").get<int>(), ks = counts.at("K_S").get<int>();
  EXPECT_GE(kf, 1);
  EXPECT_GE(ks, kf);
  EXPECT_LE(ks, 72);
  // The summary line repeats the counts.
  EXPECT_NE(last_line(r.out).find("K_F " + std::to_string(kf) + "  K_S " + std::to_string(ks)),
            std::string::npos)
      << r.out;

  // One template file per class, no more.
  int files = 0;
  for (const auto& entry : fs::directory_iterator(out / "templates")) {
    (void)entry;
    ++files;
  }
  EXPECT_EQ(files, ks);
  const auto& templates = j.at("templates");
  ASSERT_EQ(templates.size(), std::size_t(ks));
  int sum = 0;
  for (std::size_t c = 0; c < templates.size(); ++c) {
    EXPECT_EQ(templates[c].at("template").get<int>(), int(c));
    const int count = templates[c].at("count").get<int>();
    EXPECT_GE(count, 1);
    sum += count;
    char name[64];
    std::snprintf(name, sizeof name, "templates/template_%03d.obj", int(c) + 1);
    EXPECT_EQ(templates[c].at("file").get<std::string>(), name);
    EXPECT_TRUE(fs::is_regular_file(out / name)) << name;
    EXPECT_GT(templates[c].at("volume").get<double>(), 0);
  }
  EXPECT_EQ(sum, 72) << "template counts sum to N";

  // One entry per element: class, template and a 4x4 rigid transform that maps the template
  // file (canonical frame) onto the element's component of structure_M_prime.obj.
  const auto& elements = j.at("elements");
  ASSERT_EQ(elements.size(), 72u);
  const PolyMesh mp = read_obj(out / "structure_M_prime.obj").mesh;
  std::vector<int> class_count(ks, 0);
  std::size_t first = 0;
  for (std::size_t f = 0; f < elements.size(); ++f) {
    SCOPED_TRACE(::testing::Message() << "element " << f);
    const auto& e = elements[f];
    EXPECT_EQ(e.at("element").get<int>(), int(f));
    const int c = e.at("class").get<int>();
    ASSERT_GE(c, 0);
    ASSERT_LT(c, ks);
    ++class_count[c];
    EXPECT_EQ(e.at("template").get<int>(), c);
    const std::vector<double> m = e.at("transform").get<std::vector<double>>();
    ASSERT_EQ(m.size(), 16u);
    EXPECT_EQ(m[12], 0.0);
    EXPECT_EQ(m[13], 0.0);
    EXPECT_EQ(m[14], 0.0);
    EXPECT_EQ(m[15], 1.0);
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b)
        EXPECT_NEAR(m[4 * a] * m[4 * b] + m[4 * a + 1] * m[4 * b + 1] + m[4 * a + 2] * m[4 * b + 2],
                    a == b, 1e-12);
    char name[64];
    std::snprintf(name, sizeof name, "templates/template_%03d.obj", c + 1);
    const PolyMesh t = read_obj(out / name).mesh;
    ASSERT_LE(first + t.vertices.size(), mp.vertices.size());
    for (std::size_t v = 0; v < t.vertices.size(); ++v) {
      const Vec3 p = t.vertices[v];
      const Vec3 q{m[0] * p.x + m[1] * p.y + m[2] * p.z + m[3],
                   m[4] * p.x + m[5] * p.y + m[6] * p.z + m[7],
                   m[8] * p.x + m[9] * p.y + m[10] * p.z + m[11]};
      EXPECT_LT(norm(q - mp.vertices[first + v]), 1e-9) << "vertex " << v;
    }
    first += t.vertices.size();
  }
  EXPECT_EQ(first, mp.vertices.size());
  for (int c = 0; c < ks; ++c) EXPECT_EQ(class_count[c], templates[c].at("count").get<int>()) << c;

  const auto& metrics = j.at("metrics");
  EXPECT_EQ(metrics.at("definition").get<std::string>(), "rigorous");
  EXPECT_EQ(metrics.at("element_count").get<int>(), 72);
  for (const char* key : {"C_avg_deg", "C_max_deg", "G_avg", "G_max", "O_avg", "O_max"})
    EXPECT_TRUE(std::isfinite(metrics.at("summary").at(key).get<double>())) << key;
  EXPECT_EQ(j.at("parameters").at("thickness").get<double>(), 0.08);
}

TEST(BuildCli, EvaluateReproducesTheBuildMetrics) {
  TempDir tmp{"voussoir_build_cli_test"};
  for (const std::string definition : {"rigorous", "upstream"}) {
    SCOPED_TRACE(definition);
    const fs::path out = tmp / ("out_" + definition), x = tmp / ("x_" + definition + ".json");
    const RunResult b = testing::run_cli(
        tmp, build_args(vault(), "0.08", out) + " --quiet --definition " + definition);
    ASSERT_EQ(b.status, 0) << b.err;
    EXPECT_EQ(line_count(b.out), 1) << "--quiet prints only the summary line";
    const RunResult e =
        testing::run_cli(tmp, "evaluate --structure " + quote(out / "structure_M_prime.obj") +
                                  " --base-mesh " + quote(out / "base_mesh.obj") +
                                  " --quiet --definition " + definition + " --json " + quote(x));
    ASSERT_EQ(e.status, 0) << e.err;
    const nlohmann::json built = nlohmann::json::parse(read_text(out / "build.json")).at("metrics");
    nlohmann::json evaluated = nlohmann::json::parse(read_text(x));
    // (build.json leaves out the diagnostics of which contacts needed wider arithmetic.)
    EXPECT_FALSE(built.contains("refined_contacts") || built.contains("exact_contacts"));
    evaluated.erase("refined_contacts"), evaluated.erase("exact_contacts");
    EXPECT_EQ(evaluated, built) << "M' is written losslessly: the same metrics, bit for bit";
    EXPECT_EQ(evaluated.at("summary"), built.at("summary"));
  }
}

// With the surface it was made for, a build reports the base mesh's fidelity: in build.json
// (the summary and every element's distance), in the summary line, and as a colour mode of the
// report. The vault lifted by 0.01 along z is 0.01 from the vault at every vertex.
TEST(BuildCli, SurfaceGivesTheFidelityEverywhere) {
  TempDir tmp{"voussoir_build_cli_test"};
  ObjData lifted = read_obj(vault());
  for (Vec3& p : lifted.mesh.vertices) p.z += 0.01;
  write_obj(tmp / "lifted.obj", lifted.mesh);
  const fs::path out = tmp / "out";
  const RunResult r = testing::run_cli(
      tmp, build_args(tmp / "lifted.obj", "0.08", out) + " --surface " + quote(vault()));
  ASSERT_EQ(r.status, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(read_text(out / "build.json"));
  const nlohmann::json& f = j.at("fidelity");
  const double h = f.at("mean_edge_length").get<double>();
  // The lift is vertical and the vault's faces are not horizontal, so the distance to the
  // surface is at most the lift, and at the top of the vault (a horizontal tangent) nearly it.
  EXPECT_LE(f.at("max_distance_h").get<double>() * h, 0.01 + 1e-12);
  EXPECT_GT(f.at("max_distance_h").get<double>() * h, 0.009);
  EXPECT_EQ(f.at("face_distance_h").size(), 72u);
  EXPECT_EQ(f.at("max_boundary_distance_h").get<double>(), 0);  // no input mesh given
  EXPECT_NE(last_line(r.out).find("distance "), std::string::npos) << r.out;
  EXPECT_NE(last_line(r.out).find(" h  planarity "), std::string::npos) << r.out;

  // --input-mesh alone: the distance to it, boundary vertices also to its boundary.
  const RunResult in = testing::run_cli(
      tmp, build_args(tmp / "lifted.obj", "0.08", out) + " --input-mesh " + quote(vault()));
  ASSERT_EQ(in.status, 0) << in.err;
  const nlohmann::json g = nlohmann::json::parse(read_text(out / "build.json")).at("fidelity");
  EXPECT_NEAR(g.at("max_boundary_distance_h").get<double>() * h, 0.01, 1e-12);

  // Without either, no fidelity.
  ASSERT_EQ(testing::run_cli(tmp, build_args(vault(), "0.08", out)).status, 0);
  EXPECT_FALSE(nlohmann::json::parse(read_text(out / "build.json")).contains("fidelity"));
}

TEST(BuildCli, AnInputMeshWithOtherFacesIsBadInput) {
  TempDir tmp{"voussoir_build_cli_test"};
  ObjData other = read_obj(vault());
  other.mesh.faces.pop_back();
  write_obj(tmp / "other.obj", other.mesh);
  expect_bad_input(testing::run_cli(tmp, build_args(vault(), "0.08", tmp / "out") +
                                             " --input-mesh " + quote(tmp / "other.obj")),
                   "--input-mesh is the mesh the base mesh was optimized from");
  EXPECT_FALSE(fs::exists(tmp / "out"));
}

TEST(BuildCli, MissingThicknessIsBadInput) {
  TempDir tmp{"voussoir_build_cli_test"};
  expect_bad_input(
      testing::run_cli(tmp, "build --base-mesh " + quote(vault()) + " --out " + quote(tmp / "out")),
      "thickness");
  EXPECT_FALSE(fs::exists(tmp / "out"));
}

TEST(BuildCli, NegativeThicknessIsBadInput) {
  TempDir tmp{"voussoir_build_cli_test"};
  for (const char* t : {"-0.08", "0", "nan"}) {
    SCOPED_TRACE(t);
    expect_bad_input(testing::run_cli(tmp, build_args(vault(), t, tmp / "out")), "thickness");
  }
  expect_bad_input(testing::run_cli(tmp, "build --base-mesh " + quote(vault()) +
                                             " --thickness=-0.08 --out " + quote(tmp / "out")),
                   "thickness");
  EXPECT_FALSE(fs::exists(tmp / "out"));
}

TEST(BuildCli, NonManifoldBaseMeshIsBadInput) {
  TempDir tmp{"voussoir_build_cli_test"};
  const fs::path base = tmp / "fin.obj";
  // Three squares sharing the edge 1-2.
  write_text(base,
             "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 2 0 0\nv 2 1 0\nv 1 0 1\nv 1 1 1\n"
             "f 1 2 3 4\nf 2 5 6 3\nf 2 3 8 7\n");
  expect_bad_input(testing::run_cli(tmp, build_args(base, "0.1", tmp / "out")), "fin.obj");
  EXPECT_FALSE(fs::exists(tmp / "out"));
}

TEST(BuildCli, ThicknessTooLargeIsBadInputNamingTheFace) {
  TempDir tmp{"voussoir_build_cli_test"};
  // 2 is below the vault's size (a bounding box diagonal of 2.8) but too thick for a face.
  const RunResult r = testing::run_cli(tmp, build_args(vault(), "2", tmp / "out"));
  expect_bad_input(r, "base face ");
  EXPECT_NE(r.err.find("base_mesh.obj"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("thickness is too large"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(tmp / "out"));
}

TEST(BuildCli, ThicknessAboveTheMeshSizeIsRefusedBeforeTheBuild) {
  TempDir tmp{"voussoir_build_cli_test"};
  const RunResult r = testing::run_cli(tmp, build_args(vault(), "100", tmp / "out"));
  expect_bad_input(r,
                   "--thickness: 100 is more than the size of the base mesh (its bounding box "
                   "diagonal is 2.822)");
  EXPECT_FALSE(fs::exists(tmp / "out"));
}

TEST(BuildCli, FailureLeavesAnEarlierBuildUnchanged) {
  TempDir tmp{"voussoir_build_cli_test"};
  const fs::path out = tmp / "out";
  // A marker in place of build.json survives a failing build into the same directory.
  fs::create_directories(out);
  write_text(out / "build.json", "marker\n");
  const RunResult failed = testing::run_cli(tmp, build_args(vault(), "100", out));
  EXPECT_EQ(failed.status, 2) << failed.err;
  EXPECT_EQ(read_text(out / "build.json"), "marker\n");
  EXPECT_FALSE(fs::exists(out / "structure_M.obj"));

  // A complete earlier build survives too, every file of it.
  ASSERT_EQ(testing::run_cli(tmp, build_args(vault(), "0.08", out)).status, 0);
  const std::string json = read_text(out / "build.json"), m = read_text(out / "structure_M.obj"),
                    mp = read_text(out / "structure_M_prime.obj");
  ASSERT_NE(json, "marker\n");
  EXPECT_EQ(testing::run_cli(tmp, build_args(vault(), "100", out)).status, 2);
  EXPECT_EQ(read_text(out / "build.json"), json);
  EXPECT_EQ(read_text(out / "structure_M.obj"), m);
  EXPECT_EQ(read_text(out / "structure_M_prime.obj"), mp);
  const fs::path fin = tmp / "fin.obj";
  write_text(fin,
             "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 2 0 0\nv 2 1 0\nv 1 0 1\nv 1 1 1\n"
             "f 1 2 3 4\nf 2 5 6 3\nf 2 3 8 7\n");
  EXPECT_EQ(testing::run_cli(tmp, build_args(fin, "0.08", out)).status, 2);
  EXPECT_EQ(read_text(out / "build.json"), json);
}

}  // namespace
}  // namespace voussoir
