#include "voussoir/shell/seamless.h"

#include <fmt/format.h>

#include <cmath>
#include <stdexcept>

#include "voussoir/geometry/dmath.h"
#include "voussoir/parallel.h"

namespace voussoir {

namespace {

/// Where three planes meet (Cramer's rule in double precision).
Vec3 meet(const Halfspace& p, const Halfspace& q, const Halfspace& r) {
  const Vec3 c23 = cross(q.normal, r.normal), c31 = cross(r.normal, p.normal),
             c12 = cross(p.normal, q.normal);
  const double det = dot(p.normal, c23);
  return -(p.offset * c23 + q.offset * c31 + r.offset * c12) / det;
}

}  // namespace

void update_partition_plane(const BaseMesh& mesh, const AugmentedAngles& angles, int e,
                            std::vector<ElementPlanes>& planes) {
  const PolyMesh& m = mesh.mesh;
  const MeshEdge& edge = mesh.topology.edges.at(e);
  const int f = edge.face[0];
  const Vec3 a = m.vertices[edge.v[0]], b = m.vertices[edge.v[1]];
  const Vec3 dir = normalized(b - a);
  // Frame of face f at the edge: u into the face, w toward its bottom (-N), both
  // perpendicular to the edge.
  Vec3 u = normalized(cross(mesh.normal[f], dir));
  if (dot(u, mesh.centroid[f] - 0.5 * (a + b)) < 0) u = -u;
  Vec3 w = cross(dir, u);
  if (dot(w, mesh.normal[f]) > 0) w = -w;
  const dmath::SinCos theta = dmath::sincos_deg(angles.theta_deg[e][0]);
  const Vec3 d = theta.cos * u + theta.sin * w;  // in the partition plane
  Vec3 normal = cross(dir, d);
  if (dot(normal, mesh.centroid[f] - a) > 0) normal = -normal;  // face f's element inside
  const Halfspace h{normal, -dot(normal, a)};
  planes[f].side[edge.side[0]] = h;
  if (!edge.is_boundary()) planes[edge.face[1]].side[edge.side[1]] = {-h.normal, -h.offset};
}

std::vector<ElementPlanes> element_planes(const BaseMesh& mesh, const AugmentedAngles& angles,
                                          double thickness) {
  if (!(thickness > 0) || !std::isfinite(thickness))
    throw std::invalid_argument("the thickness must be a positive number");
  const PolyMesh& m = mesh.mesh;
  const std::size_t nf = m.faces.size();
  std::vector<ElementPlanes> out(nf);
  for (std::size_t f = 0; f < nf; ++f) {
    const Vec3 n = mesh.normal[f], c = mesh.centroid[f];
    out[f].side.resize(m.faces[f].size());
    out[f].top = {n, -(dot(n, c) + thickness / 2)};
    out[f].bottom = {-n, dot(n, c) - thickness / 2};
  }
  for (std::size_t e = 0; e < mesh.topology.edges.size(); ++e)
    update_partition_plane(mesh, angles, static_cast<int>(e), out);
  return out;
}

std::vector<Vec3> element_corners(const ElementPlanes& p) {
  const std::size_t L = p.side.size();
  std::vector<Vec3> corners(2 * L);
  for (std::size_t k = 0; k < L; ++k) {
    const Halfspace& before = p.side[(k + L - 1) % L];
    corners[k] = meet(p.top, before, p.side[k]);
    corners[L + k] = meet(p.bottom, before, p.side[k]);
  }
  return corners;
}

namespace {

/// The element of base face f bounded by its planes, with its faces (caps and sides from the
/// planes). Throws std::invalid_argument when it is empty or flat or misses a plane's face.
Element element_from_planes(const ElementPlanes& p, std::size_t f) {
  std::vector<Halfspace> hs = p.side;
  hs.push_back(p.top);
  hs.push_back(p.bottom);
  Element e;
  e.body = polytope_from_halfspaces(hs);
  if (e.body.dimension() < 3)
    throw std::invalid_argument(fmt::format("the element of base face {} is empty or flat", f + 1));
  auto face_for = [&](const Halfspace& h, const char* what) {
    const int pf = face_of_halfspace(e.body, h);
    if (pf < 0)
      throw std::invalid_argument(
          fmt::format("the element of base face {} has no {} (the thickness is too large for it)",
                      f + 1, what));
    ElementFace face;
    face.polytope_face = pf;
    for (int v : e.body.face(pf)) face.loop.push_back(e.body.vertex(v));
    e.faces.push_back(std::move(face));
    return static_cast<int>(e.faces.size()) - 1;
  };
  for (std::size_t k = 0; k < p.side.size(); ++k)
    e.side_of_edge.push_back(face_for(p.side[k], fmt::format("side face {}", k + 1).c_str()));
  e.top = face_for(p.top, "top cap");
  e.bottom = face_for(p.bottom, "bottom cap");
  return e;
}

}  // namespace

Structure seamless_structure(const BaseMesh& mesh, const std::vector<ElementPlanes>& planes) {
  const std::size_t nf = mesh.mesh.faces.size();
  Structure s;
  s.base_mesh = mesh.mesh;
  s.base_edge_count = static_cast<int>(mesh.topology.edges.size());
  s.elements.resize(nf);
  s.source_component.resize(nf);
  parallel_for_each_index(nf, [&](std::size_t f) {
    s.elements[f] = element_from_planes(planes[f], f);
    s.source_component[f] = static_cast<int>(f);
  });
  s.contacts = structure_contacts(mesh.mesh, mesh.topology, s.elements);
  return s;
}

}  // namespace voussoir
