// Cluster merging (§5.2): the contact sharing graph's costs, the exact invariants after every
// merge (Eq. 1 and 2 on every contact, instances exact copies of their templates, K_S counted
// right), incremental metrics identical to a from-scratch evaluation and to a rebuild from
// the angles, exact undo, and the merge loop on real inputs.
#include "voussoir/merge/merge_clusters.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <numeric>
#include <random>
#include <set>
#include <utility>

#include "fixtures.h"
#include "metrics_compare.h"
#include "test_data.h"
#include "voussoir/io/obj.h"

namespace voussoir {
namespace {

BuildResult build(const PolyMesh& mesh, double relative_thickness, int ke, int kd,
                  double polygon_tolerance = PolygonClusterOptions{}.tolerance) {
  BuildOptions o;
  o.thickness = relative_thickness * analyze_base_mesh(mesh).mean_edge_length;
  o.edge_clusters = ke;
  o.dihedral_clusters = kd;
  o.polygons.tolerance = polygon_tolerance;
  return build_shell(mesh, o);
}

/// A saddle-like translation surface whose dihedral angles vary over the mesh: many element
/// clusters at small K_D.
PolyMesh varied_surface() { return testing::translation_surface(8, 0.08, -0.05); }

using testing::expect_same_metrics;

/// θ equal bit for bit (NaN on the missing side of boundary edges equals NaN).
bool same_angles(const std::vector<std::array<double, 2>>& a,
                 const std::vector<std::array<double, 2>>& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t e = 0; e < a.size(); ++e)
    for (int s = 0; s < 2; ++s)
      if (!(a[e][s] == b[e][s] || (std::isnan(a[e][s]) && std::isnan(b[e][s])))) return false;
  return true;
}

/// Every invariant of a merge state, checked from scratch.
void expect_valid_state(MergeState& state, const BuildResult& original) {
  const BaseMesh& b = original.base;
  const AugmentedAngles& a = state.angles();
  const double beta = a.beta_deg;
  // Eq. 1 (exactly shared planes) and Eq. 2 on every contact.
  const auto& planes = state.planes();
  for (std::size_t e = 0; e < b.topology.edges.size(); ++e) {
    const MeshEdge& edge = b.topology.edges[e];
    if (edge.is_boundary()) continue;
    const double alpha = b.dihedral_deg[e];
    EXPECT_NEAR(a.theta_deg[e][0] + a.theta_deg[e][1], alpha, 1e-12) << "Eq. 1, edge " << e;
    EXPECT_LT(std::fabs(a.theta_deg[e][0] - alpha / 2), beta) << "Eq. 2, edge " << e;
    EXPECT_LT(std::fabs(a.theta_deg[e][1] - alpha / 2), beta) << "Eq. 2, edge " << e;
    const Halfspace& p = planes[edge.face[0]].side[edge.side[0]];
    const Halfspace& q = planes[edge.face[1]].side[edge.side[1]];
    EXPECT_TRUE(p.normal.x == -q.normal.x && p.normal.y == -q.normal.y &&
                p.normal.z == -q.normal.z && p.offset == -q.offset)
        << "the two elements of edge " << e << " share its partition plane exactly";
    // The labels of the two sides are complements in the edge's dihedral cluster.
    if (a.label[e][0].kind != AngleLabel::Kind::kUnclustered) {
      const auto other = complement_label(a.edge_cluster[e], a.label[e][0]);
      ASSERT_TRUE(other.has_value());
      EXPECT_EQ(*other, a.label[e][1]) << "edge " << e;
    }
  }
  // K_S: the clusters are exactly the distinct keys.
  std::set<ElementKey> keys;
  for (int f = 0; f < static_cast<int>(b.mesh.faces.size()); ++f)
    keys.insert(element_key(b, state.polygons(), a, f).first);
  EXPECT_EQ(static_cast<int>(keys.size()), state.template_count());
  // Every instance is its template placed rigidly: the M' element's vertices are exactly the
  // placed template's.
  for (int c : state.clusters()) {
    const Template& t = state.cluster_template(c);
    for (int f : state.members(c)) {
      EXPECT_EQ(state.cluster_of(f), c);
      const PolyMesh placed = placed_template(t, state.placement(f));
      std::set<std::tuple<double, double, double>> expected, actual;
      for (const Vec3& v : placed.vertices) expected.insert({v.x, v.y, v.z});
      const Element& el = state.structure().elements[f];
      for (std::size_t v = 0; v < el.body.vertex_count(); ++v) {
        const Vec3 p = el.body.vertex(v);
        actual.insert({p.x, p.y, p.z});
      }
      EXPECT_EQ(actual, expected) << "element " << f << " is not an exact copy of template " << c;
    }
  }
  // The incremental metrics are evaluate() of the current M'.
  expect_same_metrics(state.metrics(), evaluate(state.structure(), original.options.metrics));
  // And the state is what a build from its angles gives.
  const ElementClasses classes = cluster_elements(b, state.polygons(), a);
  EXPECT_EQ(classes.size(), state.template_count());
  const Replacement rep = replace_by_templates(planes, classes);
  const Structure rebuilt = make_structure(rep.structure, b.mesh, "M'", "base");
  expect_same_metrics(state.metrics(), evaluate(rebuilt, original.options.metrics));
}

TEST(MergeGraph, SideCostsAreSubgraphSizesMinusOne) {
  const BuildResult r = build(varied_surface(), 0.3, 1, 4);
  MergeState state(r);
  // Brute force: nodes (cluster, side in the polygon reference's order) joined per contact.
  std::map<std::pair<int, int>, std::set<std::pair<int, int>>> adj;
  auto node = [&](int f, int j) {
    const int L = static_cast<int>(r.base.mesh.faces[f].size());
    const int chosen = element_key(r.base, r.polygons, r.angles, f).second;
    return std::make_pair(state.cluster_of(f), ((j - chosen) % L + L) % L);
  };
  for (int c : state.clusters())
    for (int k = 0; k < static_cast<int>(r.base.mesh.faces[state.members(c)[0]].size()); ++k)
      adj[{c, k}];
  for (const MeshEdge& e : r.base.topology.edges) {
    if (e.is_boundary()) continue;
    const auto p = node(e.face[0], e.side[0]), q = node(e.face[1], e.side[1]);
    adj[p].insert(q);
    adj[q].insert(p);
  }
  int checked = 0, nonzero = 0;
  for (int c : state.clusters()) {
    const std::vector<int> cost = state.side_costs(c);
    for (int k = 0; k < static_cast<int>(cost.size()); ++k) {
      std::set<std::pair<int, int>> seen{{c, k}};
      std::vector<std::pair<int, int>> stack{{c, k}};
      while (!stack.empty()) {
        const auto p = stack.back();
        stack.pop_back();
        for (const auto& q : adj[p])
          if (seen.insert(q).second) stack.push_back(q);
      }
      EXPECT_EQ(cost[k], static_cast<int>(seen.size()) - 1) << "cluster " << c << " side " << k;
      ++checked;
      nonzero += cost[k] > 0;
    }
  }
  EXPECT_GT(nonzero, 0);
  EXPECT_GT(checked, 20);
  // Candidates come cheapest first.
  const auto total = [&](int c) {
    const auto v = state.side_costs(c);
    return std::accumulate(v.begin(), v.end(), 0);
  };
  const std::vector<int> cand = state.modification_candidates(1000);
  EXPECT_EQ(static_cast<int>(cand.size()), state.template_count());
  for (std::size_t i = 1; i < cand.size(); ++i) EXPECT_LE(total(cand[i - 1]), total(cand[i]));
}

TEST(MergeGraph, TargetsAreInTheSamePolygonClusterAndOrdered) {
  const BuildResult r = build(varied_surface(), 0.3, 1, 4);
  MergeState state(r);
  int seen = 0;
  for (int md : state.clusters()) {
    const auto targets = state.target_candidates(md, 1000);
    for (std::size_t i = 0; i < targets.size(); ++i) {
      const MergeCandidate& c = targets[i];
      EXPECT_EQ(c.modify, md);
      EXPECT_NE(c.target, md);
      EXPECT_EQ(r.polygons.cluster[state.members(c.target)[0]],
                r.polygons.cluster[state.members(md)[0]]);
      EXPECT_GE(c.changed_sides, 1);
      if (i > 0) {
        const MergeCandidate& p = targets[i - 1];
        EXPECT_TRUE(
            p.changed_sides < c.changed_sides ||
            (p.changed_sides == c.changed_sides && p.angle_change_deg <= c.angle_change_deg));
      }
      ++seen;
    }
    EXPECT_LE(state.target_candidates(md, 2).size(), 2u);
  }
  EXPECT_GT(seen, 10);
}

/// Long random sequences of merges, with and without propagation and Eq. 3 checks, and random
/// undos: after every step every invariant holds and the incremental metrics are exact.
class RandomMergeSequences : public ::testing::TestWithParam<bool> {};

TEST_P(RandomMergeSequences, KeepEveryInvariant) {
  // Across polygon clusters: tight polygon clusters, so that one edge-ID group has several.
  const BuildResult r = build(varied_surface(), 0.3, 1, 4, GetParam() ? 0.002 : 0.05);
  if (GetParam()) ASSERT_GT(r.polygons.count, 2);
  MergeOptions options;
  options.merge_polygon_clusters = GetParam();
  MergeState state(r, options);
  const int start = state.template_count();
  ASSERT_GT(start, 10);
  expect_valid_state(state, r);
  std::mt19937 rng(7);
  int accepted = 0, rejected = 0, undone = 0;
  for (int step = 0; step < 40 && state.template_count() > 2; ++step) {
    SCOPED_TRACE(::testing::Message() << "step " << step);
    const std::vector<int> cl = state.clusters();
    const int md = cl[std::uniform_int_distribution<int>(0, static_cast<int>(cl.size()) - 1)(rng)];
    auto targets = state.target_candidates(md, 1000);
    if (targets.empty()) continue;
    MergeCandidate c =
        targets[std::uniform_int_distribution<int>(0, static_cast<int>(targets.size()) - 1)(rng)];
    c.propagate = rng() % 2 == 0;
    const bool check = rng() % 3 != 0;
    const int before = state.template_count();
    const Metrics metrics_before = state.metrics();
    const AugmentedAngles angles_before = state.angles();
    const MergeRejection result = state.try_merge(c, check);
    if (result == MergeRejection::kNone) {
      ++accepted;
      EXPECT_LT(state.template_count(), before) << "K_S strictly decreases";
      if (check) EXPECT_TRUE(state.metrics().pass.all());
      if (rng() % 4 == 0) {
        state.undo_last();
        ++undone;
        EXPECT_EQ(state.template_count(), before);
        EXPECT_EQ(state.angles().label, angles_before.label);
        EXPECT_TRUE(same_angles(state.angles().theta_deg, angles_before.theta_deg));
        expect_same_metrics(state.metrics(), metrics_before);
      }
    } else {
      ++rejected;
      // Undone exactly.
      EXPECT_EQ(state.template_count(), before);
      EXPECT_EQ(state.angles().label, angles_before.label);
      EXPECT_TRUE(same_angles(state.angles().theta_deg, angles_before.theta_deg));
      expect_same_metrics(state.metrics(), metrics_before);
    }
    expect_valid_state(state, r);
    if (HasFailure()) break;
  }
  EXPECT_GE(accepted, 5);
  EXPECT_GE(rejected, 1);
  EXPECT_GE(undone, 1);
  if (GetParam())
    EXPECT_NE(state.polygons().cluster, r.polygons.cluster) << "some polygon clusters merged";
  EXPECT_LT(state.template_count(), start);
  // The evaluator did not evaluate everything every time.
  EXPECT_LT(state.contacts_evaluated(),
            static_cast<std::size_t>(accepted + rejected + 1) * r.metrics.contacts.size());
}

INSTANTIATE_TEST_SUITE_P(MergeState, RandomMergeSequences, ::testing::Values(false, true),
                         [](const auto& info) {
                           return info.param ? "AcrossPolygonClusters" : "WithinPolygonClusters";
                         });

TEST(MergeClusters, MergingPolygonClustersLowersKF) {
  BuildResult plain = build(varied_surface(), 0.3, 1, 4, 0.002), across = plain;
  ASSERT_GT(plain.polygons.count, 2);
  MergeOptions o;
  o.modify_candidates = o.target_candidates = 0;
  const MergeResult a = merge_clusters(plain, o);
  o.merge_polygon_clusters = true;
  const MergeResult b = merge_clusters(across, o);
  EXPECT_EQ(a.polygon_clusters_after, a.polygon_clusters_before);
  EXPECT_LT(b.polygon_clusters_after, b.polygon_clusters_before);
  EXPECT_EQ(b.polygon_clusters_after, across.polygons.count);
  EXPECT_LE(b.templates_after, a.templates_after);
  EXPECT_TRUE(across.metrics.pass.all());
  // The compacted polygon clusters: ids 0 .. K_F-1 in order of first appearance, the classes
  // those of the merge.
  std::set<int> used(across.polygons.cluster.begin(), across.polygons.cluster.end());
  EXPECT_EQ(static_cast<int>(used.size()), across.polygons.count);
  EXPECT_EQ(*used.rbegin(), across.polygons.count - 1);
  int next = 0;
  for (int c : across.polygons.cluster) {
    EXPECT_LE(c, next);
    if (c == next) ++next;
  }
  EXPECT_EQ(cluster_elements(across.base, across.polygons, across.angles).size(),
            b.templates_after);
}

TEST(MergeState, RejectsBadCandidates) {
  const BuildResult r = build(varied_surface(), 0.3, 1, 4);
  MergeState state(r);
  const int c = state.clusters()[0];
  EXPECT_THROW(state.try_merge({c, c, 0, 0, 0, false}), std::invalid_argument);
  EXPECT_THROW(state.try_merge({c, 100000, 0, 0, 0, false}), std::invalid_argument);
  EXPECT_THROW(state.undo_last(), std::logic_error);
}

TEST(MergeClusters, MergesKeepEq3AndDescribeTheBuild) {
  BuildResult r = build(varied_surface(), 0.3, 1, 4);
  const int before = r.classes.size();
  MergeOptions o;
  o.modify_candidates = o.target_candidates = 0;
  const MergeResult m = merge_clusters(r, o);
  EXPECT_EQ(m.templates_before, before);
  EXPECT_EQ(m.templates_after, r.classes.size());
  EXPECT_LT(m.templates_after, before);
  EXPECT_EQ(m.stats.accepted, static_cast<int>(m.steps.size()));
  EXPECT_GE(m.stats.trials, m.stats.accepted);
  EXPECT_TRUE(r.metrics.pass.all());
  // Each step lowers K_S and keeps Eq. 3.
  int last = before;
  for (const MergeStep& s : m.steps) {
    EXPECT_LT(s.templates, last);
    EXPECT_TRUE(s.errors.eq3);
    last = s.templates;
  }
  EXPECT_EQ(last, m.templates_after);
  // The updated build is what build_shell + the final angles give.
  const ElementClasses classes = cluster_elements(r.base, r.polygons, r.angles);
  EXPECT_EQ(classes.cls, r.classes.cls);
  expect_same_metrics(r.metrics, evaluate(r.replaced, r.options.metrics));
}

TEST(MergeClusters, KeepsOnlyMergesWhoseStructurePassesTheStandCheck) {
  // keeps_standing is asked after Eq. 3, with M' as the merge would leave it: refusing every
  // structure keeps the build's classes; accepting every one changes nothing.
  for (const bool joins : {false, true}) {
    MergeOptions o;
    o.join_by_shape = joins;
    BuildResult plain_build = build(varied_surface(), 0.3, 1, 4);
    const int before = plain_build.classes.size();
    const MergeResult plain = merge_clusters(plain_build, o);
    ASSERT_LT(plain.templates_after, before);
    int asked = 0;
    o.keeps_standing = [&](const Structure& s) {
      ++asked;
      return s.elements.size() == plain_build.base.mesh.faces.size();
    };
    BuildResult kept = build(varied_surface(), 0.3, 1, 4);
    const MergeResult all = merge_clusters(kept, o);
    EXPECT_EQ(all.templates_after, plain.templates_after) << joins;
    EXPECT_EQ(all.stats.rejected_unstable, 0);
    EXPECT_GE(asked, all.stats.accepted);
    o.keeps_standing = [](const Structure&) { return false; };
    BuildResult refused = build(varied_surface(), 0.3, 1, 4);
    const MergeResult none = merge_clusters(refused, o);
    EXPECT_EQ(none.templates_after, before) << joins;
    EXPECT_EQ(none.stats.accepted, 0);
    EXPECT_GT(none.stats.rejected_unstable, 0);
  }
}

TEST(MergeClusters, ThePapersCandidateLimitsAreNoBetterThanAllCandidates) {
  BuildResult a = build(varied_surface(), 0.3, 1, 4), b = a;
  const MergeResult paper = merge_clusters(a);  // m = n = 10
  MergeOptions all;
  all.modify_candidates = all.target_candidates = 0;
  const MergeResult wide = merge_clusters(b, all);
  EXPECT_LE(wide.templates_after, paper.templates_after);
  EXPECT_LT(paper.templates_after, paper.templates_before);
}

TEST(MergeClusters, FixedBoundaryKeepsBoundarySidesPerpendicular) {
  BuildResult r = build(varied_surface(), 0.3, 1, 4);
  MergeOptions o;
  o.change_boundary_sides = false;
  merge_clusters(r, o);
  for (std::size_t e = 0; e < r.base.topology.edges.size(); ++e)
    if (r.base.topology.edges[e].is_boundary()) {
      EXPECT_EQ(r.angles.theta_deg[e][0], 90.0);
      EXPECT_EQ(r.angles.label[e][0].kind, AngleLabel::Kind::kBoundary);
    }
}

TEST(MergeClusters, FixedCountModeGoesPastTheThresholdsAndReportsTheErrors) {
  // Thresholds just above the initial errors, so that the merges that keep Eq. 3 stop early.
  BuildOptions b;
  b.thickness = 0.3 * analyze_base_mesh(varied_surface()).mean_edge_length;
  b.dihedral_clusters = 4;
  const Metrics m0 = build_shell(varied_surface(), b).metrics;
  auto above = [](double v) { return 1.5 * v + 1e-9; };
  b.metrics.thresholds = {above(m0.errors.c_avg), above(m0.errors.c_max), above(m0.errors.g_avg),
                          above(m0.errors.g_max), above(m0.errors.o_avg), above(m0.errors.o_max)};
  const BuildResult initial = build_shell(varied_surface(), b);
  BuildResult normal = initial, r = initial;
  const MergeResult plain = merge_clusters(normal);
  EXPECT_TRUE(normal.metrics.pass.all());
  MergeOptions o;
  o.modify_candidates = o.target_candidates = 4;
  o.target_templates = 1;  // below K_F: angle merges, then joins by shape
  const MergeResult m = merge_clusters(r, o);
  EXPECT_EQ(m.templates_after, 1);
  EXPECT_GT(m.stats.shape_joins, 0);
  EXPECT_FALSE(r.metrics.pass.all()) << "past the thresholds";
  ASSERT_FALSE(m.steps.empty());
  EXPECT_EQ(m.steps.back().templates, m.templates_after);
  EXPECT_EQ(m.steps.back().errors.c_max, r.metrics.errors.c_max);
  EXPECT_EQ(m.steps.back().errors.g_max, r.metrics.errors.g_max);
  EXPECT_EQ(m.steps.back().errors.o_avg, r.metrics.errors.o_avg);
  EXPECT_EQ(m.steps.back().errors.eq3, r.metrics.pass.all());
  int last = m.templates_before;
  for (const MergeStep& s : m.steps) EXPECT_LT(s.templates, std::exchange(last, s.templates));
  // A reachable target: merging stops as soon as K_S is at most the target.
  BuildResult t = initial;
  o.target_templates = (m.templates_after + plain.templates_after) / 2;
  const MergeResult mid = merge_clusters(t, o);
  EXPECT_LE(mid.templates_after, o.target_templates);
  EXPECT_GT(
      mid.steps.size() >= 2 ? mid.steps[mid.steps.size() - 2].templates : mid.templates_before,
      o.target_templates);
}

TEST(MergeClusters, RejectsBadOptions) {
  BuildResult r = build(varied_surface(), 0.3, 1, 4);
  MergeOptions o;
  o.modify_candidates = -1;
  EXPECT_THROW(merge_clusters(r, o), std::invalid_argument);
  o = {};
  o.target_templates = -3;
  EXPECT_THROW(merge_clusters(r, o), std::invalid_argument);
  o = {};
  o.time_budget_seconds = 0;
  EXPECT_THROW(merge_clusters(r, o), std::invalid_argument);
  o = {};
  o.trial_budget = 0;
  EXPECT_THROW(merge_clusters(r, o), std::invalid_argument);
}

TEST(MergeClusters, TrialBudgetStopsAtTheSameStructureEveryTime) {
  const BuildResult initial = build(varied_surface(), 0.3, 1, 4);
  BuildResult full = initial;
  MergeOptions o;
  o.modify_candidates = o.target_candidates = 0;
  const MergeResult unlimited = merge_clusters(full, o);
  ASSERT_GT(unlimited.stats.trials, 4);
  o.trial_budget = 4;
  BuildResult a = initial, b = initial;
  const MergeResult ra = merge_clusters(a, o), rb = merge_clusters(b, o);
  EXPECT_TRUE(ra.stopped_by_budget);
  EXPECT_FALSE(unlimited.stopped_by_budget);
  EXPECT_GE(ra.stats.trials, 4);  // checked after each cluster to modify
  EXPECT_LT(ra.stats.trials, unlimited.stats.trials);
  EXPECT_GE(ra.templates_after, unlimited.templates_after);
  EXPECT_EQ(ra.stats.trials, rb.stats.trials);
  EXPECT_EQ(a.classes.cls, b.classes.cls);
  expect_same_metrics(a.metrics, b.metrics);
  EXPECT_TRUE(a.metrics.pass.all());
}

/// The authors' optimized Dome and Hyperbolic base meshes (their code run here): K_S after
/// merging at most theirs, Eq. 3 under the rigorous metrics.
TEST(MergeClusters, AuthorsBaseMeshesReachTheirTemplateCounts) {
  const auto run = testing::upstream_run_dir();
  if (!run) GTEST_SKIP() << "VOUSSOIR_DATA_DIR (with upstream-run/ beside it) not set: skipping";
  struct Case {
    const char* dir;
    double tau;
    int ke, kd, theirs;
  };
  for (const Case& c :
       {Case{"Dome_F45", 0.18, 4, 6, 8}, Case{"Hyperbolic_3^2-4-3-4_F103", 0.08, 3, 7, 29}}) {
    SCOPED_TRACE(c.dir);
    const auto path = *run / c.dir / "base_mesh_optimized.obj";
    if (!std::filesystem::exists(path)) GTEST_SKIP() << path << " missing";
    BuildOptions o;
    o.thickness = c.tau;
    o.edge_clusters = c.ke;
    o.dihedral_clusters = c.kd;
    o.polygons.tolerance = std::numeric_limits<double>::infinity();  // edge-ID groups, as theirs
    BuildResult r = build_shell(read_obj(path).mesh, o);
    MergeOptions m;
    m.modify_candidates = m.target_candidates = 0;
    const MergeResult res = merge_clusters(r, m);
    EXPECT_LE(res.templates_after, c.theirs);
    EXPECT_TRUE(r.metrics.pass.all());
  }
}

}  // namespace
}  // namespace voussoir
