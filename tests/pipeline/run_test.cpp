// run_pipeline(): the outer loop's (K_E, K_D) sequence, a procedural dome that meets Eq. 3 with
// its attempts recorded and its final metrics equal to evaluate() of M', one attempt for given
// K_E/K_D, a base mesh that skips remeshing, the stop at max_attempts when Eq. 3 cannot hold,
// and std::invalid_argument for bad options.
#include "voussoir/pipeline/run.h"

#include <gtest/gtest.h>

#include "fixtures.h"

#include "metrics_compare.h"

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <utility>

#include "test_data.h"
#include "voussoir/io/obj.h"
#include "voussoir/metrics/metrics.h"
#include "voussoir/remesh/surfaces.h"

namespace voussoir {
namespace {

using testing::error_of;

/// A small, fast input: a coarse spherical dome (radius 10, 60° cap, 12 rings) tiled with
/// squares of edge 2, thickness 0.5 — a few dozen elements.
RunOptions small_dome() {
  RunOptions o;
  o.surface = dome_surface(10, 60, 12);
  o.tiling = NamedTiling{"4^4"};
  o.placement.scale = 2;
  o.thickness = 0.5;
  return o;
}

/// The default-input RunResult of small_dome(), computed once.
const RunResult& small_dome_result() {
  static const RunResult r = run_pipeline(small_dome());
  return r;
}

double stage_seconds(const RunResult& r, const std::string& stage) {
  for (const auto& [name, s] : r.seconds)
    if (name == stage) return s;
  return -1;
}

using testing::expect_same_metrics;

TEST(OuterLoop, RaisesKdTwiceAsOftenAsKe) {
  const std::pair<int, int> expected[] = {{1, 1}, {1, 2}, {2, 2}, {2, 3}, {2, 4},
                                          {3, 4}, {3, 5}, {3, 6}, {4, 6}};
  for (int k = 0; k < static_cast<int>(std::size(expected)); ++k)
    EXPECT_EQ(outer_loop_clusters(k), expected[k]) << k;
  // Each attempt raises exactly one of K_E, K_D by one; neither ever decreases; K_E <= K_D <= 2
  // K_E.
  for (int k = 1; k < 200; ++k) {
    const auto [ke0, kd0] = outer_loop_clusters(k - 1);
    const auto [ke, kd] = outer_loop_clusters(k);
    EXPECT_GE(ke, ke0) << k;
    EXPECT_GE(kd, kd0) << k;
    EXPECT_EQ((ke - ke0) + (kd - kd0), 1) << k;
    EXPECT_LE(ke, kd) << k;
    EXPECT_LE(kd, 2 * ke) << k;
  }
}

TEST(RunPipeline, SmallDomeMeetsEq3) {
  const RunOptions o = small_dome();
  const RunResult& r = small_dome_result();

  // Remeshed: the parameterization, the mapped tiling and the placed tiling are kept.
  ASSERT_TRUE(r.parameterization.has_value());
  ASSERT_TRUE(r.remeshed.has_value());
  EXPECT_TRUE(r.parameterization->flipped_triangles.empty());
  EXPECT_GT(r.remeshed->kept, 10);
  EXPECT_EQ(r.remeshed->kept, static_cast<int>(r.base_mesh.faces.size()));
  EXPECT_FALSE(r.tiling_placed.faces.empty());
  EXPECT_GT(r.remeshed->dropped_outside, 0) << "the generated tiling covers more than the domain";

  // The outer loop's attempts, in its order, the last one the first to meet Eq. 3.
  ASSERT_FALSE(r.attempts.empty());
  EXPECT_LE(static_cast<int>(r.attempts.size()), o.max_attempts);
  for (std::size_t k = 0; k < r.attempts.size(); ++k) {
    SCOPED_TRACE(k);
    const RunAttempt& a = r.attempts[k];
    EXPECT_EQ(std::make_pair(a.edge_clusters, a.dihedral_clusters),
              outer_loop_clusters(static_cast<int>(k)));
    EXPECT_GE(a.polygon_clusters, 1);
    EXPECT_GE(a.templates, a.polygon_clusters);
    EXPECT_EQ(a.errors.eq3, k + 1 == r.attempts.size())
        << "the loop stops at the first attempt that meets Eq. 3";
    EXPECT_GT(a.seconds, 0);
    for (double v : {a.errors.c_avg, a.errors.c_max, a.errors.g_avg, a.errors.g_max, a.errors.o_avg,
                     a.errors.o_max})
      EXPECT_TRUE(std::isfinite(v) && v >= 0);
  }
  EXPECT_FALSE(r.stopped_by_budget);

  // Eq. 3 holds on the final (merged) structure, whose metrics are evaluate() of its M'.
  EXPECT_TRUE(r.build.metrics.errors.eq3);
  EXPECT_TRUE(r.build.metrics.pass.all());
  EXPECT_EQ(r.build.metrics.definition, MetricDefinition::kRigorous);
  EXPECT_EQ(r.build.metrics.element_count, static_cast<int>(r.base_mesh.faces.size()));
  expect_same_metrics(evaluate(r.build.replaced, r.build.options.metrics), r.build.metrics);
  EXPECT_EQ(r.build.options.thickness, o.thickness);
  EXPECT_EQ(r.build.options.edge_clusters, r.attempts.back().edge_clusters);
  EXPECT_EQ(r.build.options.dihedral_clusters, r.attempts.back().dihedral_clusters);

  // The base mesh was optimized for the last attempt's K_E, K_D (same faces, moved vertices).
  ASSERT_TRUE(r.optimized.has_value());
  EXPECT_EQ(r.optimized->mesh.faces, r.base_mesh.faces);
  EXPECT_NE(r.optimized->mesh.vertices, r.base_mesh.vertices);

  // The merge ran and did not raise K_S.
  ASSERT_TRUE(r.merge.has_value());
  EXPECT_EQ(r.merge->templates_before, r.attempts.back().templates);
  EXPECT_LE(r.merge->templates_after, r.merge->templates_before);
  EXPECT_EQ(static_cast<int>(r.build.classes.size()), r.merge->templates_after);
  EXPECT_FALSE(r.merge->started_invalid);

  // Every stage was timed.
  for (const char* stage : {"remesh", "optimize mesh", "build", "merge"})
    EXPECT_GE(stage_seconds(r, stage), 0) << stage;
  EXPECT_NE(run_summary_line(r).find("Eq. 3 satisfied"), std::string::npos) << run_summary_line(r);
}

TEST(RunPipeline, RaisesClustersUntilEq3Holds) {
  // Without the mesh optimisation the dome fails Eq. 3 at (1, 1) (G_avg 0.0064, O_max 0.049)
  // and meets it at (1, 2) with polygon clusters split by fan diagonals; the merge then keeps
  // it.
  RunOptions o = small_dome();
  o.optimize_mesh = false;
  o.build.polygons.tolerance = 0.05;
  const RunResult r = run_pipeline(o);
  ASSERT_EQ(r.attempts.size(), 2u);
  for (int k = 0; k < 2; ++k) {
    SCOPED_TRACE(k);
    const RunAttempt& a = r.attempts[k];
    EXPECT_EQ(std::make_pair(a.edge_clusters, a.dihedral_clusters), outer_loop_clusters(k));
    EXPECT_EQ(a.errors.eq3, k == 1);
  }
  EXPECT_GT(r.attempts[0].errors.g_avg, 0.005);
  EXPECT_FALSE(r.optimized.has_value());
  EXPECT_LT(stage_seconds(r, "optimize mesh"), 0);
  EXPECT_TRUE(r.build.metrics.errors.eq3);
  EXPECT_EQ(r.build.edges.centroid.size(), 1u);
  EXPECT_EQ(r.build.dihedrals.centroid.size(), 2u);
  ASSERT_TRUE(r.merge.has_value());
  EXPECT_EQ(r.merge->templates_before, r.attempts.back().templates);
  EXPECT_LE(r.merge->templates_after, r.merge->templates_before);
  EXPECT_EQ(static_cast<int>(r.build.classes.size()), r.merge->templates_after);
  expect_same_metrics(evaluate(r.build.replaced, r.build.options.metrics), r.build.metrics);
}

TEST(RunPipeline, TheStandRequirementDecidesWhichAttemptIsAccepted) {
  // On its boundary elements the dome is wedged: every attempt stands, and the run is the
  // same as without the requirement. On one fixed element it cannot stand: every attempt is
  // tried, the first that meets Eq. 3 is the result (as without it), and no merge is kept.
  const RunResult& plain = small_dome_result();
  RunOptions o = small_dome();
  o.require_stand = StandRequirement{};
  const RunResult wedged = run_pipeline(o);
  ASSERT_EQ(wedged.attempts.size(), plain.attempts.size());
  for (const RunAttempt& a : wedged.attempts) EXPECT_EQ(a.stands, std::optional<bool>(true));
  EXPECT_EQ(wedged.build.classes.size(), plain.build.classes.size());
  o.max_attempts = static_cast<int>(plain.attempts.size()) + 1;
  o.require_stand->supports.rule = SupportRule::kList;
  o.require_stand->supports.elements = {1};
  const RunResult floating = run_pipeline(o);
  ASSERT_EQ(static_cast<int>(floating.attempts.size()), o.max_attempts);
  int first_eq3 = -1;
  for (int k = 0; k < o.max_attempts; ++k) {
    EXPECT_EQ(floating.attempts[k].stands, std::optional<bool>(false)) << k;
    if (first_eq3 < 0 && floating.attempts[k].errors.eq3) first_eq3 = k;
  }
  ASSERT_GE(first_eq3, 0);
  EXPECT_EQ(floating.result_attempt, first_eq3);
  ASSERT_TRUE(floating.merge.has_value());
  EXPECT_EQ(floating.merge->stats.accepted, 0);
  EXPECT_EQ(floating.merge->templates_after, floating.merge->templates_before);
}

TEST(RunPipeline, AQuadSurfaceIsTriangulatedOnReading) {
  // A surface exported as a quad mesh runs, as its triangulated() copy does, to the bit.
  RunOptions o;
  o.surface = testing::translation_surface(10, 0.04, 0.04);
  o.tiling = NamedTiling{"4^4"};
  o.placement.scale = 1.5;
  o.thickness = 0.3;
  o.edge_clusters = 1, o.dihedral_clusters = 2;
  o.analyze = false;
  const RunResult quads = run_pipeline(o);
  o.surface = triangulated(o.surface);
  const RunResult triangles = run_pipeline(o);
  EXPECT_GT(quads.base_mesh.faces.size(), 10u);
  EXPECT_EQ(quads.base_mesh.vertices, triangles.base_mesh.vertices);
  EXPECT_EQ(quads.base_mesh.faces, triangles.base_mesh.faces);
  EXPECT_EQ(quads.build.classes.size(), triangles.build.classes.size());
  expect_same_metrics(quads.build.metrics, triangles.build.metrics);
}

TEST(RunPipeline, GivenClustersMakeOneAttempt) {
  RunOptions o = small_dome();
  o.edge_clusters = 2;
  o.dihedral_clusters = 3;
  o.optimize_mesh = false;  // one attempt either way; keep the test fast
  o.merge_clusters = false;
  const RunResult r = run_pipeline(o);
  ASSERT_EQ(r.attempts.size(), 1u);
  EXPECT_EQ(r.attempts[0].edge_clusters, 2);
  EXPECT_EQ(r.attempts[0].dihedral_clusters, 3);
  EXPECT_EQ(r.build.edges.centroid.size(), 2u);
  EXPECT_EQ(r.build.dihedrals.centroid.size(), 3u);
  EXPECT_EQ(r.attempts[0].templates, static_cast<int>(r.build.classes.size()));
  EXPECT_EQ(r.build.metrics.errors.eq3, r.build.metrics.pass.all());
  EXPECT_EQ(r.attempts[0].errors.eq3, r.build.metrics.errors.eq3);
  EXPECT_FALSE(r.merge.has_value()) << "merge_clusters = false";
  EXPECT_LT(stage_seconds(r, "merge"), 0);
  expect_same_metrics(evaluate(r.build.replaced, r.build.options.metrics), r.build.metrics);
}

TEST(RunPipeline, BaseMeshSkipsRemeshing) {
  const PolyMesh base =
      read_obj(testing::project_datasets_dir() / "elliptic-vault/base_mesh.obj").mesh;
  RunOptions o;
  o.base_mesh = base;
  o.thickness = 0.08;
  o.edge_clusters = 1;
  o.dihedral_clusters = 3;
  o.tiling = NamedTiling{"4^4"};  // ignored with a base mesh
  const RunResult r = run_pipeline(o);
  EXPECT_FALSE(r.parameterization.has_value());
  EXPECT_FALSE(r.remeshed.has_value());
  EXPECT_TRUE(r.tiling_placed.faces.empty());
  EXPECT_TRUE(r.tiling_placed.vertices.empty());
  EXPECT_EQ(r.base_mesh.vertices, base.vertices);
  EXPECT_EQ(r.base_mesh.faces, base.faces);
  EXPECT_LT(stage_seconds(r, "remesh"), 0);
  ASSERT_EQ(r.attempts.size(), 1u);
  ASSERT_TRUE(r.optimized.has_value()) << "the base mesh is optimized, staying close to itself";
  EXPECT_EQ(r.optimized->mesh.faces, base.faces);
  EXPECT_EQ(r.build.metrics.element_count, static_cast<int>(base.faces.size()));
  ASSERT_TRUE(r.merge.has_value()) << "given K_E/K_D: the merge runs";
  EXPECT_LE(r.merge->templates_after, r.merge->templates_before);
  EXPECT_EQ(static_cast<int>(r.build.classes.size()), r.merge->templates_after);
  expect_same_metrics(evaluate(r.build.replaced, r.build.options.metrics), r.build.metrics);

  // Without optimisation the build is on the given mesh itself.
  o.optimize_mesh = false;
  o.merge_clusters = false;
  const RunResult raw = run_pipeline(o);
  EXPECT_FALSE(raw.optimized.has_value());
  EXPECT_EQ(raw.build.base.mesh.faces.size(), base.faces.size());
  EXPECT_LT(stage_seconds(raw, "optimize mesh"), 0);
}

TEST(RunPipeline, StopsAtMaxAttemptsWhenEq3CannotHold) {
  RunOptions o = small_dome();
  o.build.metrics.thresholds = {0, 0, 0, 0, 0, 0};  // strict inequalities: nothing passes
  o.max_attempts = 3;
  o.optimize_mesh = false;  // the loop, not the optimisation, is under test
  const RunResult r = run_pipeline(o);
  ASSERT_EQ(r.attempts.size(), 3u);
  for (int k = 0; k < 3; ++k) {
    EXPECT_EQ(std::make_pair(r.attempts[k].edge_clusters, r.attempts[k].dihedral_clusters),
              outer_loop_clusters(k));
    EXPECT_FALSE(r.attempts[k].errors.eq3);
  }
  EXPECT_FALSE(r.build.metrics.errors.eq3);
  EXPECT_FALSE(r.merge.has_value()) << "no merge without Eq. 3 in the outer loop";
  EXPECT_LT(stage_seconds(r, "merge"), 0);
  EXPECT_FALSE(r.stopped_by_budget);
  EXPECT_EQ(r.build.options.edge_clusters, 2);
  EXPECT_EQ(r.build.options.dihedral_clusters, 2);
  EXPECT_NE(run_summary_line(r).find("Eq. 3 NOT satisfied"), std::string::npos)
      << run_summary_line(r);

  // A time budget that is already spent after the first attempt stops the loop there.
  o.time_budget_seconds = 1e-9;
  const RunResult b = run_pipeline(o);
  EXPECT_EQ(b.attempts.size(), 1u);
  EXPECT_TRUE(b.stopped_by_budget);
  EXPECT_FALSE(b.build.metrics.errors.eq3);
  EXPECT_FALSE(b.merge.has_value());
}

/// A folded strip whose first face (0.05 long, thickness 1) keeps its bottom cap only with
/// the exact partition plane of its one interior edge: with K_D = 1 that flat edge and the
/// 144° folds share one cluster, whose bisector tilts the plane by 9° (within β), and the
/// element loses its bottom cap; with K_D = 2 the plane is exact.
RunOptions strip_with_a_sliver() {
  RunOptions o;
  o.base_mesh = testing::folded_strip({0, 0, -36, -36}, 1, {0.05, 3, 3, 3, 3});
  o.thickness = 1;
  o.optimize_mesh = false;  // the loop, not the optimisation, is under test
  return o;
}

TEST(RunPipeline, AnAttemptThatCannotBeBuiltIsRecordedAndSkipped) {
  const RunResult r = run_pipeline(strip_with_a_sliver());
  ASSERT_EQ(r.attempts.size(), 2u);
  EXPECT_EQ(r.attempts[0].failure,
            "the element of base face 1 has no bottom cap (the thickness is too large for it)");
  EXPECT_TRUE(r.attempts[1].failure.empty());
  EXPECT_TRUE(r.attempts[1].errors.eq3);
  EXPECT_EQ(r.result_attempt, 1);
  EXPECT_EQ(r.build.options.dihedral_clusters, 2);
  EXPECT_EQ(r.build.metrics.element_count, 5);
}

TEST(RunPipeline, NoAttemptBuiltIsAnErrorWithTheLastReason) {
  RunOptions o = strip_with_a_sliver();
  o.thickness = 10;  // every element loses a cap in every attempt
  o.max_attempts = 3;
  const std::string e = error_of([&] { run_pipeline(o); });
  EXPECT_EQ(e.find("none of the 3 attempts of the outer loop could be built; the last: the "
                   "element of base face "),
            0u)
      << e;
  o.edge_clusters = o.dihedral_clusters = 2;  // one attempt: its own reason
  EXPECT_EQ(error_of([&] { run_pipeline(o); }).find("the element of "), 0u);
}

TEST(RunPipeline, BadOptionsThrow) {
  const auto fails = [](RunOptions o) { return error_of([&] { run_pipeline(o); }); };
  const double inf = std::numeric_limits<double>::infinity(),
               nan = std::numeric_limits<double>::quiet_NaN();
  for (double t : {0.0, -0.5, nan, inf}) {
    RunOptions o = small_dome();
    o.thickness = t;
    EXPECT_NE(fails(o).find("thickness must be a positive number"), std::string::npos) << t;
  }
  {
    RunOptions o = small_dome();
    o.edge_clusters = 2;
    EXPECT_NE(fails(o).find("give both K_E and K_D"), std::string::npos);
    o.edge_clusters = 0;
    o.dihedral_clusters = 2;
    EXPECT_NE(fails(o).find("give both K_E and K_D"), std::string::npos);
    o.edge_clusters = -1;
    EXPECT_NE(fails(o).find("K_E and K_D must be positive"), std::string::npos);
  }
  for (int attempts : {0, -3}) {
    RunOptions o = small_dome();
    o.max_attempts = attempts;
    EXPECT_NE(fails(o).find("at least one attempt"), std::string::npos) << attempts;
  }
  {
    RunOptions o = small_dome();
    o.time_budget_seconds = 0;
    EXPECT_NE(fails(o).find("time budget must be positive"), std::string::npos);
  }
  {
    RunOptions o = small_dome();
    o.tiling = {};
    EXPECT_NE(fails(o).find("no tiling given"), std::string::npos);
  }
  {
    RunOptions o = small_dome();
    o.surface = {};
    EXPECT_NE(fails(o).find("no surface and no base mesh given"), std::string::npos);
  }
  {
    RunOptions o = small_dome();
    o.placement.scale = 0;
    EXPECT_NE(fails(o).find("scale must be a positive number"), std::string::npos);
  }
  {
    RunOptions o = small_dome();
    o.tiling = NamedTiling{"5^5"};
    EXPECT_NE(fails(o).find("unknown tiling '5^5'"), std::string::npos);
  }
}

}  // namespace
}  // namespace voussoir
