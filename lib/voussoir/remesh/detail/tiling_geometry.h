// Internal: what the three sources of tilings share (tilings.h): points and convex tiles of
// the plane, and the checks of a tiling file, which repeated cells pass too.
#pragma once

#include <numbers>
#include <string>
#include <vector>

#include "voussoir/geometry/dmath.h"
#include "voussoir/io/obj.h"
#include "voussoir/mesh/poly_mesh.h"

namespace voussoir::detail {

struct P2 {
  double x = 0, y = 0;
};
inline P2 operator+(P2 a, P2 b) { return {a.x + b.x, a.y + b.y}; }
inline P2 operator-(P2 a, P2 b) { return {a.x - b.x, a.y - b.y}; }
inline P2 operator*(double s, P2 a) { return {s * a.x, s * a.y}; }
inline double cross(P2 a, P2 b) { return a.x * b.y - a.y * b.x; }
inline double dot(P2 a, P2 b) { return a.x * b.x + a.y * b.y; }

/// A convex tile: its corners, counter-clockwise.
using Tile = std::vector<P2>;

/// Twice the signed area of a loop (positive: counter-clockwise).
inline double area2(const Tile& t) {
  double a = 0;
  for (std::size_t k = 0; k < t.size(); ++k) a += cross(t[k], t[(k + 1) % t.size()]);
  return a;
}

/// Interior angle at corner p of a counter-clockwise loop (prev, p, next), in (0, 2π).
inline double corner_angle(P2 prev, P2 p, P2 next) {
  const double a = dmath::atan2(cross(next - p, prev - p), dot(next - p, prev - p));
  return a < 0 ? a + 2 * std::numbers::pi : a;
}

/// A tiling OBJ being checked: its data, which vertices faces use, and its file name.
struct TilingFile {
  std::string name;
  ObjData data;
  std::vector<char> used;

  PolyMesh& mesh() { return data.mesh; }
  P2 xy(int v) const { return P2{data.mesh.vertices[v].x, data.mesh.vertices[v].y}; }
};

/// The checks of a tiling file, on a mesh whose faces are oriented: convex faces, a manifold
/// fan around every vertex, no overlaps. Throws InputError naming the file and line.
void check_tiling(TilingFile& t);

}  // namespace voussoir::detail
