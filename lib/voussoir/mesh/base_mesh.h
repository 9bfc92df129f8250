// Analysis of a base mesh: orientation, normals, edge lengths, dihedral angles, diagonals,
// planarity and convexity of its polygons.
#pragma once

#include <stdexcept>
#include <string>
#include <vector>

#include "voussoir/mesh/poly_mesh.h"
#include "voussoir/mesh/topology.h"

namespace voussoir {

/// A polygonal base mesh with the measurements the clustering and the shell need.
///
/// Dihedral angle convention: for an interior edge between faces i and j, let u_i be the unit
/// vector in face i's best-fit plane, perpendicular to the edge, pointing into face i (u_j
/// likewise). alpha_ij in [0°, 360°) is the angle from u_i to u_j measured through the side
/// opposite to the normals (the "bottom" side): 180° for two coplanar faces, less than 180°
/// where the mesh bends toward -N (a dome whose normals point outward), more than 180° where
/// it bends toward +N. It is symmetric: alpha_ij = alpha_ji.
struct BaseMesh {
  /// The mesh with faces reoriented consistently (each connected component keeps the
  /// orientation of its first face). A reversed face keeps its first vertex:
  /// (v0, v1, ..., vL-1) becomes (v0, vL-1, ..., v1).
  PolyMesh mesh;
  MeshTopology topology;  ///< edges of the reoriented mesh
  /// Number of faces whose vertex order was reversed.
  int flipped_faces = 0;
  /// Unit normal of each face's least-squares plane, on the side from which the (reoriented)
  /// face is counter-clockwise.
  std::vector<Vec3> normal;
  /// Vertex centroid of each face (it lies on the least-squares plane).
  std::vector<Vec3> centroid;
  /// Length of each edge (indexed like topology.edges).
  std::vector<double> edge_length;
  /// alpha of each edge in degrees (see above); NaN for boundary edges.
  std::vector<double> dihedral_deg;
  /// For each face, the largest distance of a vertex from its least-squares plane.
  std::vector<double> planarity;
  /// For each face, the smallest sine of the turning angle at a vertex, signed: positive
  /// for a strictly convex polygon, zero for collinear edges, negative at a reflex vertex.
  std::vector<double> convexity;
  double mean_edge_length = 0;  ///< mean of edge_length
  /// Worst face by planarity (largest deviation) and by convexity (smallest value).
  ///@{
  int least_planar_face = -1;
  int least_convex_face = -1;
  ///@}
};

/// What analyze_base_mesh and check_faces_do_not_overlap throw for a bad base mesh: a
/// std::invalid_argument whose message names the faces and vertices counted from 1 (as in an
/// OBJ file), and the first face concerned, for callers that know where it came from.
class BaseMeshError : public std::invalid_argument {
 public:
  /// The error for `face` (counted from 0) with its message.
  BaseMeshError(int face, const std::string& message)
      : std::invalid_argument(message), face_(face) {}
  /// The face concerned, counted from 0.
  int face() const { return face_; }

 private:
  int face_;
};

/// Analyses a polygon mesh as a base mesh. Throws BaseMeshError (with the faces concerned)
/// for a face of fewer than 3 vertices or with a bad vertex index, a non-orientable component
/// or a degenerate face (zero area); a non-manifold edge throws std::invalid_argument.
BaseMesh analyze_base_mesh(const PolyMesh& mesh);

/// Throws BaseMeshError for faces of `b` that overlap, which no shell can be built on: two
/// adjacent faces folded back onto each other (a dihedral angle within 1° of 0° or 360°;
/// 180° is flat), or two faces in one plane whose polygons overlap (by more than 1e-6 of
/// the smaller one's area). For readers of base meshes; analyze_base_mesh does not check it.
void check_faces_do_not_overlap(const BaseMesh& b);

/// Lengths of the L - 3 fan diagonals of face f from its vertex `start`: to the vertices
/// start+2, ..., start+L-2 (indices modulo L), in that order. Empty for triangles.
std::vector<double> fan_diagonals(const PolyMesh& mesh, int f, int start);

}  // namespace voussoir
