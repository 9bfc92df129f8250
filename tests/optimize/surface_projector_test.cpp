// Tests for closest points on a polygon surface and its boundary.
#include "voussoir/optimize/surface_projector.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>
#include <thread>
#include <utility>
#include <vector>

namespace voussoir {
namespace {

double dist(Vec3 a, Vec3 b) { return norm(a - b); }

void expect_vec_near(Vec3 a, Vec3 b, double tol) {
  EXPECT_NEAR(a.x, b.x, tol);
  EXPECT_NEAR(a.y, b.y, tol);
  EXPECT_NEAR(a.z, b.z, tol);
}

/// The unit square [0,1]² at z = 0, split into two quads along x = 0.5.
PolyMesh split_square() {
  PolyMesh mesh;
  mesh.vertices = {{0, 0, 0}, {0.5, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0.5, 1, 0}, {1, 1, 0}};
  mesh.faces = {{0, 1, 4, 3}, {1, 2, 5, 4}};
  return mesh;
}

/// A grid of n x n quads over [x0, x1]² (vertex index = (n + 1) * row + column), lifted by
/// z = height(x, y).
template <class Height>
PolyMesh grid(int n, double x0, double x1, Height height) {
  PolyMesh mesh;
  for (int r = 0; r <= n; ++r)
    for (int c = 0; c <= n; ++c) {
      const double x = x0 + (x1 - x0) * c / n, y = x0 + (x1 - x0) * r / n;
      mesh.vertices.push_back({x, y, height(x, y)});
    }
  for (int r = 0; r < n; ++r)
    for (int c = 0; c < n; ++c) {
      const int v = (n + 1) * r + c;
      mesh.faces.push_back({v, v + 1, v + n + 2, v + n + 1});
    }
  return mesh;
}

PolyMesh saddle_grid() {
  return grid(20, -1, 1, [](double x, double y) { return x * x - y * y; });
}

/// The unit cube as 6 quads, oriented outward.
PolyMesh cube() {
  PolyMesh mesh;
  for (int i = 0; i < 8; ++i)
    mesh.vertices.push_back({double(i & 1), double((i >> 1) & 1), double(i >> 2)});
  mesh.faces = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  return mesh;
}

/// Closest point of segment [a, b] to p.
Vec3 closest_on_segment(Vec3 p, Vec3 a, Vec3 b) {
  const Vec3 d = b - a;
  const double t = std::clamp(dot(p - a, d) / dot(d, d), 0.0, 1.0);
  return a + t * d;
}

/// Brute force closest point of triangle abc to p: the projection on its plane if it falls
/// inside, else the closest point of its three sides.
Vec3 closest_on_triangle(Vec3 p, Vec3 a, Vec3 b, Vec3 c) {
  const Vec3 n = cross(b - a, c - a);
  const Vec3 q = p - (dot(p - a, n) / dot(n, n)) * n;
  const bool inside = dot(cross(b - a, q - a), n) >= 0 && dot(cross(c - b, q - b), n) >= 0 &&
                      dot(cross(a - c, q - c), n) >= 0;
  if (inside) return q;
  Vec3 best = closest_on_segment(p, a, b);
  for (Vec3 e : {closest_on_segment(p, b, c), closest_on_segment(p, c, a)})
    if (dist(p, e) < dist(p, best)) best = e;
  return best;
}

TEST(SurfaceProjector, PointAbovePlanarSquareProjectsStraightDown) {
  const SurfaceProjector projector(split_square());
  EXPECT_EQ(projector.triangle_count(), 4);
  EXPECT_EQ(projector.boundary_segment_count(), 6);
  EXPECT_TRUE(projector.has_boundary());
  for (Vec3 p : {Vec3{0.3, 0.7, 2.0}, Vec3{0.75, 0.125, -1.5}, Vec3{0.5, 0.5, 0.25}}) {
    const Vec3 q = projector.closest_point(p);
    EXPECT_EQ(q, (Vec3{p.x, p.y, 0})) << p.x << " " << p.y << " " << p.z;
  }
}

TEST(SurfaceProjector, PointOutsideSquareProjectsToEdgeOrCorner) {
  const SurfaceProjector projector(split_square());
  expect_vec_near(projector.closest_point({1.5, 0.25, 1}), {1, 0.25, 0}, 1e-15);  // edge x = 1
  expect_vec_near(projector.closest_point({0.6, -2, -1}), {0.6, 0, 0}, 1e-15);    // edge y = 0
  expect_vec_near(projector.closest_point({-1, 2, 0.5}), {0, 1, 0}, 1e-15);       // corner
  expect_vec_near(projector.closest_point({3, -3, 0}), {1, 0, 0}, 1e-15);         // corner
}

TEST(SurfaceProjector, NonPlanarQuadMatchesBruteForceOverFanTriangles) {
  PolyMesh quad;
  quad.vertices = {{0, 0, 0}, {1, 0, 0.2}, {1.2, 1, 1}, {0, 1, -0.3}};
  quad.faces = {{0, 1, 2, 3}};
  const SurfaceProjector projector(quad);
  ASSERT_EQ(projector.triangle_count(), 2);
  const auto& v = quad.vertices;
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1, 2);
  for (int i = 0; i < 200; ++i) {
    const Vec3 p{u(rng), u(rng), u(rng)};
    const Vec3 t1 = closest_on_triangle(p, v[0], v[1], v[2]);
    const Vec3 t2 = closest_on_triangle(p, v[0], v[2], v[3]);
    const Vec3 expected = dist(p, t1) <= dist(p, t2) ? t1 : t2;
    const Vec3 q = projector.closest_point(p);
    EXPECT_NEAR(dist(p, q), dist(p, expected), 1e-12);
    expect_vec_near(q, expected, 1e-9);
  }
}

TEST(SurfaceProjector, BoundaryProjectionOfInteriorPointGoesToNearestBoundaryEdge) {
  const SurfaceProjector projector(grid(2, 0, 2, [](double, double) { return 0.0; }));
  EXPECT_EQ(projector.triangle_count(), 8);
  EXPECT_EQ(projector.boundary_segment_count(), 8);
  // Distances to the sides x = 0, x = 2, y = 0, y = 2: 0.5, 1.5, 0.8, 1.2.
  expect_vec_near(projector.closest_boundary_point({0.5, 0.8, 0.3}), {0, 0.8, 0}, 1e-15);
  expect_vec_near(projector.closest_boundary_point({1.1, 1.7, 0}), {1.1, 2, 0}, 1e-15);
  // Near the interior vertex (1, 1), which is not on the boundary.
  expect_vec_near(projector.closest_boundary_point({1.05, 0.9, 0}), {1.05, 0, 0}, 1e-15);
}

TEST(SurfaceProjector, ClosedCubeHasNoBoundary) {
  const SurfaceProjector projector(cube());
  EXPECT_EQ(projector.triangle_count(), 12);
  EXPECT_FALSE(projector.has_boundary());
  EXPECT_EQ(projector.boundary_segment_count(), 0);
  EXPECT_THROW(projector.closest_boundary_point({0.5, 0.5, 0.5}), std::logic_error);
  EXPECT_THROW(projector.segments_near({0.5, 0.5, 0.5}, 1), std::logic_error);
  // From the centre-ish interior point, the nearest face is x = 0.
  expect_vec_near(projector.closest_point({0.2, 0.5, 0.45}), {0, 0.5, 0.45}, 1e-15);
}

// Tracked points (a random walk each, steps below and above the skin) get the closest point
// of the whole surface (and boundary) at every step: from their lists while they stay within
// the skin, from a new list when they leave it; distinct points may be queried concurrently.
TEST(TrackedClosestPoints, AnswersAsTheWholeSurfaceAlongRandomWalks) {
  const SurfaceProjector projector(saddle_grid());
  EXPECT_EQ(projector.triangle_count(), 800);
  EXPECT_EQ(projector.boundary_segment_count(), 80);
  TrackedClosestPoints surface(projector, false, 50, 0.05), boundary(projector, true, 50, 0.05);
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> uxy(-1.2, 1.2), uz(-0.6, 0.6), step(-0.03, 0.03);
  std::vector<Vec3> points(50);
  for (Vec3& p : points) p = {uxy(rng), uxy(rng), uz(rng)};
  for (int s = 0; s < 40; ++s) {
    for (int i = 0; i < 50; ++i) {
      points[i] += s % 10 == 9 ? Vec3{0.2, -0.1, 0.05} : Vec3{step(rng), step(rng), step(rng)};
      const Vec3 p = points[i], expected = projector.closest_point(p);
      const Vec3 q = surface.closest_point(i, p);
      ASSERT_NEAR(dist(p, q), dist(p, expected), 1e-12) << "point " << i << " step " << s;
      ASSERT_LT(dist(q, expected), 1e-9) << "point " << i << " step " << s;
      ASSERT_NEAR(dist(p, boundary.closest_point(i, p)),
                  dist(p, projector.closest_boundary_point(p)), 1e-12);
    }
  }
  EXPECT_THROW(TrackedClosestPoints(projector, false, 1, 0), std::invalid_argument);
  EXPECT_THROW(TrackedClosestPoints(SurfaceProjector(cube()), true, 1, 0.1), std::logic_error);
  EXPECT_THROW(projector.closest_point_among({0, 0, 0}, {}), std::invalid_argument);
}

TEST(SurfaceProjector, ConcurrentQueriesMatchSerialOnes) {
  const SurfaceProjector projector(saddle_grid());
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-1.2, 1.2);
  std::vector<Vec3> points(400);
  for (Vec3& p : points) p = {u(rng), u(rng), u(rng)};
  std::vector<Vec3> serial;
  for (Vec3 p : points) serial.push_back(projector.closest_point(p));
  std::vector<Vec3> parallel(points.size());
  std::vector<std::thread> threads;
  for (int t = 0; t < 4; ++t)
    threads.emplace_back([&, t] {
      for (std::size_t i = t; i < points.size(); i += 4)
        parallel[i] = projector.closest_point(points[i]);
    });
  for (auto& thread : threads) thread.join();
  for (std::size_t i = 0; i < points.size(); ++i) EXPECT_EQ(parallel[i], serial[i]) << i;
}

TEST(SurfaceProjector, MovedProjectorKeepsWorking) {
  SurfaceProjector a(split_square());
  SurfaceProjector b(std::move(a));
  EXPECT_EQ(b.closest_point({0.3, 0.7, 2.0}), (Vec3{0.3, 0.7, 0}));
  SurfaceProjector c(cube());
  c = std::move(b);
  EXPECT_EQ(c.triangle_count(), 4);
  EXPECT_EQ(c.closest_point({0.3, 0.7, 2.0}), (Vec3{0.3, 0.7, 0}));
}

TEST(SurfaceProjector, DegenerateFanTrianglesAreSkipped) {
  PolyMesh mesh;
  // Vertex 1 lies on the side from 0 to 2: the fan triangle (0, 1, 2) has zero area.
  mesh.vertices = {{0, 0, 0}, {1, 0, 0}, {2, 0, 0}, {2, 1, 0}};
  mesh.faces = {{0, 1, 2, 3}};
  const SurfaceProjector projector(mesh);
  EXPECT_EQ(projector.triangle_count(), 1);
  EXPECT_EQ(projector.boundary_segment_count(), 4);
  EXPECT_EQ(projector.closest_point({1.5, 0.25, 1}), (Vec3{1.5, 0.25, 0}));
}

TEST(SurfaceProjector, BadInputThrows) {
  EXPECT_THROW(SurfaceProjector(PolyMesh{}), std::invalid_argument);

  PolyMesh no_faces = split_square();
  no_faces.faces.clear();
  EXPECT_THROW(SurfaceProjector{no_faces}, std::invalid_argument);

  PolyMesh nan_coordinate = split_square();
  nan_coordinate.vertices[4].y = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(SurfaceProjector{nan_coordinate}, std::invalid_argument);

  PolyMesh infinite = split_square();
  infinite.vertices[0].z = std::numeric_limits<double>::infinity();
  EXPECT_THROW(SurfaceProjector{infinite}, std::invalid_argument);

  PolyMesh out_of_range = split_square();
  out_of_range.faces[1][2] = 6;
  EXPECT_THROW(SurfaceProjector{out_of_range}, std::invalid_argument);
  out_of_range.faces[1][2] = -1;
  EXPECT_THROW(SurfaceProjector{out_of_range}, std::invalid_argument);

  PolyMesh flat;  // only zero-area triangles
  flat.vertices = {{0, 0, 0}, {1, 1, 1}, {2, 2, 2}, {3, 3, 3}};
  flat.faces = {{0, 1, 2, 3}};
  EXPECT_THROW(SurfaceProjector{flat}, std::invalid_argument);

  const SurfaceProjector projector(split_square());
  EXPECT_THROW(projector.closest_point({std::numeric_limits<double>::quiet_NaN(), 0, 0}),
               std::invalid_argument);
  EXPECT_THROW(projector.closest_boundary_point({0, std::numeric_limits<double>::infinity(), 0}),
               std::invalid_argument);
}

}  // namespace
}  // namespace voussoir
