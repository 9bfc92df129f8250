// Fidelity: how far a base mesh left the surface it was made for, and how planar its faces
// are, in units of its mean edge length h. Every reuse figure (K_S, N/K_S) travels with it.
#pragma once

#include <string>
#include <vector>

#include "voussoir/mesh/poly_mesh.h"
#include "voussoir/optimize/surface_projector.h"

namespace voussoir {

/// The fidelity of one base mesh, in units of h. Distances are point-to-triangle distances of
/// the mesh's vertices to the surface; when the input mesh is known, its boundary vertices are
/// also measured to the input's boundary polyline (how far the rim moved, along the surface
/// or off it).
struct Fidelity {
  double mean_edge_length = 0;          ///< h, in model units
  std::vector<double> vertex_distance;  ///< per vertex, to the surface
  /// Per face, the largest distance of its corners (what colours an element by distance).
  std::vector<double> face_distance;
  /// The largest and the mean over the vertices.
  ///@{
  double max_distance = 0, mean_distance = 0;
  ///@}
  /// The largest distance of a boundary vertex to the input's boundary (0 without the input or
  /// a boundary).
  double max_boundary_distance = 0;
  /// Per face, its worst corner's distance to the face's least-squares plane (0 for triangles).
  std::vector<double> face_planarity;
  /// Over the faces; the mean over faces of more than three corners (0 if there are none).
  ///@{
  double worst_planarity = 0, mean_planarity = 0;
  ///@}
};

/// Measures `mesh` against `surface`, and its boundary vertices against the boundary polyline
/// of `boundary` when it is given (the input mesh `mesh` was optimised from, whose boundary
/// vertices are the same vertices). Throws std::invalid_argument for a mesh that
/// analyze_base_mesh refuses or a non-finite vertex.
Fidelity measure_fidelity(const PolyMesh& mesh, const SurfaceProjector& surface,
                          const SurfaceProjector* boundary = nullptr);

/// The same, building the projectors: `input`, when given, is the mesh `mesh` was optimised
/// from (same vertex count and faces; std::invalid_argument otherwise), whose boundary
/// polyline is the target of the boundary vertices.
Fidelity measure_fidelity(const PolyMesh& mesh, const PolyMesh& surface,
                          const PolyMesh* input = nullptr);

/// "distance 0.12/0.45 h  planarity 0.004/0.018 h": mean/max distance, mean/worst planarity
/// (averages first, as the errors are printed).
std::string fidelity_text(const Fidelity& f);

}  // namespace voussoir
