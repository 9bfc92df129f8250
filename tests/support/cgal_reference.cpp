#include "support/cgal_reference.h"

#include <CGAL/boost/graph/convert_nef_polyhedron_to_polygon_mesh.h>

#include <vector>

namespace voussoir::support::cgal {

ExactFT mesh_volume(const KMesh& m) {
  if (m.number_of_vertices() == 0) return ExactFT(0);
  const KPoint& apex = m.point(*m.vertices().begin());
  K::FT sum = 0;
  std::vector<KPoint> loop;
  for (auto f : m.faces()) {
    loop.clear();
    for (auto v : CGAL::vertices_around_face(m.halfedge(f), m)) loop.push_back(m.point(v));
    for (std::size_t k = 1; k + 1 < loop.size(); ++k)
      sum += CGAL::volume(apex, loop[0], loop[k], loop[k + 1]);
  }
  return CGAL::exact(sum);
}

int nef_dimension(const Nef& n) {
  if (n.number_of_volumes() > 1) return 3;
  if (n.number_of_facets() > 0) return 2;
  if (n.number_of_edges() > 0) return 1;
  if (n.number_of_vertices() > 0) return 0;
  return -1;
}

ExactFT nef_volume(const Nef& n) {
  KMesh m;
  if (n.number_of_volumes() > 1) CGAL::convert_nef_polyhedron_to_polygon_mesh(n, m);
  return mesh_volume(m);
}

}  // namespace voussoir::support::cgal
