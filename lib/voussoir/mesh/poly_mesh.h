// Polygon meshes with faces kept as polygons.
#pragma once

#include <vector>

#include "voussoir/geometry/vec3.h"

namespace voussoir {

/// A polygon mesh: vertex positions and faces as 0-based vertex-index cycles.
/// Faces keep their polygon order (no triangulation); orientation is as given.
struct PolyMesh {
  std::vector<Vec3> vertices;
  std::vector<std::vector<int>> faces;
};

}  // namespace voussoir
