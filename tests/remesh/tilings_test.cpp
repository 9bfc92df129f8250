// The 11 Archimedean tilings (unit edges, vertex configurations, counter-clockwise faces, a
// manifold disk covering the rectangle, densities) and reading tiling OBJ files (the
// authors' TilePattern files and bad ones).
#include "voussoir/remesh/tilings.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <map>
#include <numbers>
#include <set>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "cli_fixtures.h"
#include "test_data.h"
#include "voussoir/geometry/dmath.h"
#include "voussoir/io/input_error.h"
#include "voussoir/io/obj.h"
#include "voussoir/mesh/topology.h"

namespace voussoir {
namespace {

namespace fs = std::filesystem;
using testing::TempDir;
using testing::write_text;

/// The polygon sizes of a canonical name, read independently of the library: "3^2.4.3.4" →
/// {3, 3, 4, 3, 4}.
std::vector<int> configuration_of(const std::string& name) {
  std::vector<int> seq;
  std::size_t i = 0;
  while (i < name.size()) {
    std::size_t used = 0;
    const int n = std::stoi(name.substr(i), &used);
    i += used;
    int k = 1;
    if (i < name.size() && name[i] == '^') {
      k = std::stoi(name.substr(i + 1), &used);
      i += 1 + used;
    }
    seq.insert(seq.end(), k, n);
    if (i < name.size()) ++i;  // '.'
  }
  return seq;
}

/// The smallest rotation or reflection of a cyclic sequence.
std::vector<int> canonical(std::vector<int> seq) {
  std::vector<int> best = seq;
  for (int pass = 0; pass < 2; ++pass) {
    for (std::size_t r = 0; r < seq.size(); ++r) {
      std::rotate(seq.begin(), seq.begin() + 1, seq.end());
      best = std::min(best, seq);
    }
    std::reverse(seq.begin(), seq.end());
  }
  return best;
}

double signed_area(const PolyMesh& m, const std::vector<int>& f) {
  double a = 0;
  for (std::size_t k = 0; k < f.size(); ++k) {
    const Vec3 p = m.vertices[f[k]], q = m.vertices[f[(k + 1) % f.size()]];
    a += p.x * q.y - p.y * q.x;
  }
  return a / 2;
}

Vec3 centroid(const PolyMesh& m, const std::vector<int>& f) {
  Vec3 c;
  for (int v : f) c += m.vertices[v];
  return c / static_cast<double>(f.size());
}

/// Area of the regular n-gon with unit edges.
double regular_area(int n) { return n / (4 * dmath::tan(std::numbers::pi / n)); }

/// True if p is inside the counter-clockwise convex face (or on its boundary).
bool inside(const PolyMesh& m, const std::vector<int>& f, double x, double y) {
  for (std::size_t k = 0; k < f.size(); ++k) {
    const Vec3 p = m.vertices[f[k]], q = m.vertices[f[(k + 1) % f.size()]];
    if ((q.x - p.x) * (y - p.y) - (q.y - p.y) * (x - p.x) < -1e-12) return false;
  }
  return true;
}

/// For every interior vertex (no boundary edge), its canonical vertex configuration; plus
/// the number of boundary loops, checked to be simple.
struct Analysis {
  std::map<std::vector<int>, int> configurations;
  int interior_vertices = 0;
  int boundary_loops = 0;
  bool boundary_vertices_simple = true;  // each boundary vertex has exactly 2 boundary edges
  int components = 0;
  int euler = 0;
};

Analysis analyse(const PolyMesh& m) {
  const MeshTopology topo = build_topology(m);
  Analysis a;
  const auto nv = m.vertices.size();
  std::vector<std::vector<int>> boundary_next(nv);
  std::vector<int> boundary_degree(nv, 0);
  for (const MeshEdge& e : topo.edges)
    if (e.is_boundary()) {
      ++boundary_degree[e.v[0]], ++boundary_degree[e.v[1]];
      boundary_next[e.v[0]].push_back(e.v[1]);
    }
  std::vector<std::vector<int>> around(nv);
  for (std::size_t f = 0; f < m.faces.size(); ++f)
    for (int v : m.faces[f]) around[v].push_back(static_cast<int>(f));
  for (std::size_t v = 0; v < nv; ++v) {
    if (boundary_degree[v] != 0 && boundary_degree[v] != 2) a.boundary_vertices_simple = false;
    if (boundary_degree[v] != 0) continue;
    ++a.interior_vertices;
    auto fs = around[v];
    const Vec3 p = m.vertices[v];
    auto angle = [&](int f) {
      const Vec3 d = centroid(m, m.faces[f]) - p;
      return dmath::atan2(d.y, d.x);
    };
    std::sort(fs.begin(), fs.end(), [&](int x, int y) { return angle(x) < angle(y); });
    std::vector<int> sizes;
    for (int f : fs) sizes.push_back(static_cast<int>(m.faces[f].size()));
    ++a.configurations[canonical(sizes)];
  }
  // Boundary loops (each boundary vertex has one outgoing boundary edge when simple).
  std::vector<char> seen(nv, 0);
  for (std::size_t v = 0; v < nv; ++v) {
    if (boundary_next[v].size() != 1 || seen[v]) continue;
    ++a.boundary_loops;
    for (int u = static_cast<int>(v); !seen[u] && boundary_next[u].size() == 1;
         u = boundary_next[u][0])
      seen[u] = 1;
  }
  // Connected components of faces across edges.
  std::vector<int> comp(m.faces.size(), -1);
  for (std::size_t f0 = 0; f0 < m.faces.size(); ++f0) {
    if (comp[f0] >= 0) continue;
    std::vector<int> stack{static_cast<int>(f0)};
    comp[f0] = a.components++;
    while (!stack.empty()) {
      const int f = stack.back();
      stack.pop_back();
      for (int e : topo.face_edges[f])
        for (int g : topo.edges[e].face)
          if (g >= 0 && comp[g] < 0) comp[g] = comp[f0], stack.push_back(g);
    }
  }
  a.euler =
      static_cast<int>(nv) - static_cast<int>(topo.edges.size()) + static_cast<int>(m.faces.size());
  return a;
}

void expect_valid_tiling(const std::string& name, const PolyMesh& m, double w, double h) {
  SCOPED_TRACE(name + " " + std::to_string(w) + " x " + std::to_string(h));
  ASSERT_FALSE(m.faces.empty());
  const std::vector<int> config = canonical(configuration_of(name));
  std::set<int> sizes(config.begin(), config.end());
  // Unit edges, z = 0, regular counter-clockwise faces of the configuration's sizes.
  double worst_edge = 0;
  std::vector<char> used(m.vertices.size(), 0);
  for (const auto& f : m.faces) {
    EXPECT_TRUE(sizes.contains(static_cast<int>(f.size()))) << f.size() << "-gon";
    for (std::size_t k = 0; k < f.size(); ++k) {
      used[f[k]] = 1;
      worst_edge = std::max(
          worst_edge, std::abs(norm(m.vertices[f[k]] - m.vertices[f[(k + 1) % f.size()]]) - 1));
    }
    EXPECT_NEAR(signed_area(m, f), regular_area(static_cast<int>(f.size())), 1e-9)
        << "face CCW and regular";
  }
  EXPECT_LT(worst_edge, 1e-9);
  for (std::size_t v = 0; v < m.vertices.size(); ++v) {
    EXPECT_EQ(m.vertices[v].z, 0.0);
    EXPECT_TRUE(used[v]) << "unused vertex " << v;
  }
  // Welded: no two vertices at the same place.
  std::vector<std::pair<double, double>> xy;
  for (const Vec3& p : m.vertices) xy.emplace_back(p.x, p.y);
  std::sort(xy.begin(), xy.end());
  for (std::size_t i = 0; i + 1 < xy.size(); ++i)
    for (std::size_t j = i + 1; j < xy.size() && xy[j].first - xy[i].first < 0.5; ++j)
      EXPECT_GT(dmath::hypot(xy[j].first - xy[i].first, xy[j].second - xy[i].second), 0.5)
          << "unwelded vertices";
  // A manifold, consistently oriented, connected disk.
  std::set<std::pair<int, int>> directed;
  for (const auto& f : m.faces)
    for (std::size_t k = 0; k < f.size(); ++k)
      EXPECT_TRUE(directed.emplace(f[k], f[(k + 1) % f.size()]).second)
          << "edge traversed twice the same way";
  const Analysis a = analyse(m);
  EXPECT_TRUE(a.boundary_vertices_simple);
  EXPECT_EQ(a.boundary_loops, 1);
  EXPECT_EQ(a.components, 1);
  EXPECT_EQ(a.euler, 1);
  // Every interior vertex has the tiling's configuration.
  ASSERT_EQ(a.configurations.size(), 1u);
  EXPECT_EQ(a.configurations.begin()->first, config);
  // The tiles cover the rectangle, and each one overlaps it or lies next to one that does.
  const int samples = 24;
  for (int i = 0; i <= samples; ++i)
    for (int j = 0; j <= samples; ++j) {
      const double x = w * i / samples, y = h * j / samples;
      const bool covered = std::any_of(m.faces.begin(), m.faces.end(),
                                       [&](const auto& f) { return inside(m, f, x, y); });
      EXPECT_TRUE(covered) << "(" << x << ", " << y << ") not covered";
    }
  for (const auto& f : m.faces) {
    const Vec3 c = centroid(m, f);
    const double dx = std::max({0.0, -c.x, c.x - w}), dy = std::max({0.0, -c.y, c.y - h});
    EXPECT_LT(dmath::hypot(dx, dy), 2 * 3.87) << "tile far from the rectangle";
  }
}

TEST(Tilings, ElevenNamesInOrder) {
  const std::vector<std::string> expected = {"3^6",     "4^4",       "6^3",     "3^4.6",
                                             "3^3.4^2", "3^2.4.3.4", "3.4.6.4", "3.6.3.6",
                                             "3.12^2",  "4.6.12",    "4.8^2"};
  EXPECT_EQ(archimedean_tiling_names(), expected);
  const auto all = archimedean_tilings();
  ASSERT_EQ(all.size(), 11u);
  for (std::size_t i = 0; i < all.size(); ++i) {
    EXPECT_EQ(all[i].name, expected[i]);
    EXPECT_EQ(all[i].vertex_configuration, configuration_of(expected[i]));
    EXPECT_FALSE(all[i].common_name.empty());
    // Angles around a vertex add up to 360°.
    double sum = 0;
    for (int n : all[i].vertex_configuration) sum += 180.0 * (n - 2) / n;
    EXPECT_NEAR(sum, 360, 1e-12) << expected[i];
  }
}

TEST(Tilings, EveryTilingIsAValidManifoldDiskWithItsVertexConfiguration) {
  for (const std::string& name : archimedean_tiling_names())
    expect_valid_tiling(name, archimedean_tiling(name, 12, 12), 12, 12);
}

TEST(Tilings, ValidForSmallAndOddSizes) {
  for (const std::string& name : archimedean_tiling_names())
    for (const auto& [w, h] : std::vector<std::pair<double, double>>{
             {0.3, 0.2}, {1e-3, 7.5}, {5.37, 2.11}, {3.9, 11.3}}) {
      const PolyMesh m = archimedean_tiling(name, w, h);
      SCOPED_TRACE(name);
      const Analysis a = analyse(m);
      EXPECT_TRUE(a.boundary_vertices_simple);
      EXPECT_EQ(a.boundary_loops, 1);
      EXPECT_EQ(a.components, 1);
      EXPECT_EQ(a.euler, 1);
      if (w > 3 && h > 3) expect_valid_tiling(name, m, w, h);
    }
}

TEST(Tilings, SquaresAlignWithTheRectangle) {
  const PolyMesh m = archimedean_tiling("4^4", 12, 5);
  EXPECT_EQ(m.faces.size(), 60u);
  EXPECT_EQ(m.vertices.size(), 13u * 6u);
  EXPECT_EQ(archimedean_tiling("4^4", 0.5, 0.5).faces.size(), 1u);
}

/// Tiles per unit area of each polygon size, from the vertex configuration alone: a vertex
/// has count(n)/n n-gons, and the vertex density is 1 / sum over its corners of area(n)/n.
std::map<int, double> densities(const std::vector<int>& config) {
  std::map<int, double> per_vertex;
  double area_per_vertex = 0;
  for (int n : config) per_vertex[n] += 1.0 / n, area_per_vertex += regular_area(n) / n;
  for (auto& [n, d] : per_vertex) d /= area_per_vertex;
  return per_vertex;
}

/// Area of the part of a convex face inside [0, w] x [0, h] (Sutherland-Hodgman clipping).
double clipped_area(const PolyMesh& m, const std::vector<int>& f, double w, double h) {
  std::vector<std::pair<double, double>> poly;
  for (int v : f) poly.emplace_back(m.vertices[v].x, m.vertices[v].y);
  // Half-planes a x + b y <= c.
  const double planes[4][3] = {{-1, 0, 0}, {1, 0, w}, {0, -1, 0}, {0, 1, h}};
  for (const auto& pl : planes) {
    std::vector<std::pair<double, double>> out;
    for (std::size_t k = 0; k < poly.size(); ++k) {
      const auto p = poly[k], q = poly[(k + 1) % poly.size()];
      const double dp = pl[0] * p.first + pl[1] * p.second - pl[2],
                   dq = pl[0] * q.first + pl[1] * q.second - pl[2];
      if (dp <= 0) out.push_back(p);
      if ((dp < 0) != (dq < 0) && dp != 0 && dq != 0) {
        const double t = dp / (dp - dq);
        out.emplace_back(p.first + t * (q.first - p.first), p.second + t * (q.second - p.second));
      }
    }
    poly = std::move(out);
    if (poly.empty()) return 0;
  }
  double a = 0;
  for (std::size_t k = 0; k < poly.size(); ++k) {
    const auto p = poly[k], q = poly[(k + 1) % poly.size()];
    a += p.first * q.second - p.second * q.first;
  }
  return a / 2;
}

TEST(Tilings, PolygonAreaFractionsMatchTheKnownDensities) {
  const double w = 40, h = 30;
  for (const std::string& name : archimedean_tiling_names()) {
    SCOPED_TRACE(name);
    const PolyMesh m = archimedean_tiling(name, w, h);
    std::map<int, double> area;
    double total = 0;
    for (const auto& f : m.faces) {
      const double a = clipped_area(m, f, w, h);
      area[static_cast<int>(f.size())] += a;
      total += a;
    }
    EXPECT_NEAR(total, w * h, 1e-9 * w * h) << "the tiles cover the rectangle once";
    for (const auto& [n, density] : densities(configuration_of(name))) {
      const double expected = density * regular_area(n);  // fraction of the plane
      EXPECT_NEAR(area[n] / (w * h), expected, 0.015) << n << "-gons";
    }
  }
}

TEST(Tilings, AcceptsTheAuthorsAndOtherNameForms) {
  const std::vector<std::pair<std::string, std::string>> forms = {
      {"3^2-4-3-4", "3^2.4.3.4"},
      {"3^2-4-3-4_5542", "3^2.4.3.4"},
      {"3.3.4.3.4", "3^2.4.3.4"},
      {"4.3.4.3.3", "3^2.4.3.4"},
      {"4-8^2", "4.8^2"},
      {"4-8^2_15006", "4.8^2"},
      {"8.4.8", "4.8^2"},
      {"3^3-4^2_10086", "3^3.4^2"},
      {"4^4_7200", "4^4"},
      {"3^6_11100", "3^6"},
      {"6^3_18644", "6^3"},
      {"3^6-6^2_11844", "3.6.3.6"},
      {"6-4-3", "3.4.6.4"},
      {"3.4.4.6", ""},
      {"12^2.3", "3.12^2"},
      {"6.3.3.3.3", "3^4.6"},
      {"Snub-Square", "3^2.4.3.4"},
      {"truncated_trihexagonal", "4.6.12"},
      {"snub trihexagonal", "3^4.6"},
      {"(3.6)^2", "3.6.3.6"},
      {" 4.6.12 ", "4.6.12"}};
  for (const auto& [form, name] : forms) {
    SCOPED_TRACE(form);
    if (name.empty())
      EXPECT_THROW(find_archimedean_tiling(form), std::invalid_argument);
    else
      EXPECT_EQ(find_archimedean_tiling(form).name, name);
  }
}

TEST(Tilings, UnknownNamesListTheSupportedOnes) {
  for (const char* bad : {"12-3^3-4", "6-4-3^3", "6-4-3^4-6", "Pattern2D_Rhombus", "", "5^3", "3^",
                          "3..4", "penrose"}) {
    SCOPED_TRACE(bad);
    try {
      archimedean_tiling(bad, 10, 10);
      ADD_FAILURE() << "no exception";
    } catch (const std::invalid_argument& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find("unknown tiling '" + std::string(bad) + "'"), std::string::npos) << what;
      for (const std::string& name : archimedean_tiling_names())
        EXPECT_NE(what.find(name), std::string::npos) << what;
    }
  }
}

TEST(Tilings, BadSizesThrow) {
  const double inf = std::numeric_limits<double>::infinity();
  for (const auto& [w, h] : std::vector<std::pair<double, double>>{
           {0, 1}, {1, -1}, {std::nan(""), 1}, {1, inf}, {-inf, 1}})
    EXPECT_THROW(archimedean_tiling("4^4", w, h), std::invalid_argument) << w << " x " << h;
  try {
    archimedean_tiling("3^6", 2000, 2000);
    ADD_FAILURE() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("2 million"), std::string::npos) << e.what();
  }
  EXPECT_THROW(archimedean_tiling("4.8^2", 1e300, 1e300), std::invalid_argument);
}

TEST(Tilings, Deterministic) {
  const PolyMesh a = archimedean_tiling("3^4.6", 9, 7), b = archimedean_tiling("3^4.6", 9, 7);
  EXPECT_EQ(a.faces, b.faces);
  ASSERT_EQ(a.vertices.size(), b.vertices.size());
  for (std::size_t v = 0; v < a.vertices.size(); ++v) EXPECT_EQ(a.vertices[v], b.vertices[v]);
}

// --- read_tiling ------------------------------------------------------------------------------

TEST(ReadTiling, GeneratedTilingsReadBack) {
  TempDir tmp{"voussoir_tilings_test"};
  const PolyMesh m = archimedean_tiling("3.4.6.4", 8, 6);
  write_obj(tmp / "t.obj", m);
  const PolyMesh r = read_tiling(tmp / "t.obj");
  EXPECT_EQ(r.faces, m.faces);
  ASSERT_EQ(r.vertices.size(), m.vertices.size());
  for (std::size_t v = 0; v < m.vertices.size(); ++v) EXPECT_EQ(r.vertices[v], m.vertices[v]);
}

TEST(ReadTiling, OrientsFacesCounterClockwiseAndDropsUnusedVertices) {
  TempDir tmp{"voussoir_tilings_test"};
  // Two unit squares, the second clockwise, an unused vertex, z within tolerance.
  write_text(tmp / "cw.obj",
             "v 0 0 0\nv 1 0 0\nv 1 1 1e-9\nv 0 1 0\nv 2 0 0\nv 2 1 0\nv 5 5 0\n"
             "f 1 2 3 4\nf 2 3 6 5\n");
  const PolyMesh m = read_tiling(tmp / "cw.obj");
  ASSERT_EQ(m.faces.size(), 2u);
  EXPECT_EQ(m.vertices.size(), 6u);
  EXPECT_EQ(m.faces[1], (std::vector<int>{1, 4, 5, 2}));
  for (const auto& f : m.faces) EXPECT_GT(signed_area(m, f), 0);
  for (const Vec3& p : m.vertices) EXPECT_EQ(p.z, 0.0);
}

TEST(ReadTiling, TextParsesAsTheFileReads) {
  TempDir tmp{"voussoir_tilings_test"};
  const std::string text = format_obj(archimedean_tiling("3.6.3.6", 5, 4));
  write_text(tmp / "t.obj", text);
  const PolyMesh file = read_tiling(tmp / "t.obj");
  const PolyMesh parsed = parse_tiling(text, "t.obj");
  EXPECT_EQ(parsed.faces, file.faces);
  EXPECT_EQ(parsed.vertices, file.vertices);
  EXPECT_THROW(parse_tiling("v 0 0 0\nv 1 0 0\nv 2 0 0\nf 1 2 3\n", "t.obj"), InputError);
}

/// read_tiling throws InputError naming the file and holding `fragment`.
void expect_rejected(const TempDir& tmp, const std::string& file, const std::string& text,
                     const std::string& fragment) {
  SCOPED_TRACE(file);
  write_text(tmp / file, text);
  try {
    read_tiling(tmp / file);
    ADD_FAILURE() << "no exception";
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(file), std::string::npos) << what;
    EXPECT_NE(what.find(fragment), std::string::npos) << what;
  }
}

TEST(ReadTiling, RejectsBadTilings) {
  TempDir tmp{"voussoir_tilings_test"};
  const std::string squares = "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 2 0 0\nv 2 1 0\n";
  expect_rejected(tmp, "lifted.obj", "v 0 0 1\nv 1 0 1\nv 1 1 1\nv 0 1 1\nf 1 2 3 4\n",
                  "not in the xy plane");
  expect_rejected(
      tmp, "bent.obj",
      "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 2 0 0.3\nv 2 1 0.3\nf 1 2 3 4\nf 2 5 6 3\n",
      ":5: vertex 5 is not in the xy plane");
  expect_rejected(tmp, "xz.obj", "v 0 0 0\nv 1 0 0\nv 1 0 1\nv 0 0 1\nf 1 2 3 4\n",
                  "not in the xy plane");
  // Three triangles on one edge (non-manifold edge).
  expect_rejected(tmp, "fin.obj",
                  "v 0 0 0\nv 1 0 0\nv 0.5 1 0\nv 0.5 -1 0\nv 0.5 2 0\nf 1 2 3\nf 2 1 4\nf 1 2 5\n",
                  "non-manifold edge");
  // Two triangles meeting at a vertex only.
  expect_rejected(tmp, "bowtie.obj",
                  "v 0 0 0\nv 1 0 0\nv 0 1 0\nv -1 0 0\nv 0 -1 0\nf 1 2 3\nf 1 4 5\n",
                  "non-manifold vertex 1");
  // Two squares on the same side of their shared edge.
  expect_rejected(tmp, "folded.obj", squares + "v 0.5 0 0\nv 0.5 1 0\nf 1 2 3 4\nf 7 2 3 8\n",
                  "overlap");
  // Six triangles of 120° each winding twice around vertex 1 (a closed fan of 720°).
  expect_rejected(tmp, "wound.obj",
                  "v 0 0 0\nv 1 0 0\nv -0.5 0.866 0\nv -0.5 -0.866 0\nv 1.5 0 0\nv -0.75 1.3 0\nv "
                  "-0.75 -1.3 0\n"
                  "f 1 2 3\nf 1 3 4\nf 1 4 5\nf 1 5 6\nf 1 6 7\nf 1 7 2\n",
                  "faces overlap around vertex 1");
  expect_rejected(tmp, "degenerate.obj", "v 0 0 0\nv 1 0 0\nv 2 0 0\nv 0 1 0\nf 1 2 3\nf 1 2 4\n",
                  "zero area");
  // An L-shaped hexagon: not convex, named with its reflex corner.
  expect_rejected(tmp, "ell.obj",
                  "v 0 0 0\nv 2 0 0\nv 2 1 0\nv 1 1 0\nv 1 2 0\nv 0 2 0\nf 1 2 3 4 5 6\n",
                  ":7: face 1 is not convex: it turns clockwise at its corner 4 (vertex 4)");
  // Two squares overlapping away from any shared edge or vertex.
  expect_rejected(tmp, "stacked.obj",
                  "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 0.5 0.5 0\nv 1.5 0.5 0\nv 1.5 1.5 0\n"
                  "v 0.5 1.5 0\nf 1 2 3 4\nf 5 6 7 8\n",
                  ":10: faces 1 (line 9) and 2 overlap (by 0.25 of the smaller one's area)");
  expect_rejected(tmp, "empty.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\n", "no faces");
  expect_rejected(tmp, "missing.obj", "", "empty file");
}

TEST(ReadTiling, AuthorsTilePatterns) {
  VOUSSOIR_REQUIRE_UPSTREAM_DATA(data);
  const fs::path dir = data / "TilePattern";
  // File stem → the Archimedean tiling it names ("" = not one of the 11).
  const std::map<std::string, std::string> files = {
      {"12-3^3-4", ""},  // 2-uniform: 3.4.3.12 and 3.12.12 vertices
      {"3^2-4-3-4_5542", "3^2.4.3.4"},
      {"3^3-4^2_10086", "3^3.4^2"},
      {"3^6-6^2_11844", "3.6.3.6"},  // the name reads 3^6 + 6^2, the file is trihexagonal
      {"3^6_11100", "3^6"},
      {"4-8^2_15006", "4.8^2"},
      {"4^4_7200", "4^4"},
      {"6-4-3", "3.4.6.4"},
      {"6-4-3^3", ""},    // 2-uniform: 3.4.6.4 and 3^2.4.3.4 vertices
      {"6-4-3^4-6", ""},  // 2-uniform: 3.4.6.4 and 3.4^2.6 vertices
      {"6^3_18644", "6^3"},
      {"Pattern2D_Square+Hexagon+Dodecagon", ""},  // 4.6.12, edge length 0.4
  };
  for (const auto& [stem, name] : files) {
    SCOPED_TRACE(stem);
    const fs::path file = dir / (stem + ".obj");
    ASSERT_TRUE(fs::is_regular_file(file)) << file;
    const PolyMesh m = read_tiling(file);
    EXPECT_EQ(m.faces.size(), read_obj(file).mesh.faces.size());
    for (const auto& f : m.faces) ASSERT_GT(signed_area(m, f), 0);
    if (name.empty()) {
      EXPECT_THROW(find_archimedean_tiling(stem), std::invalid_argument);
      continue;
    }
    EXPECT_EQ(find_archimedean_tiling(stem).name, name);
    const Analysis a = analyse(m);
    EXPECT_EQ(a.components, 1);
    ASSERT_EQ(a.configurations.size(), 1u);
    EXPECT_EQ(a.configurations.begin()->first, canonical(configuration_of(name)));
  }
}

}  // namespace
}  // namespace voussoir

namespace voussoir {
namespace {

/// An L tromino of unit squares: (0,0), (1,0) and (0,1), with welded vertices.
PolyMesh l_tromino() {
  PolyMesh m;
  m.vertices = {{0, 0, 0}, {1, 0, 0}, {2, 0, 0}, {0, 1, 0},
                {1, 1, 0}, {2, 1, 0}, {0, 2, 0}, {1, 2, 0}};
  m.faces = {{0, 1, 4, 3}, {1, 2, 5, 4}, {3, 4, 7, 6}};
  return m;
}

TEST(RepeatTiling, RectangularCellsAreDetectedAndRepeated) {
  const PolyMesh cell = testing::rect_grid(2, 3);  // unit squares on [0, 2] x [0, 3]
  const auto p = rectangular_periods(cell);
  ASSERT_TRUE(p);
  EXPECT_EQ(p->t1, (std::array<double, 2>{2, 0}));
  EXPECT_EQ(p->t2, (std::array<double, 2>{0, 3}));
  const PolyMesh big = repeat_tiling(cell, *p, {-5, 5, -5, 5}, "cell.obj");
  // Every unit square of the box and around it, once: a unit grid welded into one mesh.
  EXPECT_EQ(big.faces.size() % 6, 0u);
  EXPECT_EQ(big.vertices.size() + big.faces.size(),
            static_cast<std::size_t>(build_topology(big).edges.size()) + 1);  // a disk
  // A cell that does not fill its bounding box has no rectangular periods.
  EXPECT_FALSE(rectangular_periods(l_tromino()));
}

TEST(RepeatTiling, GivenTranslationsTileOrAreAClearError) {
  // The L tromino tiles the plane by (1, 1) and (2, -1) (a lattice of index 3).
  const PolyMesh big = repeat_tiling(l_tromino(), {{1, 1}, {2, -1}}, {0, 6, 0, 6}, "l.obj");
  EXPECT_EQ(big.faces.size() % 3, 0u);
  EXPECT_EQ(big.vertices.size() + big.faces.size(),
            static_cast<std::size_t>(build_topology(big).edges.size()) + 1);  // a disk
  try {
    repeat_tiling(l_tromino(), {{1, 0}, {0, 1}}, {0, 3, 0, 3}, "l.obj");
    ADD_FAILURE() << "overlapping copies were accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("does not tile the plane with these translations"),
              std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace voussoir
