#include "voussoir/shell/templates.h"

#include <tbb/parallel_for.h>

#include <map>
#include <numeric>
#include <stdexcept>

#include "voussoir/mesh/polygon.h"
#include "voussoir/parallel.h"

namespace voussoir {

std::pair<ElementKey, int> element_key(const BaseMesh& mesh, const PolygonClusters& polygons,
                                       const AugmentedAngles& angles, int f) {
  const int L = static_cast<int>(mesh.mesh.faces[f].size());
  std::vector<AngleLabel> side(L);
  for (int k = 0; k < L; ++k) side[k] = side_label(mesh, angles, f, k);
  ElementKey key{polygons.cluster[f], {}};
  int chosen = 0;
  std::vector<AngleLabel> seq(L);
  for (int s : polygons.equivalent_shifts[f]) {
    for (int k = 0; k < L; ++k) seq[k] = side[(s + k) % L];
    if (key.labels.empty() || seq < key.labels) key.labels = seq, chosen = s;
  }
  return {std::move(key), chosen};
}

ElementClasses cluster_elements(const BaseMesh& mesh, const PolygonClusters& polygons,
                                const AugmentedAngles& angles) {
  const int nf = static_cast<int>(mesh.mesh.faces.size());
  ElementClasses out;
  out.cls.assign(nf, -1);
  out.shift.assign(nf, 0);
  std::map<ElementKey, int> class_of;
  std::vector<int> chosen(nf, 0);  // shift relative to the polygon cluster's reference
  for (int f = 0; f < nf; ++f) {
    auto [key, shift] = element_key(mesh, polygons, angles, f);
    chosen[f] = shift;
    auto [it, inserted] = class_of.emplace(std::move(key), out.size());
    if (inserted) {
      out.reference.push_back(f);
      out.count.push_back(0);
    }
    out.cls[f] = it->second;
    ++out.count[it->second];
  }
  for (int f = 0; f < nf; ++f) {
    const int L = static_cast<int>(mesh.mesh.faces[f].size());
    out.shift[f] = ((chosen[f] - chosen[out.reference[out.cls[f]]]) % L + L) % L;
  }
  return out;
}

std::vector<Vec3> corresponding_corners(const std::vector<Vec3>& corners, int shift) {
  const int L = static_cast<int>(corners.size() / 2);
  std::vector<Vec3> q(corners.size());
  for (int k = 0; k < L; ++k) {
    q[k] = corners[(shift + k) % L];
    q[L + k] = corners[L + (shift + k) % L];
  }
  return q;
}

namespace {

/// The least-squares plane through the given corners as a halfspace whose inside contains
/// `inside`.
Halfspace fitted_halfspace(const std::vector<Vec3>& pts, Vec3 inside) {
  const FittedPlane p = best_fit_plane(pts);
  Vec3 n = p.normal;
  if (dot(n, inside - p.point) > 0) n = -n;
  return {n, -dot(n, p.point)};
}

Template make_template(const std::vector<Vec3>& averaged) {
  const int L = static_cast<int>(averaged.size() / 2);
  const Vec3 centre = vertex_centroid(averaged);
  ElementPlanes planes;
  for (int k = 0; k < L; ++k) {
    const int k1 = (k + 1) % L;
    planes.side.push_back(
        fitted_halfspace({averaged[k], averaged[k1], averaged[L + k1], averaged[L + k]}, centre));
  }
  std::vector<Vec3> top(averaged.begin(), averaged.begin() + L),
      bottom(averaged.begin() + L, averaged.end());
  planes.top = fitted_halfspace(top, centre);
  planes.bottom = fitted_halfspace(bottom, centre);
  std::vector<Halfspace> hs = planes.side;
  hs.push_back(planes.top);
  hs.push_back(planes.bottom);
  Template t;
  t.body = polytope_from_halfspaces(hs);
  t.corners = element_corners(planes);
  t.faces.top = face_of_halfspace(t.body, planes.top);
  t.faces.bottom = face_of_halfspace(t.body, planes.bottom);
  for (const Halfspace& h : planes.side) t.faces.side.push_back(face_of_halfspace(t.body, h));
  // Canonical frame: corner centroid at the origin, top normal +z, first side along +x.
  const Vec3 origin = vertex_centroid(t.corners), z = planes.top.normal;
  Vec3 x = t.corners[1] - t.corners[0];
  x = normalized(x - dot(x, z) * z);
  const Vec3 y = cross(z, x);
  t.to_canonical.r = {x.x, x.y, x.z, y.x, y.y, y.z, z.x, z.y, z.z};
  t.to_canonical.t = {0, 0, 0};
  t.to_canonical.t = -t.to_canonical.apply(origin);
  return t;
}

}  // namespace

Template class_template(const std::vector<std::vector<Vec3>>& corners,
                        const std::vector<int>& members) {
  const std::vector<Vec3>& target = corners.at(members.at(0));
  std::vector<Vec3> sum(target.size());
  for (int m : members) {
    const RigidTransform t = best_rigid_transform(corners[m], target);
    for (std::size_t i = 0; i < sum.size(); ++i) sum[i] += t.apply(corners[m][i]);
  }
  for (auto& p : sum) p = p / static_cast<double>(members.size());
  return make_template(sum);
}

PolyMesh placed_template(const Template& t, const RigidTransform& placement) {
  PolyMesh m;
  m.vertices.reserve(t.body.vertex_count());
  for (std::size_t v = 0; v < t.body.vertex_count(); ++v)
    m.vertices.push_back(placement.apply(t.body.vertex(v)));
  for (std::size_t k = 0; k < t.body.face_count(); ++k) {
    const auto& face = t.body.face(k);
    m.faces.emplace_back(face.begin(), face.end());
  }
  return m;
}

Element placed_element(const Template& t, const RigidTransform& placement, int shift, int f,
                       const std::string& name) {
  FaceRoles roles = t.faces;
  const std::size_t L = roles.side.size();
  for (std::size_t k = 0; k < L; ++k) roles.side[(shift + k) % L] = t.faces.side[k];
  return element_with_roles(placed_template(t, placement), roles, name, f);
}

Structure replaced_structure(const BaseMesh& base, const Replacement& replacement,
                             const ElementClasses& classes) {
  const std::size_t n = base.mesh.faces.size();
  Structure s;
  s.base_mesh = base.mesh;
  s.base_edge_count = static_cast<int>(base.topology.edges.size());
  s.elements.resize(n);
  s.source_component.resize(n);
  std::iota(s.source_component.begin(), s.source_component.end(), 0);
  parallel_for_each_index(n, [&](std::size_t f) {
    s.elements[f] = placed_element(replacement.templates[classes.cls[f]], replacement.placement[f],
                                   classes.shift[f], static_cast<int>(f));
  });
  s.contacts = structure_contacts(base.mesh, base.topology, s.elements);
  return s;
}

Replacement replace_by_templates(const std::vector<ElementPlanes>& planes,
                                 const ElementClasses& classes) {
  const std::size_t n = planes.size();
  std::vector<std::vector<Vec3>> corners(n);
  tbb::parallel_for(std::size_t(0), n, [&](std::size_t f) {
    corners[f] = corresponding_corners(element_corners(planes[f]), classes.shift[f]);
  });
  Replacement out;
  const int nc = classes.size();
  out.templates.resize(nc);
  std::vector<std::vector<int>> members(nc);
  for (std::size_t f = 0; f < n; ++f) members[classes.cls[f]].push_back(static_cast<int>(f));
  tbb::parallel_for(0, nc, [&](int c) { out.templates[c] = class_template(corners, members[c]); });
  out.placement.resize(n);
  tbb::parallel_for(std::size_t(0), n, [&](std::size_t f) {
    out.placement[f] = best_rigid_transform(out.templates[classes.cls[f]].corners, corners[f]);
  });
  for (std::size_t f = 0; f < n; ++f) {
    const PolyMesh placed = placed_template(out.templates[classes.cls[f]], out.placement[f]);
    const int first = static_cast<int>(out.structure.vertices.size());
    out.structure.vertices.insert(out.structure.vertices.end(), placed.vertices.begin(),
                                  placed.vertices.end());
    for (std::vector<int> cyc : placed.faces) {
      for (int& v : cyc) v += first;
      out.structure.faces.push_back(std::move(cyc));
    }
  }
  return out;
}

}  // namespace voussoir
