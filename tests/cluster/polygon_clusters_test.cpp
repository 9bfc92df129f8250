// Polygon clusters (§4 (1)-(2)): grouping by cyclic edge-cluster IDs under rotation (never
// mirrored), the vertex correspondence (shift) to the cluster's reference, equivalent shifts of
// symmetric polygons, the split by fan diagonals, and numbering — on procedural flat and curved
// meshes (regular grids, 4.8.8, 3.12.12, honeycomb, a mixed fan, rhombi, a cylinder, a sphere
// cap) whose faces start at varied vertices.
#include "voussoir/cluster/polygon_clusters.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <set>
#include <stdexcept>
#include <vector>

#include "fixtures.h"
#include "test_data.h"
#include "voussoir/geometry/dmath.h"
#include "voussoir/geometry/rigid.h"
#include "voussoir/io/obj.h"

namespace voussoir {
namespace {

using testing::cylinder_grid;
using testing::folded_strip;
using testing::honeycomb;
using testing::polygon_fan;
using testing::rect_grid;
using testing::rhombus_column;
using testing::rotate_face_starts;
using testing::sphere_cap;
using testing::tiling_3_12_12;
using testing::tiling_4_8_8;
using testing::translation_surface;

struct Clustered {
  BaseMesh base;
  Partition1D edges;
  PolygonClusters pc;
};

// (0.05: these tests are about clusters split by fan diagonals, which the default tolerance,
// infinity, does not do.)
Clustered cluster(const PolyMesh& mesh, int ke, double tolerance = 0.05) {
  Clustered c;
  c.base = analyze_base_mesh(mesh);
  c.edges = kmeans1d(c.base.edge_length, ke);
  PolygonClusterOptions o;
  o.tolerance = tolerance;
  c.pc = cluster_polygons(c.base, c.edges, o);
  return c;
}

int face_size(const Clustered& c, int f) { return static_cast<int>(c.base.mesh.faces[f].size()); }

/// The corners of face f starting at its vertex `shift`.
std::vector<Vec3> corners(const Clustered& c, int f, int shift) {
  const auto& face = c.base.mesh.faces[f];
  const int L = static_cast<int>(face.size());
  std::vector<Vec3> p;
  for (int k = 0; k < L; ++k) p.push_back(c.base.mesh.vertices[face[((shift + k) % L + L) % L]]);
  return p;
}

/// Sum of squared distances after the best proper rigid alignment of face f (from its vertex
/// `shift`) onto face g (from its vertex 0).
double residual(const Clustered& c, int f, int shift, int g) {
  const std::vector<Vec3> p = corners(c, f, shift), q = corners(c, g, 0);
  return alignment_residual(best_rigid_transform(p, q), p, q);
}

/// Squared size scale of a face (its squared diameter).
double size2(const Clustered& c, int f) {
  const std::vector<Vec3> p = corners(c, f, 0);
  double d = 0;
  for (const Vec3& a : p)
    for (const Vec3& b : p) d = std::max(d, dot(a - b, a - b));
  return d;
}

/// The edge-cluster IDs of face f's sides, starting at side `shift`.
std::vector<int> ids(const Clustered& c, int f, int shift) {
  const int L = face_size(c, f);
  std::vector<int> out;
  for (int k = 0; k < L; ++k)
    out.push_back(c.edges.label[c.base.topology.face_edges[f][(shift + k) % L]]);
  return out;
}

/// Invariants that hold for every clustering: sizes, numbering by first appearance,
/// reference = first face, shift among the equivalent shifts, equal edge-ID sequences under
/// every equivalent shift, and the chosen shift having the smallest alignment residual.
void expect_well_formed(const Clustered& c, bool check_residual = true) {
  const PolygonClusters& pc = c.pc;
  const int nf = static_cast<int>(c.base.mesh.faces.size());
  ASSERT_EQ(pc.cluster.size(), std::size_t(nf));
  ASSERT_EQ(pc.shift.size(), std::size_t(nf));
  ASSERT_EQ(pc.equivalent_shifts.size(), std::size_t(nf));
  ASSERT_EQ(pc.reference.size(), std::size_t(pc.count));
  int seen = 0;
  for (int f = 0; f < nf; ++f) {
    SCOPED_TRACE(::testing::Message() << "face " << f);
    ASSERT_GE(pc.cluster[f], 0);
    ASSERT_LE(pc.cluster[f], seen) << "clusters are numbered in order of first appearance";
    if (pc.cluster[f] == seen) {
      EXPECT_EQ(pc.reference[seen], f) << "the reference is the cluster's first face";
      ++seen;
    }
    const int ref = pc.reference[pc.cluster[f]];
    const int L = face_size(c, f);
    ASSERT_EQ(face_size(c, ref), L);
    ASSERT_GE(pc.shift[f], 0);
    ASSERT_LT(pc.shift[f], L);
    const auto& eq = pc.equivalent_shifts[f];
    EXPECT_TRUE(std::is_sorted(eq.begin(), eq.end()));
    EXPECT_EQ(std::set<int>(eq.begin(), eq.end()).size(), eq.size());
    EXPECT_NE(std::find(eq.begin(), eq.end(), pc.shift[f]), eq.end())
        << "shift among equivalent_shifts";
    double best = INFINITY;
    for (int s : eq) {
      EXPECT_EQ(ids(c, f, s), ids(c, ref, 0)) << "shift " << s;
      best = std::min(best, residual(c, f, s, ref));
    }
    if (check_residual) {
      EXPECT_LE(residual(c, f, pc.shift[f], ref), best * (1 + 1e-9) + 1e-20 * size2(c, f))
          << "the chosen shift must have the smallest alignment residual";
    }
  }
  EXPECT_EQ(seen, pc.count) << "K_F = count = number of distinct clusters";
  if (nf > 0) {
    EXPECT_EQ(pc.reference[0], 0);
  }
}

/// For a mesh whose clusters are exactly congruent polygons: every face, read from its shift,
/// coincides with its reference after the best rigid alignment, and its edge lengths equal
/// the reference's in order.
void expect_congruent_correspondence(const Clustered& c) {
  for (int f = 0; f < static_cast<int>(c.base.mesh.faces.size()); ++f) {
    SCOPED_TRACE(::testing::Message() << "face " << f);
    const int ref = c.pc.reference[c.pc.cluster[f]];
    const std::vector<Vec3> p = corners(c, f, c.pc.shift[f]), q = corners(c, ref, 0);
    const double scale = std::sqrt(size2(c, f));
    for (std::size_t k = 0; k < p.size(); ++k) {
      const std::size_t k1 = (k + 1) % p.size();
      EXPECT_NEAR(norm(p[k1] - p[k]), norm(q[k1] - q[k]), 1e-12 * scale) << "side " << k;
    }
    EXPECT_LT(std::sqrt(residual(c, f, c.pc.shift[f], ref)), 1e-12 * scale);
  }
}

std::vector<int> iota_vector(int n) {
  std::vector<int> v(n);
  for (int i = 0; i < n; ++i) v[i] = i;
  return v;
}

/// rotate_face_starts moves face f's vertex list to start at (f * 5 + 3) % L.
int start_offset(int f, int L) { return (f * 5 + 3) % L; }

// --- symmetric polygons -------------------------------------------------------------------

TEST(PolygonClusters, SquareGridIsOneClusterWithFourEquivalentShifts) {
  const Clustered c = cluster(rotate_face_starts(rect_grid(4, 4)), 1);
  expect_well_formed(c);
  EXPECT_EQ(c.pc.count, 1);
  EXPECT_EQ(c.pc.reference, std::vector<int>{0});
  for (int f = 0; f < 16; ++f) {
    EXPECT_EQ(c.pc.cluster[f], 0);
    EXPECT_EQ(c.pc.equivalent_shifts[f], iota_vector(4)) << f;
  }
  expect_congruent_correspondence(c);
}

TEST(PolygonClusters, RegularHexagonsHaveSixEquivalentShifts) {
  const Clustered c = cluster(rotate_face_starts(honeycomb(3)), 1);
  expect_well_formed(c);
  ASSERT_EQ(c.pc.count, 1);
  for (int f = 0; f < 9; ++f) EXPECT_EQ(c.pc.equivalent_shifts[f], iota_vector(6)) << f;
  expect_congruent_correspondence(c);
}

TEST(PolygonClusters, RectanglesTakeTheShiftThatAligns) {
  // 1 x 1.3 rectangles: with K_E = 1 all four sides have one ID and both diagonals are equal,
  // so all four shifts match by IDs and diagonals — but only two of them (0° and 180°) are
  // congruences: those are the equivalent shifts, and the chosen shift is one of them.
  const PolyMesh m = rotate_face_starts(rect_grid(4, 3, 1, 1.3));
  const Clustered one = cluster(m, 1);
  expect_well_formed(one);
  ASSERT_EQ(one.pc.count, 1);
  for (int f = 0; f < 12; ++f) {
    const int s = one.pc.shift[f];
    EXPECT_EQ(one.pc.equivalent_shifts[f], (std::vector<int>{s % 2, s % 2 + 2})) << f;
    // The quarter turns do not align: a residual far above the chosen one.
    EXPECT_GT(residual(one, f, (s + 1) % 4, 0), 0.01);
    EXPECT_GT(residual(one, f, (s + 3) % 4, 0), 0.01);
  }
  expect_congruent_correspondence(one);

  // With K_E = 2 the two lengths get different IDs: only the half turn remains.
  const Clustered two = cluster(m, 2);
  expect_well_formed(two);
  ASSERT_EQ(two.pc.count, 1);
  for (int f = 0; f < 12; ++f) {
    const int s = two.pc.shift[f];
    EXPECT_EQ(two.pc.equivalent_shifts[f],
              (std::vector<int>{std::min(s, (s + 2) % 4), std::max(s, (s + 2) % 4)}))
        << f;
  }
  expect_congruent_correspondence(two);
}

// --- rotated identical polygons -----------------------------------------------------------

TEST(PolygonClusters, Tiling488OctagonsAndSquares) {
  const int n = 3;
  const Clustered c = cluster(rotate_face_starts(tiling_4_8_8(n)), 1);
  expect_well_formed(c);
  ASSERT_EQ(c.base.mesh.faces.size(), std::size_t(n * n + (n - 1) * (n - 1)));
  ASSERT_EQ(c.pc.count, 2);
  EXPECT_EQ(c.pc.reference, (std::vector<int>{0, n * n}));
  for (int f = 0; f < static_cast<int>(c.base.mesh.faces.size()); ++f) {
    const bool octagon = f < n * n;
    EXPECT_EQ(face_size(c, f), octagon ? 8 : 4);
    EXPECT_EQ(c.pc.cluster[f], octagon ? 0 : 1) << f;
    EXPECT_EQ(c.pc.equivalent_shifts[f], iota_vector(octagon ? 8 : 4)) << f;
  }
  expect_congruent_correspondence(c);
}

TEST(PolygonClusters, Tiling31212DodecagonsAndTriangles) {
  const int n = 3;
  const Clustered c = cluster(rotate_face_starts(tiling_3_12_12(n)), 1);
  expect_well_formed(c);
  ASSERT_EQ(c.base.mesh.faces.size(), std::size_t(n * n + 2 * (n - 1) * (n - 1)));
  EXPECT_EQ(c.base.flipped_faces, 0);
  ASSERT_EQ(c.pc.count, 2);
  EXPECT_EQ(c.pc.reference, (std::vector<int>{0, n * n}));
  for (int f = 0; f < static_cast<int>(c.base.mesh.faces.size()); ++f) {
    const bool dodecagon = f < n * n;
    ASSERT_EQ(face_size(c, f), dodecagon ? 12 : 3);
    EXPECT_EQ(c.pc.cluster[f], dodecagon ? 0 : 1) << f;
    EXPECT_EQ(c.pc.equivalent_shifts[f], iota_vector(dodecagon ? 12 : 3)) << f;
  }
  expect_congruent_correspondence(c);
}

TEST(PolygonClusters, MixedFanTypesFormTheirOwnClustersWithExactShifts) {
  // Triangles, quads, pentagons and hexagons around one vertex, each type twice at
  // different angles. Sector polygons have no rotational symmetry: one shift each.
  const std::vector<int> sizes{3, 4, 5, 6, 3, 4, 5, 6};
  const PolyMesh m = rotate_face_starts(polygon_fan(sizes, 2.0));
  for (int ke : {1, 5}) {
    SCOPED_TRACE(::testing::Message() << "K_E " << ke);
    const Clustered c = cluster(m, ke);
    expect_well_formed(c);
    ASSERT_EQ(c.pc.count, 4);
    EXPECT_EQ(c.pc.reference, (std::vector<int>{0, 1, 2, 3}));
    for (int f = 0; f < 8; ++f) {
      EXPECT_EQ(c.pc.cluster[f], f % 4) << f;
      const int L = sizes[f], ref = f % 4;
      // Face f's original vertex k is its vertex k - offset(f) after rotate_face_starts.
      const int expected = ((start_offset(ref, L) - start_offset(f, L)) % L + L) % L;
      EXPECT_EQ(c.pc.shift[f], expected) << f;
      if (ke == 5) {
        EXPECT_EQ(c.pc.equivalent_shifts[f], std::vector<int>{expected}) << f;
      }
    }
    expect_congruent_correspondence(c);
  }
}

TEST(PolygonClusters, SphereCapRingsOfTrapezoids) {
  // A latitude-longitude cap: the polar triangles and each ring of trapezoids are congruent
  // by rotations about the axis; rings differ.
  const int rings = 4, segments = 12;
  const PolyMesh m = rotate_face_starts(sphere_cap(rings, segments, 5, 60));
  {
    const Clustered c = cluster(m, rings + 1);  // one ID per distinct length
    ASSERT_EQ(c.edges.centroid.size(), std::size_t(rings + 1));
    expect_well_formed(c);
    ASSERT_EQ(c.pc.count, rings);
    std::vector<int> refs;
    for (int i = 0; i < rings; ++i) refs.push_back(i * segments);
    EXPECT_EQ(c.pc.reference, refs);
    for (int f = 0; f < rings * segments; ++f) EXPECT_EQ(c.pc.cluster[f], f / segments) << f;
    expect_congruent_correspondence(c);
  }
}

TEST(PolygonClusters, CylinderRectanglesAreOneCluster) {
  const Clustered c = cluster(rotate_face_starts(cylinder_grid(6, 3, 4, 90, 1.2)), 2);
  expect_well_formed(c);
  ASSERT_EQ(c.pc.count, 1);
  for (int f = 0; f < 18; ++f) EXPECT_EQ(c.pc.equivalent_shifts[f].size(), 2u) << f;
  expect_congruent_correspondence(c);
}

TEST(PolygonClusters, CurvedMeshesAreWellFormed) {
  for (const PolyMesh& m : {translation_surface(6, 0.1, 0.1), translation_surface(6, 0.1, -0.1),
                            folded_strip({-30, 20, -30, 20})}) {
    for (int ke : {1, 2, 3}) {
      const Clustered c = cluster(rotate_face_starts(m), ke);
      expect_well_formed(c);
    }
  }
}

// --- mirror images -----------------------------------------------------------------------

/// A convex quad with four different side lengths, counter-clockwise about +z.
const std::vector<Vec3> kQuad{{0, 0, 0}, {2, 0, 0}, {1.6, 1.1, 0}, {0.3, 1.4, 0}};

TEST(PolygonClusters, MirrorImageIsAnotherCluster) {
  // The quad and its reflection across its first side (consistently oriented, so the
  // reflection's sides come in reverse order): the edge-ID sequences differ only by reversal.
  PolyMesh m;
  m.vertices = kQuad;
  for (int k : {2, 3}) m.vertices.push_back({kQuad[k].x, -kQuad[k].y, 0});
  m.faces = {{0, 1, 2, 3}, {1, 0, 5, 4}};
  const Clustered c = cluster(m, 4);
  ASSERT_EQ(c.edges.centroid.size(), 4u);
  std::vector<int> reversed = ids(c, 0, 0);
  std::reverse(reversed.begin(), reversed.end());
  std::vector<int> mirror_ids = ids(c, 1, 0);
  EXPECT_TRUE(std::is_permutation(mirror_ids.begin(), mirror_ids.end(), reversed.begin()));
  bool reversal_is_rotation = false;
  for (int s = 0; s < 4; ++s) reversal_is_rotation |= ids(c, 1, s) == reversed;
  EXPECT_TRUE(reversal_is_rotation) << "premise: the mirror's IDs are the reversed sequence";
  // Premise: turned over in space (top and bottom swapped) the mirror image is congruent.
  {
    std::vector<Vec3> p = corners(c, 1, 0), q = corners(c, 0, 0);
    std::reverse(p.begin(), p.end());
    double best = INFINITY;
    for (int s = 0; s < 4; ++s) {
      std::vector<Vec3> r(4);
      for (int k = 0; k < 4; ++k) r[k] = p[(s + k) % 4];
      best = std::min(best, alignment_residual(best_rigid_transform(r, q), r, q));
    }
    EXPECT_LT(best, 1e-20);
  }
  expect_well_formed(c);
  EXPECT_EQ(c.pc.count, 2);
  EXPECT_EQ(c.pc.cluster, (std::vector<int>{0, 1}));
  EXPECT_EQ(c.pc.reference, (std::vector<int>{0, 1}));
}

TEST(PolygonClusters, HalfTurnedCopyIsTheSameCluster) {
  // The same quad and its copy turned by 180° about the midpoint of the first side (a
  // rotation, so the same polygon): one cluster, and the shift pairs the images.
  PolyMesh m;
  m.vertices = kQuad;
  for (int k : {2, 3}) m.vertices.push_back({2 - kQuad[k].x, -kQuad[k].y, 0});
  m.faces = {{0, 1, 2, 3}, {1, 0, 4, 5}};  // face 1: the images of vertices 0, 1, 2, 3
  for (const PolyMesh& mesh : {m, rotate_face_starts(m)}) {
    const Clustered c = cluster(mesh, 4);
    expect_well_formed(c);
    ASSERT_EQ(c.pc.count, 1);
    EXPECT_EQ(c.pc.equivalent_shifts[1].size(), 1u);
    expect_congruent_correspondence(c);
  }
  EXPECT_EQ(cluster(m, 4).pc.shift[1], 0);
  // rotate_face_starts starts face 0 at its vertex 3 and face 1 at its vertex 0.
  EXPECT_EQ(cluster(rotate_face_starts(m), 4).pc.shift[1], 3);
}

// --- the split by diagonals ----------------------------------------------------------------

TEST(PolygonClusters, RhombiSplitByDiagonal) {
  // Unit rhombi (one edge cluster) of three angle groups: 50°, 50.4°, 50.8° / 65°, 65.4° /
  // 80°, 80.4°, interleaved, the acute angle at vertex 0. Their long diagonals 2 cos(a/2)
  // (from vertex 0) lie within 0.0062 inside a group and more than 0.11 apart between groups.
  const std::vector<double> angles{50, 65, 80, 50.4, 65.4, 80.4, 50.8};
  const PolyMesh m = rhombus_column(angles);
  const std::vector<int> group{0, 1, 2, 0, 1, 2, 0};
  auto diagonal = [](double a) { return 2 * dmath::cos(a / 2 * std::numbers::pi / 180); };
  for (std::size_t i = 0; i < angles.size(); ++i)
    for (std::size_t j = 0; j < angles.size(); ++j) {
      const double d = std::fabs(diagonal(angles[i]) - diagonal(angles[j]));
      if (group[i] == group[j]) {
        EXPECT_LT(d, 0.0062);
      } else {
        EXPECT_GT(d, 0.11);
      }
    }

  struct Case {
    double tolerance;
    std::vector<int> cluster, reference;
  };
  for (const Case& k : {Case{0.01, {0, 1, 2, 0, 1, 2, 0}, {0, 1, 2}},
                        Case{0.1, {0, 0, 1, 0, 0, 1, 0}, {0, 2}},  // 50°-65° merge first
                        Case{0.2, {0, 0, 0, 0, 0, 0, 0}, {0}},
                        Case{0.0, {0, 1, 2, 3, 4, 5, 6}, {0, 1, 2, 3, 4, 5, 6}}}) {
    SCOPED_TRACE(::testing::Message() << "tolerance " << k.tolerance);
    const Clustered c = cluster(m, 1, k.tolerance);
    ASSERT_EQ(c.edges.centroid.size(), 1u);
    expect_well_formed(c);
    EXPECT_EQ(c.pc.count, static_cast<int>(k.reference.size()));
    EXPECT_EQ(c.pc.cluster, k.cluster);
    EXPECT_EQ(c.pc.reference, k.reference);
    for (int f = 0; f < 7; ++f) {
      // The acute corner corresponds to the reference's acute corner (vertex 0): the diagonal
      // from the corresponding vertex is the long one.
      const std::vector<double> d = fan_diagonals(c.base.mesh, f, c.pc.shift[f]);
      ASSERT_EQ(d.size(), 1u);
      EXPECT_NEAR(d[0], diagonal(angles[f]), 1e-12) << f;
      // The half turn is equivalent; the quarter turns (the other diagonal) only when the
      // rhombus is within the tolerance of a square, and within 0.05 of an edge at most (a
      // symmetry is geometric) — its quarter turn misfits by 2 sin|45° - a/2| at the far
      // corners.
      EXPECT_EQ(c.pc.shift[f] % 2, 0) << f;
      const double quarter =
          2 * std::fabs(dmath::sin((45 - angles[f] / 2) * std::numbers::pi / 180));
      const std::vector<int> expected = quarter <= std::min(k.tolerance, 0.05)
                                            ? std::vector<int>{0, 1, 2, 3}
                                            : std::vector<int>{0, 2};
      EXPECT_EQ(c.pc.equivalent_shifts[f], expected) << f;
    }
    // Every member within the tolerance of its cluster's mean diagonal.
    for (int q = 0; q < c.pc.count; ++q) {
      double sum = 0;
      int n = 0;
      for (int f = 0; f < 7; ++f)
        if (c.pc.cluster[f] == q) sum += diagonal(angles[f]), ++n;
      for (int f = 0; f < 7; ++f)
        if (c.pc.cluster[f] == q) {
          EXPECT_LE(std::fabs(diagonal(angles[f]) - sum / n), k.tolerance + 1e-12);
        }
    }
  }

  // Other first vertices: the same partition where both diagonals separate the groups.
  for (double tolerance : {0.01, 0.0}) {
    const Clustered c = cluster(rotate_face_starts(m), 1, tolerance);
    expect_well_formed(c);
    EXPECT_EQ(c.pc.cluster, cluster(m, 1, tolerance).pc.cluster) << tolerance;
    // A face's corresponding vertex is acute (original vertex 0 or 2) if its reference now
    // starts at an acute corner, else obtuse.
    for (int f = 0; f < 7; ++f) {
      const bool acute = start_offset(c.pc.reference[c.pc.cluster[f]], 4) % 2 == 0;
      const double a = angles[f] / 2 * std::numbers::pi / 180;
      EXPECT_NEAR(fan_diagonals(c.base.mesh, f, c.pc.shift[f])[0],
                  acute ? 2 * dmath::cos(a) : 2 * dmath::sin(a), 1e-12)
          << f;
    }
  }
}

// --- the correspondence is to the cluster's reference ------------------------------------

/// An isosceles trapezoid with bases `bottom` (at y = 0) and `top` (at y = h), centred on x0,
/// counter-clockwise from the bottom left, starting at corner `start`.
std::vector<Vec3> trapezoid(double x0, double bottom, double top, double h, int start) {
  std::vector<Vec3> p{
      {x0 - bottom / 2, 0, 0}, {x0 + bottom / 2, 0, 0}, {x0 + top / 2, h, 0}, {x0 - top / 2, h, 0}};
  std::rotate(p.begin(), p.begin() + start, p.end());
  return p;
}

TEST(PolygonClusters, ShiftIsChosenAgainstTheClusterReference) {
  // K_E = 1 puts isosceles trapezoids of two shapes in one ID group: A, then copies of a wider
  // one B, translated and listed from B's corner `start`. The diagonals split {A} from the
  // B's; a copy must correspond to B, its own cluster's reference, by its listing (shift =
  // -start mod 4, residual 0). Against A, the best alignments of a B are two mirror-related quarter
  // turns of equal residual, so a shift chosen against A (the ID group's first face) instead of
  // against B can pair the copy with B by a half turn — bases swapped.
  for (const auto& [x0, start] :
       {std::pair{10.0, 0}, std::pair{20.0, 2}, std::pair{10.0, 1}, std::pair{10.0, 3}}) {
    SCOPED_TRACE(::testing::Message() << "copy at x = " << x0 << " from corner " << start);
    testing::MeshBuilder b;
    b.add_face(trapezoid(0, 1.3, 0.67, 1.27, 0));
    b.add_face(trapezoid(5, 2.24, 1.83, 1.29, 0));
    b.add_face(trapezoid(x0, 2.24, 1.83, 1.29, start));
    const Clustered c = cluster(b.mesh(), 1);
    ASSERT_EQ(c.pc.count, 2);
    EXPECT_EQ(c.pc.cluster, (std::vector<int>{0, 1, 1}));
    EXPECT_EQ(c.pc.shift[2], (4 - start) % 4) << "the copy's vertex k is B's vertex start + k";
    EXPECT_LT(residual(c, 2, c.pc.shift[2], 1), 1e-20);
    expect_well_formed(c);
    expect_congruent_correspondence(c);
  }

  // The same on a sphere cap whose faces start at different corners: with K_E = 1 all
  // trapezoid rings share one ID group (the first ring's first face), then split by ring.
  const Clustered cap = cluster(rotate_face_starts(sphere_cap(4, 12, 5, 60)), 1);
  ASSERT_EQ(cap.pc.count, 4);
  expect_well_formed(cap);
  expect_congruent_correspondence(cap);
}

TEST(PolygonClusters, DatasetsAreWellFormed) {
  std::vector<std::pair<std::string, PolyMesh>> meshes{
      {"elliptic vault",
       read_obj(testing::project_datasets_dir() / "elliptic-vault/base_mesh.obj").mesh}};
  if (const auto data = testing::upstream_data_dir()) {
    for (const char* name : {"Cylinder", "Hyperbolic", "Igloo"})
      meshes.emplace_back(
          name,
          read_obj(*data / "result/fig_14_curvature" / name / "base_mesh_optimized.obj").mesh);
    meshes.emplace_back("teaser",
                        read_obj(*data / "result/fig_1_teaser/base_mesh_optimized.obj").mesh);
  }
  for (const auto& [name, mesh] : meshes)
    for (int ke : {1, 2, 4}) {
      SCOPED_TRACE(::testing::Message() << name << ", K_E " << ke);
      const Clustered c = cluster(mesh, ke);
      expect_well_formed(c, false);
      // The residual rule, summarised: faces whose shift is not the best alignment to their
      // cluster's reference, and the worst excess (relative to the face's squared size).
      int worse = 0;
      double worst = 0, worst_chosen = 0, worst_best = 0;
      for (int f = 0; f < static_cast<int>(mesh.faces.size()); ++f) {
        const int ref = c.pc.reference[c.pc.cluster[f]];
        double best = INFINITY;
        for (int s : c.pc.equivalent_shifts[f]) best = std::min(best, residual(c, f, s, ref));
        const double chosen = residual(c, f, c.pc.shift[f], ref);
        if (chosen > best * (1 + 1e-9) + 1e-20 * size2(c, f)) {
          ++worse;
          if ((chosen - best) / size2(c, f) > worst)
            worst = (chosen - best) / size2(c, f), worst_chosen = chosen, worst_best = best;
        }
      }
      EXPECT_EQ(worse, 0)
          << "faces whose shift is not the best alignment to their reference; worst: residual "
          << worst_chosen << " instead of " << worst_best << " (excess " << worst
          << " of the squared face size)";
    }
}

TEST(PolygonClusters, EdgeClustersMustMatchTheMesh) {
  const BaseMesh b = analyze_base_mesh(rect_grid(2, 2));
  const Partition1D wrong = kmeans1d(std::vector<double>{1, 2, 3}, 1);
  EXPECT_THROW(cluster_polygons(b, wrong), std::invalid_argument);
}

}  // namespace
}  // namespace voussoir
