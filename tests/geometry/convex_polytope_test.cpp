// Exact convex polytopes: closed-form volumes, dimensions of degenerate intersections,
// construction from halfspaces and points.
#include "voussoir/geometry/convex_polytope.h"
#include "voussoir/geometry/dmath.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

namespace voussoir {
namespace {

std::vector<Vec3> box_points(Vec3 lo, Vec3 hi) {
  std::vector<Vec3> p;
  for (int i = 0; i < 8; ++i)
    p.push_back({(i & 1) ? hi.x : lo.x, (i & 2) ? hi.y : lo.y, (i & 4) ? hi.z : lo.z});
  return p;
}

ConvexPolytope cube(Vec3 lo = {0, 0, 0}, double side = 1) {
  return convex_hull(box_points(lo, lo + Vec3{side, side, side}));
}

Rational q(long num, long den = 1) { return Rational(num, den); }

TEST(ConvexPolytope, UnitCubeFromPointsAndHalfspaces) {
  const ConvexPolytope a = cube();
  EXPECT_EQ(a.dimension(), 3);
  EXPECT_EQ(a.vertex_count(), 8u);
  EXPECT_EQ(a.face_count(), 6u);
  EXPECT_EQ(exact_volume(a), q(1));
  const std::vector<Halfspace> hs = {{{1, 0, 0}, -1}, {{-1, 0, 0}, 0}, {{0, 1, 0}, -1},
                                     {{0, -1, 0}, 0}, {{0, 0, 1}, -1}, {{0, 0, -1}, 0}};
  const ConvexPolytope b = polytope_from_halfspaces(hs);
  EXPECT_EQ(b.dimension(), 3);
  EXPECT_EQ(b.vertex_count(), 8u);
  EXPECT_EQ(exact_volume(b), q(1));
  EXPECT_EQ(volume(b), 1.0);
}

TEST(ConvexPolytope, CubeAgainstShiftedCubes) {
  const ConvexPolytope a = cube();
  const double shifts[][3] = {
      {0.5, 0.25, 0.125}, {0.75, 0, 0}, {-0.5, 0.5, -0.25}, {0.0625, 0.9375, 0.5}};
  for (const auto& s : shifts) {
    const ConvexPolytope c = intersect(a, cube({s[0], s[1], s[2]}));
    Rational expected(1);
    for (double t : s) expected *= Rational(1) - Rational(std::fabs(t));
    EXPECT_EQ(exact_volume(c), expected) << s[0] << " " << s[1] << " " << s[2];
    EXPECT_EQ(volume(c), round_to_nearest(expected));
  }
}

TEST(ConvexPolytope, CubeAgainstRotatedCube) {
  // Two concentric unit cubes, one rotated by theta about the z axis: the intersection is
  // an octagonal prism of area 1 - 2ab with a = (1 - tan(theta/2))/2 and
  // b = (1 - (1 - sin theta)/cos theta)/2 (corner triangles cut by the rotated square).
  const ConvexPolytope a = cube({-0.5, -0.5, -0.5});
  for (double deg : {10.0, 30.0, 45.0, 60.0}) {
    const double t = deg * std::numbers::pi / 180, c = dmath::cos(t), s = dmath::sin(t);
    std::vector<Vec3> r;
    for (Vec3 p : box_points({-0.5, -0.5, -0.5}, {0.5, 0.5, 0.5}))
      r.push_back({c * p.x - s * p.y, s * p.x + c * p.y, p.z});
    const ConvexPolytope i = intersect(a, convex_hull(r));
    const double ta = 0.5 * (1 - dmath::tan(t / 2)), tb = 0.5 * (1 - (1 - s) / c);
    EXPECT_EQ(i.dimension(), 3);
    EXPECT_EQ(i.face_count(), 10u);
    EXPECT_NEAR(volume(i), 1 - 2 * ta * tb, 1e-14) << deg;
    EXPECT_EQ(volume(i), round_to_nearest(exact_volume(i)));
  }
  // A rotation by 90 degrees is exact: the intersection is the cube itself.
  std::vector<Vec3> r;
  for (Vec3 p : box_points({-0.5, -0.5, -0.5}, {0.5, 0.5, 0.5})) r.push_back({-p.y, p.x, p.z});
  EXPECT_EQ(exact_volume(intersect(a, convex_hull(r))), q(1));
}

TEST(ConvexPolytope, WedgesPrismsAndTetrahedra) {
  // Triangular prism x, y >= 0, x + y <= 1, 0 <= z <= 1.
  const ConvexPolytope wedge = convex_hull(
      std::vector<Vec3>{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {1, 0, 1}, {0, 1, 1}});
  EXPECT_EQ(wedge.face_count(), 5u);
  EXPECT_EQ(exact_volume(wedge), q(1, 2));
  // Its part with x >= 1/2: a prism over a triangle with legs 1/2.
  EXPECT_EQ(exact_volume(intersect(wedge, cube({0.5, -0.5, 0}))), q(1, 8));
  // A wedge cut by a plane: the unit cube with x + z <= 1 has volume 1/2.
  const std::vector<Halfspace> cut = {{{1, 0, 0}, -1}, {{-1, 0, 0}, 0}, {{0, 1, 0}, -1},
                                      {{0, -1, 0}, 0}, {{0, 0, 1}, -1}, {{0, 0, -1}, 0},
                                      {{1, 0, 1}, -1}};
  EXPECT_EQ(exact_volume(polytope_from_halfspaces(cut)), q(1, 2));
  // Corner tetrahedron 1/6, and the cube minus it via the opposite halfspace 5/6.
  const ConvexPolytope tet =
      convex_hull(std::vector<Vec3>{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}});
  EXPECT_EQ(exact_volume(tet), q(1, 6));
  const std::vector<Halfspace> rest = {{{1, 0, 0}, -1},  {{-1, 0, 0}, 0}, {{0, 1, 0}, -1},
                                       {{0, -1, 0}, 0},  {{0, 0, 1}, -1}, {{0, 0, -1}, 0},
                                       {{-1, -1, -1}, 1}};
  EXPECT_EQ(exact_volume(polytope_from_halfspaces(rest)), q(5, 6));
  // Regular hexagonal prism of circumradius 1 and height 2: 3*sqrt(3) (rounded vertices).
  std::vector<Vec3> hex;
  for (int k = 0; k < 6; ++k) {
    const double t = k * std::numbers::pi / 3;
    hex.push_back({dmath::cos(t), dmath::sin(t), 0});
    hex.push_back({dmath::cos(t), dmath::sin(t), 2});
  }
  const ConvexPolytope prism = convex_hull(hex);
  EXPECT_EQ(prism.face_count(), 8u);
  EXPECT_NEAR(volume(prism), 3 * std::sqrt(3.0), 1e-14);
}

TEST(ConvexPolytope, TouchingIntersectionsHaveLowerDimension) {
  const ConvexPolytope a = cube();
  // Shared face, shared edge, shared vertex: zero volume, dimension 2, 1, 0.
  const ConvexPolytope face = intersect(a, cube({1, 0.25, 0.5}));
  EXPECT_EQ(face.dimension(), 2);
  EXPECT_EQ(face.vertex_count(), 4u);
  EXPECT_EQ(exact_volume(face), q(0));
  const ConvexPolytope edge = intersect(a, cube({1, 1, 0.5}));
  EXPECT_EQ(edge.dimension(), 1);
  EXPECT_EQ(edge.vertex_count(), 2u);
  const ConvexPolytope vertex = intersect(a, cube({1, 1, 1}));
  EXPECT_EQ(vertex.dimension(), 0);
  EXPECT_EQ(vertex.vertex(0), (Vec3{1, 1, 1}));
  EXPECT_TRUE(intersect(a, cube({1.5, 0, 0})).is_empty());
  // Lower-dimensional operands: a face of one cube against another cube and polygon.
  const ConvexPolytope square =
      convex_hull(std::vector<Vec3>{{0.5, 0.5, 1}, {1.5, 0.5, 1}, {1.5, 1.5, 1}, {0.5, 1.5, 1}});
  EXPECT_EQ(square.dimension(), 2);
  const ConvexPolytope top = intersect(a, square);
  EXPECT_EQ(top.dimension(), 2);
  EXPECT_EQ(top.vertex_count(), 4u);
  EXPECT_EQ(intersect(top, face).dimension(), 1);  // the segment x = 1, y in [0.5,1], z = 1
  const ConvexPolytope seg = convex_hull(std::vector<Vec3>{{-1, 0.5, 0.5}, {2, 0.5, 0.5}});
  EXPECT_EQ(seg.dimension(), 1);
  const ConvexPolytope inside = intersect(seg, a);
  ASSERT_EQ(inside.dimension(), 1);
  EXPECT_EQ(intersect(inside, face).dimension(), 0);  // the point (1, 0.5, 0.5)
  EXPECT_EQ(intersect(seg, seg).dimension(), 1);
  const ConvexPolytope pt = convex_hull(std::vector<Vec3>{{1, 0.5, 0.5}});
  EXPECT_EQ(intersect(pt, a).dimension(), 0);
  EXPECT_EQ(intersect(pt, seg).dimension(), 0);
  EXPECT_TRUE(intersect(pt, cube({2, 2, 2})).is_empty());
}

TEST(ConvexPolytope, NestedAndCoplanarFaces) {
  const ConvexPolytope a = cube();
  const ConvexPolytope inner = cube({0.25, 0.25, 0.25}, 0.5);
  EXPECT_EQ(exact_volume(intersect(a, inner)), q(1, 8));
  EXPECT_EQ(exact_volume(intersect(inner, a)), q(1, 8));
  // Coplanar bottom faces, partially overlapping.
  const ConvexPolytope b = convex_hull(box_points({0.5, 0.5, 0}, {2, 2, 0.5}));
  EXPECT_EQ(exact_volume(intersect(a, b)), q(1, 8));
  EXPECT_EQ(exact_volume(intersect(a, a)), q(1));
}

TEST(ConvexPolytope, HullDropsInteriorAndCollinearPoints) {
  std::vector<Vec3> p = box_points({0, 0, 0}, {1, 1, 1});
  p.push_back({0.5, 0, 0});      // on an edge
  p.push_back({0.5, 0.5, 0});    // inside a face
  p.push_back({0.5, 0.5, 0.5});  // inside
  p.push_back({1, 1, 1});        // duplicate
  const ConvexPolytope h = convex_hull(p);
  EXPECT_EQ(h.vertex_count(), 8u);
  EXPECT_EQ(h.face_count(), 6u);
  for (std::size_t f = 0; f < h.face_count(); ++f) EXPECT_EQ(h.face(f).size(), 4u);
}

TEST(ConvexPolytope, FacesAreCounterClockwiseFromOutside) {
  const ConvexPolytope h = intersect(cube(), cube({0.5, 0.25, 0.125}));
  Vec3 c{};
  for (std::size_t i = 0; i < h.vertex_count(); ++i) c += h.vertex(i);
  c = c / static_cast<double>(h.vertex_count());
  for (std::size_t f = 0; f < h.face_count(); ++f) {
    const auto& cyc = h.face(f);
    const Vec3 n = cross(h.vertex(cyc[1]) - h.vertex(cyc[0]), h.vertex(cyc[2]) - h.vertex(cyc[0]));
    EXPECT_GT(dot(n, h.vertex(cyc[0]) - c), 0);
  }
}

TEST(ConvexPolytope, HalfspaceConstructionErrors) {
  const std::vector<Halfspace> open = {{{1, 0, 0}, -1}, {{-1, 0, 0}, 0}, {{0, 1, 0}, -1}};
  EXPECT_THROW(polytope_from_halfspaces(open), std::invalid_argument);
  const std::vector<Halfspace> empty = {{{1, 0, 0}, 1}, {{-1, 0, 0}, 0}};  // x <= -1 and x >= 0
  EXPECT_TRUE(polytope_from_halfspaces(empty).is_empty());
  const std::vector<Halfspace> bad = {{{0, 0, 0}, 1}};
  EXPECT_THROW(polytope_from_halfspaces(bad), std::invalid_argument);
  const std::vector<Halfspace> nan = {{{std::nan(""), 0, 0}, 1}};
  EXPECT_THROW(polytope_from_halfspaces(nan), std::invalid_argument);
  // A flat slab (x <= 0 and x >= 0) inside a box is a polygon.
  const std::vector<Halfspace> flat = {{{1, 0, 0}, 0},  {{-1, 0, 0}, 0}, {{0, 1, 0}, -1},
                                       {{0, -1, 0}, 0}, {{0, 0, 1}, -1}, {{0, 0, -1}, 0}};
  const ConvexPolytope f = polytope_from_halfspaces(flat);
  EXPECT_EQ(f.dimension(), 2);
  EXPECT_EQ(f.vertex_count(), 4u);
}

TEST(ConvexPolytope, ContainsIsExact) {
  const ConvexPolytope a = cube();
  EXPECT_TRUE(contains(a, {1, 1, 1}));
  EXPECT_TRUE(contains(a, {0.5, 0.5, 0.5}));
  EXPECT_FALSE(contains(a, {1 + 0x1p-52, 0.5, 0.5}));
  const ConvexPolytope tet =
      convex_hull(std::vector<Vec3>{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}});
  EXPECT_TRUE(contains(tet, {0.25, 0.25, 0.5}));  // on the slanted face exactly
  EXPECT_FALSE(contains(tet, {0.25, 0.25, 0.5 + 0x1p-53}));
}

TEST(ConvexPolytope, VerticesWithinRoundingOfAPlaneAreCutExactly) {
  // The box 0 <= x <= 1/3 (the plane 3x - 1 = 0: its vertices' x is not a double), cut by
  // x <= fl(1/3), 1.9e-17 below 1/3, and by x <= the next double, 3.7e-17 above. Doubles
  // cannot tell either side (the vertices' coordinates round to fl(1/3) itself); the second,
  // double-double filter and the exact test must agree that the first plane cuts a sliver
  // and the second nothing.
  const double third = 1.0 / 3, above = std::nextafter(third, 1.0);
  const std::vector<Halfspace> box = {{{3, 0, 0}, -1}, {{-1, 0, 0}, 0}, {{0, 1, 0}, -1},
                                      {{0, -1, 0}, 0}, {{0, 0, 1}, -1}, {{0, 0, -1}, 0}};
  const ConvexPolytope a = polytope_from_halfspaces(box);
  ASSERT_EQ(exact_volume(a), q(1, 3));
  auto cut = [&](double x) {
    std::vector<Halfspace> hs = box;
    hs.push_back({{1, 0, 0}, -x});
    return polytope_from_halfspaces(hs);
  };
  const ConvexPolytope sliver_cut = cut(third), no_cut = cut(above);
  EXPECT_EQ(exact_volume(sliver_cut), Rational(third));
  EXPECT_LT(Rational(third), q(1, 3));
  EXPECT_EQ(exact_volume(no_cut), q(1, 3));
  // The same through intersect(), whose clip decides the sides of a's vertices.
  const ConvexPolytope slab = polytope_from_halfspaces(std::vector<Halfspace>{{{1, 0, 0}, -third},
                                                                              {{-1, 0, 0}, -1},
                                                                              {{0, 1, 0}, -2},
                                                                              {{0, -1, 0}, -1},
                                                                              {{0, 0, 1}, -2},
                                                                              {{0, 0, -1}, -1}});
  EXPECT_EQ(exact_volume(intersect(a, slab)), Rational(third));
  EXPECT_EQ(intersect(a, slab).vertex_count(), 8u);
}

TEST(ConvexPolytope, VolumeIsCorrectlyRounded) {
  // A thin sliver whose volume is not a double: the rounded value equals the exact one's
  // nearest double.
  const ConvexPolytope a = cube();
  const ConvexPolytope b = convex_hull(std::vector<Vec3>{
      {0.1, 0.2, 0.3}, {0.7, 0.1, 0.9}, {0.3, 0.8, 0.2}, {0.9, 0.9, 0.95}, {0.5, 0.5, 1.3}});
  const ConvexPolytope i = intersect(a, b);
  EXPECT_EQ(volume(i), round_to_nearest(exact_volume(i)));
  const certified::ApproxDD e = volume_enclosure(i);
  const Rational diff = exact_volume(i) - Rational(e.v.hi) - Rational(e.v.lo);
  EXPECT_LE(std::fabs(diff.get_d()), e.e);
}

}  // namespace
}  // namespace voussoir
