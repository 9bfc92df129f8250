// Each constraint family's projection is exact on constructed cases, and the hinge angle uses
// the base mesh's dihedral convention.
#include "voussoir/solver/constraints.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <cmath>
#include <limits>
#include <numbers>

#include "voussoir/geometry/dmath.h"
#include "voussoir/mesh/base_mesh.h"

namespace voussoir::solver {
namespace {

Points rows(std::initializer_list<Eigen::RowVector3d> r) {
  Points p(static_cast<int>(r.size()), 3);
  int i = 0;
  for (const auto& v : r) p.row(i++) = v;
  return p;
}

// A's rows applied to x, for one group.
Points apply(const ConstraintGroup& g, const Points& x) {
  std::vector<Eigen::Triplet<double>> t;
  const int n_rows = g.append_rows(0, t);
  Eigen::SparseMatrix<double> a(n_rows, x.rows());
  a.setFromTriplets(t.begin(), t.end());
  return a * x;
}

TEST(DistanceConstraints, ProjectsToTheTargetLengthAlongTheEdge) {
  const Points x = rows({{0, 0, 0}, {3, 4, 0}, {1, 1, 1}});
  DistanceConstraints g("edge", {{0, 1}, {2, 1}}, {10, 0.5});
  const Points ax = apply(g, x);
  Points p(2, 3);
  g.project(ax, p);
  EXPECT_EQ(p.row(0), Eigen::RowVector3d(6, 8, 0));
  EXPECT_NEAR(p.row(1).norm(), 0.5, 1e-15);
  EXPECT_NEAR((p.row(1).normalized() - (x.row(1) - x.row(2)).normalized()).norm(), 0, 1e-15);
  // A configuration already at its target is its own projection.
  g.set_targets({5, (x.row(1) - x.row(2)).norm()});
  g.project(ax, p);
  EXPECT_NEAR((p - ax).norm(), 0, 1e-15);
  EXPECT_THROW(g.set_targets({1}), std::invalid_argument);
  EXPECT_THROW(g.set_targets({1, -1}), std::invalid_argument);
}

TEST(PlanarityConstraints, ProjectsCentredPointsOntoTheirBestFitPlane) {
  // A square in z = 0 with one corner lifted by h and the opposite by -h... the best-fit
  // plane of the symmetric "saddle" (+h, -h, +h, -h) is z = 0: each point drops by ±h.
  const double h = 0.1;
  const Points x = rows({{0, 0, h}, {1, 0, -h}, {1, 1, h}, {0, 1, -h}, {5, 5, 5}});
  PlanarityConstraints g({{0, 1, 2, 3}});
  const Points ax = apply(g, x);
  Points p(4, 3);
  g.project(ax, p);
  for (int k = 0; k < 4; ++k) {
    EXPECT_NEAR(p(k, 2), 0, 1e-15);
    EXPECT_NEAR(p(k, 0), ax(k, 0), 1e-15);
    EXPECT_NEAR(p(k, 1), ax(k, 1), 1e-15);
  }
  // A planar polygon, tilted: its projection is itself.
  const Points tilted = rows({{0, 0, 0}, {1, 0, 1}, {1, 2, 3}, {0, 2, 2}});
  PlanarityConstraints one({{0, 1, 2, 3}});
  const Points at = apply(one, tilted);
  one.project(at, p);
  EXPECT_NEAR((p - at).norm(), 0, 1e-14);
}

// A rotation about a unit axis by an angle given as cosine and sine (no libm).
Eigen::Matrix3d rotation(Eigen::Vector3d axis, double c, double s) {
  axis.normalize();
  Eigen::Matrix3d k;
  k << 0, -axis.z(), axis.y(), axis.z(), 0, -axis.x(), -axis.y(), axis.x(), 0;
  return Eigen::Matrix3d::Identity() + s * k + (1 - c) * k * k;
}

TEST(PolygonShapeConstraints, ProjectsOntoTheNearestRigidCopyOfTheTemplate) {
  // A planar pentagon template (centred), and two loops: a turned and shifted copy of it, and
  // that copy with its corners disturbed.
  Points tpl = rows({{2, 0, 0}, {1, 1.5, 0}, {-1, 1.2, 0}, {-1.5, -0.5, 0}, {0, -1.8, 0}});
  tpl.rowwise() -= tpl.colwise().mean();
  const Eigen::Matrix3d r = rotation({1, 2, 3}, 0.6, 0.8);
  Points x(10, 3);
  x.topRows(5) = tpl * r.transpose();
  x.topRows(5).rowwise() += Eigen::RowVector3d(5, -2, 1);
  x.bottomRows(5) = x.topRows(5);
  x.bottomRows(5) +=
      rows({{0.1, 0, -0.05}, {0, 0.1, 0.02}, {-0.04, 0, 0.1}, {0.02, -0.08, 0}, {0, 0.03, -0.06}});
  PolygonShapeConstraints g({{0, 1, 2, 3, 4}, {5, 6, 7, 8, 9}}, {0, 0}, {tpl});
  const Points ax = apply(g, x);
  Points p(10, 3);
  g.project(ax, p);
  // The exact copy projects onto itself.
  EXPECT_LT((p.topRows(5) - ax.topRows(5)).norm(), 1e-12);
  // The disturbed one: a rigid copy of the template (same pairwise distances) ...
  for (int i = 0; i < 5; ++i)
    for (int j = 0; j < 5; ++j)
      EXPECT_NEAR((p.row(5 + i) - p.row(5 + j)).norm(), (tpl.row(i) - tpl.row(j)).norm(), 1e-12);
  // ... and no other rotation of the template is nearer to the rows.
  const double d = (p.bottomRows(5) - ax.bottomRows(5)).squaredNorm();
  for (int k = 0; k < 200; ++k) {
    const double c = -1 + 2 * ((k * 37) % 200) / 200.0, sn = std::sqrt(1 - c * c);
    const Eigen::Matrix3d q = rotation({1.0 + k % 3, 2.0 - k % 5, 0.5 + k % 7}, c, sn) * r;
    EXPECT_LE(d, (tpl * q.transpose() - ax.bottomRows(5)).squaredNorm() + 1e-12) << k;
  }
}

TEST(PolygonShapeConstraints, RejectsLoopsWithoutATemplateOfTheirSize) {
  const Points tri = rows({{1, 0, 0}, {0, 1, 0}, {-1, -1, 0}});
  EXPECT_THROW(PolygonShapeConstraints({{0, 1, 2, 3}}, {0}, {tri}), std::invalid_argument);
  EXPECT_THROW(PolygonShapeConstraints({{0, 1, 2}}, {1}, {tri}), std::invalid_argument);
  EXPECT_THROW(PolygonShapeConstraints({{0, 1}}, {0}, {tri}), std::invalid_argument);
  EXPECT_THROW(PolygonShapeConstraints({{0, 1, 2}}, {}, {tri}), std::invalid_argument);
}

TEST(ClosenessConstraints, ProjectsThroughItsTargetSet) {
  // Target set 0: the plane z = 0; target set 1: the point (7, 7, 7).
  std::vector<ClosenessConstraints::ClosestPoint> sets = {
      [](int, const Eigen::RowVector3d& q) { return Eigen::RowVector3d(q[0], q[1], 0); },
      [](int, const Eigen::RowVector3d&) { return Eigen::RowVector3d(7, 7, 7); }};
  ClosenessConstraints g({0, 1}, {0, 1}, sets);
  const Points x = rows({{1, 2, 3}, {0, 0, 0}});
  Points p(2, 3);
  g.project(apply(g, x), p);
  EXPECT_EQ(p.row(0), Eigen::RowVector3d(1, 2, 0));
  EXPECT_EQ(p.row(1), Eigen::RowVector3d(7, 7, 7));
  EXPECT_THROW(ClosenessConstraints({0}, {2}, sets), std::invalid_argument);
}

// A group that reuses another's queries asks its target set only for the points that moved
// since the other's last projection, and gets the same projections as querying itself.
TEST(ClosenessConstraints, ReusesAnotherGroupsQueriesOfTheSamePoints) {
  int queries = 0;
  std::vector<ClosenessConstraints::ClosestPoint> plane = {
      [&queries](int, const Eigen::RowVector3d& q) {
        ++queries;
        return Eigen::RowVector3d(q[0], q[1], 0);
      }};
  auto first = std::make_shared<ClosenessConstraints>(std::vector<int>{0, 1, 2},
                                                      std::vector<int>{0, 0, 0}, plane);
  ClosenessConstraints second({0, 1, 2}, {0, 0, 0}, plane);
  second.set_radius(0.5);
  second.reuse_queries_of(first);
  Points x = rows({{1, 2, 0.25}, {1, 2, -3}, {4, 5, 0.5}});
  Points p(3, 3), q(3, 3);
  first->project(apply(*first, x), p);
  second.project(apply(second, x), q);
  EXPECT_EQ(queries, 3);
  EXPECT_EQ(q.row(0), Eigen::RowVector3d(1, 2, 0.25));
  EXPECT_EQ(q.row(1), Eigen::RowVector3d(1, 2, -0.5));
  x(2, 2) = 0.75;  // one point moved since the first group's projection
  second.project(apply(second, x), q);
  EXPECT_EQ(queries, 4);
  EXPECT_EQ(q.row(2), Eigen::RowVector3d(4, 5, 0.5));
  EXPECT_THROW(second.reuse_queries_of(std::make_shared<ClosenessConstraints>(
                   std::vector<int>{0, 1}, std::vector<int>{0, 0}, plane)),
               std::invalid_argument);
}

// With a radius, closeness is a bound: a point within the radius of its closest point is its
// own projection, one beyond goes onto the sphere of that radius about it (the nearest point
// of the set offset by the radius).
TEST(ClosenessConstraints, WithARadiusProjectsOntoTheOffsetSet) {
  std::vector<ClosenessConstraints::ClosestPoint> plane = {
      [](int, const Eigen::RowVector3d& q) { return Eigen::RowVector3d(q[0], q[1], 0); }};
  ClosenessConstraints g({0, 1, 2}, {0, 0, 0}, plane);
  g.set_radius(0.5);
  const Points x = rows({{1, 2, 0.25}, {1, 2, -3}, {4, 5, 0.5}});
  Points p(3, 3);
  g.project(apply(g, x), p);
  EXPECT_EQ(p.row(0), Eigen::RowVector3d(1, 2, 0.25));  // inside
  EXPECT_EQ(p.row(1), Eigen::RowVector3d(1, 2, -0.5));  // beyond, below the plane
  EXPECT_EQ(p.row(2), Eigen::RowVector3d(4, 5, 0.5));   // on the bound
  g.set_radius(0);                                      // the plain pull onto the set again
  g.project(apply(g, x), p);
  EXPECT_EQ(p.row(1), Eigen::RowVector3d(1, 2, 0));
  EXPECT_THROW(g.set_radius(-1), std::invalid_argument);
  EXPECT_THROW(g.set_radius(std::numeric_limits<double>::infinity()), std::invalid_argument);
}

TEST(PositionConstraints, ProjectToTheirPositions) {
  PositionConstraints g({1, 0}, rows({{1, 2, 3}, {4, 5, 6}}));
  Points p(2, 3);
  g.project(apply(g, rows({{0, 0, 0}, {9, 9, 9}})), p);
  EXPECT_EQ(p, rows({{1, 2, 3}, {4, 5, 6}}));
  g.set_positions(rows({{0, 0, 1}, {0, 1, 0}}));
  g.project(apply(g, rows({{0, 0, 0}, {9, 9, 9}})), p);
  EXPECT_EQ(p, rows({{0, 0, 1}, {0, 1, 0}}));
  EXPECT_THROW(g.set_positions(rows({{0, 0, 0}})), std::invalid_argument);
  EXPECT_THROW(PositionConstraints({0}, rows({{0, 0, 0}, {1, 1, 1}})), std::invalid_argument);
}

TEST(LaplacianConstraints, RowIsTheOffsetFromTheNeighbourMeanAndProjectsToZero) {
  LaplacianConstraints g({0}, {{1, 2, 3}});
  const Points x = rows({{1, 1, 1}, {0, 0, 0}, {3, 0, 0}, {0, 3, 0}});
  const Points ax = apply(g, x);
  EXPECT_NEAR((ax.row(0) - Eigen::RowVector3d(0, 0, 1)).norm(), 0, 1e-15);
  Points p(1, 3);
  g.project(ax, p);
  EXPECT_EQ(p.row(0), Eigen::RowVector3d(0, 0, 0));
  // With the normal (0, 0, 1) allowed, only the tangential part is penalised.
  const Eigen::Vector3d n(0, 0, 1);
  LaplacianConstraints tangential({0}, {{1, 2, 3}}, {n * n.transpose()});
  tangential.project(apply(tangential, x), p);
  EXPECT_EQ(p.row(0), Eigen::RowVector3d(0, 0, 1));
  const Points shifted = rows({{1.5, 1, 1}, {0, 0, 0}, {3, 0, 0}, {0, 3, 0}});
  tangential.project(apply(tangential, shifted), p);
  EXPECT_NEAR((p.row(0) - Eigen::RowVector3d(0, 0, 1)).norm(), 0, 1e-15);
  EXPECT_THROW(LaplacianConstraints({0}, {{1}}, {2 * n * n.transpose()}), std::invalid_argument);
}

// Two unit squares sharing the edge (0,0,0)-(0,1,0), the second folded down by `fold` degrees.
PolyMesh folded_pair(double fold_deg) {
  const double a = fold_deg * std::numbers::pi / 180;
  PolyMesh m;
  m.vertices = {{0, 0, 0},
                {0, 1, 0},
                {-1, 1, 0},
                {-1, 0, 0},
                {dmath::cos(a), 1, -dmath::sin(a)},
                {dmath::cos(a), 0, -dmath::sin(a)}};
  m.faces = {{0, 1, 2, 3}, {1, 0, 5, 4}};
  return m;
}

TEST(HingeAngleConstraints, MeasuresTheBaseMeshDihedralWithFaceCentroids) {
  for (double fold : {-60.0, -10.0, 0.0, 25.0, 90.0, 150.0}) {
    const PolyMesh m = folded_pair(fold);
    const BaseMesh b = analyze_base_mesh(m);
    const MeshEdge& e = b.topology.edges[b.topology.face_edges[0][0]];
    ASSERT_FALSE(e.is_boundary());
    auto centroid = [&](int f) {
      Eigen::RowVector3d c(0, 0, 0);
      for (int v : b.mesh.faces[f])
        c += Eigen::RowVector3d(b.mesh.vertices[v].x, b.mesh.vertices[v].y, b.mesh.vertices[v].z);
      return Eigen::RowVector3d(c / b.mesh.faces[f].size());
    };
    auto at = [&](int v) {
      return Eigen::RowVector3d(b.mesh.vertices[v].x, b.mesh.vertices[v].y, b.mesh.vertices[v].z);
    };
    const double hinge =
        hinge_angle_deg(at(e.v[0]), at(e.v[1]), centroid(e.face[0]), centroid(e.face[1]));
    EXPECT_NEAR(hinge, b.dihedral_deg[b.topology.face_edges[0][0]], 1e-9) << "fold " << fold;
  }
}

// Gradient of the hinge angle (degrees) by central differences.
Eigen::Matrix<double, 4, 3> numeric_gradient(const Points& q) {
  Eigen::Matrix<double, 4, 3> g;
  const double h = 1e-6;
  for (int i = 0; i < 4; ++i)
    for (int k = 0; k < 3; ++k) {
      Points plus = q, minus = q;
      plus(i, k) += h;
      minus(i, k) -= h;
      g(i, k) = (hinge_angle_deg(plus.row(0), plus.row(1), plus.row(2), plus.row(3)) -
                 hinge_angle_deg(minus.row(0), minus.row(1), minus.row(2), minus.row(3))) /
                (2 * h);
    }
  return g;
}

TEST(HingeAngleConstraints, ProjectionIsTheNearestHingeWithTheTargetAngle) {
  const PolyMesh m = folded_pair(30);  // dihedral 150 degrees
  const BaseMesh b = analyze_base_mesh(m);
  const MeshEdge& e = b.topology.edges[b.topology.face_edges[0][0]];
  Points x(6, 3);
  for (int v = 0; v < 6; ++v)
    x.row(v) << b.mesh.vertices[v].x, b.mesh.vertices[v].y, b.mesh.vertices[v].z;
  // An asymmetric hinge: wing b stretched away from the axis (same angle).
  const double fold = 30 * std::numbers::pi / 180;
  for (int v : {4, 5}) x.row(v) += 0.7 * Eigen::RowVector3d(dmath::cos(fold), 0, -dmath::sin(fold));
  for (double target : {150.0, 120.0, 179.0, 200.0, 300.0, 10.0}) {
    HingeAngleConstraints g({{e.v[0], e.v[1], b.mesh.faces[e.face[0]], b.mesh.faces[e.face[1]]}},
                            {target});
    const Points ax = apply(g, x);
    Points p(4, 3);
    g.project(ax, p);
    EXPECT_NEAR(hinge_angle_deg(p.row(0), p.row(1), p.row(2), p.row(3)), target, 1e-10) << target;
    if (target == 150.0) {
      EXPECT_NEAR((p - ax).norm(), 0, 1e-14);
      continue;
    }
    // Nearest point: the displacement is parallel to the angle's gradient there (Lagrange).
    // Checked for changes up to 50 degrees; larger ones only have to be feasible and no worse.
    if (std::abs(target - 150) <= 50) {
      const Eigen::Matrix<double, 4, 3> grad = numeric_gradient(p);
      const Eigen::Matrix<double, 4, 3> d = ax - p;
      const double cosine = (d.array() * grad.array()).sum() / (d.norm() * grad.norm());
      EXPECT_NEAR(std::abs(cosine), 1, 1e-6) << target;
    }
    // ... and no farther than turning the wings alone about the fixed axis (a feasible point).
    const Eigen::RowVector3d t = (ax.row(1) - ax.row(0)).normalized();
    const double turn = (target - 150) * std::numbers::pi / 180;
    auto rotate = [&](Eigen::RowVector3d v, double angle) {
      const Eigen::RowVector3d o = ax.row(0), d0 = v - o;
      const Eigen::RowVector3d along = d0.dot(t) * t, perp = d0 - along;
      return Eigen::RowVector3d(o + along + dmath::cos(angle) * perp +
                                dmath::sin(angle) * t.cross(perp));
    };
    Points turned = ax;
    turned.row(2) = rotate(ax.row(2), turn);  // alpha grows when a turns counter-clockwise
    ASSERT_NEAR(hinge_angle_deg(turned.row(0), turned.row(1), turned.row(2), turned.row(3)), target,
                1e-9);
    EXPECT_LE((p - ax).norm(), (turned - ax).norm() + 1e-15) << target;
  }
}

TEST(HingeAngleConstraints, RejectsBadTargetsAndHinges) {
  EXPECT_THROW(HingeAngleConstraints({{0, 1, {2}, {3}}}, {0.0}), std::invalid_argument);
  EXPECT_THROW(HingeAngleConstraints({{0, 1, {2}, {3}}}, {360.0}), std::invalid_argument);
  EXPECT_THROW(HingeAngleConstraints({{0, 0, {2}, {3}}}, {180.0}), std::invalid_argument);
  EXPECT_THROW(HingeAngleConstraints({{0, 1, {}, {3}}}, {180.0}), std::invalid_argument);
}

}  // namespace
}  // namespace voussoir::solver
