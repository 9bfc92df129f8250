// Joins by shape (the fixed-count mode below and above what angle merges give): exactly the
// asked template count, templates exact copies, metrics identical to a from-scratch
// evaluation, the build's own classes and templates recovered when refining them, one
// trajectory for every target, and clear errors for counts no structure has.
#include "voussoir/merge/merge_by_shape.h"

#include <gtest/gtest.h>

#include <cmath>
#include <set>

#include "fixtures.h"
#include "metrics_compare.h"
#include "voussoir/merge/merge_clusters.h"

namespace voussoir {
namespace {

BuildResult build(const PolyMesh& mesh, double relative_thickness, int ke, int kd) {
  BuildOptions o;
  o.thickness = relative_thickness * analyze_base_mesh(mesh).mean_edge_length;
  o.edge_clusters = ke;
  o.dihedral_clusters = kd;
  return build_shell(mesh, o);
}

/// Dihedral angles varying over the mesh: many classes at small K_D.
PolyMesh varied_surface() { return testing::translation_surface(8, 0.08, -0.05); }

/// The vertex positions of M' element f, as placed from its template.
std::vector<Vec3> placed_vertices(const BuildResult& r, int f) {
  return placed_template(r.replacement.templates[r.classes.cls[f]], r.replacement.placement[f])
      .vertices;
}

/// Every member of a class is a rigid copy of its template: the distances between its placed
/// vertices are the template's, to rounding.
void expect_copies(const BuildResult& r) {
  for (std::size_t f = 0; f < r.classes.cls.size(); ++f) {
    const Template& t = r.replacement.templates[r.classes.cls[f]];
    const std::vector<Vec3> placed = placed_vertices(r, static_cast<int>(f));
    ASSERT_EQ(placed.size(), t.body.vertex_count());
    for (std::size_t i = 0; i < placed.size(); ++i)
      for (std::size_t j = i + 1; j < placed.size(); ++j)
        EXPECT_NEAR(norm(placed[i] - placed[j]), norm(t.body.vertex(i) - t.body.vertex(j)), 1e-12)
            << "element " << f;
  }
}

/// The classes partition the elements, numbered by first appearance, with exact counts.
void expect_partition(const ElementClasses& c, int k) {
  ASSERT_EQ(c.size(), k);
  std::vector<int> count(k, 0);
  int next = 0;
  for (std::size_t f = 0; f < c.cls.size(); ++f) {
    ASSERT_GE(c.cls[f], 0);
    ASSERT_LE(c.cls[f], next) << "numbered in order of first appearance";
    if (c.cls[f] == next) EXPECT_EQ(c.reference[next++], static_cast<int>(f));
    ++count[c.cls[f]];
  }
  EXPECT_EQ(count, c.count);
}

TEST(MergeByShape, RefiningFromOneClassPerElementEndsExactlyAtTheBuild) {
  const BuildResult original = build(varied_surface(), 0.3, 1, 4);
  ASSERT_GT(original.classes.size(), 3);
  ASSERT_LT(original.classes.size(), 64);
  BuildResult r = original;
  ShapeMergeOptions o;
  o.within_classes = true;
  o.target_templates = original.classes.size();
  const ShapeMergeResult m = merge_by_shape(r, o);
  EXPECT_EQ(m.templates_before, 64);
  // One template per element: M' is M to rounding.
  EXPECT_LT(m.metrics_before.errors.c_max, 1e-6);
  EXPECT_LT(m.metrics_before.errors.g_max, 1e-9);
  EXPECT_LT(m.metrics_before.errors.o_max, 1e-9);
  ASSERT_EQ(m.steps.size(), 64u - original.classes.size());
  // Every join stays within one build class, so the end is the build's classes, with the
  // build's correspondence, templates and metrics, bit for bit.
  EXPECT_EQ(r.classes.cls, original.classes.cls);
  EXPECT_EQ(r.classes.shift, original.classes.shift);
  EXPECT_EQ(r.classes.reference, original.classes.reference);
  for (int c = 0; c < r.classes.size(); ++c)
    EXPECT_EQ(r.replacement.templates[c].corners, original.replacement.templates[c].corners);
  testing::expect_same_metrics(r.metrics, original.metrics);
}

TEST(MergeByShape, FixedCountGivesExactlyEveryTemplateCountFromOneToN) {
  const BuildResult original = build(varied_surface(), 0.3, 1, 4);
  const int ks = original.classes.size();
  for (int target : {1, 2, ks / 2, ks - 1, ks + 1, 40, 64}) {
    SCOPED_TRACE(target);
    BuildResult r = original;
    MergeOptions o;
    o.target_templates = target;
    const MergeResult m = merge_clusters(r, o);
    EXPECT_EQ(m.templates_after, target);
    expect_partition(r.classes, target);
    expect_copies(r);
    testing::expect_same_metrics(r.metrics, evaluate(r.replaced, r.options.metrics));
    EXPECT_EQ(m.refined_from.has_value(), target > ks);
    if (!m.steps.empty()) {
      EXPECT_EQ(m.steps.back().templates, target);
      EXPECT_EQ(m.steps.back().errors.g_avg, r.metrics.errors.g_avg);
    }
  }
}

TEST(MergeByShape, OneRunToOneTemplateHoldsEveryTargetOnTheWay) {
  // Each phase stops as soon as the target is reached, so a run to K = 1 passes through the
  // structure that a run to K gives: merge.json's steps are the whole curve.
  const BuildResult original = build(varied_surface(), 0.3, 1, 4);
  BuildResult all = original;
  MergeOptions o;
  o.target_templates = 1;
  const MergeResult to_one = merge_clusters(all, o);
  ASSERT_EQ(to_one.templates_after, 1);
  ASSERT_GT(to_one.stats.shape_joins, 2);
  int previous = to_one.templates_before;
  for (const MergeStep& s : to_one.steps) {
    EXPECT_LT(s.templates, previous);
    if (s.by_shape) EXPECT_EQ(s.templates, previous - 1) << "a join removes one class";
    previous = s.templates;
  }
  const MergeStep& mid = to_one.steps[to_one.steps.size() - 2];
  ASSERT_TRUE(mid.by_shape);
  BuildResult r = original;
  o.target_templates = mid.templates;
  merge_clusters(r, o);
  EXPECT_EQ(r.metrics.errors.c_avg, mid.errors.c_avg);
  EXPECT_EQ(r.metrics.errors.o_max, mid.errors.o_max);
  EXPECT_EQ(r.metrics.errors.g_avg, mid.errors.g_avg);
}

TEST(MergeByShape, JoinsOnlyPolygonsOfTheSameNumberOfSides) {
  // Octagons and squares: two templates at least, one per side count.
  const PolyMesh mesh = testing::tiling_4_8_8(3);
  const BuildResult original = build(mesh, 0.2, 1, 1);
  EXPECT_EQ(smallest_template_count(original.base.mesh), 2);
  BuildResult r = original;
  MergeOptions o;
  o.target_templates = 2;
  merge_clusters(r, o);
  ASSERT_EQ(r.classes.size(), 2);
  std::set<std::size_t> sides[2];
  for (std::size_t f = 0; f < mesh.faces.size(); ++f)
    sides[r.classes.cls[f]].insert(mesh.faces[f].size());
  EXPECT_EQ(sides[0].size(), 1u);
  EXPECT_EQ(sides[1].size(), 1u);
  expect_copies(r);
}

TEST(MergeByShape, RefusesCountsNoStructureHas) {
  const BuildResult mixed = build(testing::tiling_4_8_8(3), 0.2, 1, 1);
  MergeOptions o;
  o.target_templates = 1;
  BuildResult r = mixed;
  try {
    merge_clusters(r, o);
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("is below 2"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("numbers of sides"), std::string::npos) << e.what();
  }
  o.target_templates = static_cast<int>(mixed.base.mesh.faces.size()) + 1;
  try {
    merge_clusters(r, o);
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("above N = 13"), std::string::npos) << e.what();
  }
  ShapeMergeOptions s;
  s.target_templates = 1;
  EXPECT_THROW(merge_by_shape(r, s), std::invalid_argument);
}

}  // namespace
}  // namespace voussoir
