// Polygon meshes with faces kept as polygons.
#pragma once

#include <span>
#include <vector>

#include "voussoir/geometry/vec3.h"

namespace voussoir {

/// A polygon mesh: vertex positions and faces as 0-based vertex-index cycles.
/// Faces keep their polygon order (no triangulation); orientation is as given.
struct PolyMesh {
  std::vector<Vec3> vertices;           ///< vertex positions
  std::vector<std::vector<int>> faces;  ///< faces as vertex-index cycles
};

/// The positions of a face's vertices (indices into mesh.vertices), in order, starting at its
/// vertex `first`.
inline std::vector<Vec3> face_points(const PolyMesh& mesh, std::span<const int> face,
                                     std::size_t first = 0) {
  std::vector<Vec3> p;
  p.reserve(face.size());
  for (std::size_t k = 0; k < face.size(); ++k)
    p.push_back(mesh.vertices[face[(first + k) % face.size()]]);
  return p;
}

}  // namespace voussoir
