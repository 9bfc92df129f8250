// `voussoir surface`: writes the named surface with its parameters, lists the surfaces, and
// turns bad names and parameters into one error line with status 2.
#include <gtest/gtest.h>

#include "cli_fixtures.h"
#include "voussoir/io/obj.h"
#include "voussoir/remesh/surfaces.h"

namespace voussoir {
namespace {

using testing::expect_bad_input;
using testing::quote;
using testing::read_text;
using testing::run_cli;
using testing::TempDir;

TEST(SurfaceCli, WritesTheSurfaceWithItsParameters) {
  TempDir dir("surface_cli");
  const auto r = run_cli(
      dir, "surface dome --radius 3 --cap-angle 45 --resolution 6 -o " + quote(dir / "dome.obj"));
  ASSERT_EQ(r.status, 0) << r.err;
  const PolyMesh expected = dome_surface(3, 45, 6);
  const ObjData obj = read_obj(dir / "dome.obj");
  EXPECT_EQ(obj.mesh.vertices, expected.vertices);  // OBJ writing is lossless
  EXPECT_EQ(obj.mesh.faces, expected.faces);
  EXPECT_NE(read_text(dir / "dome.obj")
                .find("# voussoir surface dome --radius 3 --cap-angle 45 --resolution 6"),
            std::string::npos);
  EXPECT_NE(r.out.find("dome: " + std::to_string(expected.vertices.size()) + " vertices, " +
                       std::to_string(expected.faces.size()) + " triangles"),
            std::string::npos)
      << r.out;
  // Defaults for what is not given.
  const auto v =
      run_cli(dir, "surface barrel-vault --resolution 8 --output " + quote(dir / "vault.obj"));
  ASSERT_EQ(v.status, 0) << v.err;
  EXPECT_EQ(read_obj(dir / "vault.obj").mesh.vertices, barrel_vault_surface(5, 10, 8).vertices);
}

TEST(SurfaceCli, ListsTheSurfaces) {
  TempDir dir("surface_cli_list");
  const auto r = run_cli(dir, "surface --list");
  ASSERT_EQ(r.status, 0) << r.err;
  for (const SurfaceKind& kind : surface_kinds())
    EXPECT_NE(r.out.find(kind.name), std::string::npos) << kind.name;
  EXPECT_NE(r.out.find("--cap-angle"), std::string::npos);
  const auto h = run_cli(dir, "surface --help");
  EXPECT_EQ(h.status, 0);
  EXPECT_NE(h.out.find("monkey-saddle"), std::string::npos);
}

TEST(SurfaceCli, BadNamesAndParametersAreOneErrorLine) {
  TempDir dir("surface_cli_bad");
  const std::string out = " -o " + quote(dir / "s.obj");
  expect_bad_input(run_cli(dir, "surface cone" + out),
                   "unknown surface 'cone' (known: dome, disk, barrel-vault");
  expect_bad_input(
      run_cli(dir, "surface dome --length 3" + out),
      "--length: surface 'dome' has no such parameter (its parameters: --radius, --cap-angle, "
      "--resolution)");
  expect_bad_input(run_cli(dir, "surface dome --radius abc" + out),
                   "--radius: 'abc' is not a number");
  expect_bad_input(run_cli(dir, "surface dome --cap-angle 200" + out),
                   "cap-angle must be in (0, 180) degrees");
  expect_bad_input(run_cli(dir, "surface dome --resolution 2.5" + out),
                   "resolution must be an integer");
  expect_bad_input(run_cli(dir, "surface hypar --size -1" + out), "size must be a positive number");
  expect_bad_input(run_cli(dir, "surface dome"), "--output");
  expect_bad_input(run_cli(dir, "surface" + out), "missing NAME");
  expect_bad_input(run_cli(dir, "surface dome --bogus 1" + out), "--bogus");
  EXPECT_FALSE(std::filesystem::exists(dir / "s.obj"));
}

}  // namespace
}  // namespace voussoir
