// Mapping a 2D tiling onto a parameterized surface: point location in uv through a boost
// R-tree, barycentric lifting, and the choice of one connected manifold piece.
#include "voussoir/remesh/map_tiling.h"

#include <fmt/format.h>

#include <algorithm>
#include <boost/geometry.hpp>
#include <boost/geometry/index/rtree.hpp>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numeric>
#include <stdexcept>
#include <unordered_map>
#include <utility>

#include "voussoir/geometry/dmath.h"
#include "voussoir/mesh/disjoint_sets.h"
#include "voussoir/remesh/detail/uv_rings.h"

namespace voussoir {

namespace {

namespace bg = boost::geometry;
namespace bgi = boost::geometry::index;
using BoxPoint = bg::model::point<double, 2, bg::cs::cartesian>;
using Box = bg::model::box<BoxPoint>;
using TreeValue = std::pair<Box, int>;  // bounding box (slightly enlarged), triangle index

/// Relative tolerance of the containment test (barycentric coordinates are scale-free).
constexpr double kInsideTolerance = 1e-9;

double cross2(Uv o, Uv a, Uv b) {
  return (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0]);
}

bool finite2(Uv p) { return std::isfinite(p[0]) && std::isfinite(p[1]); }

void check_inputs(const PolyMesh& surface, const Parameterization& uv, const PolyMesh& tiling,
                  const TilingPlacement& placement) {
  const auto nv = static_cast<long long>(surface.vertices.size());
  if (surface.faces.empty()) throw std::invalid_argument("map_tiling: the surface has no faces");
  if (static_cast<long long>(uv.uv.size()) != nv)
    throw std::invalid_argument(fmt::format("map_tiling: {} uv points for {} surface vertices",
                                            uv.uv.size(), surface.vertices.size()));
  for (std::size_t t = 0; t < surface.faces.size(); ++t) {
    const auto& f = surface.faces[t];
    if (f.size() != 3)
      throw std::invalid_argument(
          fmt::format("map_tiling: surface face {} has {} vertices; the surface must be a "
                      "triangle mesh",
                      t, f.size()));
    for (int v : f)
      if (v < 0 || v >= nv)
        throw std::invalid_argument(fmt::format(
            "map_tiling: surface face {} has vertex index {} out of range [0, {})", t, v, nv));
  }
  for (std::size_t i = 0; i < uv.uv.size(); ++i)
    if (!finite2(uv.uv[i]))
      throw std::invalid_argument(fmt::format("map_tiling: uv of vertex {} is not finite", i));
  if (!(placement.scale > 0) || !std::isfinite(placement.scale))
    throw std::invalid_argument(
        fmt::format("map_tiling: scale must be a positive number, got {}", placement.scale));
  if (!std::isfinite(placement.rotation_deg) || !finite2(placement.offset))
    throw std::invalid_argument("map_tiling: rotation and offset must be finite");
  const auto nt = static_cast<long long>(tiling.vertices.size());
  for (std::size_t i = 0; i < tiling.vertices.size(); ++i)
    if (!std::isfinite(tiling.vertices[i].x) || !std::isfinite(tiling.vertices[i].y))
      throw std::invalid_argument(
          fmt::format("map_tiling: tiling vertex {} has a non-finite coordinate", i));
  if (tiling.faces.empty()) throw std::invalid_argument("map_tiling: the tiling has no faces");
  for (std::size_t f = 0; f < tiling.faces.size(); ++f) {
    if (tiling.faces[f].size() < 3)
      throw std::invalid_argument(
          fmt::format("map_tiling: tiling face {} has fewer than 3 vertices", f));
    for (int v : tiling.faces[f])
      if (v < 0 || v >= nt)
        throw std::invalid_argument(fmt::format(
            "map_tiling: tiling face {} has vertex index {} out of range [0, {})", f, v, nt));
  }
}

/// Locates uv points in the triangles of a parameterization.
class UvLocator {
 public:
  UvLocator(const PolyMesh& surface, const std::vector<Uv>& uv) : surface_(surface), uv_(uv) {
    std::vector<TreeValue> boxes;
    boxes.reserve(surface.faces.size());
    for (std::size_t t = 0; t < surface.faces.size(); ++t) {
      const auto& f = surface.faces[t];
      const Uv a = uv[f[0]], b = uv[f[1]], c = uv[f[2]];
      if (cross2(a, b, c) == 0) continue;  // a degenerate uv triangle contains nothing
      double lo[2], hi[2];
      for (int k = 0; k < 2; ++k) {
        lo[k] = std::min({a[k], b[k], c[k]});
        hi[k] = std::max({a[k], b[k], c[k]});
      }
      const double pad = kInsideTolerance * std::max(hi[0] - lo[0], hi[1] - lo[1]);
      boxes.emplace_back(
          Box(BoxPoint(lo[0] - pad, lo[1] - pad), BoxPoint(hi[0] + pad, hi[1] + pad)),
          static_cast<int>(t));
    }
    tree_ = Tree(boxes.begin(), boxes.end());  // bulk loading (packing): deterministic
  }

  /// Sets `out` to the surface point whose uv is p; false if p is in no triangle.
  bool lift(Uv p, Vec3& out) const {
    candidates_.clear();
    tree_.query(bgi::intersects(BoxPoint(p[0], p[1])), std::back_inserter(candidates_));
    int best = -1;
    double best_min = 0, best_l[3] = {0, 0, 0};
    for (const TreeValue& c : candidates_) {
      const auto& f = surface_.faces[c.second];
      const Uv a = uv_[f[0]], b = uv_[f[1]], d = uv_[f[2]];
      const double area = cross2(a, b, d);
      const double l[3] = {cross2(p, b, d) / area, cross2(a, p, d) / area, cross2(a, b, p) / area};
      const double m = std::min({l[0], l[1], l[2]});
      if (m < -kInsideTolerance) continue;
      if (best < 0 || m > best_min || (m == best_min && c.second < best)) {
        best = c.second;
        best_min = m;
        std::copy(l, l + 3, best_l);
      }
    }
    if (best < 0) return false;
    const auto& f = surface_.faces[best];
    out = best_l[0] * surface_.vertices[f[0]] + best_l[1] * surface_.vertices[f[1]] +
          best_l[2] * surface_.vertices[f[2]];
    return true;
  }

 private:
  using Tree = bgi::rtree<TreeValue, bgi::quadratic<16>>;
  const PolyMesh& surface_;
  const std::vector<Uv>& uv_;
  Tree tree_;
  mutable std::vector<TreeValue> candidates_;
};

/// Which uv polygons overlap, with positive area, the triangles that close the surface's holes.
class HoleTest {
 public:
  HoleTest(const PolyMesh& surface, const std::vector<Uv>& uv, const std::vector<int>& holes) {
    std::vector<TreeValue> boxes;
    for (int t : holes) {
      const auto& f = surface.faces.at(t);
      const std::array<Uv, 3> corners = {uv[f[0]], uv[f[2]], uv[f[1]]};
      const Ring r = detail::uv_ring(corners);
      boxes.emplace_back(bg::return_envelope<Box>(r), static_cast<int>(rings_.size()));
      rings_.push_back(std::move(r));
    }
    tree_ = Tree(boxes.begin(), boxes.end());
  }

  bool overlaps_a_hole(const std::vector<Uv>& polygon) const {
    if (rings_.empty()) return false;
    const Ring p = detail::uv_ring(polygon);
    const double area = bg::area(p);
    std::vector<TreeValue> hits;
    tree_.query(bgi::intersects(bg::return_envelope<Box>(p)), std::back_inserter(hits));
    for (const TreeValue& h : hits)
      if (detail::shared_area(p, rings_[h.second]) > 1e-9 * area) return true;
    return false;
  }

 private:
  using Ring = detail::UvRing;
  using Tree = bgi::rtree<TreeValue, bgi::quadratic<16>>;
  std::vector<Ring> rings_;
  Tree tree_;
};

/// The area fraction of the surface's uv triangles (all but `skip`) whose centroid lies in no
/// placed tile.
double uncovered_fraction(const PolyMesh& surface, const std::vector<Uv>& uv,
                          const std::vector<int>& skip, const PolyMesh& tiling,
                          const std::vector<Uv>& placed) {
  std::vector<detail::UvRing> tiles;
  std::vector<TreeValue> boxes;
  for (const auto& f : tiling.faces) {
    std::vector<Uv> corners;
    for (int v : f) corners.push_back(placed[v]);
    detail::UvRing r = detail::uv_ring(corners);
    boxes.emplace_back(bg::return_envelope<Box>(r), static_cast<int>(tiles.size()));
    tiles.push_back(std::move(r));
  }
  const bgi::rtree<TreeValue, bgi::quadratic<16>> tree(boxes.begin(), boxes.end());
  std::vector<char> skipped(surface.faces.size(), 0);
  for (int t : skip) skipped[t] = 1;
  double total = 0, uncovered = 0;
  std::vector<TreeValue> hits;
  for (std::size_t t = 0; t < surface.faces.size(); ++t) {
    if (skipped[t]) continue;
    const auto& f = surface.faces[t];
    const Uv a = uv[f[0]], b = uv[f[1]], c = uv[f[2]];
    const double area = std::abs(cross2(a, b, c));
    const BoxPoint centroid((a[0] + b[0] + c[0]) / 3, (a[1] + b[1] + c[1]) / 3);
    hits.clear();
    tree.query(bgi::intersects(centroid), std::back_inserter(hits));
    total += area;
    if (std::none_of(hits.begin(), hits.end(),
                     [&](const TreeValue& h) { return bg::covered_by(centroid, tiles[h.second]); }))
      uncovered += area;
  }
  return total > 0 ? uncovered / total : 0;
}

std::uint64_t edge_key(int a, int b) {
  return (std::uint64_t{static_cast<std::uint32_t>(std::min(a, b))} << 32) |
         static_cast<std::uint32_t>(std::max(a, b));
}

/// Among `faces` (oriented tiling faces, given by index into `polygons`), the faces of the
/// largest piece connected through shared edges (ties: the piece of the lowest face);
/// `dropped` counts the others. Throws for an edge of more than two faces.
std::vector<int> largest_piece(const std::vector<std::vector<int>>& polygons,
                               const std::vector<int>& faces, int& dropped) {
  DisjointSets sets(faces.size());
  std::unordered_map<std::uint64_t, int> first_face;  // edge -> position in `faces`
  std::unordered_map<std::uint64_t, int> uses;
  for (std::size_t i = 0; i < faces.size(); ++i) {
    const auto& p = polygons[faces[i]];
    for (std::size_t k = 0; k < p.size(); ++k) {
      const auto key = edge_key(p[k], p[(k + 1) % p.size()]);
      if (++uses[key] > 2)
        throw std::invalid_argument(
            fmt::format("map_tiling: the tiling edge between vertices {} and {} belongs to "
                        "more than two faces",
                        p[k], p[(k + 1) % p.size()]));
      const auto [it, inserted] = first_face.try_emplace(key, static_cast<int>(i));
      if (!inserted) sets.unite(it->second, static_cast<int>(i));
    }
  }
  std::vector<int> size(faces.size(), 0);
  for (std::size_t i = 0; i < faces.size(); ++i) ++size[sets.find(static_cast<int>(i))];
  int best = 0;
  for (std::size_t i = 0; i < faces.size(); ++i)
    if (size[i] > size[best]) best = static_cast<int>(i);  // roots are the lowest members
  std::vector<int> kept;
  for (std::size_t i = 0; i < faces.size(); ++i)
    if (sets.find(static_cast<int>(i)) == best) kept.push_back(faces[i]);
  dropped += static_cast<int>(faces.size() - kept.size());
  return kept;
}

/// Removes pinches: at every vertex whose faces (among `faces`) form several fans joined
/// through shared edges, the faces of all fans but the largest (ties: the fan of the lowest
/// face) are removed. Returns the number removed.
int remove_pinches(const std::vector<std::vector<int>>& polygons, std::vector<int>& faces) {
  // Corners (face position i, side k) are joined across every shared edge at both its ends.
  std::vector<int> base(faces.size() + 1, 0);
  for (std::size_t i = 0; i < faces.size(); ++i)
    base[i + 1] = base[i] + static_cast<int>(polygons[faces[i]].size());
  DisjointSets corners(base.back());
  std::unordered_map<std::uint64_t, std::pair<int, int>> first;  // edge -> (position, side)
  for (std::size_t i = 0; i < faces.size(); ++i) {
    const auto& p = polygons[faces[i]];
    const int n = static_cast<int>(p.size());
    for (int k = 0; k < n; ++k) {
      const auto [it, inserted] =
          first.try_emplace(edge_key(p[k], p[(k + 1) % n]), static_cast<int>(i), k);
      if (inserted) continue;
      const auto [j, s] = it->second;
      const auto& q = polygons[faces[j]];
      const int m = static_cast<int>(q.size());
      // Opposite orientation: side s of q runs q[s] -> q[s+1] = p[k+1] -> p[k].
      corners.unite(base[i] + k, base[j] + (s + 1) % m);
      corners.unite(base[i] + (k + 1) % n, base[j] + s);
    }
  }
  // Per vertex: fans (corner roots) with their face counts.
  std::unordered_map<int, std::vector<std::pair<int, int>>> fans;  // vertex -> (root, faces)
  for (std::size_t i = 0; i < faces.size(); ++i) {
    const auto& p = polygons[faces[i]];
    for (std::size_t k = 0; k < p.size(); ++k) {
      const int root = corners.find(base[i] + static_cast<int>(k));
      auto& list = fans[p[k]];
      auto it =
          std::find_if(list.begin(), list.end(), [&](const auto& e) { return e.first == root; });
      if (it == list.end())
        list.emplace_back(root, 1);
      else
        ++it->second;
    }
  }
  std::vector<char> drop(faces.size(), 0);
  bool any = false;
  for (const auto& [v, list] : fans) {
    if (list.size() < 2) continue;
    any = true;
    auto keep = list.begin();
    for (auto it = list.begin(); it != list.end(); ++it)
      if (it->second > keep->second || (it->second == keep->second && it->first < keep->first))
        keep = it;
    for (std::size_t i = 0; i < faces.size(); ++i) {
      const auto& p = polygons[faces[i]];
      for (std::size_t k = 0; k < p.size(); ++k)
        if (p[k] == v && corners.find(base[i] + static_cast<int>(k)) != keep->first) drop[i] = 1;
    }
  }
  if (!any) return 0;
  std::vector<int> kept;
  for (std::size_t i = 0; i < faces.size(); ++i)
    if (!drop[i]) kept.push_back(faces[i]);
  const int removed = static_cast<int>(faces.size() - kept.size());
  faces = std::move(kept);
  return removed;
}

}  // namespace

MappedBaseMesh map_tiling(const PolyMesh& surface, const Parameterization& uv,
                          const PolyMesh& tiling, const TilingPlacement& placement,
                          const std::vector<int>& hole_triangles) {
  check_inputs(surface, uv, tiling, placement);

  double signed_total = 0;
  for (const auto& f : surface.faces) signed_total += cross2(uv.uv[f[0]], uv.uv[f[1]], uv.uv[f[2]]);
  if (!(signed_total != 0))
    throw std::invalid_argument("map_tiling: the uv map has zero total area");
  const double orientation = signed_total > 0 ? 1 : -1;

  // Place and lift the tiling's vertices.
  const dmath::SinCos angle = dmath::sincos_deg(placement.rotation_deg);
  const double cs = angle.cos, sn = angle.sin, s = placement.scale;
  const int nt = static_cast<int>(tiling.vertices.size());
  std::vector<Uv> placed(nt);
  for (int i = 0; i < nt; ++i) {
    const double x = s * tiling.vertices[i].x, y = s * tiling.vertices[i].y;
    placed[i] = {cs * x - sn * y + placement.offset[0], sn * x + cs * y + placement.offset[1]};
  }
  const UvLocator locator(surface, uv.uv);
  std::vector<Vec3> lifted(nt);
  std::vector<signed char> inside(nt, -1);  // -1 not yet located, 0 outside, 1 inside
  auto located = [&](int v) {
    if (inside[v] < 0) inside[v] = locator.lift(placed[v], lifted[v]) ? 1 : 0;
    return inside[v] == 1;
  };

  MappedBaseMesh result;
  // Orient every tiling face like the surface in uv, keep those with all vertices inside.
  std::vector<std::vector<int>> polygons(tiling.faces.size());
  std::vector<int> candidates;
  for (std::size_t f = 0; f < tiling.faces.size(); ++f) {
    std::vector<int> p = tiling.faces[f];
    double area = 0;
    for (std::size_t k = 0; k < p.size(); ++k)
      area += cross2({0, 0}, placed[p[k]], placed[p[(k + 1) % p.size()]]);
    if (area == 0)
      throw std::invalid_argument(fmt::format("map_tiling: tiling face {} has zero area", f));
    if (area * orientation < 0) std::reverse(p.begin() + 1, p.end());
    polygons[f] = std::move(p);
    if (std::all_of(polygons[f].begin(), polygons[f].end(), located))
      candidates.push_back(static_cast<int>(f));
    else
      ++result.dropped_outside;
  }
  result.reversed = orientation < 0;
  result.uncovered_fraction = uncovered_fraction(surface, uv.uv, hole_triangles, tiling, placed);
  result.tiling_fate.assign(tiling.faces.size(), kTileOutside);
  const HoleTest holes(surface, uv.uv, hole_triangles);
  std::erase_if(candidates, [&](int f) {
    std::vector<Uv> poly;
    for (int v : polygons[f]) poly.push_back(placed[v]);
    const bool over = holes.overlaps_a_hole(poly);
    result.dropped_holes += over;
    result.tiling_fate[f] = over ? kTileOverHole : kTileDisconnected;  // until kept below
    return over;
  });

  if (candidates.empty()) {
    double lo[2] = {INFINITY, INFINITY}, hi[2] = {-INFINITY, -INFINITY},
           tlo[2] = {INFINITY, INFINITY}, thi[2] = {-INFINITY, -INFINITY};
    for (const Uv& p : uv.uv)
      for (int k = 0; k < 2; ++k) lo[k] = std::min(lo[k], p[k]), hi[k] = std::max(hi[k], p[k]);
    for (const Uv& p : placed)
      for (int k = 0; k < 2; ++k) tlo[k] = std::min(tlo[k], p[k]), thi[k] = std::max(thi[k], p[k]);
    throw std::invalid_argument(fmt::format(
        "map_tiling: no tiling polygon lies inside the uv domain (all {} dropped): the domain "
        "spans [{:.6g}, {:.6g}] "
        "x [{:.6g}, {:.6g}], the placed tiling [{:.6g}, {:.6g}] x [{:.6g}, {:.6g}]; adjust the "
        "scale or offset",
        tiling.faces.size(), lo[0], hi[0], lo[1], hi[1], tlo[0], thi[0], tlo[1], thi[1]));
  }

  // One connected piece, manifold at every vertex (removing a pinch may split it again).
  std::vector<int> faces = largest_piece(polygons, candidates, result.dropped_disconnected);
  while (const int removed = remove_pinches(polygons, faces)) {
    result.dropped_nonmanifold += removed;
    faces = largest_piece(polygons, faces, result.dropped_disconnected);
  }
  std::sort(faces.begin(), faces.end());
  for (int f : faces) result.tiling_fate[f] = kTileKept;

  std::vector<int> index(nt, -1);
  for (int f : faces)
    for (int v : polygons[f]) index[v] = 0;
  for (int v = 0; v < nt; ++v)
    if (index[v] == 0) {
      index[v] = static_cast<int>(result.mesh.vertices.size());
      result.mesh.vertices.push_back(lifted[v]);
      result.tiling_vertex.push_back(v);
    }
  for (int f : faces) {
    std::vector<int> face;
    for (int v : polygons[f]) face.push_back(index[v]);
    result.mesh.faces.push_back(std::move(face));
    result.tiling_face.push_back(f);
  }
  result.kept = static_cast<int>(faces.size());
  return result;
}

}  // namespace voussoir
