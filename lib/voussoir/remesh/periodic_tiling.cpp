#include "voussoir/remesh/tilings.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <map>
#include <optional>
#include <stdexcept>
#include <utility>

#include "voussoir/io/input_error.h"
#include "voussoir/mesh/polygon.h"
#include "voussoir/mesh/topology.h"
#include "voussoir/remesh/detail/tiling_geometry.h"

namespace voussoir {

using namespace detail;

namespace {

/// The vertex of `out` at p, welding points within `tol` (a grid of cells `tol` wide, the
/// neighbouring cells searched too); appended when there is none.
int welded_vertex(PolyMesh& out, std::map<std::pair<long long, long long>, std::vector<int>>& grid,
                  Vec3 p, double tol) {
  const long long cx = std::llround(p.x / tol), cy = std::llround(p.y / tol);
  for (long long dx = -1; dx <= 1; ++dx)
    for (long long dy = -1; dy <= 1; ++dy) {
      const auto it = grid.find({cx + dx, cy + dy});
      if (it == grid.end()) continue;
      for (int v : it->second)
        if (std::abs(out.vertices[v].x - p.x) <= tol && std::abs(out.vertices[v].y - p.y) <= tol)
          return v;
    }
  const int v = static_cast<int>(out.vertices.size());
  out.vertices.push_back({p.x, p.y, 0});
  grid[{cx, cy}].push_back(v);
  return v;
}

/// The bounding box of the vertices in the xy plane: {x0, x1, y0, y1}.
std::array<double, 4> xy_box(const PolyMesh& m) {
  if (m.vertices.empty()) return {INFINITY, -INFINITY, INFINITY, -INFINITY};
  const auto [lo, hi] = bounding_box(m.vertices);
  return {lo.x, hi.x, lo.y, hi.y};
}

/// The cell's largest extent.
double cell_size(const PolyMesh& cell) {
  const auto b = xy_box(cell);
  return std::max(b[1] - b[0], b[3] - b[2]);
}

/// Copies of the cell at i t1 + j t2 for i in [i0, i1], j in [j0, j1], welded and checked.
PolyMesh copies(const PolyMesh& cell, const TilingPeriods& p, std::array<long long, 4> range,
                const std::string& name) {
  const double tol = 1e-7 * cell_size(cell);
  const long long count = (range[1] - range[0] + 1) * (range[3] - range[2] + 1);
  if (count * static_cast<long long>(cell.faces.size()) > 2'000'000)
    throw std::invalid_argument(
        fmt::format("{}: repeating it to cover the surface needs {} copies, more than 2 million "
                    "tiles; use a larger --scale",
                    name, count));
  TilingFile t{name, {}, {}};
  std::map<std::pair<long long, long long>, std::vector<int>> grid;
  for (long long i = range[0]; i <= range[1]; ++i)
    for (long long j = range[2]; j <= range[3]; ++j) {
      const double dx = i * p.t1[0] + j * p.t2[0], dy = i * p.t1[1] + j * p.t2[1];
      for (const auto& f : cell.faces) {
        std::vector<int> face;
        for (int v : f)
          face.push_back(welded_vertex(t.mesh(), grid,
                                       {cell.vertices[v].x + dx, cell.vertices[v].y + dy, 0}, tol));
        t.mesh().faces.push_back(std::move(face));
      }
    }
  t.data.face_lines.assign(t.mesh().faces.size(), 0);
  t.data.vertex_lines.assign(t.mesh().vertices.size(), 0);
  t.used.assign(t.mesh().vertices.size(), 1);
  try {
    build_topology(t.mesh());  // no edge in more than two faces
    check_tiling(t);
  } catch (const std::exception& e) {
    throw InputError(name, 0,
                     fmt::format("the repeated cell does not tile the plane with these "
                                 "translations ({:.6g}, {:.6g}) and ({:.6g}, {:.6g}): {}",
                                 p.t1[0], p.t1[1], p.t2[0], p.t2[1], e.what()));
  }
  return std::move(t.mesh());
}

}  // namespace

std::optional<TilingPeriods> rectangular_periods(const PolyMesh& cell) {
  const auto [x0, x1, y0, y1] = xy_box(cell);
  // The cell must fill its bounding box (a diamond-shaped patch of squares does not), and four
  // copies side by side must fit together.
  double area = 0;
  for (const auto& f : cell.faces) {
    Tile tile;
    for (int v : f) tile.push_back({cell.vertices[v].x, cell.vertices[v].y});
    area += 0.5 * std::abs(area2(tile));
  }
  const double box = (x1 - x0) * (y1 - y0);
  if (!(std::abs(area - box) <= 1e-6 * box)) return std::nullopt;
  const TilingPeriods p{{x1 - x0, 0}, {0, y1 - y0}};
  try {
    copies(cell, p, {0, 1, 0, 1}, "cell");
    return p;
  } catch (const std::exception&) {
    return std::nullopt;
  }
}

PolyMesh repeat_tiling(const PolyMesh& cell, const TilingPeriods& p,
                       const std::array<double, 4>& box, const std::string& name) {
  const double det = p.t1[0] * p.t2[1] - p.t1[1] * p.t2[0];
  if (!(std::abs(det) > 0) || !std::isfinite(det))
    throw InputError(name, 0, "the two --repeat translations must not be parallel");
  // The range of (i, j) whose copies can reach the box: its corners in the basis t1, t2,
  // widened by the cell's own extent.
  double lo[2] = {INFINITY, INFINITY}, hi[2] = {-INFINITY, -INFINITY};
  const double size = cell_size(cell);
  for (double x : {box[0] - size, box[1] + size})
    for (double y : {box[2] - size, box[3] + size}) {
      const double a = (x * p.t2[1] - y * p.t2[0]) / det, b = (p.t1[0] * y - p.t1[1] * x) / det;
      lo[0] = std::min(lo[0], a), hi[0] = std::max(hi[0], a);
      lo[1] = std::min(lo[1], b), hi[1] = std::max(hi[1], b);
    }
  return copies(
      cell, p,
      {static_cast<long long>(std::floor(lo[0])) - 1, static_cast<long long>(std::ceil(hi[0])) + 1,
       static_cast<long long>(std::floor(lo[1])) - 1, static_cast<long long>(std::ceil(hi[1])) + 1},
      name);
}

}  // namespace voussoir
