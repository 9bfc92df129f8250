// ARAP parameterization through CGAL's Surface_mesh_parameterization, plus the input checks,
// the placement of the result and its distortion measures.

// CGAL's parameterizers default to Eigen solvers only when this is defined (CGAL's CMake
// target CGAL::Eigen3_support would define it for the whole library; only this file needs it).
#ifndef CGAL_EIGEN3_ENABLED
#define CGAL_EIGEN3_ENABLED 1
#endif

#include "voussoir/remesh/parameterize.h"

#include <CGAL/Eigen_solver_traits.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/Surface_mesh_parameterization/ARAP_parameterizer_3.h>
#include <CGAL/Surface_mesh_parameterization/Error_code.h>
#include <CGAL/Surface_mesh_parameterization/parameterize.h>
#include <fmt/format.h>

#include <Eigen/SparseLU>
#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <numeric>
#include <stdexcept>
#include <string>

#include "voussoir/mesh/disjoint_sets.h"
#include "voussoir/mesh/topology.h"

namespace voussoir {

namespace {

// --- input checks ---------------------------------------------------------------------------

bool is_finite(Vec3 v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }

/// Indices, face sizes, repeated vertices and coordinates (all that build_topology assumes).
void check_faces(const PolyMesh& mesh, bool triangles_only) {
  if (mesh.faces.empty()) throw std::invalid_argument("the surface has no faces");
  for (std::size_t i = 0; i < mesh.vertices.size(); ++i)
    if (!is_finite(mesh.vertices[i]))
      throw std::invalid_argument(fmt::format("vertex {} has a non-finite coordinate", i));
  const auto n = static_cast<long long>(mesh.vertices.size());
  for (std::size_t f = 0; f < mesh.faces.size(); ++f) {
    const auto& face = mesh.faces[f];
    if (triangles_only && face.size() != 3)
      throw std::invalid_argument(
          fmt::format("face {} has {} vertices; the surface must be a triangle mesh", f, face.size()));
    if (face.size() < 3) throw std::invalid_argument(fmt::format("face {} has fewer than 3 vertices", f));
    for (std::size_t k = 0; k < face.size(); ++k) {
      if (face[k] < 0 || face[k] >= n)
        throw std::invalid_argument(
            fmt::format("face {} has vertex index {} out of range [0, {})", f, face[k], n));
      for (std::size_t l = 0; l < k; ++l)
        if (face[l] == face[k])
          throw std::invalid_argument(fmt::format("face {} uses vertex {} twice", f, face[k]));
    }
  }
}

/// Topology of a mesh that passed check_faces (throws for the defects listed in the header).
SurfaceTopology count_topology(const PolyMesh& mesh) {
  const MeshTopology topo = build_topology(mesh);  // throws for a non-manifold edge
  const int nv = static_cast<int>(mesh.vertices.size()), nf = static_cast<int>(mesh.faces.size());

  std::vector<int> corner_base(nf + 1, 0);  // corner (f, k) has index corner_base[f] + k
  for (int f = 0; f < nf; ++f) corner_base[f + 1] = corner_base[f] + static_cast<int>(mesh.faces[f].size());
  std::vector<char> used(nv, 0);
  for (const auto& face : mesh.faces)
    for (int v : face) used[v] = 1;
  for (int v = 0; v < nv; ++v)
    if (!used[v]) throw std::invalid_argument(fmt::format("vertex {} is not used by any face", v));

  DisjointSets faces(nf), corners(corner_base[nf]);
  for (const MeshEdge& e : topo.edges) {
    if (e.is_boundary()) continue;
    const int f0 = e.face[0], f1 = e.face[1], s0 = e.side[0], s1 = e.side[1];
    const auto& face1 = mesh.faces[f1];
    const int l1 = static_cast<int>(face1.size());
    // Consistent orientation: face[1] traverses the edge from v[1] to v[0].
    if (face1[s1] != e.v[1])
      throw std::invalid_argument(fmt::format(
          "faces {} and {} are not consistently oriented (both traverse the edge from vertex {} to {})", f0, f1,
          e.v[0], e.v[1]));
    faces.unite(f0, f1);
    const int l0 = static_cast<int>(mesh.faces[f0].size());
    // Corners at v[0]: (f0, s0) and (f1, s1 + 1); at v[1]: (f0, s0 + 1) and (f1, s1).
    corners.unite(corner_base[f0] + s0, corner_base[f1] + (s1 + 1) % l1);
    corners.unite(corner_base[f0] + (s0 + 1) % l0, corner_base[f1] + s1);
  }
  // A manifold vertex has all its corners in one fan.
  std::vector<int> fan(nv, -1);
  for (int f = 0; f < nf; ++f)
    for (int k = 0; k < static_cast<int>(mesh.faces[f].size()); ++k) {
      const int v = mesh.faces[f][k], root = corners.find(corner_base[f] + k);
      if (fan[v] < 0) fan[v] = root;
      else if (fan[v] != root)
        throw std::invalid_argument(fmt::format(
            "non-manifold vertex {}: its faces form more than one fan (the surface pinches there)", v));
    }

  SurfaceTopology t;
  t.vertices = nv;
  t.edges = static_cast<int>(topo.edges.size());
  t.faces = nf;
  for (int f = 0; f < nf; ++f) t.components += faces.find(f) == f;
  // Boundary loops: every boundary vertex of a manifold, oriented mesh has one outgoing
  // boundary edge (as its single face traverses it).
  std::vector<int> next(nv, -1);
  for (const MeshEdge& e : topo.edges)
    if (e.is_boundary()) next[e.v[0]] = e.v[1];
  std::vector<char> seen(nv, 0);
  for (int v = 0; v < nv; ++v) {
    if (next[v] < 0 || seen[v]) continue;
    ++t.boundary_loops;
    for (int w = v; !seen[w]; w = next[w]) seen[w] = 1;
  }
  t.euler_characteristic = t.vertices - t.edges + t.faces;
  if (t.components == 1) t.genus = (2 - t.euler_characteristic - t.boundary_loops) / 2;
  return t;
}

void require_disk(const SurfaceTopology& t) {
  if (t.components != 1)
    throw std::invalid_argument(fmt::format(
        "the surface has {} connected components ({} boundary loops in all, Euler characteristic V - E + F = "
        "{} - {} + {} = {}); it must be one piece of disk topology",
        t.components, t.boundary_loops, t.vertices, t.edges, t.faces, t.euler_characteristic));
  if (!t.is_disk())
    throw std::invalid_argument(fmt::format(
        "the surface is not a topological disk: it has {} boundary loops and genus {} (Euler characteristic "
        "V - E + F = {} - {} + {} = {} = 2 - 2g - b); a disk has 1 boundary loop and genus 0",
        t.boundary_loops, t.genus, t.vertices, t.edges, t.faces, t.euler_characteristic));
}

/// Every triangle has non-zero 3D area (exactly: its edge vectors' cross product is non-zero).
void check_triangle_areas(const PolyMesh& mesh) {
  for (std::size_t t = 0; t < mesh.faces.size(); ++t) {
    const auto& f = mesh.faces[t];
    const Vec3 p = mesh.vertices[f[0]];
    if (cross(mesh.vertices[f[1]] - p, mesh.vertices[f[2]] - p) == Vec3{0, 0, 0})
      throw std::invalid_argument(fmt::format("triangle {} has zero area", t));
  }
}

// --- CGAL -----------------------------------------------------------------------------------

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using SurfaceMesh = CGAL::Surface_mesh<K::Point_3>;
using VertexIndex = SurfaceMesh::Vertex_index;

/// A model of SparseLinearAlgebraTraits_d for ARAP's global step: its matrix is the same in
/// every iteration (cotangent Laplacian with one pinned vertex), so it is factorized once
/// (sparse LU: the pinned row makes it non-symmetric) instead of twice per iteration as
/// CGAL::Eigen_solver_traits does. A new matrix object (address, size or non-zeros) is
/// factorized again. Copies share the factorization (the parameterizer is copied before use).
class FactorOnceSolver {
 public:
  using Matrix = CGAL::Eigen_sparse_matrix<double>;
  using Vector = CGAL::Eigen_vector<double>;
  using NT = double;

  bool linear_solver(const Matrix& A, const Vector& B, Vector& X, NT& D) {
    D = 1;
    const auto& a = A.eigen_object();
    State& s = *state_;
    if (s.matrix != &A || s.rows != a.rows() || s.nonzeros != a.nonZeros()) {
      s.lu.compute(a);
      s.ok = s.lu.info() == Eigen::Success;
      s.matrix = &A;
      s.rows = a.rows();
      s.nonzeros = a.nonZeros();
    }
    if (!s.ok) return false;
    ++s.solves;
    X = s.lu.solve(B.eigen_object());
    return s.lu.info() == Eigen::Success;
  }
  /// Systems solved so far (ARAP solves two per iteration, one for u and one for v).
  int solves() const { return state_->solves; }

 private:
  struct State {
    Eigen::SparseLU<Matrix::EigenType> lu;
    const Matrix* matrix = nullptr;
    Eigen::Index rows = -1, nonzeros = -1;
    bool ok = false;
    int solves = 0;
  };
  std::shared_ptr<State> state_ = std::make_shared<State>();
};

/// Runs CGAL's ARAP on `mesh` (already normalized); returns uv per vertex and sets the
/// number of iterations run.
std::vector<Uv> run_cgal_arap(const PolyMesh& mesh, const ArapOptions& options, int& iterations) {
  namespace SMP = CGAL::Surface_mesh_parameterization;
  SurfaceMesh sm;
  sm.reserve(mesh.vertices.size(), mesh.vertices.size() + mesh.faces.size(), mesh.faces.size());
  for (const Vec3& p : mesh.vertices) sm.add_vertex(K::Point_3(p.x, p.y, p.z));
  for (const auto& f : mesh.faces)
    if (sm.add_face(VertexIndex(f[0]), VertexIndex(f[1]), VertexIndex(f[2])) == SurfaceMesh::null_face())
      throw std::logic_error("parameterize_arap: CGAL rejected a face of a checked surface");
  SurfaceMesh::Halfedge_index border;
  for (auto h : sm.halfedges())
    if (sm.is_border(h)) {
      border = h;
      break;
    }
  auto uvmap = sm.add_property_map<VertexIndex, K::Point_2>("v:uv").first;

  // lambda -> infinity is pure ARAP. CGAL takes its closed-form rotation step only when
  // lambda dominates the face's cotangent-weighted terms (of the order of the squared edge
  // length, 1 after normalization); otherwise it solves the hybrid model's cubic system
  // exactly (slow, GMP). 1e14 makes the closed form apply to all but extreme slivers.
  constexpr double kLambda = 1e14;
  using Parameterizer = SMP::ARAP_parameterizer_3<SurfaceMesh, SMP::Two_vertices_parameterizer_3<SurfaceMesh>,
                                                  FactorOnceSolver>;
  const FactorOnceSolver solver;
  const Parameterizer arap(SMP::Two_vertices_parameterizer_3<SurfaceMesh>(), solver, kLambda,
                           static_cast<unsigned>(options.max_iterations), options.tolerance);
  const SMP::Error_code status = SMP::parameterize(sm, arap, border, uvmap);
  if (status != SMP::OK)
    throw std::runtime_error(std::string("ARAP parameterization failed: ") + SMP::get_error_message(status));
  iterations = solver.solves() / 2;
  std::vector<Uv> uv(mesh.vertices.size());
  for (std::size_t i = 0; i < uv.size(); ++i) {
    const K::Point_2& p = uvmap[VertexIndex(static_cast<SurfaceMesh::size_type>(i))];
    uv[i] = {p.x(), p.y()};
  }
  return uv;
}

// --- placement and distortion -----------------------------------------------------------------

double signed_uv_area(const std::vector<int>& f, std::span<const Uv> uv) {
  const Uv a = uv[f[0]], b = uv[f[1]], c = uv[f[2]];
  return 0.5 * ((b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]));
}

/// Reflects uv if the map reverses orientation, then moves it rigidly onto the surface's xy
/// projection (2D Procrustes, vertices weighted equally).
void place(const PolyMesh& surface, std::vector<Uv>& uv) {
  double total = 0;
  for (const auto& f : surface.faces) total += signed_uv_area(f, uv);
  if (total < 0)
    for (Uv& p : uv) p[1] = -p[1];
  const double n = static_cast<double>(uv.size());
  Uv pc{0, 0}, qc{0, 0};
  for (std::size_t i = 0; i < uv.size(); ++i) {
    pc = {pc[0] + uv[i][0] / n, pc[1] + uv[i][1] / n};
    qc = {qc[0] + surface.vertices[i].x / n, qc[1] + surface.vertices[i].y / n};
  }
  double c = 0, s = 0;  // sum of p.q and p x q over centred points
  for (std::size_t i = 0; i < uv.size(); ++i) {
    const double px = uv[i][0] - pc[0], py = uv[i][1] - pc[1];
    const double qx = surface.vertices[i].x - qc[0], qy = surface.vertices[i].y - qc[1];
    c += px * qx + py * qy;
    s += px * qy - py * qx;
  }
  const double angle = std::atan2(s, c), cs = std::cos(angle), sn = std::sin(angle);
  for (Uv& p : uv) {
    const double px = p[0] - pc[0], py = p[1] - pc[1];
    p = {cs * px - sn * py + qc[0], sn * px + cs * py + qc[1]};
  }
}

}  // namespace

SurfaceTopology surface_topology(const PolyMesh& mesh) {
  check_faces(mesh, false);
  return count_topology(mesh);
}

ParameterizationDistortion measure_distortion(const PolyMesh& surface, std::span<const Uv> uv,
                                              std::vector<int>* flipped) {
  if (uv.size() != surface.vertices.size())
    throw std::invalid_argument(fmt::format("measure_distortion: {} uv points for {} vertices", uv.size(),
                                            surface.vertices.size()));
  check_faces(surface, true);
  check_triangle_areas(surface);
  const int nf = static_cast<int>(surface.faces.size());
  std::vector<double> det(nf);
  ParameterizationDistortion d;
  d.triangles = nf;
  d.sigma_min = d.area_ratio_min = std::numeric_limits<double>::infinity();
  d.sigma_max = d.area_ratio_max = d.anisotropy_max = 0;
  double area3 = 0, area2 = 0, signed_total = 0;
  for (int t = 0; t < nf; ++t) {
    const auto& f = surface.faces[t];
    const Vec3 p0 = surface.vertices[f[0]], e1 = surface.vertices[f[1]] - p0, e2 = surface.vertices[f[2]] - p0;
    const Vec3 n = cross(e1, e2);
    const double a3 = 0.5 * norm(n);
    // Local frame: x along e1, y in the plane (toward e2). Local coordinates (l1, 0), (x2, y2).
    const double l1 = norm(e1);
    const Vec3 ex = e1 / l1, ey = normalized(cross(n, e1));
    const double x2 = dot(e2, ex), y2 = dot(e2, ey);
    const Uv u0 = uv[f[0]];
    const double u1x = uv[f[1]][0] - u0[0], u1y = uv[f[1]][1] - u0[1];
    const double u2x = uv[f[2]][0] - u0[0], u2y = uv[f[2]][1] - u0[1];
    // J [l1 x2; 0 y2] = [u1 u2]  =>  J = [u1 u2] [1/l1, -x2/(l1 y2); 0, 1/y2].
    const double a = u1x / l1, c = u1y / l1;
    const double b = (u2x - a * x2) / y2, dd = (u2y - c * x2) / y2;
    // Singular values of [a b; c dd]: (s1 ± s2) / 2, s1² - s2² = 4 det.
    const double s1 = std::hypot(a + dd, c - b), s2 = std::hypot(a - dd, c + b);
    const double sigma1 = 0.5 * (s1 + s2), sigma2 = 0.5 * std::abs(s1 - s2);
    det[t] = a * dd - b * c;
    const double a2 = std::abs(det[t]) * a3;
    area3 += a3;
    area2 += a2;
    signed_total += det[t] * a3;
    d.sigma_min = std::min(d.sigma_min, sigma2);
    d.sigma_max = std::max(d.sigma_max, sigma1);
    const double aniso = sigma2 > 0 ? sigma1 / sigma2 : std::numeric_limits<double>::infinity();
    d.anisotropy_max = std::max(d.anisotropy_max, aniso);
    d.anisotropy_mean += aniso * a3;
    const double ratio = sigma1 * sigma2;
    d.area_ratio_min = std::min(d.area_ratio_min, ratio);
    d.area_ratio_max = std::max(d.area_ratio_max, ratio);
    d.area_ratio_mean += ratio * a3;
    d.arap_energy += a3 * ((sigma1 - 1) * (sigma1 - 1) + (sigma2 - 1) * (sigma2 - 1));
  }
  d.anisotropy_mean /= area3;
  d.area_ratio_mean /= area3;
  d.arap_energy /= area3;
  d.total_area_ratio = area2 / area3;
  if (flipped) {
    flipped->clear();
    const double orientation = signed_total < 0 ? -1 : 1;
    for (int t = 0; t < nf; ++t)
      if (!(orientation * det[t] > 0)) flipped->push_back(t);
  }
  return d;
}

Parameterization parameterize_arap(const PolyMesh& surface, const ArapOptions& options) {
  if (options.max_iterations < 1)
    throw std::invalid_argument(fmt::format("parameterize_arap: max_iterations must be >= 1, got {}",
                                            options.max_iterations));
  check_faces(surface, true);
  check_triangle_areas(surface);
  require_disk(count_topology(surface));

  // Normalize (centroid at the origin, mean edge length 1) so that CGAL's lambda test and
  // tolerances see the same numbers at every model scale.
  Vec3 centre{0, 0, 0};
  for (const Vec3& p : surface.vertices) centre += p / static_cast<double>(surface.vertices.size());
  double edge_sum = 0;
  for (const auto& f : surface.faces)
    for (int k = 0; k < 3; ++k) edge_sum += norm(surface.vertices[f[(k + 1) % 3]] - surface.vertices[f[k]]);
  const double scale = edge_sum / (3.0 * static_cast<double>(surface.faces.size()));
  PolyMesh normalized = surface;
  for (Vec3& p : normalized.vertices) p = (p - centre) / scale;

  Parameterization result;
  result.uv = run_cgal_arap(normalized, options, result.iterations);
  for (Uv& p : result.uv) p = {p[0] * scale, p[1] * scale};
  place(surface, result.uv);
  result.distortion = measure_distortion(surface, result.uv, &result.flipped_triangles);
  return result;
}

}  // namespace voussoir
