// `voussoir tiling`: the written OBJ, the summary line, --list, and one-line errors with exit
// status 2.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "cli_fixtures.h"
#include "voussoir/io/obj.h"
#include "voussoir/remesh/tilings.h"

namespace voussoir {
namespace {

namespace fs = std::filesystem;
using testing::expect_bad_input;
using testing::line_count;
using testing::quote;
using testing::RunResult;
using testing::TempDir;

TEST(TilingCli, WritesTheTiling) {
  TempDir tmp{"voussoir_tiling_cli_test"};
  const fs::path out = tmp / "sub" / "p.obj";
  const RunResult r = testing::run_cli(tmp, "tiling 4-8^2 --size 10,6 -o " + quote(out));
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(r.err, "");
  EXPECT_EQ(line_count(r.out), 1) << r.out;
  const ObjData d = read_obj(out, {.require_manifold = true});
  const PolyMesh expected = archimedean_tiling("4.8^2", 10, 6);
  EXPECT_EQ(d.mesh.faces, expected.faces);
  ASSERT_EQ(d.mesh.vertices.size(), expected.vertices.size());
  for (std::size_t v = 0; v < expected.vertices.size(); ++v)
    EXPECT_EQ(d.mesh.vertices[v], expected.vertices[v]);
  int squares = 0, octagons = 0;
  for (const auto& f : d.mesh.faces) (f.size() == 4 ? squares : octagons)++;
  EXPECT_EQ(r.out.rfind("4.8^2 (truncated square): ", 0), 0u) << r.out;
  EXPECT_NE(r.out.find(std::to_string(d.mesh.faces.size()) + " tiles (" + std::to_string(squares) +
                       " squares, " + std::to_string(octagons) + " octagons), " +
                       std::to_string(d.mesh.vertices.size()) + " vertices"),
            std::string::npos)
      << r.out;
}

TEST(TilingCli, ListsTheElevenTilings) {
  TempDir tmp{"voussoir_tiling_cli_test"};
  const RunResult r = testing::run_cli(tmp, "tiling --list");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(line_count(r.out), 11) << r.out;
  for (const std::string& name : archimedean_tiling_names())
    EXPECT_NE(r.out.find(name + " "), std::string::npos) << name;
  EXPECT_NE(r.out.find("snub square"), std::string::npos) << r.out;
}

TEST(TilingCli, UnknownNameIsBadInput) {
  TempDir tmp{"voussoir_tiling_cli_test"};
  const RunResult r = testing::run_cli(tmp, "tiling 6-4-3^3 --size 4,4 -o " + quote(tmp / "p.obj"));
  expect_bad_input(r, "unknown tiling '6-4-3^3'");
  EXPECT_NE(r.err.find("3^2.4.3.4"), std::string::npos) << "lists the supported names: " << r.err;
  EXPECT_FALSE(fs::exists(tmp / "p.obj"));
  expect_bad_input(testing::run_cli(tmp, "tiling --size 4,4 -o " + quote(tmp / "p.obj")),
                   "missing NAME");
}

TEST(TilingCli, BadSizeIsBadInput) {
  TempDir tmp{"voussoir_tiling_cli_test"};
  for (const char* size : {"4", "4,0", "4,-1", "x,4", "4,4,4", "nan,4", "4,inf", "''"}) {
    SCOPED_TRACE(size);
    expect_bad_input(testing::run_cli(tmp, std::string("tiling 4^4 --size ") + size + " -o " +
                                               quote(tmp / "p.obj")),
                     "--size");
  }
  expect_bad_input(testing::run_cli(tmp, "tiling 4^4 --size=-1,4 -o " + quote(tmp / "p.obj")),
                   "--size");
  expect_bad_input(testing::run_cli(tmp, "tiling 3^6 --size 5000,5000 -o " + quote(tmp / "p.obj")),
                   "2 million");
  expect_bad_input(testing::run_cli(tmp, "tiling 3^6 -o " + quote(tmp / "p.obj")), "--size");
  expect_bad_input(testing::run_cli(tmp, "tiling 3^6 --size 4,4"), "--output");
  EXPECT_FALSE(fs::exists(tmp / "p.obj"));
}

}  // namespace
}  // namespace voussoir
