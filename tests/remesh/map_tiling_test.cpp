// Mapping a tiling onto a parameterized surface: exact on a flat square, drops what lies
// outside or apart, keeps the surface's orientation, and fails clearly when nothing is left.
#include "voussoir/remesh/map_tiling.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "fixtures.h"
#include "voussoir/geometry/dmath.h"
#include "voussoir/mesh/base_mesh.h"
#include "voussoir/remesh/parameterize.h"
#include "voussoir/remesh/surfaces.h"

namespace voussoir {
namespace {

using testing::rect_grid;

using testing::error_of;

/// The identity parameterization of a flat surface in z = 0: uv = (x, y).
Parameterization flat_uv(const PolyMesh& surface) {
  Parameterization p;
  for (const Vec3& v : surface.vertices) p.uv.push_back({v.x, v.y});
  return p;
}

/// Newell normal of a polygon (not normalized; its length is twice the area).
Vec3 polygon_normal(const PolyMesh& m, const std::vector<int>& f) {
  Vec3 n{0, 0, 0};
  for (std::size_t k = 0; k < f.size(); ++k)
    n += cross(m.vertices[f[k]], m.vertices[f[(k + 1) % f.size()]]);
  return n;
}

TEST(MapTiling, SquareGridOnAFlatSquareIsExact) {
  // The surface: [-2, 2]² in z = 0, triangulated finer than the tiling and not aligned with it
  // (step 4/7), so tiling vertices fall inside triangles and on their edges.
  const PolyMesh surface = hypar_surface(4, 0, 7);
  const PolyMesh tiling = rect_grid(4, 4);  // 4^4: unit squares on [0, 4]²
  const MappedBaseMesh r = map_tiling(surface, flat_uv(surface), tiling, {1, 0, {-2, -2}});
  EXPECT_EQ(r.kept, 16);
  EXPECT_EQ(r.dropped_outside, 0);
  EXPECT_EQ(r.dropped_disconnected, 0);
  EXPECT_EQ(r.dropped_nonmanifold, 0);
  EXPECT_FALSE(r.reversed);
  ASSERT_EQ(r.mesh.vertices.size(), 25u);
  EXPECT_EQ(r.mesh.faces, tiling.faces);  // every vertex used, in tiling order
  for (std::size_t v = 0; v < r.mesh.vertices.size(); ++v) {
    EXPECT_EQ(r.tiling_vertex[v], static_cast<int>(v));
    const Vec3 expected = tiling.vertices[v] - Vec3{2, 2, 0};
    EXPECT_NEAR(r.mesh.vertices[v].x, expected.x, 1e-12);
    EXPECT_NEAR(r.mesh.vertices[v].y, expected.y, 1e-12);
    EXPECT_NEAR(r.mesh.vertices[v].z, 0, 1e-12);
  }
  for (int f = 0; f < 16; ++f) EXPECT_EQ(r.tiling_face[f], f);
}

TEST(MapTiling, PlacementScalesThenRotatesThenTranslates) {
  const PolyMesh surface = hypar_surface(4, 0, 4);
  PolyMesh square;
  square.vertices = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}};
  square.faces = {{0, 1, 2, 3}};
  const MappedBaseMesh r = map_tiling(surface, flat_uv(surface), square, {0.5, 90, {0.25, -0.5}});
  ASSERT_EQ(r.kept, 1);
  // p -> R(90°) (0.5 p) + (0.25, -0.5).
  const Vec3 expected[4] = {{0.25, -0.5, 0}, {0.25, 0, 0}, {-0.25, 0, 0}, {-0.25, -0.5, 0}};
  for (int v = 0; v < 4; ++v) {
    EXPECT_NEAR(r.mesh.vertices[v].x, expected[v].x, 1e-12) << v;
    EXPECT_NEAR(r.mesh.vertices[v].y, expected[v].y, 1e-12) << v;
  }
}

TEST(MapTiling, PolygonsOutsideTheDomainAreDroppedAndCounted) {
  const PolyMesh surface = hypar_surface(4, 0, 5);
  // 6 x 6 squares on [-3, 3]²: the 16 inside [-2, 2]² stay, the ring of 20 around them goes.
  const MappedBaseMesh r = map_tiling(surface, flat_uv(surface), rect_grid(6, 6), {1, 0, {-3, -3}});
  EXPECT_EQ(r.kept, 16);
  EXPECT_EQ(r.dropped_outside, 20);
  EXPECT_EQ(r.dropped_disconnected, 0);
  EXPECT_EQ(r.mesh.vertices.size(), 25u);  // unused vertices removed
  for (const Vec3& p : r.mesh.vertices) {
    EXPECT_LE(std::abs(p.x), 2 + 1e-12);
    EXPECT_LE(std::abs(p.y), 2 + 1e-12);
  }
  for (int f : r.tiling_face)
    EXPECT_TRUE(f % 6 >= 1 && f % 6 <= 4 && f / 6 >= 1 && f / 6 <= 4) << f;
}

TEST(MapTiling, FacesFollowTheSurfaceOrientation) {
  const PolyMesh surface = hypar_surface(4, 0, 4);
  PolyMesh clockwise = rect_grid(2, 2);
  for (auto& f : clockwise.faces) std::reverse(f.begin(), f.end());
  // Tiling faces in either orientation come out counter-clockwise about the surface normal.
  const MappedBaseMesh a = map_tiling(surface, flat_uv(surface), clockwise, {1, 0, {-1, -1}});
  EXPECT_FALSE(a.reversed);
  for (const auto& f : a.mesh.faces) EXPECT_GT(polygon_normal(a.mesh, f).z, 0);
  // A uv map that reverses the orientation (uv = (x, -y)): the faces are reversed again, and
  // the tiling lands mirrored in 3D.
  Parameterization mirrored = flat_uv(surface);
  for (Uv& p : mirrored.uv) p[1] = -p[1];
  const MappedBaseMesh b = map_tiling(surface, mirrored, rect_grid(2, 2), {1, 0, {-1, -1}});
  EXPECT_TRUE(b.reversed);
  EXPECT_EQ(b.kept, 4);
  for (const auto& f : b.mesh.faces) EXPECT_GT(polygon_normal(b.mesh, f).z, 0);
  for (std::size_t v = 0; v < b.mesh.vertices.size(); ++v) {
    const Vec3 t = rect_grid(2, 2).vertices[b.tiling_vertex[v]];
    EXPECT_NEAR(b.mesh.vertices[v].x, t.x - 1, 1e-12);
    EXPECT_NEAR(b.mesh.vertices[v].y, -(t.y - 1), 1e-12);
  }
}

TEST(MapTiling, OntoADomeGivesAnOutwardBaseMeshWithNearUnitEdges) {
  const PolyMesh dome = dome_surface(10, 60, 12);
  const Parameterization uv = parameterize_arap(dome);
  const MappedBaseMesh r = map_tiling(dome, uv, rect_grid(20, 20), {1, 0, {-10, -10}});
  EXPECT_GT(r.kept, 250);  // the cap's uv domain is about a disk of radius 10.4
  EXPECT_GT(r.dropped_outside, 0);
  EXPECT_EQ(r.kept + r.dropped_outside + r.dropped_disconnected + r.dropped_nonmanifold, 400);
  const BaseMesh base = analyze_base_mesh(r.mesh);
  EXPECT_EQ(base.flipped_faces, 0);
  const double c = -10 * dmath::cos(60 * std::numbers::pi / 180);
  for (std::size_t f = 0; f < r.mesh.faces.size(); ++f)
    EXPECT_GT(dot(base.normal[f], base.centroid[f] - Vec3{0, 0, c}), 0)
        << "face " << f << " points inward";
  // Unit tiling edges stretch by the parameterization's singular values (chords: a bit less).
  for (double len : base.edge_length) {
    EXPECT_GT(len, 0.85);
    EXPECT_LT(len, 1.2);
  }
  // Every vertex lies on the dome's triangles: within the chord sag of the sphere.
  for (const Vec3& p : r.mesh.vertices) EXPECT_NEAR(norm(p - Vec3{0, 0, c}), 10, 0.05);
}

TEST(MapTiling, KeepsTheLargestPieceAndUndoesPinches) {
  const PolyMesh surface = hypar_surface(20, 0, 10);  // [-10, 10]²
  // A 3 x 3 block and a lone square apart from it.
  PolyMesh two = rect_grid(3, 3);
  const int n = static_cast<int>(two.vertices.size());
  two.vertices.insert(two.vertices.end(), {{5, 0, 0}, {6, 0, 0}, {6, 1, 0}, {5, 1, 0}});
  two.faces.push_back({n, n + 1, n + 2, n + 3});
  const MappedBaseMesh a = map_tiling(surface, flat_uv(surface), two);
  EXPECT_EQ(a.kept, 9);
  EXPECT_EQ(a.dropped_disconnected, 1);
  EXPECT_EQ(a.mesh.vertices.size(), 16u);

  // A 3 x 3 grid without squares 2 and 4 (face j * 3 + i is square (i, j)): squares 1 and 5
  // touch only at the corner (2, 1) but are joined around the ring, a pinch. The fan of the
  // lower face (1) stays, square 5 goes.
  PolyMesh ring = rect_grid(3, 3);
  ring.faces.erase(ring.faces.begin() + 4);
  ring.faces.erase(ring.faces.begin() + 2);
  const MappedBaseMesh b = map_tiling(surface, flat_uv(surface), ring);
  EXPECT_EQ(b.dropped_nonmanifold, 1);
  EXPECT_EQ(b.dropped_disconnected, 0);
  EXPECT_EQ(b.kept, 6);
  EXPECT_EQ(b.tiling_face, (std::vector<int>{0, 1, 2, 4, 5, 6}));  // indices into ring.faces
  EXPECT_NO_THROW(analyze_base_mesh(b.mesh));
}

TEST(MapTiling, NothingInsideAndBadInputAreClearErrors) {
  const PolyMesh surface = hypar_surface(4, 0, 4);
  const Parameterization uv = flat_uv(surface);
  const std::string msg = error_of([&] {
    map_tiling(surface, uv, rect_grid(4, 4), {1, 0, {100, 100}});
  });
  EXPECT_NE(msg.find("no tiling polygon lies inside the uv domain (all 16 dropped): the domain "
                     "spans [-2, 2] x [-2, "
                     "2], the placed tiling [100, 104] x [100, 104]"),
            std::string::npos)
      << msg;
  EXPECT_NE(error_of([&] {
              map_tiling(surface, uv, rect_grid(1, 1), {0, 0, {0, 0}});
            }).find("scale must be a positive number, got 0"),
            std::string::npos);
  Parameterization short_uv = uv;
  short_uv.uv.pop_back();
  EXPECT_NE(error_of([&] {
              map_tiling(surface, short_uv, rect_grid(1, 1));
            }).find("24 uv points for 25 surface vertices"),
            std::string::npos);
  EXPECT_NE(error_of([&] {
              map_tiling(rect_grid(2, 2), flat_uv(rect_grid(2, 2)), rect_grid(1, 1));
            }).find("surface face 0 has 4 vertices"),
            std::string::npos);
  PolyMesh bad_tiling = rect_grid(1, 1);
  bad_tiling.faces[0].push_back(9);
  EXPECT_NE(error_of([&] {
              map_tiling(surface, uv, bad_tiling);
            }).find("tiling face 0 has vertex index 9 out of range"),
            std::string::npos);
}

}  // namespace
}  // namespace voussoir
