#include "voussoir/remesh/holes.h"

#include <fmt/format.h>

#include <stdexcept>

#include "voussoir/mesh/disjoint_sets.h"
#include "voussoir/mesh/polygon.h"
#include "voussoir/mesh/topology.h"

namespace voussoir {

namespace {

/// The connected components and the vertices used by faces.
std::pair<int, int> components_and_used_vertices(const PolyMesh& m) {
  DisjointSets sets(m.vertices.size());
  for (const auto& f : m.faces)
    for (std::size_t k = 1; k < f.size(); ++k) sets.unite(f[0], f[k]);
  std::vector<char> used(m.vertices.size(), 0);
  for (const auto& f : m.faces)
    for (int v : f) used[v] = 1;
  int components = 0, vertices = 0;
  for (int v = 0; v < static_cast<int>(used.size()); ++v) {
    vertices += used[v];
    components += used[v] && sets.find(v) == v;
  }
  return {components, vertices};
}

double loop_length(const PolyMesh& m, const std::vector<int>& loop) {
  double s = 0;
  for (std::size_t k = 0; k < loop.size(); ++k)
    s += norm(m.vertices[loop[(k + 1) % loop.size()]] - m.vertices[loop[k]]);
  return s;
}

}  // namespace

FilledSurface fill_holes(const PolyMesh& surface) {
  FilledSurface out;
  out.mesh = surface;
  MeshTopology topo;
  try {
    topo = build_topology(surface);
  } catch (const std::invalid_argument&) {
    return out;  // parameterize_arap() names the problem
  }
  const auto loops = boundary_loops(surface, topo);
  const auto [pieces, used] = components_and_used_vertices(surface);
  if (loops.size() < 2 || pieces != 1) return out;
  const int chi =
      used - static_cast<int>(topo.edges.size()) + static_cast<int>(surface.faces.size());
  const int genus = (2 - chi - static_cast<int>(loops.size())) / 2;
  if (genus != 0)
    throw std::invalid_argument(fmt::format(
        "the surface has genus {} ({} boundary loops, Euler characteristic {}): only surfaces of "
        "genus 0 (a disk, possibly with holes) can be parameterized and tiled",
        genus, loops.size(), chi));
  std::size_t outer = 0;
  for (std::size_t l = 1; l < loops.size(); ++l)
    if (loop_length(surface, loops[l]) > loop_length(surface, loops[outer])) outer = l;
  for (std::size_t l = 0; l < loops.size(); ++l) {
    if (l == outer) continue;
    const auto& loop = loops[l];
    std::vector<Vec3> pts;
    for (int v : loop) pts.push_back(surface.vertices[v]);
    const int centre = static_cast<int>(out.mesh.vertices.size());
    out.mesh.vertices.push_back(vertex_centroid(pts));
    for (std::size_t k = 0; k < loop.size(); ++k) {
      // The surface's face runs loop[k] -> loop[k+1]; the fan runs it the other way.
      out.hole_triangles.push_back(static_cast<int>(out.mesh.faces.size()));
      out.mesh.faces.push_back({loop[(k + 1) % loop.size()], loop[k], centre});
    }
    ++out.holes;
  }
  return out;
}

}  // namespace voussoir
