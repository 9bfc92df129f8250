// Exact non-convex solids (geometry/exact_solid.h): volumes and intersections against closed
// forms, the orientation of the faces, and a clear error for faces that bound no solid.
#include "voussoir/geometry/exact_solid.h"

#include <gtest/gtest.h>

#include <stdexcept>
#include <string>

namespace voussoir {
namespace {

struct Faces {
  std::vector<Vec3> points;
  std::vector<std::vector<int>> faces;
};

/// A prism over a simple polygon (counter-clockwise in the xy-plane) from z0 to z1, its
/// caps one polygon each (non-convex when the polygon is).
Faces prism(const std::vector<std::array<double, 2>>& polygon, double z0, double z1) {
  Faces out;
  const int n = static_cast<int>(polygon.size());
  for (const auto& [x, y] : polygon) out.points.push_back({x, y, z0});
  for (const auto& [x, y] : polygon) out.points.push_back({x, y, z1});
  std::vector<int> bottom, top;
  for (int k = n - 1; k >= 0; --k) bottom.push_back(k);
  for (int k = 0; k < n; ++k) top.push_back(n + k);
  out.faces = {bottom, top};
  for (int k = 0; k < n; ++k) out.faces.push_back({k, (k + 1) % n, n + (k + 1) % n, n + k});
  return out;
}

/// An L-shaped hexagon: the square [0,2]^2 without [1,2]^2 (area 3).
const std::vector<std::array<double, 2>> kL = {{0, 0}, {2, 0}, {2, 1}, {1, 1}, {1, 2}, {0, 2}};

TEST(ExactSolid, VolumeOfANonConvexPrismIsExact) {
  const Faces l = prism(kL, 0, 0.5);
  const SolidFromFaces s = solid_from_faces(l.points, l.faces);
  EXPECT_EQ(s.volume, Rational(3, 2));
  EXPECT_EQ(volume(s.solid), Rational(3, 2));
  for (char r : s.reversed) EXPECT_FALSE(r);
}

TEST(ExactSolid, InwardAndInconsistentFacesAreTurnedOutward) {
  Faces l = prism(kL, 0, 0.5);
  for (auto& f : l.faces) std::reverse(f.begin(), f.end());
  std::reverse(l.faces[3].begin(), l.faces[3].end());  // one face now agrees with the outside
  const SolidFromFaces s = solid_from_faces(l.points, l.faces);
  EXPECT_EQ(s.volume, Rational(3, 2));
  for (std::size_t f = 0; f < l.faces.size(); ++f) EXPECT_EQ(s.reversed[f], f != 3) << f;
}

TEST(ExactSolid, IntersectionOfNonConvexSolidsMatchesItsClosedForm) {
  // The L turned a quarter, {(2 - y, x)}, is [0,2]^2 without [0,1]x[1,2]; the two L's share
  // [0,2]x[0,1] (area 2), and heights [0, 0.5] and [0.25, 1] overlap over 0.25.
  std::vector<std::array<double, 2>> turned;
  for (const auto& [x, y] : kL) turned.push_back({2 - y, x});
  const Faces a = prism(kL, 0, 0.5), b = prism(turned, 0.25, 1);
  const ExactSolid sa = solid_from_faces(a.points, a.faces).solid;
  const ExactSolid sb = solid_from_faces(b.points, b.faces).solid;
  EXPECT_EQ(volume(intersect(sa, sb)), Rational(1, 2));
  // Touching along a face only: no volume.
  const Faces c = prism(kL, 0.5, 0.75);
  EXPECT_EQ(volume(intersect(sa, solid_from_faces(c.points, c.faces).solid)), Rational(0));
}

TEST(ExactSolid, ConvexPolytopeSolidHasItsVolume) {
  const std::vector<Vec3> corners = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 1, 0},
                                     {0, 0, 1}, {1, 0, 1}, {0, 1, 1}, {1, 1, 1}};
  const ConvexPolytope cube = convex_hull(corners);
  EXPECT_EQ(volume(solid_of(cube)), Rational(1));
  // The unit cube lies in the tall L prism's corner square.
  const Faces l = prism(kL, -1, 2);
  const ExactSolid inter = intersect(solid_of(cube), solid_from_faces(l.points, l.faces).solid);
  EXPECT_EQ(volume(inter), Rational(1));
  const std::vector<Vec3> triangle = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  EXPECT_EQ(volume(solid_of(convex_hull(triangle))), Rational(0));
}

TEST(ExactSolid, SelfIntersectingFacesFollowTheEvenOddRule) {
  // A prism over a bow tie (two triangles of opposite winding meeting at (0.5, 0.5)): its
  // faces wind +1 around one half and -1 around the other; both are inside, 1/4 each.
  const Faces bow = prism({{0, 0}, {1, 1}, {1, 0}, {0, 1}}, 0, 2);
  const SolidFromFaces s = solid_from_faces(bow.points, bow.faces);
  EXPECT_EQ(s.volume, Rational(1));
  // Against a box over the right half [0.5, 1] x [0, 1]: the right triangle, area 1/4.
  const Faces right = prism({{0.5, 0}, {1, 0}, {1, 1}, {0.5, 1}}, 0, 2);
  EXPECT_EQ(volume(intersect(s.solid, solid_from_faces(right.points, right.faces).solid)),
            Rational(1, 2));
}

/// The message solid_from_faces throws for the faces.
std::string error_of(const Faces& f) {
  try {
    solid_from_faces(f.points, f.faces);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST(ExactSolid, FacesThatBoundNoSolidAreRefusedWithTheReason) {
  Faces open = prism(kL, 0, 1);
  open.faces.pop_back();
  EXPECT_NE(error_of(open).find("do not close"), std::string::npos) << error_of(open);
  Faces flat = prism(kL, 0, 0);
  EXPECT_FALSE(error_of(flat).empty());
  Faces tiny = prism(kL, 0, 1);
  tiny.faces[0] = {0, 1};
  EXPECT_NE(error_of(tiny).find("fewer than three"), std::string::npos);
}

}  // namespace
}  // namespace voussoir
