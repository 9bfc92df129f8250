#include "voussoir/mesh/topology.h"

#include <algorithm>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <unordered_map>

namespace voussoir {

namespace {

/// Packs an undirected edge (vertex pair in either order) into one 64-bit key.
std::uint64_t edge_key(int a, int b) {
  auto lo = static_cast<std::uint32_t>(std::min(a, b));
  auto hi = static_cast<std::uint32_t>(std::max(a, b));
  return (std::uint64_t{lo} << 32) | hi;
}

/// The message for an edge that a third face (`third`) also uses.
std::string non_manifold_message(const MeshEdge& edge, int third) {
  return "non-manifold edge between vertices " + std::to_string(edge.v[0]) + " and " +
         std::to_string(edge.v[1]) + ": faces " + std::to_string(edge.face[0]) + ", " +
         std::to_string(edge.face[1]) + " and " + std::to_string(third);
}

}  // namespace

/// Walks the faces in order and each face's sides in order; the first face to use an edge
/// fixes its orientation (v[0] → v[1]), the second fills face[1]/side[1] whatever its
/// direction, and a third throws std::invalid_argument.
MeshTopology build_topology(const PolyMesh& mesh) {
  MeshTopology topology;
  std::size_t sides = 0;
  for (const auto& face : mesh.faces) sides += face.size();
  std::unordered_map<std::uint64_t, int> edge_of;
  edge_of.reserve(sides / 2 + 1);
  topology.edges.reserve(sides / 2 + 1);
  topology.face_edges.resize(mesh.faces.size());

  for (std::size_t f = 0; f < mesh.faces.size(); ++f) {
    const auto& face = mesh.faces[f];
    auto& edges_of_face = topology.face_edges[f];
    edges_of_face.resize(face.size());
    const int n = static_cast<int>(face.size());
    for (int k = 0; k < n; ++k) {
      const int a = face[k], b = face[(k + 1) % n];
      auto [it, inserted] =
          edge_of.try_emplace(edge_key(a, b), static_cast<int>(topology.edges.size()));
      if (inserted) {
        MeshEdge edge;
        edge.v[0] = a;
        edge.v[1] = b;
        edge.face[0] = static_cast<int>(f);
        edge.side[0] = k;
        topology.edges.push_back(edge);
      } else {
        MeshEdge& edge = topology.edges[it->second];
        if (edge.face[1] >= 0)
          throw std::invalid_argument(non_manifold_message(edge, static_cast<int>(f)));
        edge.face[1] = static_cast<int>(f);
        edge.side[1] = k;
      }
      edges_of_face[k] = it->second;
    }
  }

  for (const MeshEdge& edge : topology.edges)
    ++(edge.is_boundary() ? topology.boundary_edge_count : topology.interior_edge_count);
  return topology;
}

std::vector<std::vector<int>> boundary_loops(const PolyMesh& m, const MeshTopology& topo) {
  std::vector<int> next(m.vertices.size(), -1);
  for (const MeshEdge& e : topo.edges)
    if (e.is_boundary()) next[e.v[0]] = e.v[1];
  std::vector<char> seen(m.vertices.size(), 0);
  std::vector<std::vector<int>> loops;
  for (int v = 0; v < static_cast<int>(next.size()); ++v) {
    if (next[v] < 0 || seen[v]) continue;
    loops.emplace_back();
    for (int w = v; w >= 0 && !seen[w]; w = next[w]) seen[w] = 1, loops.back().push_back(w);
  }
  return loops;
}

}  // namespace voussoir
