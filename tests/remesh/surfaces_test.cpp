// Procedural surfaces: oriented disks on the intended shapes, regular triangles, sensible sizes,
// and clear errors from the name dispatcher.
#include "voussoir/remesh/surfaces.h"

#include <gtest/gtest.h>

#include "fixtures.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <numbers>
#include <stdexcept>
#include <string>

#include "voussoir/geometry/dmath.h"
#include "voussoir/mesh/topology.h"
#include "voussoir/remesh/parameterize.h"

namespace voussoir {
namespace {

Vec3 face_normal(const PolyMesh& m, const std::vector<int>& f) {
  return cross(m.vertices[f[1]] - m.vertices[f[0]], m.vertices[f[2]] - m.vertices[f[0]]);
}

/// Smallest interior angle of any triangle, in degrees.
double min_angle_deg(const PolyMesh& m) {
  double least = 180;
  for (const auto& f : m.faces)
    for (int c = 0; c < 3; ++c) {
      const Vec3 a = m.vertices[f[c]], b = m.vertices[f[(c + 1) % 3]],
                 d = m.vertices[f[(c + 2) % 3]];
      const double cosine = std::clamp(dot(normalized(b - a), normalized(d - a)), -1.0, 1.0);
      least = std::min(least, dmath::acos(cosine) * 180 / std::numbers::pi);
    }
  return least;
}

/// Vertices on a boundary edge.
std::vector<int> boundary_vertices(const PolyMesh& m) {
  std::vector<int> out;
  for (const MeshEdge& e : build_topology(m).edges)
    if (e.is_boundary()) out.push_back(e.v[0]);
  return out;
}

/// Checks the common contract: a triangle-mesh disk of reasonable size and quality whose
/// vertices satisfy `on_surface` (residual ~ 0) and whose triangle normals agree with `up`.
void expect_surface(const std::string& name, const PolyMesh& m,
                    const std::function<double(Vec3)>& on_surface,
                    const std::function<Vec3(Vec3)>& up) {
  SCOPED_TRACE(name);
  for (const auto& f : m.faces) ASSERT_EQ(f.size(), 3u);
  const SurfaceTopology t = surface_topology(m);
  EXPECT_TRUE(t.is_disk()) << t.components << " components, " << t.boundary_loops
                           << " loops, genus " << t.genus;
  EXPECT_GT(min_angle_deg(m), 35.0);
  for (const Vec3& p : m.vertices)
    EXPECT_NEAR(on_surface(p), 0, 1e-9) << p.x << " " << p.y << " " << p.z;
  for (const auto& f : m.faces) {
    const Vec3 centroid = (m.vertices[f[0]] + m.vertices[f[1]] + m.vertices[f[2]]) / 3.0;
    EXPECT_GT(dot(normalized(face_normal(m, f)), normalized(up(centroid))), 0.9);
  }
}

TEST(Surfaces, DomeIsASphericalCapOnTheGround) {
  const double r = 10, cap = 60;
  const PolyMesh m = dome_surface(r, cap, 12);
  const Vec3 centre{0, 0, -r * dmath::cos(cap * std::numbers::pi / 180)};
  expect_surface(
      "dome", m, [&](Vec3 p) { return norm(p - centre) - r; }, [&](Vec3 p) { return p - centre; });
  for (int v : boundary_vertices(m)) EXPECT_NEAR(m.vertices[v].z, 0, 1e-12);
  EXPECT_EQ(m.vertices[0].x, 0);  // the apex
  EXPECT_NEAR(m.vertices[0].z, r * (1 - dmath::cos(cap * std::numbers::pi / 180)), 1e-12);
  // A hemisphere and a larger-than-hemisphere cap are disks too.
  for (double angle : {90.0, 150.0})
    EXPECT_TRUE(surface_topology(dome_surface(r, angle, 8)).is_disk());
}

TEST(Surfaces, FlatDiskIsTheHexagonalDisk) {
  const PolyMesh m = disk_surface(2, 5);
  expect_surface(
      "disk", m, [](Vec3 p) { return p.z; },
      [](Vec3) {
        return Vec3{0, 0, 1};
      });
  EXPECT_EQ(m.faces.size(), 6u * 5 * 5);
  for (int v : boundary_vertices(m))
    EXPECT_NEAR(dmath::hypot(m.vertices[v].x, m.vertices[v].y), 2, 1e-12);
}

TEST(Surfaces, BarrelVaultIsAHalfCylinder) {
  const double r = 3, length = 7;
  const PolyMesh m = barrel_vault_surface(r, length, 12);
  expect_surface(
      "barrel-vault", m, [&](Vec3 p) { return dmath::hypot(p.x, p.z) - r; },
      [](Vec3 p) {
        return Vec3{p.x, 0, p.z};
      });
  double ymin = 1e9, ymax = -1e9, zmin = 1e9;
  for (const Vec3& p : m.vertices)
    ymin = std::min(ymin, p.y), ymax = std::max(ymax, p.y), zmin = std::min(zmin, p.z);
  EXPECT_EQ(ymin, 0);
  EXPECT_NEAR(ymax, length, 1e-12);
  EXPECT_NEAR(zmin, 0, 1e-12);
}

TEST(Surfaces, CatenaryVaultHasTheGivenSpanAndRise) {
  const double span = 8, rise = 6, depth = 5;
  const PolyMesh m = catenary_vault_surface(span, rise, depth, 16);
  // The profile is a catenary: z = a (cosh(s/2a) - cosh(x/a)) for some a; recover a from the
  // crown and the feet, then check every vertex.
  double crown = 0;
  for (const Vec3& p : m.vertices) crown = std::max(crown, p.z);
  EXPECT_NEAR(crown, rise, 1e-9);
  double lo = 1e-3, hi = 1e3;  // a (cosh(4 / a) - 1) = 6
  for (int i = 0; i < 200; ++i) {
    const double a = std::sqrt(lo * hi);
    (a * (dmath::cosh(span / 2 / a) - 1) > rise ? lo : hi) = a;
  }
  const double a = lo;
  expect_surface(
      "catenary-vault", m,
      [&](Vec3 p) { return p.z - a * (dmath::cosh(span / 2 / a) - dmath::cosh(p.x / a)); },
      [&](Vec3 p) {
        return Vec3{dmath::sinh(p.x / a), 0, 1};
      });
  double xmin = 1e9, xmax = -1e9;
  for (const Vec3& p : m.vertices) xmin = std::min(xmin, p.x), xmax = std::max(xmax, p.x);
  EXPECT_EQ(xmin, -span / 2);
  EXPECT_EQ(xmax, span / 2);
  // Equal arc length along the arch: the edges of the bottom row (y = 0) are all equal.
  std::vector<Vec3> row;
  for (const Vec3& p : m.vertices)
    if (p.y == 0) row.push_back(p);
  ASSERT_EQ(row.size(), 17u);
  const double first = norm(row[1] - row[0]);
  for (std::size_t i = 1; i + 1 < row.size(); ++i)
    EXPECT_NEAR(norm(row[i + 1] - row[i]), first, 0.02 * first);
}

TEST(Surfaces, HyparAndMonkeySaddleAreHeightFields) {
  const double size = 6, h = 1.5;
  const double k = 4 * h / (size * size);
  expect_surface(
      "hypar", hypar_surface(size, h, 10), [&](Vec3 p) { return p.z - k * p.x * p.y; },
      [&](Vec3 p) {
        return Vec3{-k * p.y, -k * p.x, 1};
      });
  const double r = 4, km = 1.0 / (r * r * r);
  expect_surface(
      "monkey-saddle", monkey_saddle_surface(r, 1, 10),
      [&](Vec3 p) { return p.z - km * (p.x * p.x * p.x - 3 * p.x * p.y * p.y); },
      [&](Vec3 p) {
        return Vec3{-km * (3 * p.x * p.x - 3 * p.y * p.y), km * 6 * p.x * p.y, 1};
      });
  // Height 0: a flat square and a flat disk.
  for (const Vec3& p : hypar_surface(size, 0, 3).vertices) EXPECT_EQ(p.z, 0);
}

TEST(Surfaces, DefaultsGiveAFewThousandRegularTriangles) {
  for (const SurfaceKind& kind : surface_kinds()) {
    SCOPED_TRACE(kind.name);
    const PolyMesh m = make_surface(kind.name);
    EXPECT_GE(m.faces.size(), 2000u);
    EXPECT_LE(m.faces.size(), 5000u);
    EXPECT_GT(min_angle_deg(m), 35.0);
    EXPECT_TRUE(surface_topology(m).is_disk());
  }
}

TEST(Surfaces, DispatcherMatchesTheFunctions) {
  EXPECT_EQ(make_surface("dome").vertices, dome_surface().vertices);
  EXPECT_EQ(make_surface("disk").faces, disk_surface().faces);
  EXPECT_EQ(make_surface("barrel-vault").vertices, barrel_vault_surface().vertices);
  EXPECT_EQ(make_surface("catenary-vault").vertices, catenary_vault_surface().vertices);
  EXPECT_EQ(make_surface("hypar").vertices, hypar_surface().vertices);
  EXPECT_EQ(make_surface("monkey-saddle").vertices, monkey_saddle_surface().vertices);
  const PolyMesh m = make_surface("dome", {{"radius", 3}, {"cap-angle", 45}, {"resolution", 5}});
  EXPECT_EQ(m.vertices, dome_surface(3, 45, 5).vertices);
  EXPECT_EQ(m.faces, dome_surface(3, 45, 5).faces);
  EXPECT_EQ(
      make_surface("catenary-vault", {{"span", 4}, {"rise", 1}, {"depth", 2}, {"resolution", 6}})
          .vertices,
      catenary_vault_surface(4, 1, 2, 6).vertices);
  // Every kind lists a resolution and its defaults are valid.
  for (const SurfaceKind& kind : surface_kinds())
    EXPECT_TRUE(
        std::any_of(kind.parameters.begin(), kind.parameters.end(),
                    [](const SurfaceParameter& p) { return p.name == "resolution" && p.integer; }))
        << kind.name;
}

using testing::error_of;

TEST(Surfaces, BadNamesAndParametersAreClearErrors) {
  EXPECT_NE(
      error_of([] { make_surface("cone"); }).find("unknown surface 'cone' (known: dome, disk,"),
      std::string::npos);
  EXPECT_NE(error_of([] {
              make_surface("dome", {{"length", 3}});
            })
                .find("surface 'dome' has no parameter 'length' (its parameters: radius, "
                      "cap-angle, resolution)"),
            std::string::npos);
  EXPECT_NE(error_of([] {
              make_surface("dome", {{"resolution", 2.5}});
            }).find("resolution must be an integer"),
            std::string::npos);
  EXPECT_NE(error_of([] {
              make_surface("dome", {{"cap-angle", 180}});
            }).find("cap-angle must be in (0, 180)"),
            std::string::npos);
  EXPECT_NE(error_of([] {
              dome_surface(-1, 60, 4);
            }).find("dome: radius must be a positive number, got -1"),
            std::string::npos);
  EXPECT_NE(error_of([] {
              barrel_vault_surface(1, 1, 1);
            }).find("resolution must be an integer in [2, 1000], got 1"),
            std::string::npos);
  EXPECT_NE(error_of([] { hypar_surface(1, -1, 4); }).find("height must be a non-negative number"),
            std::string::npos);
  EXPECT_NE(
      error_of([] { catenary_vault_surface(1, NAN, 1, 4); }).find("rise must be a positive number"),
      std::string::npos);
  EXPECT_NE(error_of([] { monkey_saddle_surface(1, 1, 1001); }).find("[1, 1000]"),
            std::string::npos);
}

}  // namespace
}  // namespace voussoir
