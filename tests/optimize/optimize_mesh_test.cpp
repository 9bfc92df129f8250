// Base-mesh optimisation on constructed cases: a jittered flat grid becomes the regular grid
// (one edge length, planar, on the plane, boundary on the boundary); a cylinder patch keeps
// its faces planar and its vertices near the cylinder; the energy never increases within a
// solve; bad options are rejected.
#include "voussoir/optimize/optimize_mesh.h"

#include <gtest/gtest.h>

#include <Eigen/Core>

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
  o.polygons.tolerance = 0.05;  // K_F split by fan diagonals: the jittered quads differ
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

// The result does not depend on the CPU's cache sizes, which Eigen reads at run time to block
// its dense matrix products (docs/determinism.md): the same bits with tiny and large caches.
TEST(OptimizeMesh, SameBitsWhateverTheCacheSizes) {
  const PolyMesh jittered = grid(12, 0.15, 4.0);
  MeshOptimizationOptions o;
  o.edge_clusters = 2;
  o.dihedral_clusters = 2;
  std::ptrdiff_t l1 = 0, l2 = 0, l3 = 0;
  Eigen::internal::manage_caching_sizes(Eigen::GetAction, &l1, &l2, &l3);
  Eigen::setCpuCacheSizes(1024, 4096, 16384);
  const MeshOptimizationResult small = optimize_mesh(jittered, jittered, o);
  Eigen::setCpuCacheSizes(1 << 20, 1 << 23, 1 << 26);
  const MeshOptimizationResult large = optimize_mesh(jittered, jittered, o);
  Eigen::setCpuCacheSizes(l1, l2, l3);
  EXPECT_EQ(small.iterations, large.iterations);
  EXPECT_EQ(small.mesh.vertices, large.mesh.vertices);
}

// Progress tells the stage, the round and the time left, and reporting changes nothing.
TEST(OptimizeMesh, ProgressNamesStageRoundAndTimeLeft) {
  struct Recorder : Progress {
    std::vector<ProgressEvent> events;
    void report(const ProgressEvent& e, bool) override { events.push_back(e); }
  } recorder;
  const PolyMesh jittered = grid(6, 0.15, 4.0);
  MeshOptimizationOptions o;
  o.edge_clusters = 2;
  o.dihedral_clusters = 2;
  const MeshOptimizationResult with = optimize_mesh(jittered, jittered, o, &recorder);
  const MeshOptimizationResult without = optimize_mesh(jittered, jittered, o);
  EXPECT_EQ(with.mesh.vertices, without.mesh.vertices);
  bool e1 = false, e2 = false;
  for (const ProgressEvent& e : recorder.events) {
    e1 = e1 || e.stage == "optimize-mesh E1";
    e2 = e2 || e.stage == "optimize-mesh E2";
    EXPECT_NE(e.message.find("round "), std::string::npos) << e.message;
    EXPECT_NE(e.message.find(" s left"), std::string::npos) << e.message;
  }
  EXPECT_TRUE(e1 && e2);
}

TEST(OptimizeMesh, CylinderPatchStaysPlanarAndClose) {
  const PolyMesh jittered = grid(6, 0.15, 4.0);
  MeshOptimizationOptions o;
  o.edge_clusters = 2;
  o.dihedral_clusters = 2;
  const MeshOptimizationResult r = optimize_mesh(jittered, jittered, o);
  EXPECT_LT(r.after.terms.edge, 0.1 * r.before.terms.edge);
  EXPECT_LT(r.after.terms.dihedral, 0.1 * r.before.terms.dihedral);
  EXPECT_LE(r.after.fidelity.worst_planarity, o.max_planarity);
  EXPECT_TRUE(r.planarity_met);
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
  // The stages ran in order: E1 rounds, E2 rounds, then the planarising solves (none when E2
  // left the faces planar enough).
  ASSERT_GE(r.solves.size(), 2u);
  EXPECT_EQ(r.solves.front().stage, "E1");
  const std::vector<std::string> order = {"E1", "E2", "planarize"};
  std::size_t stage = 0;
  for (const MeshSolveRecord& s : r.solves) {
    while (stage < order.size() && s.stage != order[stage]) ++stage;
    ASSERT_LT(stage, order.size()) << "stage " << s.stage << " out of order";
  }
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
  EXPECT_LE(shape.after.fidelity.worst_planarity, o.max_planarity);
}

// The distance bound holds at the end: the cylinder patch, which clustering pulls 0.1 h off
// its surface, ends within a bound of 0.03 h, planar to 0.02 h, without a fallback; the
// vertices that went beyond the solver's radius got a larger weight on the way.
TEST(OptimizeMesh, SurfaceBoundHoldsAtTheEnd) {
  const PolyMesh jittered = grid(6, 0.15, 4.0);
  MeshOptimizationOptions o;
  o.edge_clusters = 2;
  o.dihedral_clusters = 2;
  o.max_surface_distance = std::numeric_limits<double>::infinity();
  const MeshOptimizationResult free = optimize_mesh(jittered, jittered, o);
  o.max_surface_distance = 0.03;
  const MeshOptimizationResult bounded = optimize_mesh(jittered, jittered, o);
  EXPECT_TRUE(free.surface_bound_met);  // no bound
  EXPECT_GT(free.after.fidelity.max_distance, 0.03);
  EXPECT_TRUE(bounded.surface_bound_met);
  EXPECT_TRUE(bounded.planarity_met);
  EXPECT_FALSE(bounded.fell_back);
  EXPECT_LE(bounded.after.fidelity.max_distance, 0.03);
  EXPECT_LE(bounded.after.fidelity.max_boundary_distance, 0.03);
  EXPECT_LE(bounded.after.fidelity.worst_planarity, o.max_planarity);
  int raised = 0;
  for (const MeshSolveRecord& s : bounded.solves) raised += s.beyond_bound;
  EXPECT_GT(raised, 0);
  // Still clustered: the edge energy drops to a tenth of the input's.
  EXPECT_LT(bounded.after.terms.edge, 0.1 * bounded.before.terms.edge);
  o.max_surface_distance = 0;
  EXPECT_THROW(optimize_mesh(jittered, jittered, o), std::invalid_argument);
}

// When the clustered mesh cannot keep the bound (clustering weighted a million times over
// the bound's largest weight), the result is the valid mesh nearest to it from the input,
// said so; with a bound no planar mesh keeps, the result says it breaks it.
TEST(OptimizeMesh, ABoundTheClustersCannotKeepFallsBackToAValidMesh) {
  const PolyMesh jittered = grid(6, 0.15, 4.0);
  MeshOptimizationOptions o;
  o.edge_clusters = 1;
  o.dihedral_clusters = 1;
  o.weights.edge = o.weights.dihedral = o.weights.polygon = 1e12;
  o.max_surface_distance = 0.02;
  const MeshOptimizationResult r = optimize_mesh(jittered, jittered, o);
  EXPECT_TRUE(r.fell_back);
  EXPECT_TRUE(r.surface_bound_met);
  EXPECT_TRUE(r.planarity_met);
  EXPECT_LE(r.after.fidelity.max_distance, 0.02);
  EXPECT_LE(r.after.fidelity.worst_planarity, o.max_planarity);
  EXPECT_GE(r.kept_fraction, 0);
  EXPECT_LT(r.kept_fraction, 1);
  bool fallback_solve = false;
  for (const MeshSolveRecord& s : r.solves)
    fallback_solve = fallback_solve || s.stage == "fallback";
  EXPECT_TRUE(fallback_solve);

  o.max_planarity = 1e-14;  // no solve gets a curved patch this planar
  const MeshOptimizationResult none = optimize_mesh(jittered, jittered, o);
  EXPECT_FALSE(none.planarity_met);
  EXPECT_FALSE(none.fell_back);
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

// A spent time budget starts no E1 or E2 round, but a planarizing solve still runs (the
// input is not planar enough): the mesh is planar and convex. (The solver's stop hook, which ends a
// solve under way, is tested in local_global_test.cpp.)
TEST(OptimizeMesh, SpentTimeBudgetStillGivesAPlanarMesh) {
  PolyMesh jittered = grid(6, 0.15, 4.0);
  // Vertices alternately 0.04 in and out along the radius (y is the cylinder's axis): faces
  // 0.04 off planar, beyond 0.02 h.
  for (std::size_t v = 0; v < jittered.vertices.size(); ++v) {
    Vec3& p = jittered.vertices[v];
    const double s = ((v % 7) + (v / 7)) % 2 == 0 ? 1.01 : 0.99;
    p.x *= s, p.z *= s;
  }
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
  EXPECT_LE(r.after.fidelity.worst_planarity, o.max_planarity);
  const BaseMesh after = analyze_base_mesh(r.mesh);
  EXPECT_GT(after.convexity[after.least_convex_face], 0);

  o.time_budget_seconds = std::numeric_limits<double>::infinity();
  const MeshOptimizationResult full = optimize_mesh(jittered, jittered, o);
  EXPECT_FALSE(full.stopped_by_time_budget);
  EXPECT_GT(full.solves.size(), 2u);
}

}  // namespace
}  // namespace voussoir
