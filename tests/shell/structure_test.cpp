// Reading shell structures: matching elements to base faces (in any file order), caps, side
// faces, contacts, merging of coplanar pieces, and the input errors.
#include "voussoir/shell/structure.h"
#include "voussoir/metrics/metrics.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <numeric>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "fixtures.h"
#include "metrics_compare.h"
#include "test_data.h"
#include "voussoir/io/input_error.h"
#include "voussoir/mesh/polygon.h"

namespace voussoir {
namespace {

namespace fs = std::filesystem;
using testing::add_box;
using testing::add_hexahedron;
using testing::box_corners;
using testing::grid;
using testing::kBoxFaces;
using testing::TempDir;
using testing::two_squares;

// --- checks on structures ------------------------------------------------------------

Vec3 centroid_of(const ConvexPolytope& p) {
  std::vector<Vec3> pts;
  for (std::size_t i = 0; i < p.vertex_count(); ++i) pts.push_back(p.vertex(i));
  return vertex_centroid(pts);
}

Vec3 base_centroid(const PolyMesh& b, int f) {
  std::vector<Vec3> pts;
  for (int v : b.faces[f]) pts.push_back(b.vertices[v]);
  return vertex_centroid(pts);
}

bool near(Vec3 a, Vec3 b, double tol = 1e-12) { return norm(a - b) <= tol; }

/// Runs make_structure and returns the InputError it throws (fails the test otherwise).
InputError make_error(const PolyMesh& s, const PolyMesh& b,
                      const StructureReadOptions& options = {}) {
  try {
    make_structure(s, b, "s.obj", "b.obj", {}, options);
  } catch (const InputError& e) {
    return e;
  } catch (const std::exception& e) {
    ADD_FAILURE() << "threw something other than InputError: " << e.what();
    return InputError("", 0, "");
  }
  ADD_FAILURE() << "make_structure did not throw";
  return InputError("", 0, "");
}

#define EXPECT_CONTAINS(text, fragment)                          \
  EXPECT_NE(std::string(text).find(fragment), std::string::npos) \
      << "'" << (text) << "' lacks '" << (fragment) << "'"

/// Checks caps and side faces of element `e` over base face `f` of `b`, boxes z in [0, 1].
void expect_caps_and_sides(const Structure& s, int f) {
  const Element& e = s.elements[f];
  SCOPED_TRACE("element over base face " + std::to_string(f));
  ASSERT_GE(e.top, 0);
  ASSERT_GE(e.bottom, 0);
  for (const Vec3& p : e.faces[e.top].loop) EXPECT_EQ(p.z, 1.0);
  for (const Vec3& p : e.faces[e.bottom].loop) EXPECT_EQ(p.z, 0.0);
  EXPECT_TRUE(near(newell_normal(e.faces[e.top].loop), {0, 0, 1}));
  EXPECT_TRUE(near(newell_normal(e.faces[e.bottom].loop), {0, 0, -1}));
  const auto& face = s.base_mesh.faces[f];
  ASSERT_EQ(e.side_of_edge.size(), face.size());
  const Vec3 c = base_centroid(s.base_mesh, f);
  std::set<int> distinct;
  for (std::size_t k = 0; k < face.size(); ++k) {
    const Vec3 a = s.base_mesh.vertices[face[k]],
               b = s.base_mesh.vertices[face[(k + 1) % face.size()]];
    // Outward direction of side k in the base plane.
    Vec3 out = normalized(cross(b - a, {0, 0, 1}));
    if (dot(out, 0.5 * (a + b) - c) < 0) out = -out;
    const int g = e.side_of_edge[k];
    ASSERT_GE(g, 0);
    ASSERT_LT(g, static_cast<int>(e.faces.size()));
    distinct.insert(g);
    EXPECT_TRUE(near(newell_normal(e.faces[g].loop), out)) << "side " << k;
    // The face lies in the vertical plane through the side.
    for (const Vec3& p : e.faces[g].loop) EXPECT_EQ(dot(p - a, out), 0.0) << "side " << k;
  }
  EXPECT_EQ(distinct.size(), face.size());
  EXPECT_EQ(distinct.count(e.top), 0u);
  EXPECT_EQ(distinct.count(e.bottom), 0u);
}

/// Every face loop of every element points away from the element's centre.
void expect_outward_faces(const Structure& s) {
  for (std::size_t i = 0; i < s.elements.size(); ++i) {
    const Vec3 c = centroid_of(s.elements[i].body);
    for (const ElementFace& f : s.elements[i].faces)
      EXPECT_GT(dot(vector_area2(f.loop), vertex_centroid(f.loop) - c), 0) << "element " << i;
  }
}

// --- matching, caps, sides, contacts ----------------------------------------------------

TEST(StructureRead, TwoCubesInFileOrder) {
  PolyMesh m;
  add_box(m, {0, 0, 0}, {1, 1, 1});
  add_box(m, {1, 0, 0}, {2, 1, 1}, 0b101010);  // three faces inward
  const Structure s = make_structure(m, two_squares(), "s.obj", "b.obj");
  ASSERT_EQ(s.elements.size(), 2u);
  EXPECT_EQ(s.source_component, (std::vector<int>{0, 1}));
  EXPECT_EQ(s.base_edge_count, 7);
  EXPECT_EQ(s.base_mesh.faces, two_squares().faces);
  for (int f = 0; f < 2; ++f) {
    EXPECT_EQ(s.elements[f].faces.size(), 6u);
    EXPECT_EQ(s.elements[f].body.vertex_count(), 8u);
    EXPECT_TRUE(near(centroid_of(s.elements[f].body), {0.5 + f, 0.5, 0.5}));
    expect_caps_and_sides(s, f);
  }
  expect_outward_faces(s);

  ASSERT_EQ(s.contacts.size(), 1u);
  const Contact& c = s.contacts[0];
  EXPECT_EQ(c.base_edge, 1);  // edge 2-3 (1-based), the second side of base face 1
  EXPECT_EQ(c.element, (std::array<int, 2>{0, 1}));
  // Base face 0 traverses the shared edge as its side 1, base face 1 as its side 3.
  EXPECT_EQ(c.face[0], s.elements[0].side_of_edge[1]);
  EXPECT_EQ(c.face[1], s.elements[1].side_of_edge[3]);
  EXPECT_EQ(c.ends[0], (Vec3{1, 0, .5}));
  EXPECT_EQ(c.ends[1], (Vec3{1, 1, .5}));
  for (int side = 0; side < 2; ++side)
    for (const Vec3& p : s.elements[c.element[side]].faces[c.face[side]].loop) EXPECT_EQ(p.x, 1.0);
  EXPECT_TRUE(near(newell_normal(s.elements[0].faces[c.face[0]].loop), {1, 0, 0}));
  EXPECT_TRUE(near(newell_normal(s.elements[1].faces[c.face[1]].loop), {-1, 0, 0}));
}

TEST(StructureRead, TwoCubesInReverseFileOrder) {
  PolyMesh m;
  add_box(m, {1, 0, 0}, {2, 1, 1}, 0b000111);
  add_box(m, {0, 0, 0}, {1, 1, 1}, 0b111000);
  const Structure s = make_structure(m, two_squares(), "s.obj", "b.obj");
  ASSERT_EQ(s.elements.size(), 2u);
  EXPECT_EQ(s.source_component, (std::vector<int>{1, 0}));
  EXPECT_TRUE(near(centroid_of(s.elements[0].body), {0.5, 0.5, 0.5}));
  EXPECT_TRUE(near(centroid_of(s.elements[1].body), {1.5, 0.5, 0.5}));
  for (int f = 0; f < 2; ++f) expect_caps_and_sides(s, f);
  expect_outward_faces(s);
  ASSERT_EQ(s.contacts.size(), 1u);
  EXPECT_EQ(s.contacts[0].element, (std::array<int, 2>{0, 1}));
  EXPECT_TRUE(near(newell_normal(s.elements[0].faces[s.contacts[0].face[0]].loop), {1, 0, 0}));
  EXPECT_TRUE(near(newell_normal(s.elements[1].faces[s.contacts[0].face[1]].loop), {-1, 0, 0}));
}

/// The 3 x 3 grid with its 9 boxes written in the order `perm` (component c is the box over
/// base face perm[c]), with mixed face orientations.
PolyMesh shuffled_grid_boxes(const std::vector<int>& perm) {
  PolyMesh m;
  for (std::size_t c = 0; c < perm.size(); ++c) {
    const int f = perm[c], i = f % 3, j = f / 3;
    add_box(m, {double(i), double(j), 0}, {i + 1.0, j + 1.0, 1}, (37u * (c + 1)) & 63u);
  }
  return m;
}

TEST(StructureRead, GridElementsMatchedRegardlessOfFileOrder) {
  const std::vector<std::vector<int>> orders = {{0, 1, 2, 3, 4, 5, 6, 7, 8},
                                                {8, 7, 6, 5, 4, 3, 2, 1, 0},
                                                {4, 0, 8, 2, 6, 1, 7, 3, 5},
                                                {3, 6, 1, 8, 0, 5, 2, 7, 4}};
  const PolyMesh base = grid(3);
  for (const auto& perm : orders) {
    SCOPED_TRACE(::testing::PrintToString(perm));
    const Structure s = make_structure(shuffled_grid_boxes(perm), base, "s.obj", "b.obj");
    ASSERT_EQ(s.elements.size(), 9u);
    ASSERT_EQ(s.source_component.size(), 9u);
    for (int f = 0; f < 9; ++f) {
      // elements[f] is the box over base face f, and came from the component that holds it.
      EXPECT_TRUE(near(centroid_of(s.elements[f].body), base_centroid(base, f))) << f;
      EXPECT_EQ(perm[s.source_component[f]], f);
      expect_caps_and_sides(s, f);
    }
    expect_outward_faces(s);
  }
}

TEST(StructureRead, GridContactsOnePerInteriorEdge) {
  const PolyMesh base = grid(3);
  const Structure s =
      make_structure(shuffled_grid_boxes({2, 5, 8, 1, 4, 7, 0, 3, 6}), base, "s.obj", "b.obj");
  EXPECT_EQ(s.base_edge_count, 24);
  ASSERT_EQ(s.contacts.size(), 12u);
  std::set<int> edges;
  std::set<std::pair<int, int>> pairs;
  for (const Contact& c : s.contacts) {
    edges.insert(c.base_edge);
    EXPECT_GE(c.base_edge, 0);
    EXPECT_LT(c.base_edge, 24);
    pairs.insert({std::min(c.element[0], c.element[1]), std::max(c.element[0], c.element[1])});
    const Vec3 c0 = base_centroid(base, c.element[0]), c1 = base_centroid(base, c.element[1]);
    // Neighbours in the grid.
    EXPECT_EQ(norm(c1 - c0), 1.0);
    // The facing faces: element 0's face points at element 1 and the other way round, and
    // both lie in the plane between them, which holds the base edge.
    const Vec3 dir = c1 - c0;
    const auto& f0 = s.elements[c.element[0]].faces[c.face[0]].loop;
    const auto& f1 = s.elements[c.element[1]].faces[c.face[1]].loop;
    EXPECT_TRUE(near(newell_normal(f0), dir));
    EXPECT_TRUE(near(newell_normal(f1), -dir));
    const Vec3 mid = 0.5 * (c0 + c1);
    for (const Vec3& p : f0) EXPECT_EQ(dot(p - mid, dir), 0.0);
    for (const Vec3& p : f1) EXPECT_EQ(dot(p - mid, dir), 0.0);
    for (const Vec3& p : c.ends) EXPECT_EQ(dot(p - mid, dir), 0.0);
    EXPECT_EQ(c.ends[0].z, 0.5);
    EXPECT_EQ(norm(c.ends[1] - c.ends[0]), 1.0);
    // The facing faces are the ones picked for the base edge's sides.
    const auto& fa = base.faces[c.element[0]];
    int side = -1;
    for (std::size_t k = 0; k < fa.size(); ++k)
      if (base.vertices[fa[k]] == c.ends[0] && base.vertices[fa[(k + 1) % fa.size()]] == c.ends[1])
        side = static_cast<int>(k);
    ASSERT_GE(side, 0) << "ends are not a side of element[0]'s base face, traversed forward";
    EXPECT_EQ(c.face[0], s.elements[c.element[0]].side_of_edge[side]);
  }
  EXPECT_EQ(edges.size(), 12u);
  EXPECT_EQ(pairs.size(), 12u);
}

TEST(StructureRead, CoplanarTrianglesMergedIntoOneFace) {
  // Element 1: its top and its contact face (x = 1) each split into two triangles, one of
  // them written inward; element 2: the bottom split along the other diagonal.
  PolyMesh m;
  const auto p = box_corners({0, 0, 0}, {1, 1, 1});
  for (const Vec3& v : p) m.vertices.push_back(v);
  m.faces = {{0, 2, 3, 1}, {4, 5, 7},    {6, 7, 4} /* inward */,
             {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 4, 6, 2},
             {1, 3, 7},    {1, 7, 5}};
  const auto q = box_corners({1, 0, 0}, {2, 1, 1});
  for (const Vec3& v : q) m.vertices.push_back(v);
  for (const std::vector<int>& f : std::vector<std::vector<int>>{{0, 2, 3},
                                                                 {0, 3, 1},
                                                                 {4, 5, 7, 6},
                                                                 {0, 1, 5, 4},
                                                                 {2, 6, 7, 3},
                                                                 {0, 4, 6, 2},
                                                                 {1, 3, 7, 5}}) {
    std::vector<int> g;
    for (int v : f) g.push_back(v + 8);
    m.faces.push_back(g);
  }
  const Structure s = make_structure(m, two_squares(), "s.obj", "b.obj");
  for (int f = 0; f < 2; ++f) {
    SCOPED_TRACE(f);
    EXPECT_EQ(s.elements[f].faces.size(), 6u);
    for (const ElementFace& face : s.elements[f].faces) EXPECT_EQ(face.loop.size(), 4u);
    expect_caps_and_sides(s, f);
  }
  expect_outward_faces(s);
  ASSERT_EQ(s.contacts.size(), 1u);
  const auto& contact_face = s.elements[0].faces[s.contacts[0].face[0]].loop;
  EXPECT_EQ(contact_face.size(), 4u);
  EXPECT_DOUBLE_EQ(norm(vector_area2(contact_face)), 2.0);
}

// --- errors -----------------------------------------------------------------------------

TEST(StructureReadErrors, ElementCountDiffersFromBaseFaceCount) {
  PolyMesh m;
  add_box(m, {0, 0, 0}, {1, 1, 1});
  const InputError e = make_error(m, two_squares());
  EXPECT_EQ(e.file(), "s.obj");
  EXPECT_CONTAINS(e.problem(), "1 elements");
  EXPECT_CONTAINS(e.problem(), "2 faces");
  EXPECT_CONTAINS(e.problem(), "b.obj");

  add_box(m, {1, 0, 0}, {2, 1, 1});
  add_box(m, {2, 0, 0}, {3, 1, 1});
  const InputError e3 = make_error(m, two_squares());
  EXPECT_CONTAINS(e3.problem(), "3 elements");
}

TEST(StructureReadErrors, ElementFarFromItsBaseFace) {
  // One base face, one element moved far away: the nearest element does not contain the
  // base face's centroid.
  PolyMesh b;
  b.vertices = {{0, 0, .5}, {1, 0, .5}, {1, 1, .5}, {0, 1, .5}};
  b.faces = {{0, 1, 2, 3}};
  PolyMesh m;
  add_box(m, {10, 0, 0}, {11, 1, 1});
  const InputError e = make_error(m, b);
  EXPECT_EQ(e.file(), "s.obj");
  EXPECT_CONTAINS(e.problem(), "cannot match element 1");
  EXPECT_CONTAINS(e.problem(), "outside");

  // Two base faces: the second element lifted by 0.75 is still nearest to its base face
  // but no longer contains its centroid.
  PolyMesh m2;
  add_box(m2, {0, 0, 0}, {1, 1, 1});
  add_box(m2, {1, 0, 0.75}, {2, 1, 1.75});
  const InputError e2 = make_error(m2, two_squares());
  EXPECT_CONTAINS(e2.problem(), "cannot match element 2");
  EXPECT_CONTAINS(e2.problem(), "base face 2");
}

TEST(StructureReadErrors, TwoBaseFacesNearestToOneElement) {
  PolyMesh m;
  add_box(m, {0, 0, 0}, {1, 1, 1});
  add_box(m, {10, 0, 0}, {11, 1, 1});  // far away: both base centroids are nearest element 1
  const InputError e = make_error(m, two_squares());
  EXPECT_EQ(e.file(), "s.obj");
  EXPECT_CONTAINS(e.problem(), "cannot match elements to base faces");
  EXPECT_CONTAINS(e.problem(), "base faces 1 and 2");
  EXPECT_CONTAINS(e.problem(), "both nearest to element 1");
}

TEST(StructureReadErrors, ElementFarFromConvex) {
  // Element 2's top is a fan of four triangles around its centre, pushed 20% (0.2) inside.
  PolyMesh m;
  add_box(m, {0, 0, 0}, {1, 1, 1});
  const auto p = box_corners({1, 0, 0}, {2, 1, 1});
  const int o = static_cast<int>(m.vertices.size());
  for (const Vec3& v : p) m.vertices.push_back(v);
  m.vertices.push_back({1.5, 0.5, 0.8});
  const int c = o + 8;
  for (int f : {0, 2, 3, 4, 5}) {
    std::vector<int> g;
    for (int v : kBoxFaces[f]) g.push_back(o + v);
    m.faces.push_back(g);
  }
  const auto& top = kBoxFaces[1];
  for (int k = 0; k < 4; ++k) m.faces.push_back({o + top[k], o + top[(k + 1) % 4], c});
  // Read as convex elements only, it is refused with the deviation; by default it is the solid
  // its faces bound.
  StructureReadOptions convex;
  convex.elements = ElementReading::kConvex;
  const InputError e = make_error(m, two_squares(), convex);
  EXPECT_EQ(e.file(), "s.obj");
  EXPECT_CONTAINS(e.problem(), "element 2 is not convex");
  EXPECT_CONTAINS(e.problem(), "vertex 17");  // 1-based index of the pushed vertex
  EXPECT_CONTAINS(e.problem(), "lies 0.2 inside");
  // 0.2 of a diameter of sqrt(3): 11.5%.
  EXPECT_CONTAINS(e.problem(), "11.5%");

  EXPECT_FALSE(make_structure(m, two_squares(), "s.obj", "b.obj").elements[1].pieces.empty());
  // Without one of its sides it bounds nothing: refused, saying why.
  PolyMesh open = m;
  open.faces.erase(open.faces.begin() + 8);
  const InputError unclosed = make_error(open, two_squares());
  EXPECT_CONTAINS(unclosed.problem(), "element 2 is not convex and does not bound a solid");
  EXPECT_CONTAINS(unclosed.problem(), "do not close");

  // Pushed in by less than the tolerance (0.1% of the diameter), it is accepted as convex.
  m.vertices[c].z = 1 - 1e-4;
  EXPECT_FALSE(make_structure(m, two_squares(), "s.obj", "b.obj", {}, convex).elements[1].solid);
  EXPECT_FALSE(make_structure(m, two_squares(), "s.obj", "b.obj").elements[1].solid);
}

TEST(StructureReadErrors, FlatElement) {
  PolyMesh m;
  add_box(m, {0, 0, 0}, {1, 1, 1});
  const int o = static_cast<int>(m.vertices.size());
  for (const Vec3& v : {Vec3{1, 0, .5}, Vec3{2, 0, .5}, Vec3{2, 1, .5}, Vec3{1, 1, .5}})
    m.vertices.push_back(v);
  m.faces.push_back({o, o + 1, o + 2, o + 3});
  m.faces.push_back({o + 3, o + 2, o + 1, o});
  const InputError e = make_error(m, two_squares());
  EXPECT_EQ(e.file(), "s.obj");
  EXPECT_CONTAINS(e.problem(), "element 2 is flat");
  EXPECT_CONTAINS(e.problem(), "2 dimensions");
}

TEST(StructureReadErrors, ElementMissingASideFace) {
  // Element 1 without its -y face (the side of base edge 1 -> 2).
  PolyMesh m;
  add_hexahedron(m, box_corners({0, 0, 0}, {1, 1, 1}), 0, {2});
  add_box(m, {1, 0, 0}, {2, 1, 1});
  const InputError e = make_error(m, two_squares());
  EXPECT_EQ(e.file(), "s.obj");
  EXPECT_CONTAINS(e.problem(), "element 1 (base face 1) has no side face");
  EXPECT_CONTAINS(e.problem(), "from vertex 1 to 2");
}

TEST(StructureReadErrors, ElementWithoutCaps) {
  // Element 2 is a tall octahedron around (1.5, .5, .5): every face normal is at more than
  // 60 degrees from the base normal, so no face can be a cap.
  PolyMesh m;
  add_box(m, {0, 0, 0}, {1, 1, 1});
  const int o = static_cast<int>(m.vertices.size());
  for (const Vec3& v : {Vec3{1, .5, .5}, Vec3{2, .5, .5}, Vec3{1.5, 0, .5}, Vec3{1.5, 1, .5},
                        Vec3{1.5, .5, -.2}, Vec3{1.5, .5, 1.2}})
    m.vertices.push_back(v);
  const int X0 = o, X1 = o + 1, Y0 = o + 2, Y1 = o + 3, Z0 = o + 4, Z1 = o + 5;
  m.faces.insert(m.faces.end(), {{X1, Y1, Z1},
                                 {Y1, X0, Z1},
                                 {X0, Y0, Z1},
                                 {Y0, X1, Z1},
                                 {Y1, X1, Z0},
                                 {X0, Y1, Z0},
                                 {Y0, X0, Z0},
                                 {X1, Y0, Z0}});
  const InputError e = make_error(m, two_squares());
  EXPECT_EQ(e.file(), "s.obj");
  EXPECT_CONTAINS(e.problem(), "element 2 (base face 2) has no top and bottom faces");
}

// --- files --------------------------------------------------------------------------------

/// Writes `m` as OBJ: the vertices, then the faces (face f on line vertices + f + 1).
void write_mesh(const fs::path& path, const PolyMesh& m) {
  std::ofstream out(path);
  out.precision(17);
  for (const Vec3& v : m.vertices) out << "v " << v.x << ' ' << v.y << ' ' << v.z << '\n';
  for (const auto& f : m.faces) {
    out << 'f';
    for (int v : f) out << ' ' << v + 1;
    out << '\n';
  }
}

TEST(StructureReadFiles, ReadsTwoCubes) {
  TempDir dir("voussoir_structure_test");
  PolyMesh m;
  add_box(m, {1, 0, 0}, {2, 1, 1}, 0b010101);
  add_box(m, {0, 0, 0}, {1, 1, 1});
  write_mesh(dir.path() / "s.obj", m);
  write_mesh(dir.path() / "b.obj", two_squares());
  const Structure s = read_structure(dir.path() / "s.obj", dir.path() / "b.obj");
  EXPECT_EQ(s.source_component, (std::vector<int>{1, 0}));
  EXPECT_EQ(s.contacts.size(), 1u);
  for (int f = 0; f < 2; ++f) expect_caps_and_sides(s, f);
}

TEST(StructureReadFiles, ErrorNamesStructureFileAndLineOfElement) {
  TempDir dir("voussoir_structure_test");
  PolyMesh m;
  add_box(m, {0, 0, 0}, {1, 1, 1});
  add_box(m, {1, 0, 0.75}, {2, 1, 1.75});  // does not contain its base face's centroid
  const fs::path sp = dir.path() / "s.obj", bp = dir.path() / "b.obj";
  write_mesh(sp, m);
  write_mesh(bp, two_squares());
  try {
    read_structure(sp, bp);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), sp.string());
    EXPECT_EQ(e.line(), 16 + 6 + 1);  // the first face of element 2
    EXPECT_CONTAINS(e.what(), sp.string() + ":23: ");
    EXPECT_CONTAINS(e.problem(), "cannot match element 2");
  }
}

TEST(StructureReadFiles, NonManifoldBaseMesh) {
  TempDir dir("voussoir_structure_test");
  PolyMesh b = two_squares();
  b.vertices.push_back({1, 0.5, 1.5});
  b.faces.push_back({1, 2, 6});  // a third face on the edge 2-3
  PolyMesh m;
  add_box(m, {0, 0, 0}, {1, 1, 1});
  add_box(m, {1, 0, 0}, {2, 1, 1});
  add_box(m, {0.9, 0.4, 1}, {1.1, 0.6, 1.4});
  const fs::path sp = dir.path() / "s.obj", bp = dir.path() / "b.obj";
  write_mesh(sp, m);
  write_mesh(bp, b);
  try {
    read_structure(sp, bp);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), bp.string());
    EXPECT_CONTAINS(e.what(), bp.string());
    EXPECT_CONTAINS(e.problem(), "manifold");
  }
  // In memory, too: make_structure names the base mesh.
  const InputError e = make_error(m, b);
  EXPECT_EQ(e.file(), "b.obj");
}

TEST(StructureReadFiles, MissingFile) {
  TempDir dir("voussoir_structure_test");
  write_mesh(dir.path() / "b.obj", two_squares());
  EXPECT_THROW(read_structure(dir.path() / "none.obj", dir.path() / "b.obj"), InputError);
}

// --- the authors' data ----------------------------------------------------------------------

TEST(StructureReadUpstream, ArchElementsNotInFileOrder) {
  VOUSSOIR_REQUIRE_UPSTREAM_DATA(data);
  const fs::path dir = data / "result" / "fig_17_fabrication" / "Arch";
  const Structure s =
      read_structure(dir / "shell_structure_optimized.obj", dir / "base_mesh_optimized.obj");
  const std::size_t n = s.base_mesh.faces.size();
  ASSERT_GT(n, 0u);
  ASSERT_EQ(s.elements.size(), n);
  ASSERT_EQ(s.source_component.size(), n);
  // A bijection between base faces and file components, not the identity.
  std::vector<int> sorted = s.source_component;
  std::sort(sorted.begin(), sorted.end());
  std::vector<int> identity(n);
  std::iota(identity.begin(), identity.end(), 0);
  EXPECT_EQ(sorted, identity);
  EXPECT_NE(s.source_component, identity);
  for (std::size_t f = 0; f < n; ++f) {
    EXPECT_EQ(s.elements[f].body.dimension(), 3) << f;
    EXPECT_TRUE(contains(s.elements[f].body, base_centroid(s.base_mesh, static_cast<int>(f)))) << f;
    EXPECT_EQ(s.elements[f].side_of_edge.size(), s.base_mesh.faces[f].size()) << f;
  }
}

}  // namespace
}  // namespace voussoir

namespace voussoir {
namespace {

// The authors' code run on Roof_6^3_F133 wrote twelve non-convex elements (caps with reflex
// corners, six of them with self-intersecting hexagons as caps; every vertex still on the
// convex hull).
// Read as convex elements they are refused, naming the element and the deviation; by default
// they are the solids their faces bound (CGAL Nef polyhedra, even-odd rule). The contact of
// elements 66 and 95 then overlaps as the file's solids do: scripts/mc-check (winding
// numbers of the fan-triangulated faces, 8e6 samples, seed 1) gives 2.49e-7 with the 99%
// interval [2.3871e-7, 2.59906e-7]; the hulls would overlap by 0.188 V̄.
TEST(StructureReadUpstreamRun, NonConvexElementsOfRoof63AreEvaluatedAsTheirSolids) {
  auto run = testing::upstream_run_dir();
  if (!run) GTEST_SKIP() << "upstream-run data not found (beside VOUSSOIR_DATA_DIR)";
  const auto dir = *run / "Roof_6^3_F133";
  const auto shell = dir / "shell_structure.obj", base = dir / "base_mesh_optimized.obj";
  StructureReadOptions convex;
  convex.elements = ElementReading::kConvex;
  try {
    read_structure(shell, base, convex);
    FAIL() << "non-convex elements were accepted as convex";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("is not convex"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("outside the plane"), std::string::npos) << e.what();
    EXPECT_GT(e.line(), 0);
  }
  // Six of the twelve are convex pieces, the six with self-intersecting caps CGAL Nef; read
  // all twelve as Nef polyhedra, every number is the same.
  const Structure s = read_structure(shell, base);
  StructureReadOptions nef;
  nef.convex_pieces = false;
  const Structure sn = read_structure(shell, base, nef);
  int solids = 0, pieces = 0;
  for (const Element& e : s.elements) solids += e.solid.has_value(), pieces += !e.pieces.empty();
  EXPECT_EQ(solids, 6);  // the six with self-intersecting caps
  EXPECT_EQ(pieces, 6);
  ASSERT_TRUE(s.elements[95].solid || !s.elements[95].pieces.empty());
  for (const MetricDefinition def : {MetricDefinition::kRigorous, MetricDefinition::kUpstream}) {
    MetricOptions options;
    options.definition = def;
    const Metrics m = evaluate(s, options);
    testing::expect_same_metrics(m, evaluate(sn, options));
    const auto c = std::find_if(m.contacts.begin(), m.contacts.end(),
                                [](const ContactMetrics& k) { return k.base_edge == 227; });
    ASSERT_NE(c, m.contacts.end());
    EXPECT_EQ(c->element[0] + c->element[1], 66 + 95);
    const double overlap = c->overlap * m.mean_element_volume;
    EXPECT_GT(overlap, 2.3871e-7);
    EXPECT_LT(overlap, 2.59906e-7);
  }
  // Read as their hulls (as the Table 1 tests read the authors' shells), 0.188 V̄.
  StructureReadOptions lax;
  lax.max_concavity = 1;
  MetricOptions up;
  up.definition = MetricDefinition::kUpstream;
  const Metrics h = evaluate(read_structure(shell, base, lax), up);
  const auto c = std::find_if(h.contacts.begin(), h.contacts.end(),
                              [](const ContactMetrics& k) { return k.base_edge == 227; });
  ASSERT_NE(c, h.contacts.end());
  EXPECT_NEAR(c->overlap, 0.1881848404, 1e-9);
}

}  // namespace
}  // namespace voussoir
