// Fidelity on constructed cases with closed forms: a grid lifted off its plane is that far from
// it everywhere; a quad twisted by ±e is planar to e; boundary vertices slid
// along the surface are 0 from the surface and the slide from the input's boundary. On a
// bumpy mesh over a curved surface, every distance equals a brute-force point-to-triangle
// minimum written here (Ericson's closest point on a triangle, over every triangle).
#include "voussoir/optimize/fidelity.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>

#include "voussoir/geometry/dmath.h"

namespace voussoir {
namespace {

// An n x n grid of quads of edge `edge` in z = 0, or on the paraboloid z = k (x^2 + y^2).
PolyMesh grid(int n, double edge, double k = 0) {
  PolyMesh m;
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i) {
      const double x = i * edge, y = j * edge;
      m.vertices.push_back({x, y, k * (x * x + y * y)});
    }
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      const int a = j * (n + 1) + i;
      m.faces.push_back({a, a + 1, a + n + 2, a + n + 1});
    }
  return m;
}

// The grid's quads split into triangles (a fine triangle surface for the projector).
PolyMesh triangulated(const PolyMesh& quads) {
  PolyMesh t;
  t.vertices = quads.vertices;
  for (const auto& f : quads.faces) {
    t.faces.push_back({f[0], f[1], f[2]});
    t.faces.push_back({f[0], f[2], f[3]});
  }
  return t;
}

TEST(Fidelity, LiftedGridIsItsLiftFromThePlane) {
  const PolyMesh plane = grid(4, 0.5);
  PolyMesh lifted = plane;
  for (Vec3& p : lifted.vertices) p.z += 0.1;
  const Fidelity f = measure_fidelity(lifted, plane);
  EXPECT_DOUBLE_EQ(f.mean_edge_length, 0.5);
  for (double d : f.vertex_distance) EXPECT_NEAR(d, 0.2, 1e-15);  // 0.1 / h
  EXPECT_NEAR(f.max_distance, 0.2, 1e-15);
  EXPECT_NEAR(f.mean_distance, 0.2, 1e-15);
  ASSERT_EQ(f.face_distance.size(), lifted.faces.size());
  for (double d : f.face_distance) EXPECT_NEAR(d, 0.2, 1e-15);
  EXPECT_EQ(f.worst_planarity, 0);
  EXPECT_EQ(f.mean_planarity, 0);
}

TEST(Fidelity, TwistedQuadIsPlanarToItsTwist) {
  // Corners alternately e above and below z = 0: by symmetry the best-fit plane is z = 0, and
  // every corner is e from it and from the flat square; every edge is sqrt(1 + 4 e^2).
  const double e = 0.03;
  PolyMesh quad;
  quad.vertices = {{0, 0, e}, {1, 0, -e}, {1, 1, e}, {0, 1, -e}};
  quad.faces = {{0, 1, 2, 3}};
  PolyMesh flat = quad;
  for (Vec3& p : flat.vertices) p.z = 0;
  const Fidelity f = measure_fidelity(quad, flat);
  const double h = std::sqrt(1 + 4 * e * e);
  EXPECT_NEAR(f.mean_edge_length, h, 1e-15);
  EXPECT_NEAR(f.worst_planarity, e / h, 1e-15);
  EXPECT_DOUBLE_EQ(f.mean_planarity, f.worst_planarity);
  EXPECT_NEAR(f.max_distance, e / h, 1e-15);
  EXPECT_NEAR(f.mean_distance, e / h, 1e-15);
}

TEST(Fidelity, TrianglesCountAsPlanarAndDoNotDiluteTheMean) {
  PolyMesh m;
  m.vertices = {{0, 0, 0.03}, {1, 0, -0.03}, {1, 1, 0.03}, {0, 1, -0.03}, {2, 0, 0}};
  m.faces = {{0, 1, 2, 3}, {1, 4, 2}};
  const Fidelity f = measure_fidelity(m, m);
  EXPECT_EQ(f.face_planarity[1], 0);
  EXPECT_GT(f.face_planarity[0], 0);
  EXPECT_DOUBLE_EQ(f.mean_planarity, f.face_planarity[0]);
  EXPECT_DOUBLE_EQ(f.worst_planarity, f.face_planarity[0]);
  EXPECT_EQ(f.max_distance, 0);  // measured against itself
}

TEST(Fidelity, BoundarySlidAlongThePlaneIsMeasuredAgainstTheInputsBoundary) {
  const PolyMesh input = grid(4, 1);
  PolyMesh slid = input;
  // Every boundary vertex moves 0.25 toward the centre, in the plane.
  for (Vec3& p : slid.vertices) {
    const bool boundary = p.x == 0 || p.y == 0 || p.x == 4 || p.y == 4;
    if (!boundary) continue;
    p.x += p.x == 0 ? 0.25 : p.x == 4 ? -0.25 : 0;
    p.y += p.y == 0 ? 0.25 : p.y == 4 ? -0.25 : 0;
  }
  const SurfaceProjector surface(input);
  const Fidelity on_surface = measure_fidelity(slid, surface);
  EXPECT_EQ(on_surface.max_distance, 0);
  EXPECT_EQ(on_surface.max_boundary_distance, 0);  // no input given
  const Fidelity f = measure_fidelity(slid, surface, &surface);
  EXPECT_EQ(f.max_distance, 0);
  const double h = f.mean_edge_length;
  EXPECT_NEAR(f.max_boundary_distance * h, 0.25, 1e-15);  // a side's vertex, 0.25 from its side
}

// Ericson, Real-Time Collision Detection, 5.1.5: the closest point of triangle abc to p.
Vec3 closest_on_triangle(Vec3 p, Vec3 a, Vec3 b, Vec3 c) {
  const Vec3 ab = b - a, ac = c - a, ap = p - a;
  const double d1 = dot(ab, ap), d2 = dot(ac, ap);
  if (d1 <= 0 && d2 <= 0) return a;
  const Vec3 bp = p - b;
  const double d3 = dot(ab, bp), d4 = dot(ac, bp);
  if (d3 >= 0 && d4 <= d3) return b;
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) return a + (d1 / (d1 - d3)) * ab;
  const Vec3 cp = p - c;
  const double d5 = dot(ab, cp), d6 = dot(ac, cp);
  if (d6 >= 0 && d5 <= d6) return c;
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) return a + (d2 / (d2 - d6)) * ac;
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && d4 - d3 >= 0 && d5 - d6 >= 0)
    return b + ((d4 - d3) / ((d4 - d3) + (d5 - d6))) * (c - b);
  const double denom = 1 / (va + vb + vc);
  return a + (vb * denom) * ab + (vc * denom) * ac;
}

TEST(Fidelity, DistancesAreTheBruteForcePointToTriangleMinima) {
  const PolyMesh surface = triangulated(grid(12, 0.25, 0.15));
  PolyMesh bumpy = grid(6, 0.5, 0.15);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-0.08, 0.08);
  for (Vec3& p : bumpy.vertices) p = p + Vec3{u(rng), u(rng), u(rng)};
  const Fidelity f = measure_fidelity(bumpy, surface);
  double max = 0, sum = 0;
  for (std::size_t v = 0; v < bumpy.vertices.size(); ++v) {
    const Vec3 p = bumpy.vertices[v];
    double best = std::numeric_limits<double>::infinity();
    for (const auto& t : surface.faces)
      best = std::min(
          best, norm(p - closest_on_triangle(p, surface.vertices[t[0]], surface.vertices[t[1]],
                                             surface.vertices[t[2]])));
    EXPECT_NEAR(f.vertex_distance[v] * f.mean_edge_length, best, 1e-12) << v;
    max = std::max(max, best), sum += best;
  }
  EXPECT_NEAR(f.max_distance * f.mean_edge_length, max, 1e-12);
  EXPECT_NEAR(f.mean_distance * f.mean_edge_length, sum / bumpy.vertices.size(), 1e-12);
  EXPECT_GT(f.max_distance, 0.05);  // the case is not trivial
}

TEST(Fidelity, RefusesAnInputWithOtherFaces) {
  const PolyMesh a = grid(3, 1);
  PolyMesh b = grid(3, 1);
  b.faces.pop_back();
  EXPECT_THROW(measure_fidelity(a, a, &b), std::invalid_argument);
  PolyMesh bad = a;
  bad.vertices[0].x = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(measure_fidelity(bad, a), std::invalid_argument);
}

}  // namespace
}  // namespace voussoir
