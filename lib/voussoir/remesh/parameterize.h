// As-rigid-as-possible parameterization of a disk-topology triangle surface (Liu et al. 2008),
// the first step of mapping a 2D tessellation onto the surface (paper §3, Fig. 3 a-b).
#pragma once

#include <array>
#include <span>
#include <vector>

#include "voussoir/mesh/poly_mesh.h"

namespace voussoir {

/// A point of the parameter (uv) plane.
using Uv = std::array<double, 2>;

/// How far a parameterization is from an isometry. Per triangle, J is the Jacobian of the
/// linear map from the 3D triangle (in an orthonormal frame of its plane, oriented by the
/// triangle's vertex order) to its uv image, with singular values sigma1 >= sigma2 >= 0
/// (an isometry has sigma1 = sigma2 = 1). Means are weighted by 3D triangle area; flipped
/// triangles take part with their unsigned singular values.
struct ParameterizationDistortion {
  int triangles = 0;  ///< triangles measured
  /// Smallest sigma2 and largest sigma1 over all triangles.
  ///@{
  double sigma_min = 0, sigma_max = 0;
  ///@}
  /// Anisotropy sigma1 / sigma2 (1 for a conformal map): largest and area-weighted mean.
  ///@{
  double anisotropy_max = 0, anisotropy_mean = 0;
  ///@}
  /// Area ratio sigma1 sigma2 = (uv area) / (3D area): smallest, largest, area-weighted mean.
  ///@{
  double area_ratio_min = 0, area_ratio_max = 0, area_ratio_mean = 0;
  ///@}
  /// ARAP energy sum_t A_t ((sigma1 - 1)² + (sigma2 - 1)²) / sum_t A_t: zero exactly for an
  /// isometry.
  double arap_energy = 0;
  /// Total unsigned uv area / total 3D area.
  double total_area_ratio = 0;
};

/// A parameterization of a triangle surface: one uv point per vertex.
struct Parameterization {
  /// uv[i] is the image of surface vertex i (same indexing as the surface's vertices).
  std::vector<Uv> uv;
  ParameterizationDistortion distortion;  ///< how far uv is from an isometry
  /// Triangles whose uv image has non-positive signed area relative to the map's orientation
  /// (the sign of the total signed uv area), ascending. Empty for a valid (locally
  /// injective) parameterization.
  std::vector<int> flipped_triangles;
  /// ARAP local/global iterations run (0 when not computed by parameterize_arap).
  int iterations = 0;
};

/// Options of parameterize_arap().
struct ArapOptions {
  /// Largest number of local/global iterations.
  int max_iterations = 100;
  /// Stop when the relative change of the ARAP energy between two iterations is below this.
  double tolerance = 1e-8;
};

/// Computes the as-rigid-as-possible parameterization of a triangle surface of disk topology
/// (Liu, Zhang, Xu, Gotsman, Gortler 2008, "A Local/Global Approach to Mesh
/// Parameterization"): cotangent weights, the closest rotation per triangle (local step) and
/// one sparse Cholesky factorization of the Laplacian with one vertex pinned (global step),
/// initialised with Floater's mean-value embedding of the surface with its boundary on a
/// circle (one-to-one). The ARAP result is not post-processed: where it folds (surfaces far
/// from developable, e.g. a spherical cap beyond about 150°) the flipped triangles are listed,
/// not hidden. Uses only IEEE basic operations and dmath, so it is the same on every CPU.
///
/// Scale: ARAP's own, which preserves lengths on average (no rescaling; compare
/// distortion.total_area_ratio with 1). Placement: the uv map keeps the orientation of the
/// surface (triangles counter-clockwise about the surface normal are counter-clockwise in
/// uv) and is moved rigidly (rotation and translation, no reflection) to best match the
/// surface's projection onto the xy plane in the least-squares sense (vertices weighted
/// equally). So a flat surface in the plane z = 0, counter-clockwise about +z, gets uv = (x, y)
/// up to rounding, and a tessellation placed in uv lands roughly where it would in plan view.
///
/// Throws std::invalid_argument for: no faces, a vertex index out of range, a non-finite
/// coordinate, a face that is not a triangle, a repeated vertex in a face, a zero-area
/// triangle, a vertex used by no face, a non-manifold edge or vertex, inconsistently oriented
/// faces, more than one connected component, or a single component that is not a topological
/// disk — the message then gives the number of boundary loops b, the genus g and the Euler
/// characteristic V - E + F = 2 - 2g - b. Deterministic.
Parameterization parameterize_arap(const PolyMesh& triangle_surface,
                                   const ArapOptions& options = {});

/// The surface with every polygon face split into triangles (geometry/solid_pieces.h's
/// face_triangles: ear clipping in the face's dominant projection, from its lexicographically
/// smallest corner, so a non-planar quad is split along a diagonal chosen by its geometry, not
/// by where its corner list starts); triangles (and faces with an index out of range, for
/// parameterize_arap() to name) are kept as they are, faces in order, each face's triangles in
/// its orientation. A quad mesh from a modelling tool (e.g. Rhino) becomes the triangle surface
/// parameterize_arap() needs.
PolyMesh triangulated(const PolyMesh& surface);

/// Distortion and flipped triangles of the uv map `uv` (one point per vertex of the triangle
/// surface), as reported by parameterize_arap(). Throws std::invalid_argument if the sizes
/// differ, a face is not a triangle, an index is out of range, a coordinate is not finite or a
/// triangle has zero 3D area.
ParameterizationDistortion measure_distortion(const PolyMesh& triangle_surface,
                                              std::span<const Uv> uv,
                                              std::vector<int>* flipped_triangles = nullptr);

/// Topological summary of a polygon mesh, as checked by parameterize_arap().
struct SurfaceTopology {
  /// V, E and F.
  ///@{
  int vertices = 0, edges = 0, faces = 0;
  ///@}
  int components = 0;            ///< connected through shared edges
  int boundary_loops = 0;        ///< closed chains of boundary edges
  int euler_characteristic = 0;  ///< V - E + F
  /// (2 - chi - b) / 2 for a single component (chi = 2 - 2g - b), -1 otherwise.
  int genus = -1;
  /// One component of disk topology: one boundary loop, genus 0.
  bool is_disk() const { return components == 1 && boundary_loops == 1 && genus == 0; }
};

/// Counts the topology of a manifold, consistently oriented polygon mesh (faces of any size).
/// Throws std::invalid_argument for the same defects as parameterize_arap() except the face
/// size, zero areas and the topology itself.
SurfaceTopology surface_topology(const PolyMesh& mesh);

}  // namespace voussoir
