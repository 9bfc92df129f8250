// Base-mesh optimisation on constructed cases: a jittered flat grid becomes the regular grid
// (one edge length, planar, on the plane, boundary on the boundary); a cylinder patch keeps
// its faces planar and its vertices near the cylinder; the energy never increases within a
// solve; bad options are rejected.
#include "voussoir/optimize/optimize_mesh.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>
#include <random>

#include "voussoir/geometry/dmath.h"
#include "voussoir/mesh/base_mesh.h"

namespace voussoir {
namespace {

// An n x n grid of unit quads in z = 0 (or bent around the y axis on a cylinder of radius R),
// with interior vertices jittered by up to `jitter` in the parameter plane.
PolyMesh grid(int n, double jitter, double radius = 0, unsigned seed = 3) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-jitter, jitter);
  PolyMesh m;
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i) {
      const bool interior = i > 0 && j > 0 && i < n && j < n;
      double s = i + (interior ? u(rng) : 0), t = j + (interior ? u(rng) : 0);
      if (radius > 0)
        m.vertices.push_back({radius * dmath::sin(s / radius), t, radius * dmath::cos(s / radius)});
      else
        m.vertices.push_back({s, t, 0});
    }
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      const int a = j * (n + 1) + i;
      m.faces.push_back({a, a + 1, a + n + 2, a + n + 1});
    }
  return m;
}

TEST(OptimizeMesh, JitteredFlatGridBecomesRegular) {
  const PolyMesh jittered = grid(5, 0.2);
  const PolyMesh plane = grid(5, 0);
  MeshOptimizationOptions o;
  o.edge_clusters = 1;
  o.dihedral_clusters = 1;
  const MeshOptimizationResult r = optimize_mesh(jittered, plane, o);
  EXPECT_GT(r.before.terms.edge, 0.05);
  EXPECT_LT(r.after.terms.edge, 1e-4 * r.before.terms.edge);
  // Closeness is a penalty weighed against edge strain: the grid stretches slightly (its edges
  // are longer than 1 on average at the start) and the boundary follows, by a few percent of
  // an edge.
  EXPECT_NEAR(r.edges.centroid.at(0), 1, 0.01);
  EXPECT_LT(r.after.worst_planarity, 1e-9);
  EXPECT_LT(r.after.worst_surface_distance, 0.03);
  EXPECT_LT(r.after.worst_boundary_distance, 0.03);
  for (Vec3 p : r.mesh.vertices) EXPECT_NEAR(p.z, 0, 1e-9);  // stays in the plane
  EXPECT_EQ(r.after.polygon_clusters, 1);
  EXPECT_GT(r.before.polygon_clusters, 1);
  // Faces and vertex order are the input's.
  EXPECT_EQ(r.mesh.faces, jittered.faces);
  ASSERT_EQ(r.mesh.vertices.size(), jittered.vertices.size());
  // Nearly the regular grid: every vertex within 0.03 of its grid position (it started up to
  // 0.28 away).
  for (std::size_t v = 0; v < plane.vertices.size(); ++v)
    EXPECT_LT(norm(r.mesh.vertices[v] - plane.vertices[v]), 0.03) << v;
}

TEST(OptimizeMesh, CylinderPatchStaysPlanarAndClose) {
  const PolyMesh jittered = grid(6, 0.15, 4.0);
  MeshOptimizationOptions o;
  o.edge_clusters = 2;
  o.dihedral_clusters = 2;
  const MeshOptimizationResult r = optimize_mesh(jittered, jittered, o);
  EXPECT_LT(r.after.terms.edge, 0.1 * r.before.terms.edge);
  EXPECT_LT(r.after.terms.dihedral, 0.1 * r.before.terms.dihedral);
  EXPECT_LT(r.after.worst_planarity, 1e-3 * r.after.mean_edge_length);
  // E2's shape form pulls the polygons to one template harder than the diagonal form did, at a
  // little closeness: 0.067 of the mean edge here, against 0.047 with --e2-diagonals.
  EXPECT_LT(r.after.worst_surface_distance, 0.1 * r.after.mean_edge_length);
  // Every solve of the schedule has a non-increasing energy.
  std::size_t at = 0;
  for (const MeshSolveRecord& s : r.solves) {
    for (int k = 1; k <= s.iterations; ++k)
      ASSERT_LE(r.energy_trace[at + k], r.energy_trace[at + k - 1]);
    at += s.iterations + 1;
  }
  EXPECT_EQ(at, r.energy_trace.size());
  // The stages ran in order: E1 rounds, E2 rounds, then the planarising solve.
  ASSERT_GE(r.solves.size(), 3u);
  EXPECT_EQ(r.solves.front().stage, "E1");
  EXPECT_EQ(r.solves.back().stage, "planarize");
  // Faces stay convex.
  const BaseMesh after = analyze_base_mesh(r.mesh);
  EXPECT_GT(after.convexity[after.least_convex_face], 0);
}

// E2's shape form makes the polygons of each edge-ID group congruent: no group is split by
// its fan diagonals afterwards, and they come out no worse than with the diagonal form.
TEST(OptimizeMesh, ShapeFormOfE2MakesEachGroupCongruent) {
  const PolyMesh jittered = grid(6, 0.15, 4.0);
  MeshOptimizationOptions o;
  o.edge_clusters = 2;
  o.dihedral_clusters = 2;
  const MeshOptimizationResult shape = optimize_mesh(jittered, jittered, o);
  o.e2_shape = false;
  const MeshOptimizationResult diagonals = optimize_mesh(jittered, jittered, o);
  EXPECT_EQ(shape.after.polygon_clusters, shape.after.edge_id_groups);
  EXPECT_LE(shape.after.polygon_clusters, diagonals.after.polygon_clusters);
  EXPECT_LT(shape.after.worst_planarity, 1e-3 * shape.after.mean_edge_length);
}

// The distance bound raises the closeness weights of the vertices beyond it: the cylinder
// patch ends nearer its surface than without, and surface_bound_met says whether it ended
// within the bound.
TEST(OptimizeMesh, SurfaceBoundPullsTheMeshBackToTheSurface) {
  const PolyMesh jittered = grid(6, 0.15, 4.0);
  MeshOptimizationOptions o;
  o.edge_clusters = 2;
  o.dihedral_clusters = 2;
  const MeshOptimizationResult free = optimize_mesh(jittered, jittered, o);
  o.max_surface_distance = 0.03;
  const MeshOptimizationResult bounded = optimize_mesh(jittered, jittered, o);
  const auto distance = [](const MeshOptimizationResult& r) {
    return std::max(r.after.worst_surface_distance, r.after.worst_boundary_distance) /
           r.after.mean_edge_length;
  };
  EXPECT_TRUE(free.surface_bound_met);  // no bound
  EXPECT_GT(distance(free), 0.03);
  EXPECT_LT(distance(bounded), 0.5 * distance(free));
  EXPECT_EQ(bounded.surface_bound_met, distance(bounded) <= 0.03);
  int raised = 0;
  for (const MeshSolveRecord& s : bounded.solves) raised += s.beyond_bound;
  EXPECT_GT(raised, 0);
  EXPECT_LT(bounded.after.worst_planarity, 1e-3 * bounded.after.mean_edge_length);
  o.max_surface_distance = 0;
  EXPECT_THROW(optimize_mesh(jittered, jittered, o), std::invalid_argument);
}

TEST(OptimizeMesh, MeasuringTheInputGivesTheBeforeQuality) {
  const PolyMesh m = grid(4, 0.2, 3.0);
  MeshOptimizationOptions o;
  o.edge_clusters = 2;
  o.dihedral_clusters = 3;
  const MeshOptimizationResult r = optimize_mesh(m, m, o);
  const MeshQuality q = measure_mesh_quality(m, m, m, 2, 3, o.polygons);
  EXPECT_EQ(q.terms.edge, r.before.terms.edge);
  EXPECT_EQ(q.terms.dihedral, r.before.terms.dihedral);
  EXPECT_EQ(q.polygon_clusters, r.before.polygon_clusters);
  EXPECT_EQ(q.worst_surface_distance, 0);
}

TEST(OptimizeMesh, RejectsBadOptions) {
  const PolyMesh m = grid(2, 0.1);
  MeshOptimizationOptions o;
  o.edge_clusters = 0;
  EXPECT_THROW(optimize_mesh(m, m, o), std::invalid_argument);
  o.edge_clusters = 1;
  o.weights.surface = 0;
  EXPECT_THROW(optimize_mesh(m, m, o), std::invalid_argument);
  o.weights.surface = 1;
  o.weights.edge = -1;
  EXPECT_THROW(optimize_mesh(m, m, o), std::invalid_argument);
  o.weights.edge = 1;
  o.max_iterations = 0;
  EXPECT_THROW(optimize_mesh(m, m, o), std::invalid_argument);
  o.max_iterations = 500;
  o.time_budget_seconds = 0;
  EXPECT_THROW(optimize_mesh(m, m, o), std::invalid_argument);
}

// A spent time budget starts no E1 or E2 round, but the planarizing solve still runs: the
// mesh is planar and convex. (The solver's stop hook, which ends a solve under way, is tested
// in local_global_test.cpp.)
TEST(OptimizeMesh, SpentTimeBudgetStillGivesAPlanarMesh) {
  const PolyMesh jittered = grid(6, 0.15, 4.0);
  MeshOptimizationOptions o;
  o.edge_clusters = 2;
  o.dihedral_clusters = 2;
  o.time_budget_seconds = 1e-9;
  const MeshOptimizationResult r = optimize_mesh(jittered, jittered, o);
  EXPECT_TRUE(r.stopped_by_time_budget);
  ASSERT_EQ(r.solves.size(), 1u);
  EXPECT_EQ(r.solves[0].stage, "planarize");
  EXPECT_GT(r.solves[0].iterations, 1);
  EXPECT_EQ(r.mesh.faces, jittered.faces);
  EXPECT_LT(r.after.worst_planarity, 1e-3 * r.after.mean_edge_length);
  const BaseMesh after = analyze_base_mesh(r.mesh);
  EXPECT_GT(after.convexity[after.least_convex_face], 0);

  o.time_budget_seconds = std::numeric_limits<double>::infinity();
  const MeshOptimizationResult full = optimize_mesh(jittered, jittered, o);
  EXPECT_FALSE(full.stopped_by_time_budget);
  EXPECT_GT(full.solves.size(), 2u);
}

}  // namespace
}  // namespace voussoir
