// Surfaces with holes: fill_holes() closes every boundary loop but the outer one, the filled
// surface is parameterized as a disk, map_tiling() drops exactly the polygons over the holes,
// the pipeline runs, and a surface of higher genus is a clear error.
#include "voussoir/remesh/holes.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "fixtures.h"
#include "voussoir/pipeline/run.h"
#include "voussoir/remesh/map_tiling.h"
#include "voussoir/remesh/parameterize.h"

namespace voussoir {
namespace {

using testing::error_of;
using testing::rect_grid;

/// [0, 6]² in z = 0 in triangles of cells 0.5 wide, without the cells inside [2, 4]²: one
/// hole, whose boundary has 16 edges (the grid points strictly inside it are not vertices).
PolyMesh square_with_hole() {
  PolyMesh m;
  const int n = 12;
  std::vector<int> index((n + 1) * (n + 1), -1);
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i) {
      if (i > 4 && i < 8 && j > 4 && j < 8) continue;
      index[j * (n + 1) + i] = static_cast<int>(m.vertices.size());
      m.vertices.push_back({0.5 * i, 0.5 * j, 0});
    }
  auto v = [&](int i, int j) { return index[j * (n + 1) + i]; };
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      if (i >= 4 && i < 8 && j >= 4 && j < 8) continue;
      m.faces.push_back({v(i, j), v(i + 1, j), v(i + 1, j + 1)});
      m.faces.push_back({v(i, j), v(i + 1, j + 1), v(i, j + 1)});
    }
  return m;
}

Parameterization flat_uv(const PolyMesh& surface) {
  Parameterization p;
  for (const Vec3& x : surface.vertices) p.uv.push_back({x.x, x.y});
  return p;
}

TEST(FillHoles, ClosesTheInnerLoopWithAFan) {
  const PolyMesh s = square_with_hole();
  const FilledSurface f = fill_holes(s);
  EXPECT_EQ(f.holes, 1);
  ASSERT_EQ(f.hole_triangles.size(), 16u);
  EXPECT_EQ(f.mesh.vertices.size(), s.vertices.size() + 1);
  EXPECT_EQ(f.mesh.vertices.back(), (Vec3{3, 3, 0}));
  EXPECT_EQ(f.hole_triangles.front(), static_cast<int>(s.faces.size()));
  // The filled surface is a disk the parameterization takes, without folds.
  const Parameterization p = parameterize_arap(f.mesh);
  EXPECT_TRUE(p.flipped_triangles.empty());
  // A disk comes back as it is.
  const FilledSurface disk = fill_holes(f.mesh);
  EXPECT_EQ(disk.holes, 0);
  EXPECT_EQ(disk.mesh.faces, f.mesh.faces);
}

TEST(FillHoles, PolygonsOverTheHoleAreDropped) {
  const FilledSurface f = fill_holes(square_with_hole());
  // Unit squares on [0, 6]²: the four inside [2, 4]² lie over the hole.
  const MappedBaseMesh aligned =
      map_tiling(f.mesh, flat_uv(f.mesh), rect_grid(6, 6), {}, f.hole_triangles);
  EXPECT_EQ(aligned.dropped_holes, 4);
  EXPECT_EQ(aligned.kept, 32);
  EXPECT_EQ(aligned.uncovered_fraction, 0);
  // A 2 x 2 patch covers 4 of the surface's 32 (the hole not counted): 28/32 uncovered.
  EXPECT_EQ(
      map_tiling(f.mesh, flat_uv(f.mesh), rect_grid(2, 2), {}, f.hole_triangles).uncovered_fraction,
      28.0 / 32);
  // Moved by a quarter: nine squares reach into the hole, and the outer ring leaves the domain.
  const MappedBaseMesh shifted =
      map_tiling(f.mesh, flat_uv(f.mesh), rect_grid(6, 6), {1, 0, {0.25, 0.25}}, f.hole_triangles);
  EXPECT_EQ(shifted.dropped_holes, 9);
  EXPECT_EQ(shifted.dropped_outside, 11);
  EXPECT_EQ(shifted.kept, 36 - 9 - 11);
  ASSERT_EQ(shifted.tiling_fate.size(), 36u);
  EXPECT_EQ(std::count(shifted.tiling_fate.begin(), shifted.tiling_fate.end(), kTileOverHole), 9);
  EXPECT_EQ(std::count(shifted.tiling_fate.begin(), shifted.tiling_fate.end(), kTileOutside), 11);
  EXPECT_EQ(std::count(shifted.tiling_fate.begin(), shifted.tiling_fate.end(), kTileKept), 16);
  for (const auto& face : shifted.mesh.faces)
    for (int v : face) {  // no kept corner inside the hole
      const Vec3 p = shifted.mesh.vertices[v];
      EXPECT_FALSE(p.x > 2 && p.x < 4 && p.y > 2 && p.y < 4) << p.x << " " << p.y;
    }
  // Without the hole triangles the fan would be tiled like the surface.
  EXPECT_EQ(map_tiling(f.mesh, flat_uv(f.mesh), rect_grid(6, 6)).dropped_holes, 0);
}

TEST(FillHoles, ThePipelineRunsOnASurfaceWithAHole) {
  RunOptions o;
  o.surface = square_with_hole();
  o.tiling = NamedTiling{"4^4"};
  o.placement.scale = 0.5;
  o.thickness = 0.1;
  o.edge_clusters = 1, o.dihedral_clusters = 1;
  const RunResult r = run_pipeline(o);
  EXPECT_EQ(r.surface_holes, 1);
  ASSERT_TRUE(r.remeshed);
  EXPECT_GE(r.remeshed->dropped_holes, 16);  // the hole is 2 x 2, the squares 0.5 wide
  EXPECT_GT(r.remeshed->kept, 80);
  EXPECT_TRUE(r.build.metrics.errors.eq3);
}

/// A torus (R 2, r 1) of n x n quads in triangles, without two of its triangles far apart:
/// genus 1 with two boundary loops.
PolyMesh torus_with_two_holes(int n) {
  PolyMesh m;
  const double pi = 3.14159265358979323846;
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      const double u = 2 * pi * i / n, w = 2 * pi * j / n;
      m.vertices.push_back(
          {(2 + std::cos(w)) * std::cos(u), (2 + std::cos(w)) * std::sin(u), std::sin(w)});
    }
  auto v = [n](int i, int j) { return (j % n) * n + (i % n); };
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      m.faces.push_back({v(i, j), v(i + 1, j), v(i + 1, j + 1)});
      m.faces.push_back({v(i, j), v(i + 1, j + 1), v(i, j + 1)});
    }
  m.faces.erase(m.faces.begin() + n * n);  // a triangle half-way round
  m.faces.erase(m.faces.begin());
  return m;
}

TEST(FillHoles, HigherGenusIsAClearError) {
  const std::string e = error_of([] { fill_holes(torus_with_two_holes(8)); });
  EXPECT_NE(e.find("genus 1"), std::string::npos) << e;
  EXPECT_NE(e.find("only surfaces of genus 0"), std::string::npos) << e;
}

}  // namespace
}  // namespace voussoir
