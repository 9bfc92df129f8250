// Tests for base-mesh analysis: orientation, planes, dihedral angles, planarity, convexity.
#include "voussoir/mesh/base_mesh.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <numbers>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "test_data.h"
#include "voussoir/geometry/dmath.h"
#include "voussoir/io/obj.h"

namespace voussoir {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kDeg = 180.0 / kPi;

/// An nx × ny grid of unit squares in the plane z = 0 (vertex index = (nx + 1) * row +
/// column), all counter-clockwise about +z, shifted by `offset`.
PolyMesh grid(int nx, int ny, Vec3 offset = {}) {
  PolyMesh mesh;
  for (int r = 0; r <= ny; ++r)
    for (int c = 0; c <= nx; ++c) mesh.vertices.push_back(offset + Vec3{double(c), double(r), 0});
  for (int r = 0; r < ny; ++r)
    for (int c = 0; c < nx; ++c) {
      const int v = (nx + 1) * r + c;
      mesh.faces.push_back({v, v + 1, v + nx + 2, v + nx + 1});
    }
  return mesh;
}

/// The unit cube [0,1]^3 (vertex index = x + 2y + 4z) with outward counter-clockwise faces.
PolyMesh cube() {
  PolyMesh mesh;
  for (int i = 0; i < 8; ++i)
    mesh.vertices.push_back({double(i & 1), double((i >> 1) & 1), double(i >> 2)});
  mesh.faces = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  return mesh;
}

/// Two unit quads sharing the edge (0,0,0)-(1,0,0): quad 0 flat at y in [-1, 0] (normal +z),
/// quad 1 leaving the edge in the direction (0, cos phi, -sin phi): folded down (toward -N)
/// for phi > 0, up for phi < 0. Expected alpha = 180° - phi.
PolyMesh folded_pair(double phi_deg) {
  const double phi = phi_deg / kDeg, c = dmath::cos(phi), s = dmath::sin(phi);
  PolyMesh mesh;
  mesh.vertices = {{0, 0, 0}, {1, 0, 0}, {0, -1, 0}, {1, -1, 0}, {0, c, -s}, {1, c, -s}};
  mesh.faces = {{2, 3, 1, 0}, {0, 1, 5, 4}};
  return mesh;
}

/// Index of the edge between vertices a and b.
int edge_between(const MeshTopology& t, int a, int b) {
  for (std::size_t e = 0; e < t.edges.size(); ++e)
    if ((t.edges[e].v[0] == a && t.edges[e].v[1] == b) ||
        (t.edges[e].v[0] == b && t.edges[e].v[1] == a))
      return int(e);
  return -1;
}

/// The message of the std::invalid_argument that analyze_base_mesh throws ("" if none).
std::string analysis_error(const PolyMesh& mesh) {
  try {
    analyze_base_mesh(mesh);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

/// The dihedral angle by the "acos + side test" formula: u = n × e made to point from the edge
/// midpoint toward the centroid, angle = acos(u_i · u_j), alpha = angle if the short wedge is
/// below ((u_i + u_j) · (n_i + n_j) < 0), else 360° - angle. Used as an independent reference.
double reference_alpha(const BaseMesh& b, int e) {
  const MeshEdge& edge = b.topology.edges[e];
  const Vec3 p = b.mesh.vertices[edge.v[0]], q = b.mesh.vertices[edge.v[1]];
  const Vec3 d = q - p, m = 0.5 * (p + q);
  auto inward = [&](int f) {
    Vec3 u = normalized(cross(b.normal[f], d));
    return dot(b.centroid[f] - m, u) < 0 ? -u : u;
  };
  const int i = edge.face[0], j = edge.face[1];
  const Vec3 ui = inward(i), uj = inward(j);
  const double angle = dmath::acos(std::clamp(dot(ui, uj), -1.0, 1.0)) * kDeg;
  return dot(ui + uj, b.normal[i] + b.normal[j]) < 0 ? angle : 360.0 - angle;
}

TEST(BaseMesh, FlatGrid) {
  for (const Vec3 offset : {Vec3{}, Vec3{1e5, -2e5, 3e5}}) {
    SCOPED_TRACE(offset.x);
    const double tol = offset.x == 0 ? 1e-12 : 1e-7;
    const BaseMesh b = analyze_base_mesh(grid(4, 3, offset));
    ASSERT_EQ(b.mesh.faces.size(), 12u);
    EXPECT_EQ(b.flipped_faces, 0);
    EXPECT_EQ(b.mesh.faces, grid(4, 3, offset).faces);
    EXPECT_EQ(b.topology.interior_edge_count, 17);
    EXPECT_EQ(b.topology.boundary_edge_count, 14);
    ASSERT_EQ(b.dihedral_deg.size(), b.topology.edges.size());
    ASSERT_EQ(b.edge_length.size(), b.topology.edges.size());
    for (std::size_t e = 0; e < b.topology.edges.size(); ++e) {
      EXPECT_NEAR(b.edge_length[e], 1.0, 1e-9);
      if (b.topology.edges[e].is_boundary()) {
        EXPECT_TRUE(std::isnan(b.dihedral_deg[e])) << e;
      } else {
        EXPECT_NEAR(b.dihedral_deg[e], 180.0, tol) << e;
      }
    }
    for (std::size_t f = 0; f < 12; ++f) {
      EXPECT_NEAR(b.normal[f].z, 1.0, 1e-15);
      EXPECT_NEAR(b.planarity[f], 0.0, offset.x == 0 ? 1e-15 : 1e-9);
      EXPECT_NEAR(b.convexity[f], 1.0, 1e-12);
      EXPECT_NEAR(b.centroid[f].x, offset.x + double(f % 4) + 0.5, 1e-9);
      EXPECT_NEAR(b.centroid[f].y, offset.y + double(f / 4) + 0.5, 1e-9);
      EXPECT_NEAR(b.centroid[f].z, offset.z, 1e-9);
    }
    EXPECT_NEAR(b.mean_edge_length, 1.0, 1e-9);
    EXPECT_GE(b.least_planar_face, 0);
    EXPECT_GE(b.least_convex_face, 0);
  }
}

TEST(BaseMesh, CubeOutwardIs90AndInwardIs270) {
  const BaseMesh out = analyze_base_mesh(cube());
  EXPECT_EQ(out.flipped_faces, 0);
  ASSERT_EQ(out.topology.interior_edge_count, 12);
  EXPECT_EQ(out.topology.boundary_edge_count, 0);
  for (double a : out.dihedral_deg) EXPECT_NEAR(a, 90.0, 1e-12);
  for (std::size_t f = 0; f < 6; ++f)
    EXPECT_NEAR(dot(out.normal[f], out.centroid[f] - Vec3{0.5, 0.5, 0.5}), 0.5, 1e-15) << f;

  // Reversing only the first face makes the whole (single) component follow it: inward.
  PolyMesh in = cube();
  std::reverse(in.faces[0].begin(), in.faces[0].end());
  const BaseMesh inward = analyze_base_mesh(in);
  EXPECT_EQ(inward.flipped_faces, 5);
  for (double a : inward.dihedral_deg) EXPECT_NEAR(a, 270.0, 1e-12);
  for (std::size_t f = 0; f < 6; ++f)
    EXPECT_NEAR(dot(inward.normal[f], inward.centroid[f] - Vec3{0.5, 0.5, 0.5}), -0.5, 1e-15) << f;
}

TEST(BaseMesh, OctahedronWithMixedOrientation) {
  PolyMesh mesh;
  mesh.vertices = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
  // Every face listed as (x-vertex, y-vertex, z-vertex): outward exactly when the product of
  // the signs is positive, so four of the eight need a flip (face 0 is outward).
  for (int sx : {0, 1})
    for (int sy : {0, 1})
      for (int sz : {0, 1}) mesh.faces.push_back({sx, 2 + sy, 4 + sz});
  const BaseMesh b = analyze_base_mesh(mesh);
  EXPECT_EQ(b.flipped_faces, 4);
  const double expected = dmath::acos(-1.0 / 3.0) * kDeg;  // 109.47°: a convex solid, outward
  for (double a : b.dihedral_deg) EXPECT_NEAR(a, expected, 1e-12);
  for (std::size_t f = 0; f < 8; ++f) EXPECT_GT(dot(b.normal[f], b.centroid[f]), 0) << f;
}

TEST(BaseMesh, FoldedPairGivesExactAngle) {
  for (double phi :
       {1.0, 30.0, 45.0, 90.0, 135.0, 170.0, -1.0, -30.0, -90.0, -150.0, -170.0, 1e-7, -1e-7}) {
    SCOPED_TRACE(phi);
    const BaseMesh b = analyze_base_mesh(folded_pair(phi));
    const int e = edge_between(b.topology, 0, 1);
    ASSERT_GE(e, 0);
    EXPECT_NEAR(b.dihedral_deg[e], 180.0 - phi, 1e-11);
    if (phi > 0) {  // folded down: a dome
      EXPECT_LT(b.dihedral_deg[e], 180.0);
    } else {
      EXPECT_GT(b.dihedral_deg[e], 180.0);
    }
    // Both faces are planar: the second normal is (0, sin phi, cos phi).
    EXPECT_NEAR(b.normal[1].y, dmath::sin(phi / kDeg), 1e-14);
    EXPECT_NEAR(b.normal[1].z, dmath::cos(phi / kDeg), 1e-14);
    if (std::fabs(phi) > 1e-3) {
      EXPECT_NEAR(b.dihedral_deg[e], reference_alpha(b, e), 1e-9);
    }
    EXPECT_EQ(b.topology.boundary_edge_count, 6);
    for (std::size_t k = 0; k < b.dihedral_deg.size(); ++k)
      if (int(k) != e) {
        EXPECT_TRUE(std::isnan(b.dihedral_deg[k]));
      }
  }
}

TEST(BaseMesh, FlippingBothFacesGivesTheSupplementaryReflexAngle) {
  // With the normals on the other side, a dome of alpha becomes 360° - alpha.
  PolyMesh mesh = folded_pair(40.0);
  for (auto& f : mesh.faces) std::reverse(f.begin(), f.end());
  const BaseMesh b = analyze_base_mesh(mesh);
  EXPECT_EQ(b.flipped_faces, 0);
  EXPECT_NEAR(b.dihedral_deg[edge_between(b.topology, 0, 1)], 360.0 - 140.0, 1e-11);
}

TEST(BaseMesh, DihedralIsSymmetric) {
  // Folded pair listed in either order: the edge's face[0] changes, alpha does not.
  for (double phi : {25.0, -65.0, 0.0, 120.0}) {
    PolyMesh a = folded_pair(phi), b = a;
    std::swap(b.faces[0], b.faces[1]);
    const BaseMesh ra = analyze_base_mesh(a), rb = analyze_base_mesh(b);
    const int ea = edge_between(ra.topology, 0, 1), eb = edge_between(rb.topology, 0, 1);
    EXPECT_NE(ra.mesh.faces[ra.topology.edges[ea].face[0]],
              rb.mesh.faces[rb.topology.edges[eb].face[0]]);
    EXPECT_EQ(ra.dihedral_deg[ea], rb.dihedral_deg[eb]) << phi;
  }

  // A non-planar, bumpy grid listed forward and backward: every interior edge swaps its
  // face[0] and face[1], and every angle is the same.
  PolyMesh bumpy = grid(5, 4);
  for (std::size_t v = 0; v < bumpy.vertices.size(); ++v) {
    Vec3& p = bumpy.vertices[v];
    p.z = 0.3 * dmath::sin(1.3 * p.x + 0.4) * dmath::cos(0.9 * p.y) +
          0.05 * dmath::sin(7.0 * double(v));
    p.x += 0.1 * dmath::cos(3.0 * double(v));
  }
  PolyMesh backward = bumpy;
  std::reverse(backward.faces.begin(), backward.faces.end());
  const BaseMesh f = analyze_base_mesh(bumpy), r = analyze_base_mesh(backward);
  EXPECT_EQ(f.flipped_faces, 0);
  EXPECT_EQ(r.flipped_faces, 0);
  const int faces = int(bumpy.faces.size());
  int compared = 0;
  for (std::size_t e = 0; e < f.topology.edges.size(); ++e) {
    const MeshEdge& fe = f.topology.edges[e];
    if (fe.is_boundary()) continue;
    const int re = edge_between(r.topology, fe.v[0], fe.v[1]);
    ASSERT_GE(re, 0);
    const MeshEdge& other = r.topology.edges[re];
    EXPECT_EQ(other.face[0], faces - 1 - fe.face[1]);  // the roles of the faces are swapped
    EXPECT_EQ(other.face[1], faces - 1 - fe.face[0]);
    EXPECT_EQ(f.dihedral_deg[e], r.dihedral_deg[re]) << e;
    EXPECT_NEAR(f.dihedral_deg[e], reference_alpha(f, int(e)), 1e-9) << e;
    EXPECT_NE(f.dihedral_deg[e], 180.0);
    ++compared;
  }
  EXPECT_EQ(compared, f.topology.interior_edge_count);
}

TEST(BaseMesh, ReorientsReversedFaces) {
  PolyMesh mesh = grid(3, 3);
  const PolyMesh original = mesh;
  for (int f : {1, 5, 7}) std::reverse(mesh.faces[f].begin(), mesh.faces[f].end());
  // The input itself traverses some interior edges in the same direction from both faces.
  const MeshTopology input_topology = build_topology(mesh);
  int same = 0;
  for (const MeshEdge& e : input_topology.edges)
    if (!e.is_boundary() && mesh.faces[e.face[1]][e.side[1]] == e.v[0]) ++same;
  EXPECT_GT(same, 0);

  const BaseMesh b = analyze_base_mesh(mesh);
  EXPECT_EQ(b.flipped_faces, 3);
  for (std::size_t f = 0; f < 9; ++f) {
    EXPECT_NEAR(b.normal[f].z, 1.0, 1e-15) << f;
    // A flipped face keeps its first vertex and reverses the rest.
    std::vector<int> expected = mesh.faces[f];
    if (f == 1 || f == 5 || f == 7) std::reverse(expected.begin() + 1, expected.end());
    EXPECT_EQ(b.mesh.faces[f], expected) << f;
    // ... which is a rotation of the original cycle.
    std::vector<int> rotated = b.mesh.faces[f];
    std::rotate(rotated.begin(), std::find(rotated.begin(), rotated.end(), original.faces[f][0]),
                rotated.end());
    EXPECT_EQ(rotated, original.faces[f]) << f;
  }
  ASSERT_EQ(b.topology.interior_edge_count, 12);
  for (std::size_t e = 0; e < b.topology.edges.size(); ++e) {
    const MeshEdge& edge = b.topology.edges[e];
    if (edge.is_boundary()) continue;
    const auto& second = b.mesh.faces[edge.face[1]];
    EXPECT_EQ(second[edge.side[1]], edge.v[1]) << e;  // traversed oppositely
    EXPECT_EQ(second[(edge.side[1] + 1) % second.size()], edge.v[0]) << e;
    EXPECT_NEAR(b.dihedral_deg[e], 180.0, 1e-12);
  }
}

TEST(BaseMesh, EachComponentKeepsItsFirstFaceOrientation) {
  // First face reversed: the rest of its component follows it.
  PolyMesh mesh = grid(2, 2);
  std::reverse(mesh.faces[0].begin(), mesh.faces[0].end());
  const BaseMesh b = analyze_base_mesh(mesh);
  EXPECT_EQ(b.flipped_faces, 3);
  for (const Vec3& n : b.normal) EXPECT_NEAR(n.z, -1.0, 1e-15);
  EXPECT_EQ(b.mesh.faces[0], mesh.faces[0]);

  // Two separate squares of opposite orientation are both kept.
  PolyMesh two;
  two.vertices = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0},
                  {3, 0, 0}, {4, 0, 0}, {4, 1, 0}, {3, 1, 0}};
  two.faces = {{0, 1, 2, 3}, {7, 6, 5, 4}};
  const BaseMesh t = analyze_base_mesh(two);
  EXPECT_EQ(t.flipped_faces, 0);
  EXPECT_NEAR(t.normal[0].z, 1.0, 1e-15);
  EXPECT_NEAR(t.normal[1].z, -1.0, 1e-15);
  EXPECT_EQ(t.topology.interior_edge_count, 0);
}

TEST(BaseMesh, MoebiusStripThrows) {
  // Quads along a circle of radius 3 whose cross direction turns by half a turn: after the
  // last quad the top row meets the bottom row.
  const int n = 8;
  PolyMesh mesh;
  for (int k = 0; k < n; ++k) {
    const double theta = 2 * kPi * k / n, psi = theta / 2;
    const Vec3 radial{dmath::cos(theta), dmath::sin(theta), 0}, up{0, 0, 1};
    const Vec3 c = 3.0 * radial, w = dmath::cos(psi) * radial + dmath::sin(psi) * up;
    mesh.vertices.push_back(c + 0.5 * w);  // top: 2k
    mesh.vertices.push_back(c - 0.5 * w);  // bottom: 2k + 1
  }
  for (int k = 0; k + 1 < n; ++k) mesh.faces.push_back({2 * k, 2 * k + 1, 2 * k + 3, 2 * k + 2});
  mesh.faces.push_back({2 * (n - 1), 2 * (n - 1) + 1, 0, 1});  // bottom(n) = top(0) and vice versa
  EXPECT_NO_THROW(build_topology(mesh));
  const std::string message = analysis_error(mesh);
  EXPECT_NE(message.find("not orientable"), std::string::npos) << message;
  EXPECT_NE(message.find("face "), std::string::npos) << message;

  // Without the twist (a cylinder band) it is fine.
  PolyMesh band = mesh;
  band.faces.back() = {2 * (n - 1), 2 * (n - 1) + 1, 1, 0};
  for (int k = 0; k < n; ++k) {
    const double theta = 2 * kPi * k / n;
    band.vertices[2 * k] = {3 * dmath::cos(theta), 3 * dmath::sin(theta), 0.5};
    band.vertices[2 * k + 1] = {3 * dmath::cos(theta), 3 * dmath::sin(theta), -0.5};
  }
  const BaseMesh b = analyze_base_mesh(band);
  EXPECT_EQ(b.topology.interior_edge_count, n);
  const double expected = 180.0 - 360.0 / n;  // normals outward (face 0 is outward)
  EXPECT_GT(dot(b.normal[0], b.centroid[0]), 0);
  for (std::size_t e = 0; e < b.topology.edges.size(); ++e)
    if (!b.topology.edges[e].is_boundary()) {
      EXPECT_NEAR(b.dihedral_deg[e], expected, 1e-11);
    }
}

TEST(BaseMesh, NonManifoldEdgeThrows) {
  PolyMesh mesh;
  mesh.vertices = {{0, 0, 0}, {1, 0, 0}, {0.5, 1, 0}, {0.5, -1, 0}, {0.5, 0, 1}};
  mesh.faces = {{0, 1, 2}, {1, 0, 3}, {0, 1, 4}};
  const std::string message = analysis_error(mesh);
  EXPECT_NE(message.find("non-manifold"), std::string::npos) << message;
}

TEST(BaseMesh, DegenerateFacesThrow) {
  // A sliver triangle (height 1e-20 over a base of 1) next to a grid.
  PolyMesh mesh = grid(2, 1);
  mesh.vertices.push_back({0, 2, 0});
  mesh.vertices.push_back({0.5, 2, 1e-20});
  mesh.vertices.push_back({1, 2, 0});
  mesh.faces.push_back({6, 7, 8});
  std::string message = analysis_error(mesh);
  EXPECT_NE(message.find("face 3 is degenerate"), std::string::npos) << message;  // from 1
  try {
    analyze_base_mesh(mesh);
  } catch (const BaseMeshError& e) {
    EXPECT_EQ(e.face(), 2);  // from 0
  }

  // A quad whose four vertices are collinear, and bad indices.
  PolyMesh line;
  line.vertices = {{0, 0, 0}, {1, 1, 1}, {2, 2, 2}, {3, 3, 3}};
  line.faces = {{0, 1, 3, 2}};
  EXPECT_NE(analysis_error(line).find("face 1 is degenerate"), std::string::npos);
  line.faces = {{0, 1, 4}};
  EXPECT_NE(analysis_error(line).find("out of range"), std::string::npos);
  line.faces = {{0, 1}};
  EXPECT_NE(analysis_error(line).find("fewer than 3"), std::string::npos);
}

/// The message of the BaseMeshError that check_faces_do_not_overlap throws for `mesh`, and
/// the face it names ("" and -1 if none is thrown).
std::pair<std::string, int> overlap_error(const PolyMesh& mesh) {
  try {
    check_faces_do_not_overlap(analyze_base_mesh(mesh));
  } catch (const BaseMeshError& e) {
    return {e.what(), e.face()};
  }
  return {"", -1};
}

TEST(BaseMesh, FoldedFacesAreRefused) {
  // The second quad is folded back over the first across their edge (vertices 2 and 3).
  PolyMesh folded;
  folded.vertices = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, {0.5, 0, 0}, {0.5, 1, 0}};
  folded.faces = {{0, 1, 2, 3}, {1, 4, 5, 2}};
  const auto [message, face] = overlap_error(folded);
  EXPECT_NE(message.find("face 1 and face 2 are folded back onto each other across the edge "
                         "between vertices 2 and 3"),
            std::string::npos)
      << message;
  EXPECT_EQ(face, 1);
  // Folded only 10° short of flat on the other side: a sharp crease, not a fold.
  PolyMesh crease = folded;
  crease.vertices[4] = {1 - 0.5 * dmath::cos(10 * kPi / 180), 0, 0.5 * dmath::sin(10 * kPi / 180)};
  crease.vertices[5] = {crease.vertices[4].x, 1, crease.vertices[4].z};
  EXPECT_EQ(overlap_error(crease).first, "");
}

TEST(BaseMesh, CoplanarOverlapsAreRefused) {
  // Two triangles of a square and, as a component of its own, a third one lying over the first.
  PolyMesh mesh;
  mesh.vertices = {{0, 0, 0},     {2, 0, 0},   {0, 2, 0},  {2, 2, 0},
                   {0.2, 0.2, 0}, {1, 0.2, 0}, {0.2, 1, 0}};
  mesh.faces = {{0, 1, 2}, {1, 3, 2}, {4, 5, 6}};
  const auto [message, face] = overlap_error(mesh);
  EXPECT_NE(message.find("face 1 and face 3 lie in one plane and overlap (by 1 of the smaller"),
            std::string::npos)
      << message;
  EXPECT_EQ(face, 2);
  // Lifted out of the plane by a tenth of an edge it no longer overlaps.
  for (int v : {4, 5, 6}) mesh.vertices[v].z = 0.1;
  EXPECT_EQ(overlap_error(mesh).first, "");
}

TEST(BaseMesh, EdgeToEdgeFacesDoNotOverlap) {
  EXPECT_EQ(overlap_error(grid(4, 3)).first, "");
  EXPECT_EQ(overlap_error(grid(3, 3, {1e5, -2e5, 3e5})).first, "");
  // A non-convex L-shaped face and the square in its notch, in one plane: they share two edges.
  PolyMesh notch;
  notch.vertices = {{0, 0, 0}, {2, 0, 0}, {2, 1, 0}, {1, 1, 0}, {1, 2, 0}, {0, 2, 0}, {2, 2, 0}};
  notch.faces = {{0, 1, 2, 3, 4, 5}, {3, 2, 6, 4}};
  EXPECT_EQ(overlap_error(notch).first, "");
}

TEST(BaseMesh, PlanarityOfTwistedQuads) {
  const double h = 0.1;
  // Alternate corners at ±h: the square plus an alternating offset along z, so the
  // covariance is diag(1, 1, 4h²) and the plane is z = 0 with every distance exactly h.
  PolyMesh alt;
  alt.vertices = {{0, 0, h}, {1, 0, -h}, {1, 1, h}, {0, 1, -h}};
  alt.faces = {{0, 1, 2, 3}};
  const BaseMesh a = analyze_base_mesh(alt);
  EXPECT_NEAR(a.planarity[0], h, 1e-15);
  EXPECT_NEAR(a.normal[0].z, 1.0, 1e-15);
  EXPECT_EQ(a.least_planar_face, 0);

  // One corner (0,1) lifted by h. About the centroid (1/2, 1/2, h/4), in the coordinates
  // s = (x + y)/√2, t = (y - x)/√2 and z, the covariance is diag(1) ⊕ [[1, h/√2], [h/√2, 3h²/4]]:
  // the normal lies in the (t, z) plane, along (h/√2, λ - 1) for the smallest eigenvalue λ.
  // The distances are then ≈ ±h/4: exactly h/4 to first order (the vertical least-squares
  // residuals are ±h/4), with an O(h³) change as the orthogonal fit tilts (0.02506 for h = 0.1).
  PolyMesh lifted;
  lifted.vertices = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, h}};
  lifted.faces = {{0, 1, 2, 3}};
  const double tr = 1 + 0.75 * h * h, det = 0.25 * h * h;
  const double lambda = 0.5 * (tr - std::sqrt(tr * tr - 4 * det));
  const double nt0 = h / std::sqrt(2.0), nz0 = lambda - 1, len = dmath::hypot(nt0, nz0);
  const double nt = nt0 / len, nz = nz0 / len;
  const double t[4] = {0, -1 / std::sqrt(2.0), 0, 1 / std::sqrt(2.0)};
  const double z[4] = {-h / 4, -h / 4, -h / 4, 3 * h / 4};
  double expected = 0;
  for (int k = 0; k < 4; ++k) expected = std::max(expected, std::fabs(t[k] * nt + z[k] * nz));
  const BaseMesh l = analyze_base_mesh(lifted);
  EXPECT_NEAR(l.planarity[0], expected, 1e-15);
  EXPECT_NEAR(l.planarity[0], h / 4, h * h * h);
  EXPECT_NEAR(std::fabs(l.normal[0].z), std::fabs(nz), 1e-14);

  // In a mesh, the lifted quad is reported as the least planar face.
  PolyMesh mesh = grid(3, 1);
  mesh.vertices[5].z = h;  // (1, 1): corner (0, 1) of face 1 and, by symmetry, alike for face 0
  const BaseMesh m = analyze_base_mesh(mesh);
  EXPECT_NEAR(m.planarity[2], 0.0, 1e-15);
  EXPECT_NEAR(m.planarity[0], expected, 1e-15);
  EXPECT_NEAR(m.planarity[1], expected, 1e-15);
  EXPECT_TRUE(m.least_planar_face == 0 || m.least_planar_face == 1) << m.least_planar_face;
}

TEST(BaseMesh, DartIsLeastConvex) {
  // A flat dart (arrowhead, reflex at (0, 2.5)) next to a triangle across the edge from the
  // reflex vertex to (1, 0), plus a unit square.
  PolyMesh mesh;
  mesh.vertices = {{1, 0, 0}, {0, 3, 0}, {-1, 0, 0}, {0, 2.5, 0}, {0, 0, 0},
                   {5, 0, 0}, {6, 0, 0}, {6, 1, 0},  {5, 1, 0}};
  mesh.faces = {{5, 6, 7, 8}, {0, 1, 2, 3}, {3, 4, 0}};
  const BaseMesh b = analyze_base_mesh(mesh);
  EXPECT_EQ(b.flipped_faces, 0);
  EXPECT_NEAR(b.convexity[0], 1.0, 1e-15);
  // At the reflex vertex: e_in = (1, 2.5), e_out = (1, -2.5): sin = -5 / 7.25 = -20/29.
  EXPECT_NEAR(b.convexity[1], -20.0 / 29.0, 1e-15);
  EXPECT_GT(b.convexity[2], 0);
  EXPECT_EQ(b.least_convex_face, 1);

  // The dart's vertex centroid (0, 1.375) lies beyond its edge 3-0, yet that flat edge is
  // 180°: the inward direction is taken from the face orientation, not from the centroid.
  const int e = edge_between(b.topology, 3, 0);
  ASSERT_GE(e, 0);
  const Vec3 m = 0.5 * (mesh.vertices[3] + mesh.vertices[0]);
  const Vec3 left = cross(b.normal[1], mesh.vertices[0] - mesh.vertices[3]);  // into the dart
  EXPECT_LT(dot(b.centroid[1] - m, left), 0);
  EXPECT_NEAR(b.dihedral_deg[e], 180.0, 1e-12);

  // Regular hexagon: every turning angle is 60°.
  PolyMesh hex;
  for (int k = 0; k < 6; ++k)
    hex.vertices.push_back({dmath::cos(k * kPi / 3), dmath::sin(k * kPi / 3), 0});
  hex.faces = {{0, 1, 2, 3, 4, 5}};
  EXPECT_NEAR(analyze_base_mesh(hex).convexity[0], std::sqrt(3.0) / 2, 1e-15);

  // Collinear consecutive edges give zero.
  PolyMesh flat_corner;
  flat_corner.vertices = {{0, 0, 0}, {1, 0, 0}, {2, 0, 0}, {2, 1, 0}, {0, 1, 0}};
  flat_corner.faces = {{0, 1, 2, 3, 4}};
  EXPECT_NEAR(analyze_base_mesh(flat_corner).convexity[0], 0.0, 1e-15);
}

TEST(BaseMesh, FanDiagonals) {
  PolyMesh mesh;
  for (int k = 0; k < 6; ++k)
    mesh.vertices.push_back({dmath::cos(k * kPi / 3), dmath::sin(k * kPi / 3), 0});
  mesh.vertices.push_back({3, 0, 0});
  mesh.vertices.push_back({4, 0, 0});
  mesh.vertices.push_back({4, 1, 0});
  mesh.vertices.push_back({3, 1, 0});
  mesh.faces = {{0, 1, 2, 3, 4, 5}, {6, 7, 8, 9}, {0, 6, 9}};
  for (int start : {0, 1, 2, 3, 4, 5, 6, -1}) {
    const std::vector<double> d = fan_diagonals(mesh, 0, start);
    ASSERT_EQ(d.size(), 3u) << start;
    EXPECT_NEAR(d[0], std::sqrt(3.0), 1e-15);
    EXPECT_NEAR(d[1], 2.0, 1e-15);
    EXPECT_NEAR(d[2], std::sqrt(3.0), 1e-15);
  }
  for (int start : {0, 1, 2, 3}) {
    const std::vector<double> d = fan_diagonals(mesh, 1, start);
    ASSERT_EQ(d.size(), 1u);
    EXPECT_NEAR(d[0], std::sqrt(2.0), 1e-15);
  }
  EXPECT_TRUE(fan_diagonals(mesh, 2, 0).empty());
  EXPECT_THROW(fan_diagonals(mesh, 3, 0), std::out_of_range);
  EXPECT_THROW(fan_diagonals(mesh, -1, 0), std::out_of_range);
}

TEST(BaseMesh, UpstreamCylinderOptimized) {
  VOUSSOIR_REQUIRE_UPSTREAM_DATA(data);
  const auto path = data / "result" / "fig_14_curvature" / "Cylinder" / "base_mesh_optimized.obj";
  ASSERT_TRUE(std::filesystem::exists(path)) << path;
  const PolyMesh mesh = read_obj(path).mesh;
  BaseMesh b;
  ASSERT_NO_THROW(b = analyze_base_mesh(mesh));
  ASSERT_EQ(b.mesh.faces.size(), 475u);
  ASSERT_GE(b.least_planar_face, 0);
  const double worst = b.planarity[b.least_planar_face];
  std::printf(
      "Cylinder base_mesh_optimized: %d flipped faces, %d interior / %d boundary edges\n"
      "  worst planarity %.6g (face %d), mean edge length %.6g, ratio %.3g\n"
      "  least convex face %d (convexity %.4f)\n",
      b.flipped_faces, b.topology.interior_edge_count, b.topology.boundary_edge_count, worst,
      b.least_planar_face, b.mean_edge_length, worst / b.mean_edge_length, b.least_convex_face,
      b.convexity[b.least_convex_face]);
  EXPECT_GT(b.mean_edge_length, 0);
  EXPECT_LT(worst, 0.01 * b.mean_edge_length);
  double lo = 360, hi = 0;
  for (std::size_t e = 0; e < b.topology.edges.size(); ++e) {
    const double a = b.dihedral_deg[e];
    if (b.topology.edges[e].is_boundary()) {
      EXPECT_TRUE(std::isnan(a));
      continue;
    }
    EXPECT_GT(a, 90.0) << e;
    EXPECT_LT(a, 270.0) << e;
    lo = std::min(lo, a);
    hi = std::max(hi, a);
  }
  std::printf("  dihedral angles in [%.4f°, %.4f°]\n", lo, hi);
}

}  // namespace
}  // namespace voussoir
