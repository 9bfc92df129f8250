// Tests for the edge topology of polygon meshes.
#include "voussoir/mesh/topology.h"

#include <gtest/gtest.h>

#include <stdexcept>
#include <string>

namespace voussoir {
namespace {

/// A 2x2 grid of quads on a 3x3 vertex lattice (vertex index = 3 * row + column), all
/// oriented counter-clockwise.
PolyMesh quad_grid() {
  PolyMesh mesh;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) mesh.vertices.push_back({double(c), double(r), 0});
  mesh.faces = {{0, 1, 4, 3}, {1, 2, 5, 4}, {3, 4, 7, 6}, {4, 5, 8, 7}};
  return mesh;
}

/// Checks the invariants every topology must satisfy against its mesh.
void expect_consistent(const PolyMesh& mesh, const MeshTopology& t) {
  ASSERT_EQ(t.face_edges.size(), mesh.faces.size());
  for (std::size_t f = 0; f < mesh.faces.size(); ++f) {
    const auto& face = mesh.faces[f];
    ASSERT_EQ(t.face_edges[f].size(), face.size());
    for (std::size_t k = 0; k < face.size(); ++k) {
      const MeshEdge& e = t.edges.at(t.face_edges[f][k]);
      const int a = face[k], b = face[(k + 1) % face.size()];
      EXPECT_TRUE((e.v[0] == a && e.v[1] == b) || (e.v[0] == b && e.v[1] == a));
      const bool as_first = e.face[0] == int(f) && e.side[0] == int(k);
      const bool as_second = e.face[1] == int(f) && e.side[1] == int(k);
      EXPECT_TRUE(as_first || as_second) << "face " << f << " side " << k;
    }
  }
  int interior = 0;
  for (const MeshEdge& e : t.edges) {
    const auto& face = mesh.faces.at(e.face[0]);
    EXPECT_EQ(face[e.side[0]], e.v[0]);
    EXPECT_EQ(face[(e.side[0] + 1) % face.size()], e.v[1]);
    if (!e.is_boundary()) ++interior;
  }
  EXPECT_EQ(t.interior_edge_count, interior);
  EXPECT_EQ(t.boundary_edge_count, int(t.edges.size()) - interior);
}

TEST(Topology, QuadGrid) {
  const PolyMesh mesh = quad_grid();
  const MeshTopology t = build_topology(mesh);
  ASSERT_EQ(t.edges.size(), 12u);
  EXPECT_EQ(t.interior_edge_count, 4);
  EXPECT_EQ(t.boundary_edge_count, 8);
  // Edges in order of first appearance, face by face, side by side.
  EXPECT_EQ(t.face_edges[0], (std::vector<int>{0, 1, 2, 3}));
  EXPECT_EQ(t.face_edges[1], (std::vector<int>{4, 5, 6, 1}));
  EXPECT_EQ(t.face_edges[2], (std::vector<int>{2, 7, 8, 9}));
  EXPECT_EQ(t.face_edges[3], (std::vector<int>{6, 10, 11, 7}));
  // The interior edge 1-4 is first seen in face 0 (side 1) and shared by face 1 (side 3).
  const MeshEdge& e = t.edges[1];
  EXPECT_EQ(e.v[0], 1);
  EXPECT_EQ(e.v[1], 4);
  EXPECT_EQ(e.face[0], 0);
  EXPECT_EQ(e.side[0], 1);
  EXPECT_EQ(e.face[1], 1);
  EXPECT_EQ(e.side[1], 3);
  EXPECT_FALSE(e.is_boundary());
  // A boundary edge: 0-1 in face 0 only.
  EXPECT_TRUE(t.edges[0].is_boundary());
  EXPECT_EQ(t.edges[0].face[1], -1);
  EXPECT_EQ(t.edges[0].side[1], -1);
  expect_consistent(mesh, t);
}

TEST(Topology, SingleTriangle) {
  PolyMesh mesh;
  mesh.vertices = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  mesh.faces = {{0, 1, 2}};
  const MeshTopology t = build_topology(mesh);
  ASSERT_EQ(t.edges.size(), 3u);
  EXPECT_EQ(t.interior_edge_count, 0);
  EXPECT_EQ(t.boundary_edge_count, 3);
  EXPECT_EQ(t.face_edges[0], (std::vector<int>{0, 1, 2}));
  EXPECT_EQ(t.edges[2].v[0], 2);
  EXPECT_EQ(t.edges[2].v[1], 0);
  EXPECT_EQ(t.edges[2].side[0], 2);
  for (const MeshEdge& e : t.edges) EXPECT_TRUE(e.is_boundary());
  expect_consistent(mesh, t);
}

TEST(Topology, EmptyMesh) {
  const MeshTopology t = build_topology(PolyMesh{});
  EXPECT_TRUE(t.edges.empty());
  EXPECT_TRUE(t.face_edges.empty());
  EXPECT_EQ(t.interior_edge_count, 0);
  EXPECT_EQ(t.boundary_edge_count, 0);
}

TEST(Topology, NonManifoldFanThrows) {
  PolyMesh mesh;
  mesh.vertices = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}};
  mesh.faces = {{0, 1, 2}, {1, 0, 3}, {0, 1, 4}};
  try {
    build_topology(mesh);
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()),
              "non-manifold edge between vertices 0 and 1: faces 0, 1 and 2");
  }
}

TEST(Topology, InconsistentOrientationIsStillOneInteriorEdge) {
  PolyMesh mesh;
  mesh.vertices = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, -1, 0}};
  mesh.faces = {{0, 1, 2}, {0, 1, 3}};  // both traverse 0 -> 1
  const MeshTopology t = build_topology(mesh);
  ASSERT_EQ(t.edges.size(), 5u);
  EXPECT_EQ(t.interior_edge_count, 1);
  EXPECT_EQ(t.boundary_edge_count, 4);
  const MeshEdge& e = t.edges[0];
  EXPECT_EQ(e.v[0], 0);
  EXPECT_EQ(e.v[1], 1);
  EXPECT_EQ(e.face[0], 0);
  EXPECT_EQ(e.side[0], 0);
  EXPECT_EQ(e.face[1], 1);
  EXPECT_EQ(e.side[1], 0);
  EXPECT_EQ(t.face_edges[1][0], 0);
  expect_consistent(mesh, t);
}

TEST(Topology, MixedPolygons) {
  // A pentagon and a hexagon sharing edge 0-1, plus a triangle on edge 1-2 of the pentagon.
  PolyMesh mesh;
  for (int i = 0; i < 10; ++i) mesh.vertices.push_back({double(i), 0, 0});
  mesh.faces = {{0, 1, 2, 3, 4}, {1, 0, 5, 6, 7, 8}, {2, 1, 9}};
  const MeshTopology t = build_topology(mesh);
  EXPECT_EQ(t.edges.size(), 5u + 5u + 2u);
  EXPECT_EQ(t.interior_edge_count, 2);
  EXPECT_EQ(t.boundary_edge_count, 10);
  expect_consistent(mesh, t);
}

}  // namespace
}  // namespace voussoir
