#include "voussoir/remesh/tilings.h"

#include <fmt/format.h>

#include <algorithm>
#include <boost/geometry.hpp>
#include <boost/geometry/index/rtree.hpp>
#include <cmath>
#include <cstdint>
#include <limits>
#include <map>
#include <optional>
#include <stdexcept>
#include <unordered_map>
#include <utility>

#include "voussoir/geometry/dmath.h"
#include "voussoir/io/input_error.h"
#include "voussoir/io/obj.h"
#include "voussoir/mesh/polygon.h"
#include "voussoir/remesh/detail/tiling_geometry.h"
#include "voussoir/remesh/detail/uv_rings.h"

namespace voussoir {

using namespace detail;

namespace {

// The edge a -> b as one key.
std::uint64_t edge_key(int a, int b) {
  return (static_cast<std::uint64_t>(static_cast<std::uint32_t>(a)) << 32) |
         static_cast<std::uint32_t>(b);
}

// Every used vertex in the plane z = 0 (to 1e-6 of the extent); z is then set to 0.
void check_in_xy_plane(TilingFile& t) {
  PolyMesh& mesh = t.mesh();
  const auto nv = mesh.vertices.size();
  double x0 = std::numeric_limits<double>::infinity(), x1 = -x0, y0 = x0, y1 = -x0;
  for (std::size_t v = 0; v < nv; ++v)
    if (t.used[v]) {
      const Vec3 p = mesh.vertices[v];
      x0 = std::min(x0, p.x), x1 = std::max(x1, p.x), y0 = std::min(y0, p.y),
      y1 = std::max(y1, p.y);
    }
  const double extent = std::max(x1 - x0, y1 - y0);
  if (!(extent > 0)) throw InputError(t.name, 0, "the tiling has no extent in the xy plane");
  const double z_tolerance = 1e-6 * extent;
  for (std::size_t v = 0; v < nv; ++v)
    if (t.used[v] && std::abs(mesh.vertices[v].z) > z_tolerance)
      throw InputError(
          t.name, t.data.vertex_lines[v],
          fmt::format("vertex {} is not in the xy plane: z = {} (a tiling lies in the plane z = 0; "
                      "|z| may be at most {:.3g}, 1e-6 of its extent)",
                      v + 1, mesh.vertices[v].z, z_tolerance));
  for (auto& p : mesh.vertices) p.z = 0;
}

// Faces of nonzero area, turned counter-clockwise.
void orient_faces(TilingFile& t) {
  for (std::size_t f = 0; f < t.mesh().faces.size(); ++f) {
    auto& face = t.mesh().faces[f];
    Tile tile;
    double perimeter = 0;
    for (std::size_t k = 0; k < face.size(); ++k) {
      tile.push_back(t.xy(face[k]));
      const P2 e = t.xy(face[(k + 1) % face.size()]) - t.xy(face[k]);
      perimeter += dmath::hypot(e.x, e.y);
    }
    const double a2 = area2(tile);
    if (!(std::abs(a2) > 1e-9 * perimeter * perimeter))
      throw InputError(t.name, t.data.face_lines[f],
                       fmt::format("face {} has zero area in the xy plane", f + 1));
    if (a2 < 0) std::reverse(face.begin() + 1, face.end());
  }
}

// The directed edges of the faces, each face's index by edge key. Counter-clockwise faces on
// both sides of an edge traverse it in opposite directions, so a repeated one is an overlap.
std::unordered_map<std::uint64_t, int> directed_edges(const TilingFile& t) {
  std::unordered_map<std::uint64_t, int> directed;
  const auto& faces = t.data.mesh.faces;
  for (std::size_t f = 0; f < faces.size(); ++f) {
    const auto& face = faces[f];
    for (std::size_t k = 0; k < face.size(); ++k) {
      const int a = face[k], b = face[(k + 1) % face.size()];
      const auto [it, inserted] = directed.emplace(edge_key(a, b), static_cast<int>(f));
      if (!inserted)
        throw InputError(
            t.name, t.data.face_lines[f],
            fmt::format("faces on lines {} and {} overlap: both lie on the same side of the edge "
                        "between vertices {} and {}",
                        t.data.face_lines[it->second], t.data.face_lines[f], std::min(a, b) + 1,
                        std::max(a, b) + 1));
    }
  }
  return directed;
}

// Around each vertex: at most two boundary edges, and angles adding up to at most 360°
// (exactly 360° inside).
void check_vertex_fans(const TilingFile& t,
                       const std::unordered_map<std::uint64_t, int>& directed) {
  const auto nv = t.data.mesh.vertices.size();
  std::vector<int> boundary(nv, 0);
  std::vector<double> angle(nv, 0);
  for (const auto& face : t.data.mesh.faces) {
    const auto n = face.size();
    for (std::size_t k = 0; k < n; ++k) {
      const int a = face[k], b = face[(k + 1) % n];
      if (!directed.contains(edge_key(b, a))) ++boundary[a], ++boundary[b];
      angle[a] += corner_angle(t.xy(face[(k + n - 1) % n]), t.xy(a), t.xy(b));
    }
  }
  constexpr double two_pi = 2 * std::numbers::pi;
  for (std::size_t v = 0; v < nv; ++v) {
    if (!t.used[v]) continue;
    if (boundary[v] > 2)
      throw InputError(
          t.name, t.data.vertex_lines[v],
          fmt::format("non-manifold vertex {}: faces meet there at the vertex only", v + 1));
    if (boundary[v] == 0 ? std::abs(angle[v] - two_pi) > 1e-6 : angle[v] > two_pi + 1e-6)
      throw InputError(
          t.name, t.data.vertex_lines[v],
          fmt::format("faces overlap around vertex {}: their angles there add up to {:.6g}°{}",
                      v + 1, angle[v] * 180 / std::numbers::pi,
                      boundary[v] == 0 ? ", not 360°" : ""));
  }
}

// The mesh without the vertices that no face uses.
PolyMesh without_unused_vertices(TilingFile& t) {
  PolyMesh& mesh = t.mesh();
  std::vector<int> index(mesh.vertices.size(), -1);
  PolyMesh out;
  for (std::size_t v = 0; v < mesh.vertices.size(); ++v)
    if (t.used[v])
      index[v] = static_cast<int>(out.vertices.size()), out.vertices.push_back(mesh.vertices[v]);
  out.faces = std::move(mesh.faces);
  for (auto& face : out.faces)
    for (int& v : face) v = index[v];
  return out;
}

// Every face convex: counter-clockwise (after orient_faces), no corner turns clockwise by more
// than a rounding error (sine 1e-6 of the corner's edges; straight corners are allowed).
void check_convex_faces(const TilingFile& t) {
  const auto& faces = t.data.mesh.faces;
  for (std::size_t f = 0; f < faces.size(); ++f) {
    const auto& face = faces[f];
    const std::size_t n = face.size();
    for (std::size_t k = 0; k < n; ++k) {
      const P2 a = t.xy(face[(k + n - 1) % n]), b = t.xy(face[k]), c = t.xy(face[(k + 1) % n]);
      const P2 u = b - a, w = c - b;
      const double turn = u.x * w.y - u.y * w.x;
      if (turn < -1e-6 * dmath::hypot(u.x, u.y) * dmath::hypot(w.x, w.y))
        throw InputError(t.name, t.data.face_lines[f],
                         fmt::format("face {} is not convex: it turns clockwise at its corner "
                                     "{} (vertex {}); tiles must be convex polygons",
                                     f + 1, k + 1, face[k] + 1));
    }
  }
}

// No two faces overlap with positive area (those around a shared edge or vertex were checked
// already; this also finds faces that overlap elsewhere): a Boost R-tree over the faces'
// boxes, Boost.Geometry's intersection of the candidates.
void check_no_overlaps(const TilingFile& t) {
  namespace bg = boost::geometry;
  namespace bgi = boost::geometry::index;
  using Box = detail::UvBox;
  const auto& faces = t.data.mesh.faces;
  std::vector<detail::UvRing> rings;
  std::vector<std::pair<Box, int>> boxes;
  for (std::size_t f = 0; f < faces.size(); ++f) {
    std::vector<Uv> corners;
    for (int v : faces[f]) corners.push_back({t.xy(v).x, t.xy(v).y});
    detail::UvRing r = detail::uv_ring(corners);
    boxes.emplace_back(bg::return_envelope<Box>(r), static_cast<int>(f));
    rings.push_back(std::move(r));
  }
  const bgi::rtree<std::pair<Box, int>, bgi::quadratic<16>> tree(boxes.begin(), boxes.end());
  std::vector<std::pair<Box, int>> hits;
  for (std::size_t f = 0; f < faces.size(); ++f) {
    hits.clear();
    tree.query(bgi::intersects(boxes[f].first), std::back_inserter(hits));
    const double area = bg::area(rings[f]);
    for (const auto& [box, g] : hits) {
      if (g <= static_cast<int>(f)) continue;  // (shared_area: 0 when they are apart)
      const double a = detail::shared_area(rings[f], rings[g]);
      if (a > 1e-6 * std::min(area, bg::area(rings[g])))
        throw InputError(t.name, t.data.face_lines[g],
                         fmt::format("faces {} (line {}) and {} overlap (by {:.3g} of the smaller "
                                     "one's area); tiles may only meet along their edges",
                                     f + 1, t.data.face_lines[f], g + 1,
                                     a / std::min(area, bg::area(rings[g]))));
    }
  }
}

}  // namespace

namespace detail {

void check_tiling(TilingFile& t) {
  check_convex_faces(t);
  check_vertex_fans(t, directed_edges(t));
  check_no_overlaps(t);
}

}  // namespace detail

namespace {

// read_tiling()'s checks on a parsed OBJ.
PolyMesh checked_tiling(TilingFile& t) {
  t.used.assign(t.mesh().vertices.size(), 0);
  for (const auto& f : t.mesh().faces)
    for (int v : f) t.used[v] = 1;
  check_in_xy_plane(t);
  orient_faces(t);
  check_tiling(t);
  return without_unused_vertices(t);
}

// A tiling's OBJ options: base-mesh-like, so manifold.
ObjReadOptions tiling_obj_options() {
  ObjReadOptions options;
  options.require_manifold = true;
  return options;
}

}  // namespace

PolyMesh read_tiling(const std::filesystem::path& obj) {
  TilingFile t{obj.string(), read_obj(obj, tiling_obj_options()), {}};
  return checked_tiling(t);
}

PolyMesh parse_tiling(std::string_view text, const std::string& name) {
  TilingFile t{name, parse_obj(text, name, tiling_obj_options()), {}};
  return checked_tiling(t);
}

}  // namespace voussoir
