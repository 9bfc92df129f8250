// Edge topology of a polygon mesh: interior and boundary edges, face adjacency.
#pragma once

#include <vector>

#include "voussoir/mesh/poly_mesh.h"

namespace voussoir {

/// One undirected edge of a polygon mesh.
/// `face[0]` traverses it from `v[0]` to `v[1]` as its side `side[0]` (the side from the
/// face's vertex `side` to vertex `side + 1`). `face[1]` is the other face (-1 on the boundary).
struct MeshEdge {
  int v[2] = {-1, -1};     ///< its vertices
  int face[2] = {-1, -1};  ///< its faces (face[1] -1 on the boundary)
  int side[2] = {-1, -1};  ///< its side in each face
  /// Whether only one face has it.
  bool is_boundary() const { return face[1] < 0; }
};

/// Edges of a mesh, in order of first appearance (face by face, side by side).
struct MeshTopology {
  std::vector<MeshEdge> edges;  ///< the edges
  /// face_edges[f][k] = index of the edge on side k of face f (vertex k to vertex k+1).
  std::vector<std::vector<int>> face_edges;
  int interior_edge_count = 0;  ///< edges with two faces
  int boundary_edge_count = 0;  ///< edges with one face
};

/// Builds the edge topology of `mesh`. Throws std::invalid_argument naming the edge and the
/// faces when an edge is shared by more than two faces (non-manifold edge).
MeshTopology build_topology(const PolyMesh& mesh);

/// The boundary loops of `mesh` (`topology` its edges) as vertex cycles, in the direction
/// their faces traverse them, each from its lowest vertex, in order of that vertex. Meant for
/// manifold, consistently oriented meshes, where every boundary vertex has one outgoing
/// boundary edge.
std::vector<std::vector<int>> boundary_loops(const PolyMesh& mesh, const MeshTopology& topology);

}  // namespace voussoir
