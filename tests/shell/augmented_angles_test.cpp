// Initial augmented angles (§5.2): Eq. 1 (θ_ij + θ_ji = α_ij) on every interior edge, Eq. 2
// (|θ − α/2| < β) on every side, 90° on the boundary, one label per edge, and the fallback to
// θ = α/2 where a cluster bisector would violate Eq. 2 — on flat, dome, sphere-cap, saddle,
// cylinder and folded meshes and the authors' Igloo.
#include "voussoir/shell/augmented_angles.h"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include "fixtures.h"
#include "test_data.h"
#include "voussoir/io/obj.h"

namespace voussoir {
namespace {

using testing::cylinder_grid;
using testing::folded_strip;
using testing::rect_grid;
using testing::sphere_cap;
using testing::translation_surface;

struct NamedMesh {
  std::string name;
  PolyMesh mesh;
};

std::vector<NamedMesh> synthetic_meshes() {
  return {{"flat grid", rect_grid(5, 4)},
          {"dome", translation_surface(8, 0.08, 0.08)},
          {"sphere cap", sphere_cap(4, 12, 5, 60)},
          {"saddle", translation_surface(8, 0.08, -0.08)},
          {"cylinder strip", cylinder_grid(10, 2, 4, 150)},
          {"folded strip", folded_strip({-30, 20, -10, 25, -40})}};
}

/// Every property of initial_angles' result for one mesh and one partition.
void expect_valid_angles(const BaseMesh& b, const Partition1D& dihedral, const AugmentedAngles& a,
                         double beta) {
  const auto& edges = b.topology.edges;
  const std::size_t ne = edges.size();
  ASSERT_EQ(a.theta_deg.size(), ne);
  ASSERT_EQ(a.label.size(), ne);
  ASSERT_EQ(a.edge_cluster.size(), ne);
  EXPECT_EQ(a.beta_deg, beta);
  EXPECT_EQ(a.cluster_centroid_deg, dihedral.centroid);
  const std::vector<int> interior = interior_edges(b);
  ASSERT_EQ(interior.size(), dihedral.label.size());
  std::size_t next = 0;
  int unclustered = 0;
  for (std::size_t e = 0; e < ne; ++e) {
    SCOPED_TRACE(::testing::Message() << "edge " << e);
    EXPECT_EQ(a.label[e][0], a.label[e][1]) << "one label on both sides of an edge";
    if (edges[e].is_boundary()) {
      EXPECT_EQ(a.theta_deg[e][0], 90.0);
      EXPECT_TRUE(std::isnan(a.theta_deg[e][1]));
      EXPECT_EQ(a.label[e][0].kind, AngleLabel::Kind::kBoundary);
      EXPECT_EQ(a.edge_cluster[e], -1);
      continue;
    }
    ASSERT_LT(next, interior.size());
    EXPECT_EQ(interior[next], static_cast<int>(e)) << "interior edges in topology order";
    const int k = dihedral.label[next++];
    const double alpha = b.dihedral_deg[e];
    const double t0 = a.theta_deg[e][0], t1 = a.theta_deg[e][1];
    EXPECT_EQ(a.edge_cluster[e], k);
    // Eq. 1 (to rounding) and Eq. 2 on both sides.
    EXPECT_NEAR(t0 + t1, alpha, 1e-12) << "Eq. 1";
    EXPECT_LT(std::fabs(t0 - alpha / 2), beta) << "Eq. 2, side 0";
    EXPECT_LT(std::fabs(t1 - alpha / 2), beta) << "Eq. 2, side 1";
    EXPECT_GT(t0, 0);
    EXPECT_GT(t1, 0);
    switch (a.label[e][0].kind) {
      case AngleLabel::Kind::kClusterBisector:
        EXPECT_EQ(a.label[e][0].index, k);
        EXPECT_EQ(t0, dihedral.centroid[k] / 2) << "θ = ᾱ_k / 2 on the face[0] side";
        EXPECT_LT(std::fabs(dihedral.centroid[k] / 2 - alpha / 2), beta);
        break;
      case AngleLabel::Kind::kUnclustered:
        ++unclustered;
        EXPECT_EQ(a.label[e][0].index, static_cast<int>(e));
        EXPECT_EQ(t0, alpha / 2);
        EXPECT_EQ(t1, alpha / 2);
        EXPECT_GE(std::fabs(dihedral.centroid[k] / 2 - alpha / 2), beta)
            << "fallback only when needed";
        break;
      case AngleLabel::Kind::kBoundary:
        ADD_FAILURE() << "an interior edge labelled as boundary";
        break;
      case AngleLabel::Kind::kClusterCombination:
        ADD_FAILURE() << "initial angles are bisectors: no combinations";
        break;
    }
  }
  EXPECT_EQ(a.unclustered_edges, unclustered);
}

/// The count of interior edges where t0 + t1 == alpha holds exactly in floating point.
int exact_eq1(const BaseMesh& b, const AugmentedAngles& a) {
  int n = 0;
  for (int e : interior_edges(b)) n += a.theta_deg[e][0] + a.theta_deg[e][1] == b.dihedral_deg[e];
  return n;
}

TEST(AugmentedAngles, EquationsHoldOnSyntheticMeshes) {
  for (const NamedMesh& m : synthetic_meshes()) {
    const BaseMesh b = analyze_base_mesh(m.mesh);
    const std::vector<double> alphas = interior_dihedral_angles(b);
    ASSERT_FALSE(alphas.empty()) << m.name;
    for (int kd = 1; kd <= 4; ++kd) {
      SCOPED_TRACE(::testing::Message() << m.name << ", K_D " << kd);
      const Partition1D p = kmeans1d(alphas, kd);
      const AugmentedAngles a = initial_angles(b, p);
      expect_valid_angles(b, p, a, 10);
      EXPECT_EQ(exact_eq1(b, a), static_cast<int>(alphas.size())) << "Eq. 1 exactly in doubles";
    }
  }
}

TEST(AugmentedAngles, FlatGridIsNinetyDegreesEverywhere) {
  const BaseMesh b = analyze_base_mesh(rect_grid(4, 3));
  const AugmentedAngles a = initial_angles(b, kmeans1d(interior_dihedral_angles(b), 1));
  EXPECT_EQ(a.unclustered_edges, 0);
  for (std::size_t e = 0; e < b.topology.edges.size(); ++e) {
    EXPECT_NEAR(a.theta_deg[e][0], 90, 1e-12);
    if (!b.topology.edges[e].is_boundary()) {
      EXPECT_NEAR(a.theta_deg[e][1], 90, 1e-12);
    }
  }
}

TEST(AugmentedAngles, DomeAnglesOpenDownward) {
  // A dome (normals up, bending toward -N) has α < 180°, hence θ < 90°; a saddle has both.
  const BaseMesh dome = analyze_base_mesh(translation_surface(6, 0.1, 0.1));
  const AugmentedAngles a = initial_angles(dome, kmeans1d(interior_dihedral_angles(dome), 2));
  for (int e : interior_edges(dome)) {
    EXPECT_LT(dome.dihedral_deg[e], 180);
    EXPECT_LT(a.theta_deg[e][0], 90);
    EXPECT_LT(a.theta_deg[e][1], 90);
  }
  const BaseMesh saddle = analyze_base_mesh(translation_surface(6, 0.1, -0.1));
  int below = 0, above = 0;
  for (int e : interior_edges(saddle)) (saddle.dihedral_deg[e] < 180 ? below : above)++;
  EXPECT_GT(below, 0);
  EXPECT_GT(above, 0);
}

TEST(AugmentedAngles, UpstreamIglooWithTwentyClusters) {
  VOUSSOIR_REQUIRE_UPSTREAM_DATA(data);
  const BaseMesh b = analyze_base_mesh(
      read_obj(data / "result/fig_14_curvature/Igloo/base_mesh_optimized.obj").mesh);
  const std::vector<double> alphas = interior_dihedral_angles(b);
  for (int kd : {1, 2, 3, 4, 20}) {
    SCOPED_TRACE(::testing::Message() << "K_D " << kd);
    const Partition1D p = kmeans1d(alphas, kd);
    const AugmentedAngles a = initial_angles(b, p);
    expect_valid_angles(b, p, a, 10);
    if (kd == 20) {
      EXPECT_EQ(p.centroid.size(), 20u);
    }
    // The header documents Eq. 1 with ==: bit-exact in doubles.
    EXPECT_EQ(exact_eq1(b, a), static_cast<int>(alphas.size()));
  }
}

// --- the fallback -------------------------------------------------------------------------

TEST(AugmentedAngles, BisectorViolatingEquation2FallsBackToHalfTheDihedral) {
  // Folds of 150° and 200° forced into one cluster: ᾱ = 175°, bisector 87.5°, 12.5° away from
  // both α/2 = 75° and 100°, so with β = 10° both edges take θ = α/2.
  const BaseMesh b = analyze_base_mesh(folded_strip({-30, 20}));
  const std::vector<double> alphas = interior_dihedral_angles(b);
  ASSERT_EQ(alphas.size(), 2u);
  EXPECT_NEAR(alphas[0], 150, 1e-9);
  EXPECT_NEAR(alphas[1], 200, 1e-9);
  const Partition1D one = kmeans1d(alphas, 1);
  ASSERT_EQ(one.centroid.size(), 1u);
  const AugmentedAngles a = initial_angles(b, one, 10);
  expect_valid_angles(b, one, a, 10);
  EXPECT_EQ(a.unclustered_edges, 2);
  for (int i = 0; i < 2; ++i) {
    const int e = interior_edges(b)[i];
    EXPECT_EQ(a.label[e][0].kind, AngleLabel::Kind::kUnclustered);
    EXPECT_EQ(a.theta_deg[e][0], b.dihedral_deg[e] / 2);
    EXPECT_EQ(a.theta_deg[e][1], b.dihedral_deg[e] / 2);
  }
  // Two clusters, or a β above 12.5°: both bisectors allowed.
  EXPECT_EQ(initial_angles(b, kmeans1d(alphas, 2), 10).unclustered_edges, 0);
  const AugmentedAngles wide = initial_angles(b, one, 13);
  expect_valid_angles(b, one, wide, 13);
  EXPECT_EQ(wide.unclustered_edges, 0);
  for (int e : interior_edges(b)) {
    EXPECT_EQ(wide.theta_deg[e][0], one.centroid[0] / 2);
  }
}

TEST(AugmentedAngles, OnlyTheViolatingEdgesFallBack) {
  // 150°, 200°, 200°, 200°: ᾱ = 187.5°, bisector 93.75° — 6.25° from 100° (kept) but
  // 18.75° from 75° (falls back).
  const BaseMesh b = analyze_base_mesh(folded_strip({-30, 20, 20, 20}));
  const std::vector<double> alphas = interior_dihedral_angles(b);
  ASSERT_EQ(alphas.size(), 4u);
  const Partition1D one = kmeans1d(alphas, 1);
  const AugmentedAngles a = initial_angles(b, one);
  expect_valid_angles(b, one, a, 10);
  EXPECT_EQ(a.unclustered_edges, 1);
  const std::vector<int> interior = interior_edges(b);
  EXPECT_EQ(a.label[interior[0]][0], (AngleLabel{AngleLabel::Kind::kUnclustered, interior[0], {}}));
  for (int i = 1; i < 4; ++i) {
    EXPECT_EQ(a.label[interior[i]][0], (AngleLabel{AngleLabel::Kind::kClusterBisector, 0, {}}));
    EXPECT_NEAR(a.theta_deg[interior[i]][0], 93.75, 1e-9);
    EXPECT_NEAR(a.theta_deg[interior[i]][1], 200 - 93.75, 1e-9);
  }
}

TEST(AugmentedAngles, RejectsMismatchedClustersAndBadBeta) {
  const BaseMesh b = analyze_base_mesh(rect_grid(2, 2));
  const std::vector<double> alphas = interior_dihedral_angles(b);
  ASSERT_EQ(alphas.size(), 4u);
  EXPECT_THROW(initial_angles(b, kmeans1d(std::vector<double>{180, 180}, 1)),
               std::invalid_argument);
  const Partition1D p = kmeans1d(alphas, 1);
  EXPECT_THROW(initial_angles(b, p, 0), std::invalid_argument);
  EXPECT_THROW(initial_angles(b, p, -1), std::invalid_argument);
  EXPECT_THROW(initial_angles(b, p, std::nan("")), std::invalid_argument);
}

}  // namespace
}  // namespace voussoir
