// Element classes, templates and M' (§4 (3)): classes partition the elements by polygon
// cluster and label sequence; every placed instance is a rigid copy of its template; a
// template is a convex solid with L + 2 faces; M' is valid evaluator input; and on meshes
// whose classes are exactly congruent (uniform grid, rotationally symmetric caps and vaults)
// M' reproduces the seamless M to rounding.
#include "voussoir/shell/templates.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "fixtures.h"
#include "test_data.h"
#include "voussoir/build/build.h"
#include "voussoir/io/input_error.h"
#include "voussoir/io/obj.h"
#include "voussoir/mesh/polygon.h"

namespace voussoir {
namespace {

using testing::cylinder_grid;
using testing::polygon_fan;
using testing::rect_grid;
using testing::rotate_face_starts;
using testing::sphere_cap;
using testing::tiling_4_8_8;
using testing::translation_surface;

BuildResult build(const PolyMesh& mesh, double relative_thickness, int ke, int kd) {
  BuildOptions o;
  o.thickness = relative_thickness * analyze_base_mesh(mesh).mean_edge_length;
  o.edge_clusters = ke;
  o.dihedral_clusters = kd;
  return build_shell(mesh, o);
}

/// The augmented-angle label on side k of face f.
AngleLabel side_label(const BuildResult& r, int f, int k) {
  const int e = r.base.topology.face_edges[f][k];
  const MeshEdge& edge = r.base.topology.edges[e];
  return r.angles.label[e][edge.face[0] == f && edge.side[0] == k ? 0 : 1];
}

double diameter(const std::vector<Vec3>& p) {
  double d = 0;
  for (const Vec3& a : p)
    for (const Vec3& b : p) d = std::max(d, norm(a - b));
  return d;
}

/// The element's corners in its class reference's order.
std::vector<Vec3> corresponding_corners(const BuildResult& r, int f) {
  const std::vector<Vec3> c = element_corners(r.planes[f]);
  const int L = static_cast<int>(c.size() / 2), s = r.classes.shift[f];
  std::vector<Vec3> q(c.size());
  for (int k = 0; k < L; ++k) {
    q[k] = c[(s + k) % L];
    q[L + k] = c[L + (s + k) % L];
  }
  return q;
}

void expect_rotation(const RigidTransform& t) {
  const auto& r = t.r;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) {
      const double d =
          r[3 * i] * r[3 * j] + r[3 * i + 1] * r[3 * j + 1] + r[3 * i + 2] * r[3 * j + 2];
      EXPECT_NEAR(d, i == j ? 1.0 : 0.0, 1e-12);
    }
  const double det = r[0] * (r[4] * r[8] - r[5] * r[7]) - r[1] * (r[3] * r[8] - r[5] * r[6]) +
                     r[2] * (r[3] * r[7] - r[4] * r[6]);
  EXPECT_NEAR(det, 1.0, 1e-12) << "a rotation, never a reflection";
}

/// The invariants of classes, templates, placements and M' for one build.
void expect_valid_replacement(const BuildResult& r) {
  const int n = static_cast<int>(r.base.mesh.faces.size());
  const ElementClasses& cl = r.classes;
  ASSERT_EQ(cl.cls.size(), std::size_t(n));
  ASSERT_EQ(cl.shift.size(), std::size_t(n));
  ASSERT_EQ(cl.count.size(), cl.reference.size());
  int sum = 0;
  for (int c : cl.count) sum += c;
  EXPECT_EQ(sum, n) << "class counts sum to N";
  std::vector<int> members(cl.size(), 0);
  int seen = 0;
  for (int f = 0; f < n; ++f) {
    SCOPED_TRACE(::testing::Message() << "element " << f);
    const int c = cl.cls[f];
    ASSERT_GE(c, 0);
    ASSERT_LE(c, seen) << "classes numbered by first appearance";
    if (c == seen) {
      EXPECT_EQ(cl.reference[c], f);
      ++seen;
    }
    ++members[c];
    const int ref = cl.reference[c];
    const int L = static_cast<int>(r.base.mesh.faces[f].size());
    ASSERT_EQ(static_cast<int>(r.base.mesh.faces[ref].size()), L);
    EXPECT_EQ(r.polygons.cluster[f], r.polygons.cluster[ref]) << "one polygon cluster per class";
    ASSERT_GE(cl.shift[f], 0);
    ASSERT_LT(cl.shift[f], L);
    for (int k = 0; k < L; ++k) {
      const int kf = (cl.shift[f] + k) % L;
      EXPECT_EQ(side_label(r, f, kf), side_label(r, ref, k)) << "label sequence, side " << k;
      EXPECT_EQ(r.edges.label[r.base.topology.face_edges[f][kf]],
                r.edges.label[r.base.topology.face_edges[ref][k]])
          << "edge-cluster IDs, side " << k;
    }
  }
  EXPECT_EQ(members, cl.count);
  EXPECT_EQ(seen, cl.size());

  // Templates: convex solids with L + 2 faces.
  const Replacement& rep = r.replacement;
  ASSERT_EQ(rep.templates.size(), std::size_t(cl.size()));
  for (int c = 0; c < cl.size(); ++c) {
    SCOPED_TRACE(::testing::Message() << "template " << c);
    const Template& t = rep.templates[c];
    const std::size_t L = r.base.mesh.faces[cl.reference[c]].size();
    EXPECT_EQ(t.body.dimension(), 3);
    EXPECT_EQ(t.body.face_count(), L + 2);
    EXPECT_EQ(t.corners.size(), 2 * L);
    EXPECT_GT(volume(t.body), 0);
    expect_rotation(t.to_canonical);
  }

  // Placements: M' component f is the template moved by placement[f], a rigid motion.
  ASSERT_EQ(rep.placement.size(), std::size_t(n));
  std::size_t first_vertex = 0, first_face = 0;
  for (int f = 0; f < n; ++f) {
    SCOPED_TRACE(::testing::Message() << "element " << f);
    const Template& t = rep.templates[cl.cls[f]];
    const RigidTransform& p = rep.placement[f];
    expect_rotation(p);
    ASSERT_LE(first_vertex + t.body.vertex_count(), rep.structure.vertices.size());
    ASSERT_LE(first_face + t.body.face_count(), rep.structure.faces.size());
    std::vector<Vec3> tv, placed;
    for (std::size_t v = 0; v < t.body.vertex_count(); ++v) {
      tv.push_back(t.body.vertex(v));
      placed.push_back(rep.structure.vertices[first_vertex + v]);
      EXPECT_EQ(placed.back(), p.apply(tv.back())) << "vertex " << v;
    }
    for (std::size_t k = 0; k < t.body.face_count(); ++k) {
      std::vector<int> expected;
      for (int v : t.body.face(k)) expected.push_back(static_cast<int>(first_vertex) + v);
      EXPECT_EQ(rep.structure.faces[first_face + k], expected) << "face " << k;
    }
    const double size = diameter(tv);
    for (std::size_t i = 0; i < tv.size(); ++i)
      for (std::size_t j = i + 1; j < tv.size(); ++j)
        ASSERT_NEAR(norm(placed[i] - placed[j]), norm(tv[i] - tv[j]), 1e-9 * size) << i << "-" << j;
    first_vertex += t.body.vertex_count();
    first_face += t.body.face_count();
  }
  EXPECT_EQ(first_vertex, rep.structure.vertices.size());
  EXPECT_EQ(first_face, rep.structure.faces.size());

  // M' is valid input for the evaluator, and the build evaluated exactly that.
  const Structure mp = make_structure(rep.structure, r.base.mesh, "M'", "base mesh");
  EXPECT_EQ(mp.elements.size(), std::size_t(n));
  EXPECT_EQ(mp.contacts.size(), std::size_t(r.base.topology.interior_edge_count));
  for (int f = 0; f < n; ++f)
    EXPECT_EQ(mp.source_component[f], f) << "M' components in base-face order";
  EXPECT_EQ(r.replaced.elements.size(), std::size_t(n));
}

TEST(Templates, ElementsOfMPrimeAreTiedToTheirBaseFacesAndPlanesByConstruction) {
  // A fold whose dihedral angle is 50°: each element's side face at the fold leans 65° from
  // the outward direction of its base side, too far for a reader that finds side faces by
  // their normals (it refuses M' read back from its mesh), while M' built from the templates
  // knows which face lies in which plane.
  const PolyMesh strip = testing::folded_strip({-130, 0});
  const BuildResult r = build(strip, 0.1, 1, 2);
  std::string e;
  try {
    make_structure(r.replacement.structure, r.base.mesh, "M'", "base mesh");
  } catch (const InputError& x) {
    e = x.what();
  }
  EXPECT_NE(e.find("has no side face for the base edge"), std::string::npos) << e;
  ASSERT_EQ(r.replaced.elements.size(), 3u);
  for (int f = 0; f < 3; ++f) {
    const Element& mp = r.replaced.elements[f];
    const Element& m = r.seamless.elements[f];
    ASSERT_EQ(mp.side_of_edge.size(), m.side_of_edge.size());
    auto normal = [](const Element& x, int face) { return newell_normal(x.faces[face].loop); };
    for (std::size_t k = 0; k < m.side_of_edge.size(); ++k)
      EXPECT_GT(dot(normal(mp, mp.side_of_edge[k]), normal(m, m.side_of_edge[k])), 0.9999)
          << "element " << f << ", side " << k << " is in the plane of M's side";
    EXPECT_GT(dot(normal(mp, mp.top), normal(m, m.top)), 0.9999);
    EXPECT_GT(dot(normal(mp, mp.bottom), normal(m, m.bottom)), 0.9999);
  }
  EXPECT_LT(r.metrics.errors.c_max, 1e-6) << "the contacts compare the faces that meet";
}

/// The largest distance between an element's corners (in class order) and its placed
/// template's corners, relative to the element's size.
double worst_placement_misfit(const BuildResult& r) {
  double worst = 0;
  for (int f = 0; f < static_cast<int>(r.base.mesh.faces.size()); ++f) {
    const std::vector<Vec3> q = corresponding_corners(r, f);
    const Template& t = r.replacement.templates[r.classes.cls[f]];
    for (std::size_t i = 0; i < q.size(); ++i)
      worst = std::max(worst,
                       norm(r.replacement.placement[f].apply(t.corners[i]) - q[i]) / diameter(q));
  }
  return worst;
}

/// The number of distinct values, treating values within `tol` (after sorting) as equal.
int distinct(std::vector<double> v, double tol) {
  std::sort(v.begin(), v.end());
  int n = v.empty() ? 0 : 1;
  for (std::size_t i = 1; i < v.size(); ++i) n += v[i] - v[i - 1] > tol;
  return n;
}

/// K_D making every dihedral angle its own cluster's centroid (to rounding), so that both
/// sides of an edge get θ = α/2 and elements with equal labels are congruent.
int exact_kd(const PolyMesh& mesh) {
  return distinct(interior_dihedral_angles(analyze_base_mesh(mesh)), 1e-9);
}
int exact_ke(const PolyMesh& mesh) { return distinct(analyze_base_mesh(mesh).edge_length, 1e-12); }

void expect_near_zero(const Metrics& m) {
  EXPECT_LT(m.errors.c_max, 1e-6);
  EXPECT_LT(m.errors.g_max, 1e-9);
  EXPECT_LT(m.errors.o_max, 1e-9);
  EXPECT_TRUE(m.pass.all());
}

TEST(Templates, ClassesTemplatesAndPlacementsOnSyntheticMeshes) {
  struct Case {
    std::string name;
    PolyMesh mesh;
    int ke, kd;
  };
  for (const Case& c : {Case{"dome", translation_surface(6, 0.1, 0.1), 2, 2},
                        Case{"saddle", rotate_face_starts(translation_surface(6, 0.1, -0.1)), 1, 3},
                        Case{"sphere cap", rotate_face_starts(sphere_cap(4, 12, 5, 60)), 5, 2},
                        Case{"cylinder", rotate_face_starts(cylinder_grid(8, 3, 4, 120)), 2, 1},
                        Case{"fan", polygon_fan({3, 4, 5, 6, 3, 4, 5, 6}, 2), 5, 1},
                        Case{"4.8.8", rotate_face_starts(tiling_4_8_8(3)), 1, 1}}) {
    SCOPED_TRACE(c.name);
    const BuildResult r = build(c.mesh, 0.25, c.ke, c.kd);
    expect_valid_replacement(r);
  }
}

TEST(Templates, ClassesTemplatesAndPlacementsOnTheEllipticVault) {
  expect_valid_replacement(build(
      read_obj(testing::project_datasets_dir() / "elliptic-vault/base_mesh.obj").mesh, 0.3, 1, 2));
}

TEST(Templates, ClassesTemplatesAndPlacementsOnTheUpstreamIgloo) {
  VOUSSOIR_REQUIRE_UPSTREAM_DATA(data);
  expect_valid_replacement(build(
      read_obj(data / "result/fig_14_curvature/Igloo/base_mesh_optimized.obj").mesh, 0.3, 2, 20));
}

TEST(Templates, UniformGridInteriorIsOneClassAndMPrimeIsSeamless) {
  for (bool rotated : {false, true}) {
    SCOPED_TRACE(rotated ? "faces from varied first vertices" : "faces from the lower-left vertex");
    const int n = 5;
    const PolyMesh g = rotated ? rotate_face_starts(rect_grid(n, n)) : rect_grid(n, n);
    const BuildResult r = build(g, 0.2, 1, 1);
    expect_valid_replacement(r);
    // Interior, edge and corner elements: three classes of all-bisector / one boundary side /
    // two boundary sides.
    EXPECT_EQ(r.classes.size(), 3);
    int interior_class = -1;
    for (int j = 1; j + 1 < n; ++j)
      for (int i = 1; i + 1 < n; ++i) {
        const int f = j * n + i;
        if (interior_class < 0) interior_class = r.classes.cls[f];
        EXPECT_EQ(r.classes.cls[f], interior_class) << f;
      }
    ASSERT_GE(interior_class, 0);
    EXPECT_EQ(r.classes.count[interior_class], (n - 2) * (n - 2));
    EXPECT_LT(worst_placement_misfit(r), 1e-12);
    expect_near_zero(r.metrics);
    MetricOptions up;
    up.definition = MetricDefinition::kUpstream;
    expect_near_zero(evaluate(r.replaced, up));
  }
}

TEST(Templates, CongruentClassesReproduceTheSeamlessShell) {
  // Rotationally symmetric meshes with one edge cluster per edge length and one dihedral
  // cluster per dihedral angle: the members of every class are congruent (up to rounding), so
  // each template equals its members and M' = M to rounding — whatever vertex each face is
  // listed from.
  const PolyMesh cap = sphere_cap(4, 12, 5, 60), vault = cylinder_grid(8, 3, 4, 120);
  ASSERT_EQ(exact_ke(cap), 5);
  ASSERT_EQ(exact_kd(cap), 7);
  ASSERT_EQ(exact_ke(vault), 2);
  ASSERT_EQ(exact_kd(vault), 2);
  struct Case {
    std::string name;
    PolyMesh mesh;
  };
  for (const Case& c :
       {Case{"sphere cap", cap}, Case{"sphere cap, varied first vertices", rotate_face_starts(cap)},
        Case{"cylinder vault", vault},
        Case{"cylinder vault, varied first vertices", rotate_face_starts(vault)}}) {
    SCOPED_TRACE(c.name);
    const BuildResult r = build(c.mesh, 0.25, exact_ke(c.mesh), exact_kd(c.mesh));
    expect_valid_replacement(r);
    EXPECT_EQ(r.angles.unclustered_edges, 0);
    EXPECT_LT(worst_placement_misfit(r), 1e-9);
    expect_near_zero(r.metrics);
  }
}

TEST(Templates, CorrespondenceIgnoresFirstVertices) {
  // The same congruent sphere cap with K_E = 1: the trapezoids' edge-ID sequences are then
  // symmetric and both their diagonals are equal, so every rotation is an "equivalent shift"
  // of the polygon clustering, although only the identity is a congruence. The elements of a
  // ring are still congruent to each other, so their class's correspondence must pair
  // congruent corners: M' must not depend on the vertex each face is listed from.
  const PolyMesh cap = sphere_cap(4, 12, 5, 60);
  for (bool rotated : {false, true}) {
    SCOPED_TRACE(rotated ? "varied first vertices" : "faces listed alike");
    const BuildResult r = build(rotated ? rotate_face_starts(cap) : cap, 0.25, 1, exact_kd(cap));
    expect_valid_replacement(r);
    EXPECT_LT(worst_placement_misfit(r), 1e-9);
    expect_near_zero(r.metrics);
  }
}

TEST(Templates, ElementCorrespondenceIsACongruence) {
  // 1 x 1.3 rectangles, K_E = K_D = 1: all four rotations of a rectangle are "equivalent
  // shifts" (one edge-ID, equal diagonals) and all interior labels are equal, but only the
  // identity and the half turn are congruences — which PolygonClusters::shift does pick. The
  // interior elements are identical boxes, so their template must fit each of them exactly,
  // whatever vertex each face is listed from.
  const int n = 5;
  for (bool rotated : {false, true}) {
    SCOPED_TRACE(rotated ? "varied first vertices" : "faces listed alike");
    const PolyMesh g = rect_grid(n, n, 1, 1.3);
    const BuildResult r = build(rotated ? rotate_face_starts(g) : g, 0.2, 1, 1);
    expect_valid_replacement(r);
    double worst = 0;
    for (int j = 1; j + 1 < n; ++j)
      for (int i = 1; i + 1 < n; ++i) {
        const int f = j * n + i;
        const std::vector<Vec3> q = corresponding_corners(r, f);
        const Template& t = r.replacement.templates[r.classes.cls[f]];
        for (std::size_t k = 0; k < q.size(); ++k)
          worst = std::max(worst, norm(r.replacement.placement[f].apply(t.corners[k]) - q[k]));
        // The class correspondence agrees with the polygon correspondence up to a symmetry
        // of the rectangle (0 or a half turn).
        const int ref = r.classes.reference[r.classes.cls[f]];
        const int d =
            ((r.classes.shift[f] - r.polygons.shift[f] + r.polygons.shift[ref]) % 4 + 4) % 4;
        EXPECT_EQ(d % 2, 0) << "element " << f << ": a quarter turn of a 1 x 1.3 rectangle";
      }
    EXPECT_LT(worst, 1e-9) << "interior template misfit";
  }
}

}  // namespace
}  // namespace voussoir
