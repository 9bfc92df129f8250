// Block files: the same two touching boxes read from OBJ (components and groups), OFF, PLY and
// JSON give the same assembly and metrics; each kind of bad file gets an error naming it.
#include "voussoir/io/blocks.h"

#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "fixtures.h"
#include "voussoir/io/input_error.h"
#include "voussoir/metrics/metrics.h"
#include "voussoir/shell/assembly.h"

namespace voussoir {
namespace {

const std::vector<std::vector<int>> kFaces{{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4},
                                           {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};

/// The corners of the unit box at x0, index k = x + 2y + 4z.
std::vector<Vec3> corners(double x0) {
  std::vector<Vec3> v;
  for (int k = 0; k < 8; ++k) v.push_back({x0 + (k & 1), double((k >> 1) & 1), double(k >> 2)});
  return v;
}

void write(const std::filesystem::path& p, const std::string& text) { std::ofstream(p) << text; }

/// Two boxes side by side (x in [0, 1] and [1, 2]) in each format.
std::string as_obj(bool groups) {
  std::ostringstream s;
  for (double x0 : {0.0, 1.0})
    for (const Vec3& p : corners(x0)) s << "v " << p.x << ' ' << p.y << ' ' << p.z << '\n';
  for (int b = 0; b < 2; ++b) {
    if (groups) s << "o stone_" << b << '\n';
    for (const auto& f : kFaces) {
      s << 'f';
      for (int v : f) s << ' ' << v + 1 + 8 * b;
      s << '\n';
    }
  }
  return s.str();
}

std::string as_off() {
  std::ostringstream s;
  s << "OFF\n16 12 0\n";
  for (double x0 : {0.0, 1.0})
    for (const Vec3& p : corners(x0)) s << p.x << ' ' << p.y << ' ' << p.z << '\n';
  for (int b = 0; b < 2; ++b)
    for (const auto& f : kFaces) {
      s << f.size();
      for (int v : f) s << ' ' << v + 8 * b;
      s << '\n';
    }
  return s.str();
}

std::string as_ply() {
  std::ostringstream s;
  s << "ply\nformat ascii 1.0\nelement vertex 16\nproperty double x\nproperty double y\n"
       "property double z\nelement face 12\nproperty list uchar int vertex_indices\n"
       "end_header\n";
  const std::string off = as_off();
  s << off.substr(off.find('\n', 4) + 1);  // the same vertex and face lines as OFF
  return s.str();
}

std::string as_json() {
  std::ostringstream s;
  s << "{\"blocks\": [";
  for (int b = 0; b < 2; ++b) {
    s << (b ? ", " : "") << "{\"name\": \"stone " << b << "\", \"vertices\": [";
    const auto c = corners(b);
    for (int k = 0; k < 8; ++k)
      s << (k ? ", " : "") << '[' << c[k].x << ", " << c[k].y << ", " << c[k].z << ']';
    s << "], \"faces\": [";
    for (std::size_t f = 0; f < kFaces.size(); ++f) {
      s << (f ? ", " : "") << '[';
      for (std::size_t i = 0; i < 4; ++i) s << (i ? ", " : "") << kFaces[f][i];
      s << ']';
    }
    s << "]}";
  }
  s << "]}\n";
  return s.str();
}

TEST(Blocks, EveryFormatGivesTheSameAssembly) {
  testing::TempDir dir{"voussoir_blocks_test"};
  const std::vector<std::tuple<std::string, std::string, BlocksBy>> files{
      {"a.obj", as_obj(false), BlocksBy::kComponent},
      {"g.obj", as_obj(true), BlocksBy::kGroup},
      {"a.OFF", as_off(), BlocksBy::kComponent},
      {"a.ply", as_ply(), BlocksBy::kComponent},
      {"a.json", as_json(), BlocksBy::kComponent}};
  std::optional<Metrics> first;
  for (const auto& [name, text, by] : files) {
    SCOPED_TRACE(name);
    write(dir.path() / name, text);
    const Structure s = read_assembly(dir.path() / name, by);
    ASSERT_EQ(s.elements.size(), 2u);
    ASSERT_EQ(s.contacts.size(), 1u);
    EXPECT_EQ(s.contacts[0].ends[0], (Vec3{1, 0.5, 0.5}));
    const Metrics m = evaluate(s);
    EXPECT_EQ(m.mean_element_volume, 1);
    if (!first) first = m;
    EXPECT_EQ(m.errors.c_max, first->errors.c_max);
    EXPECT_EQ(m.errors.g_max, first->errors.g_max);
  }
  EXPECT_EQ(read_assembly(dir.path() / "g.obj", BlocksBy::kGroup).element_names,
            (std::vector<std::string>{"stone_0", "stone_1"}));
  EXPECT_EQ(read_assembly(dir.path() / "a.json").element_names,
            (std::vector<std::string>{"stone 0", "stone 1"}));
}

TEST(Blocks, BadFilesAreNamedWithTheProblem) {
  testing::TempDir dir{"voussoir_blocks_test"};
  auto expect_error = [&](const std::string& name, const std::string& text, BlocksBy by,
                          const std::string& message) {
    SCOPED_TRACE(name);
    write(dir.path() / name, text);
    try {
      read_blocks(dir.path() / name, by);
      ADD_FAILURE() << "expected an InputError";
    } catch (const InputError& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find(name), std::string::npos) << what;
      EXPECT_NE(what.find(message), std::string::npos) << what;
    }
  };
  expect_error("a.xyz", "1 2 3\n", BlocksBy::kComponent, "unknown format '.xyz'");
  expect_error("a.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n", BlocksBy::kComponent, "not a valid off");
  expect_error("a.json", "{\"blocks\": [", BlocksBy::kComponent, "a.json:1: not valid JSON (");
  expect_error("s.json", "{\"blocks\": [\n  {\"vertices\": [1,]}\n]}", BlocksBy::kComponent,
               "s.json:2: not valid JSON (syntax error while parsing value");
  expect_error("h.json",
               "{\"blocks\": [{\"vertices\": [[0,0,0],[1e31,0,0],[0,1,0]], \"faces\": "
               "[[0,1,2]]}]}",
               BlocksBy::kComponent,
               "block 1: vertex 1 has the coordinate 1e+31, too large for the geometry");
  expect_error("b.json", "{\"stones\": []}", BlocksBy::kComponent, "expected {\"blocks\"");
  // nlohmann::json reports a number too large for a double as out_of_range, not parse_error.
  expect_error("o.json", "{\"blocks\": [{\"vertices\": [[1e999, 0, 0]], \"faces\": []}]}",
               BlocksBy::kComponent, "not valid JSON");
  expect_error("c.json",
               "{\"blocks\": [{\"vertices\": [[0,0,0],[1,0,0],[0,1,0]], \"faces\": [[0,1,3]]}]}",
               BlocksBy::kComponent, "block 1: face index 3 is not one of its 3 vertices");
  expect_error("d.json", "{\"blocks\": [{\"vertices\": [[0,0,0],[1,0,0]], \"faces\": [[0,1]]}]}",
               BlocksBy::kComponent, "face 1 has 2 vertices");
  expect_error("e.json", "{\"blocks\": [{\"vertices\": [[0,0]], \"faces\": []}]}",
               BlocksBy::kComponent, "a vertex must be [x, y, z]");
  expect_error("n.obj", as_obj(false), BlocksBy::kGroup, "has no `o` or `g` lines");
  expect_error("n.off", as_off(), BlocksBy::kGroup, "blocks by group need an OBJ file");
  EXPECT_THROW(read_blocks(dir.path() / "missing.ply"), InputError);
}

TEST(Blocks, JsonTextParsesAsTheFileReads) {
  testing::TempDir dir{"voussoir_blocks_test"};
  write(dir.path() / "a.json", as_json());
  const BlockFile file = read_blocks(dir.path() / "a.json");
  const BlockFile text = parse_json_blocks(as_json(), "a.json");
  EXPECT_EQ(text.mesh.faces, file.mesh.faces);
  EXPECT_EQ(text.mesh.vertices, file.mesh.vertices);
  EXPECT_EQ(text.blocks, file.blocks);
  EXPECT_EQ(text.names, file.names);
  EXPECT_EQ(text.face_lines, file.face_lines);
  try {
    parse_json_blocks("{\"blocks\": [", "t.json");
    ADD_FAILURE() << "expected an InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("t.json:1: not valid JSON ("), std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace voussoir
