// The seamless structure M (DESIGN.md § Definitions): element planes shared exactly by
// neighbours, elements with two caps and one side face per base side, corners on their
// planes, the partition planes at the augmented angles, and C = G = O = 0 exactly under both
// metric definitions — on synthetic meshes, the elliptic vault and the authors' base meshes.
#include "voussoir/shell/seamless.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <optional>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

#include "fixtures.h"
#include "test_data.h"
#include "voussoir/geometry/dmath.h"
#include "voussoir/io/obj.h"
#include "voussoir/metrics/metrics.h"

namespace voussoir {
namespace {

using testing::cylinder_grid;
using testing::folded_strip;
using testing::polygon_fan;
using testing::rect_grid;
using testing::rotate_face_starts;
using testing::sphere_cap;
using testing::tiling_3_12_12;
using testing::tiling_4_8_8;
using testing::translation_surface;

struct Shell {
  BaseMesh base;
  Partition1D dihedrals;
  AugmentedAngles angles;
  std::vector<ElementPlanes> planes;
  Structure m;
};

Shell make_shell(const PolyMesh& mesh, double thickness, int kd) {
  Shell s;
  s.base = analyze_base_mesh(mesh);
  s.dihedrals = kmeans1d(interior_dihedral_angles(s.base), kd);
  s.angles = initial_angles(s.base, s.dihedrals);
  s.planes = element_planes(s.base, s.angles, thickness);
  s.m = seamless_structure(s.base, s.planes);
  return s;
}

struct Case {
  std::string name;
  PolyMesh mesh;
  double thickness;  ///< relative to the mean edge length
  bool planar = true;
};

std::vector<Case> synthetic_cases() {
  return {{"flat grid", rect_grid(4, 3), 0.2},
          {"4.8.8", tiling_4_8_8(2), 0.3},
          {"3.12.12", rotate_face_starts(tiling_3_12_12(2)), 0.3},
          {"fan", polygon_fan({3, 4, 5, 6, 3, 4, 5, 6}, 2), 0.2},
          {"dome", translation_surface(6, 0.1, 0.1), 0.3},
          {"sphere cap", rotate_face_starts(sphere_cap(3, 10, 4, 50)), 0.3},
          {"saddle", translation_surface(6, 0.1, -0.1), 0.3},
          {"cylinder", cylinder_grid(8, 2, 4, 120), 0.3},
          {"folded strip", folded_strip({-30, 20, -10, 25}), 0.2}};
}

std::vector<Case> file_cases() {
  std::vector<Case> out;
  out.push_back({"elliptic vault",
                 read_obj(testing::project_datasets_dir() / "elliptic-vault/base_mesh.obj").mesh,
                 0.3, false});
  if (const auto data = testing::upstream_data_dir()) {
    for (const char* name : {"Cylinder", "Hyperbolic", "Igloo"})
      out.push_back(
          {std::string("fig_14 ") + name,
           read_obj(*data / "result/fig_14_curvature" / name / "base_mesh_optimized.obj").mesh, 0.3,
           false});
    out.push_back({"fig_1 teaser",
                   read_obj(*data / "result/fig_1_teaser/base_mesh_optimized.obj").mesh, 0.3,
                   false});
  }
  return out;
}

bool negated(const Halfspace& a, const Halfspace& b) {
  return a.normal.x == -b.normal.x && a.normal.y == -b.normal.y && a.normal.z == -b.normal.z &&
         a.offset == -b.offset;
}

void expect_exact_zero(const Metrics& m) {
  EXPECT_EQ(m.errors.c_avg, 0.0);
  EXPECT_EQ(m.errors.c_max, 0.0);
  EXPECT_EQ(m.errors.g_avg, 0.0);
  EXPECT_EQ(m.errors.g_max, 0.0);
  EXPECT_EQ(m.errors.o_avg, 0.0);
  EXPECT_EQ(m.errors.o_max, 0.0);
  EXPECT_TRUE(m.pass.all());
}

/// The structural checks of M for one case.
void expect_valid_shell(const Shell& s) {
  const PolyMesh& mesh = s.base.mesh;
  const std::size_t nf = mesh.faces.size();
  ASSERT_EQ(s.planes.size(), nf);
  ASSERT_EQ(s.m.elements.size(), nf);
  EXPECT_EQ(s.m.base_edge_count, static_cast<int>(s.base.topology.edges.size()));
  EXPECT_EQ(s.m.contacts.size(), std::size_t(s.base.topology.interior_edge_count));
  for (std::size_t f = 0; f < nf; ++f) {
    SCOPED_TRACE(::testing::Message() << "element " << f);
    const Element& e = s.m.elements[f];
    const std::size_t L = mesh.faces[f].size();
    ASSERT_EQ(s.planes[f].side.size(), L);
    EXPECT_EQ(e.body.dimension(), 3);
    EXPECT_EQ(e.body.face_count(), L + 2);
    ASSERT_EQ(e.faces.size(), L + 2);
    ASSERT_EQ(e.side_of_edge.size(), L);
    std::set<int> faces(e.side_of_edge.begin(), e.side_of_edge.end());
    faces.insert(e.top);
    faces.insert(e.bottom);
    EXPECT_EQ(faces.size(), L + 2) << "two caps and L distinct side faces";
    EXPECT_GE(*faces.begin(), 0);
    std::set<int> polytope_faces;
    for (const ElementFace& ef : e.faces) polytope_faces.insert(ef.polytope_face);
    EXPECT_EQ(polytope_faces.size(), L + 2);
    EXPECT_EQ(face_of_halfspace(e.body, s.planes[f].top), e.faces[e.top].polytope_face);
    EXPECT_EQ(face_of_halfspace(e.body, s.planes[f].bottom), e.faces[e.bottom].polytope_face);
    for (std::size_t k = 0; k < L; ++k)
      EXPECT_EQ(face_of_halfspace(e.body, s.planes[f].side[k]),
                e.faces[e.side_of_edge[k]].polytope_face)
          << k;

    // Corners on their three planes.
    const std::vector<Vec3> corners = element_corners(s.planes[f]);
    ASSERT_EQ(corners.size(), 2 * L);
    auto on = [](const Halfspace& h, Vec3 x) {
      const double scale = norm(h.normal) * norm(x) + std::fabs(h.offset);
      return std::fabs(dot(h.normal, x) + h.offset) <= 1e-12 * scale;
    };
    for (std::size_t k = 0; k < L; ++k) {
      const Halfspace& before = s.planes[f].side[(k + L - 1) % L];
      const Halfspace& side = s.planes[f].side[k];
      EXPECT_TRUE(on(s.planes[f].top, corners[k]) && on(before, corners[k]) && on(side, corners[k]))
          << "top " << k;
      EXPECT_TRUE(on(s.planes[f].bottom, corners[L + k]) && on(before, corners[L + k]) &&
                  on(side, corners[L + k]))
          << "bottom " << k;
      // ... and at the base vertex k, above and below it.
      const Vec3 v = mesh.vertices[mesh.faces[f][k]];
      EXPECT_GT(dot(corners[k] - v, s.base.normal[f]), 0);
      EXPECT_LT(dot(corners[L + k] - v, s.base.normal[f]), 0);
    }
  }
  // Neighbours share each partition plane exactly, negated.
  for (std::size_t ei = 0; ei < s.base.topology.edges.size(); ++ei) {
    const MeshEdge& edge = s.base.topology.edges[ei];
    if (edge.is_boundary()) continue;
    const Halfspace& a = s.planes[edge.face[0]].side[edge.side[0]];
    const Halfspace& b = s.planes[edge.face[1]].side[edge.side[1]];
    EXPECT_TRUE(negated(a, b)) << "edge " << ei;
    const Element& ea = s.m.elements[edge.face[0]];
    const Element& eb = s.m.elements[edge.face[1]];
    EXPECT_TRUE(faces_coplanar(ea.body, ea.faces[ea.side_of_edge[edge.side[0]]].polytope_face,
                               eb.body, eb.faces[eb.side_of_edge[edge.side[1]]].polytope_face))
        << "edge " << ei;
  }
  for (const Contact& c : s.m.contacts) {
    const MeshEdge& edge = s.base.topology.edges[c.base_edge];
    EXPECT_EQ(c.element[0], edge.face[0]);
    EXPECT_EQ(c.element[1], edge.face[1]);
    EXPECT_EQ(c.face[0], s.m.elements[edge.face[0]].side_of_edge[edge.side[0]]);
    EXPECT_EQ(c.face[1], s.m.elements[edge.face[1]].side_of_edge[edge.side[1]]);
  }
}

/// The angle (degrees) between face s of an edge and the partition plane, measured from the
/// face toward its -N side: θ of that side.
double measured_theta(const Shell& sh, int e, int s) {
  const MeshEdge& edge = sh.base.topology.edges[e];
  const int f = edge.face[s];
  const Vec3 a = sh.base.mesh.vertices[edge.v[0]], b = sh.base.mesh.vertices[edge.v[1]];
  const Vec3 dir = normalized(b - a), n = sh.base.normal[f];
  Vec3 u = normalized(cross(n, dir));
  if (dot(u, sh.base.centroid[f] - 0.5 * (a + b)) < 0) u = -u;
  const Vec3 w = -n;  // perpendicular to the edge for planar faces
  const Halfspace& h = sh.planes[f].side[edge.side[s]];
  Vec3 d = normalized(cross(h.normal, dir));  // in the plane, perpendicular to the edge
  if (dot(d, w) < 0) d = -d;
  return dmath::atan2(dot(d, w), dot(d, u)) * 180 / std::numbers::pi;
}

TEST(Seamless, SyntheticShellsAreExactlySeamless) {
  for (const Case& c : synthetic_cases()) {
    for (int kd : {1, 3}) {
      SCOPED_TRACE(::testing::Message() << c.name << ", K_D " << kd);
      const BaseMesh b = analyze_base_mesh(c.mesh);
      const Shell s = make_shell(c.mesh, c.thickness * b.mean_edge_length, kd);
      expect_valid_shell(s);
      expect_exact_zero(evaluate(s.m));
      MetricOptions up;
      up.definition = MetricDefinition::kUpstream;
      expect_exact_zero(evaluate(s.m, up));
      // The partition planes make the augmented angles with both faces (Eq. 1 in space).
      for (std::size_t e = 0; e < s.base.topology.edges.size(); ++e) {
        const int sides = s.base.topology.edges[e].is_boundary() ? 1 : 2;
        for (int side = 0; side < sides; ++side)
          EXPECT_NEAR(measured_theta(s, int(e), side), s.angles.theta_deg[e][side], 1e-9)
              << "edge " << e << " side " << side;
      }
    }
  }
}

TEST(Seamless, DatasetShellsAreExactlySeamless) {
  for (const Case& c : file_cases()) {
    SCOPED_TRACE(c.name);
    const BaseMesh b = analyze_base_mesh(c.mesh);
    const Shell s = make_shell(c.mesh, c.thickness * b.mean_edge_length, 2);
    expect_valid_shell(s);
    expect_exact_zero(evaluate(s.m));
    MetricOptions up;
    up.definition = MetricDefinition::kUpstream;
    expect_exact_zero(evaluate(s.m, up));
  }
}

TEST(Seamless, ThicknessMustBePositive) {
  const BaseMesh b = analyze_base_mesh(rect_grid(2, 2));
  const AugmentedAngles a = initial_angles(b, kmeans1d(interior_dihedral_angles(b), 1));
  for (double t : {0.0, -0.1, std::nan(""), double(INFINITY)})
    EXPECT_THROW(element_planes(b, a, t), std::invalid_argument) << t;
}

TEST(Seamless, AbsurdThicknessNamesTheFace) {
  // A dome's side planes converge below it: far enough down they meet and the bottom cap
  // no longer bounds the element. The error names the (1-based) base face.
  const PolyMesh mesh = sphere_cap(3, 10, 4, 50);
  const BaseMesh b = analyze_base_mesh(mesh);
  const AugmentedAngles a = initial_angles(b, kmeans1d(interior_dihedral_angles(b), 1));
  const auto planes = element_planes(b, a, 100);
  try {
    seamless_structure(b, planes);
    ADD_FAILURE() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("base face "), std::string::npos) << what;
    EXPECT_NE(what.find("thickness is too large"), std::string::npos) << what;
    RecordProperty("message", what);
  }
}

}  // namespace
}  // namespace voussoir
