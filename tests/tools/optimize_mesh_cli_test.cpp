// `voussoir optimize-mesh`: writes the optimised mesh (same faces as the input) and its report,
// the result feeds `voussoir build`, and bad input gives one error line with status 2.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "cli_fixtures.h"
#include "test_data.h"
#include "voussoir/io/obj.h"

namespace voussoir {
namespace {

using testing::expect_bad_input;
using testing::quote;
using testing::read_text;
using testing::TempDir;

std::filesystem::path vault() {
  return testing::project_datasets_dir() / "elliptic-vault/base_mesh.obj";
}

TEST(OptimizeMeshCli, WritesTheMeshAndReportAndFeedsBuild) {
  TempDir dir("optimize_mesh_cli");
  const auto r = testing::run_cli(dir, "optimize-mesh --base-mesh " + quote(vault()) +
                                           " --ke 2 --kd 2 --out " + quote(dir / "out"));
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("E_edge"), std::string::npos);
  EXPECT_NE(r.out.find("K_F"), std::string::npos);
  const ObjData in = read_obj(vault()), out = read_obj(dir / "out/base_mesh_optimized.obj");
  EXPECT_EQ(out.mesh.faces, in.mesh.faces);
  EXPECT_EQ(out.mesh.vertices.size(), in.mesh.vertices.size());
  const auto j = nlohmann::json::parse(read_text(dir / "out/optimize_mesh.json"));
  EXPECT_EQ(j["parameters"]["K_E"], 2);
  EXPECT_EQ(j["parameters"]["lambda"].size(), 6u);
  EXPECT_LE(j["after"]["E_edge"].get<double>(), j["before"]["E_edge"].get<double>());
  EXPECT_LT(j["after"]["worst_planarity_relative"].get<double>(), 1e-3);
  EXPECT_EQ(j["energy_per_iteration"].size(),
            j["iterations"].get<std::size_t>() + j["solves"].size());
  // The optimised mesh is a valid base mesh for `voussoir build`.
  const auto b = testing::run_cli(
      dir, "build --base-mesh " + quote(dir / "out/base_mesh_optimized.obj") +
               " --thickness 0.1 --ke 2 --kd 2 --quiet --out " + quote(dir / "build"));
  EXPECT_EQ(b.status, 0) << b.err;
}

TEST(OptimizeMeshCli, BadInputIsOneErrorLine) {
  TempDir dir("optimize_mesh_cli_bad");
  expect_bad_input(
      testing::run_cli(dir, "optimize-mesh --base-mesh " + quote(vault()) + " --ke 0 --kd 1"),
      "--ke");
  expect_bad_input(testing::run_cli(dir, "optimize-mesh --base-mesh " + quote(dir / "missing.obj") +
                                             " --ke 1 --kd 1"),
                   "missing.obj");
  expect_bad_input(testing::run_cli(dir, "optimize-mesh --base-mesh " + quote(vault()) + " --ke 1"),
                   "--kd");
  expect_bad_input(testing::run_cli(dir, "optimize-mesh --base-mesh " + quote(vault()) +
                                             " --ke 1 --kd 1 --lambda 1 2 1 0 1 1"),
                   "λ4");
  testing::write_text(dir / "nonmanifold.obj",
                      "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 -1 0\nv 0 0 1\nf 1 2 3\nf 2 1 4\nf 1 2 5\n");
  expect_bad_input(testing::run_cli(dir, "optimize-mesh --base-mesh " +
                                             quote(dir / "nonmanifold.obj") + " --ke 1 --kd 1"),
                   "nonmanifold.obj");
}

}  // namespace
}  // namespace voussoir
