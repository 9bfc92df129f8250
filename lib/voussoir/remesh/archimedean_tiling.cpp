#include "voussoir/remesh/tilings.h"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <limits>
#include <map>
#include <numbers>
#include <optional>
#include <stdexcept>
#include <unordered_map>
#include <utility>

#include "voussoir/geometry/dmath.h"
#include "voussoir/mesh/polygon.h"
#include "voussoir/remesh/detail/tiling_geometry.h"

namespace voussoir {

using namespace detail;

namespace {

/// The regular n-gon with unit edges, centre `c`, one corner at angle `phase_deg` (degrees).
Tile regular(int n, P2 c, double phase_deg) {
  const double r = 0.5 / dmath::sincos_deg(180.0 / n).sin;  // circumradius of a unit edge
  Tile t(n);
  for (int k = 0; k < n; ++k) {
    const dmath::SinCos angle = dmath::sincos_deg(phase_deg + 360.0 * k / n);
    t[k] = {c.x + r * angle.cos, c.y + r * angle.sin};
  }
  return t;
}

// --- the translational unit cells --------------------------------------------------------------
//
// Written by hand from the geometry of each tiling (no library provides them): lattice vectors
// a, b and the tiles of one cell, so that the translates i a + j b of the cell tile the plane
// edge to edge. Every tile is a regular polygon with unit edges; s = sqrt(3).

/// A periodic tiling: lattice vectors and the tiles of one translational unit cell.
struct Cell {
  P2 a, b;
  std::vector<Tile> tiles;
};

constexpr double s3 = std::numbers::sqrt3;

/// 3^6: two triangles (up, down) in the rhombus a = (1, 0), b = (1/2, s/2).
Cell cell_3_6() {
  return {{1, 0},
          {0.5, s3 / 2},
          {{{0, 0}, {1, 0}, {0.5, s3 / 2}}, {{1, 0}, {1.5, s3 / 2}, {0.5, s3 / 2}}}};
}

/// 4^4: the unit square.
Cell cell_4_4() { return {{1, 0}, {0, 1}, {{{0, 0}, {1, 0}, {1, 1}, {0, 1}}}}; }

/// 6^3: one hexagon (corners at 0°, 60°, ...) on the triangular lattice of spacing s.
Cell cell_6_3() { return {{1.5, s3 / 2}, {0, s3}, {regular(6, {0, 0}, 0)}}; }

/// 3^4.6: a hexagon with corners V_k at k·60°, its six edge triangles (V_{k+1}, V_k,
/// V_k + V_{k+1}) and two free triangles (corners in three different hexagons), on the
/// triangular lattice of spacing sqrt(7): a = (5/2, s/2), b = a rotated by 60° = (1/2, 3s/2).
Cell cell_3_4_6() {
  Cell c{{2.5, s3 / 2}, {0.5, 1.5 * s3}, {}};
  const Tile hex = regular(6, {0, 0}, 0);
  c.tiles.push_back(hex);
  for (int k = 0; k < 6; ++k) {
    const P2 p = hex[k], q = hex[(k + 1) % 6];
    c.tiles.push_back({q, p, p + q});
  }
  c.tiles.push_back({{1, 0}, {1.5, -s3 / 2}, {2, 0}});
  c.tiles.push_back({{0.5, s3 / 2}, {1.5, s3 / 2}, {1, s3}});
  return c;
}

/// 3^3.4^2: a row of unit squares under a row of triangles; a = (1, 0), b = (1/2, 1 + s/2).
Cell cell_3_3_4_2() {
  const double top = 1 + s3 / 2;
  return {{1, 0},
          {0.5, top},
          {{{0, 0}, {1, 0}, {1, 1}, {0, 1}},
           {{0, 1}, {1, 1}, {0.5, top}},
           {{1, 1}, {1.5, top}, {0.5, top}}}};
}

/// 3^2.4.3.4: an axis-aligned unit square A = [0,1]^2, its four edge triangles, and the square
/// B (rotated by 60°) at A's corner (1, 0) on the far side of A's lower edge triangle; square
/// lattice of side (1 + s)/sqrt(2): a = ((2 + s)/2, -1/2), b = (1/2, (2 + s)/2).
Cell cell_3_2_4_3_4() {
  const double h = s3 / 2;
  return {{(2 + s3) / 2, -0.5},
          {0.5, (2 + s3) / 2},
          {{{0, 0}, {1, 0}, {1, 1}, {0, 1}},
           {{0, 0}, {0.5, -h}, {1, 0}},
           {{1, 0}, {1 + h, 0.5}, {1, 1}},
           {{1, 1}, {0.5, 1 + h}, {0, 1}},
           {{0, 1}, {-h, 0.5}, {0, 0}},
           {{1, 0}, {0.5, -h}, {0.5 + h, -0.5 - h}, {1 + h, -0.5}}}};
}

/// Lattice vectors of the triangular lattice of spacing `l`: a = (l, 0), b = l (1/2, s/2).
std::pair<P2, P2> triangular(double l) { return {{l, 0}, {l / 2, l * s3 / 2}}; }

/// 3.4.6.4: hexagons (corners at 30° + k·60°) on the triangular lattice of spacing 1 + s,
/// squares at a/2, b/2, (a+b)/2 between neighbouring hexagons, triangles at (a+b)/3 and
/// 2(a+b)/3 with corners pointing at the hexagons.
Cell cell_3_4_6_4() {
  const auto [a, b] = triangular(1 + s3);
  return {a,
          b,
          {regular(6, {0, 0}, 30), regular(4, 0.5 * a, 45), regular(4, 0.5 * b, 15),
           regular(4, 0.5 * (a + b), 75), regular(3, (1.0 / 3) * (a + b), 90),
           regular(3, (2.0 / 3) * (a + b), 30)}};
}

/// 3.6.3.6: hexagons (corners at k·60°) on the triangular lattice of spacing 2, meeting at
/// corners; the two triangles between them.
Cell cell_3_6_3_6() {
  const auto [a, b] = triangular(2);
  return {a,
          b,
          {regular(6, {0, 0}, 0),
           {{1, 0}, {1.5, s3 / 2}, {0.5, s3 / 2}},
           {{1.5, s3 / 2}, {2.5, s3 / 2}, {2, s3}}}};
}

/// 3.12^2: dodecagons (corners at 15° + k·30°) sharing edges on the triangular lattice of
/// spacing 2 + s (twice the dodecagon's inradius); triangles at (a+b)/3 and 2(a+b)/3.
Cell cell_3_12_2() {
  const auto [a, b] = triangular(2 + s3);
  return {a,
          b,
          {regular(12, {0, 0}, 15), regular(3, (1.0 / 3) * (a + b), 30),
           regular(3, (2.0 / 3) * (a + b), 90)}};
}

/// 4.6.12: dodecagons (corners at 15° + k·30°) on the triangular lattice of spacing 3 + s,
/// squares at a/2, b/2, (a+b)/2 between neighbouring dodecagons, hexagons (corners at k·60°)
/// at (a+b)/3 and 2(a+b)/3.
Cell cell_4_6_12() {
  const auto [a, b] = triangular(3 + s3);
  return {a,
          b,
          {regular(12, {0, 0}, 15), regular(4, 0.5 * a, 45), regular(4, 0.5 * b, 15),
           regular(4, 0.5 * (a + b), 75), regular(6, (1.0 / 3) * (a + b), 0),
           regular(6, (2.0 / 3) * (a + b), 0)}};
}

/// 4.8^2: octagons (corners at 22.5° + k·45°) on the square lattice of spacing 1 + sqrt(2),
/// squares (corners at k·90°) at the cell centres.
Cell cell_4_8_2() {
  const double l = 1 + std::numbers::sqrt2;
  return {{l, 0}, {0, l}, {regular(8, {0, 0}, 22.5), regular(4, {l / 2, l / 2}, 0)}};
}

// --- names -------------------------------------------------------------------------------------

struct Entry {
  const char* name;
  const char* common_name;
  std::vector<int> configuration;
  Cell (*cell)();
};

const std::vector<Entry>& entries() {
  static const std::vector<Entry> table = {
      {"3^6", "triangular", {3, 3, 3, 3, 3, 3}, cell_3_6},
      {"4^4", "square", {4, 4, 4, 4}, cell_4_4},
      {"6^3", "hexagonal", {6, 6, 6}, cell_6_3},
      {"3^4.6", "snub hexagonal", {3, 3, 3, 3, 6}, cell_3_4_6},
      {"3^3.4^2", "elongated triangular", {3, 3, 3, 4, 4}, cell_3_3_4_2},
      {"3^2.4.3.4", "snub square", {3, 3, 4, 3, 4}, cell_3_2_4_3_4},
      {"3.4.6.4", "rhombitrihexagonal", {3, 4, 6, 4}, cell_3_4_6_4},
      {"3.6.3.6", "trihexagonal", {3, 6, 3, 6}, cell_3_6_3_6},
      {"3.12^2", "truncated hexagonal", {3, 12, 12}, cell_3_12_2},
      {"4.6.12", "truncated trihexagonal", {4, 6, 12}, cell_4_6_12},
      {"4.8^2", "truncated square", {4, 8, 8}, cell_4_8_2},
  };
  return table;
}

/// The smallest of the sequence's rotations and reflections.
std::vector<int> canonical_cycle(const std::vector<int>& seq) {
  std::vector<int> best = seq, t;
  for (int dir = 0; dir < 2; ++dir) {
    std::vector<int> s = seq;
    if (dir == 1) std::reverse(s.begin(), s.end());
    for (std::size_t r = 0; r < s.size(); ++r) {
      t.assign(s.begin() + r, s.end());
      t.insert(t.end(), s.begin(), s.begin() + r);
      best = std::min(best, t);
    }
  }
  return best;
}

/// "3^2.4.3.4" or "3^2-4-3-4" → {3, 3, 4, 3, 4}; nullopt if it is not of that form.
std::optional<std::vector<int>> parse_configuration(std::string_view s) {
  std::vector<int> seq;
  std::size_t i = 0;
  auto number = [&](int& out) {
    const std::size_t start = i;
    long v = 0;
    while (i < s.size() && std::isdigit(static_cast<unsigned char>(s[i])) && i - start < 4)
      v = 10 * v + (s[i++] - '0');
    out = static_cast<int>(v);
    return i > start && (i == s.size() || !std::isdigit(static_cast<unsigned char>(s[i])));
  };
  while (true) {
    int n = 0, k = 1;
    if (!number(n) || n < 3) return std::nullopt;
    if (i < s.size() && s[i] == '^') {
      ++i;
      if (!number(k) || k < 1) return std::nullopt;
    }
    if (seq.size() + k > 12) return std::nullopt;  // no vertex has more than 6 polygons
    seq.insert(seq.end(), k, n);
    if (i == s.size()) return seq;
    if (s[i] != '.' && s[i] != '-') return std::nullopt;
    ++i;
  }
}

std::string supported_names() {
  std::string list;
  for (const Entry& e : entries())
    list += fmt::format("{}{} ({})", list.empty() ? "" : ", ", e.name, e.common_name);
  return list;
}

const Entry& find_entry(std::string_view name) {
  std::string s;
  for (char c : name) s += static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  while (!s.empty() && std::isspace(static_cast<unsigned char>(s.back()))) s.pop_back();
  while (!s.empty() && std::isspace(static_cast<unsigned char>(s.front()))) s.erase(s.begin());
  // The authors' file names end in "_<number of tiles>".
  if (const auto us = s.rfind('_'); us != std::string::npos && us + 1 < s.size() &&
                                    std::all_of(s.begin() + us + 1, s.end(), [](char c) {
                                      return std::isdigit(static_cast<unsigned char>(c));
                                    }))
    s.resize(us);
  const auto& table = entries();
  auto by_name = [&](const char* canonical) -> const Entry& {
    return *std::find_if(table.begin(), table.end(),
                         [&](const Entry& e) { return std::string_view(e.name) == canonical; });
  };
  std::string words = s;
  std::replace(words.begin(), words.end(), '_', ' ');
  std::replace(words.begin(), words.end(), '-', ' ');
  for (const Entry& e : table)
    if (words == e.common_name || words == std::string(e.common_name) + " tiling") return e;
  if (words == "snub trihexagonal") return by_name("3^4.6");
  // The authors' TilePattern names that are not vertex configurations.
  if (s == "6-4-3" || s == "6.4.3") return by_name("3.4.6.4");
  if (s == "3^6-6^2" || s == "3^6.6^2" || s == "(3.6)^2") return by_name("3.6.3.6");
  if (const auto seq = parse_configuration(s)) {
    const std::vector<int> c = canonical_cycle(*seq);
    for (const Entry& e : table)
      if (canonical_cycle(e.configuration) == c) return e;
  }
  throw std::invalid_argument(fmt::format(
      "unknown tiling '{}': supported are the 11 Archimedean tilings {}; write a vertex "
      "configuration with '.' or '-' between the polygon sizes (e.g. 3^2-4-3-4)",
      name, supported_names()));
}

ArchimedeanTiling to_tiling(const Entry& e) { return {e.name, e.common_name, e.configuration}; }

// --- generation --------------------------------------------------------------------------------

/// True if the tile's interior meets the open rectangle (0, w) x (0, h) (separating axes:
/// the rectangle's two and the tile's edge normals; touching counts as separate).
bool interior_meets_rectangle(const Tile& t, double w, double h) {
  constexpr double eps = 1e-9;
  double x0 = t[0].x, x1 = t[0].x, y0 = t[0].y, y1 = t[0].y;
  for (const P2& p : t) {
    x0 = std::min(x0, p.x), x1 = std::max(x1, p.x);
    y0 = std::min(y0, p.y), y1 = std::max(y1, p.y);
  }
  if (std::min(x1, w) - std::max(x0, 0.0) <= eps || std::min(y1, h) - std::max(y0, 0.0) <= eps)
    return false;
  const P2 corners[4] = {{0, 0}, {w, 0}, {w, h}, {0, h}};
  for (std::size_t k = 0; k < t.size(); ++k) {
    const P2 d = t[(k + 1) % t.size()] - t[k];
    const P2 n{d.y, -d.x};  // outward normal (counter-clockwise tile), length 1
    const double edge = dot(n, t[k]);
    double lowest = std::numeric_limits<double>::infinity();
    for (const P2& c : corners) lowest = std::min(lowest, dot(n, c));
    if (lowest >= edge - eps) return false;
  }
  return true;
}

/// Largest distance between two corners of a tile.
double diameter(const Tile& t) {
  double d = 0;
  for (const P2& p : t)
    for (const P2& q : t) d = std::max(d, dmath::hypot(p.x - q.x, p.y - q.y));
  return d;
}

/// Merges points closer than 1e-6: distinct corners of these tilings are at least one edge
/// length apart, so a grid of 0.5-wide buckets holds at most one of them per bucket.
class Welder {
 public:
  int add(P2 p) {
    constexpr double tol = 1e-6, cell = 0.5;
    const auto bx = static_cast<std::int64_t>(std::floor(p.x / cell)),
               by = static_cast<std::int64_t>(std::floor(p.y / cell));
    auto probe = [&](std::int64_t x, std::int64_t y) -> int {
      const auto it = buckets_.find(key(x, y));
      if (it == buckets_.end()) return -1;
      const P2 q = points_[it->second];
      return std::abs(q.x - p.x) <= tol && std::abs(q.y - p.y) <= tol ? it->second : -1;
    };
    if (const int v = probe(bx, by); v >= 0) return v;
    const double fx = p.x / cell - bx, fy = p.y / cell - by, near = tol / cell;
    for (int dx = -1; dx <= 1; ++dx)
      for (int dy = -1; dy <= 1; ++dy) {
        if ((dx == 0 && dy == 0) || (dx < 0 && fx > near) || (dx > 0 && fx < 1 - near) ||
            (dy < 0 && fy > near) || (dy > 0 && fy < 1 - near))
          continue;
        if (const int v = probe(bx + dx, by + dy); v >= 0) return v;
      }
    const int v = static_cast<int>(points_.size());
    points_.push_back(p);
    buckets_.emplace(key(bx, by), v);
    return v;
  }
  const std::vector<P2>& points() const { return points_; }

 private:
  static std::uint64_t key(std::int64_t x, std::int64_t y) {
    return (static_cast<std::uint64_t>(static_cast<std::uint32_t>(x)) << 32) |
           static_cast<std::uint32_t>(y);
  }
  std::unordered_map<std::uint64_t, int> buckets_;
  std::vector<P2> points_;
};

/// The tiles of a periodic tiling near a rectangle, welded, with vertex → tile incidence.
struct Patch {
  std::vector<std::vector<int>> tiles;  // corner vertex ids, counter-clockwise
  std::vector<P2> centroids;
  std::vector<P2> points;
  std::vector<std::vector<int>> around;  // vertex → incident tiles, counter-clockwise
  std::vector<char> complete;            // vertex: its incident tiles fill 360°
};

Patch make_patch(const Cell& cell, double x0, double y0, double x1, double y1) {
  // Lattice coordinates (u, v) of p = u a + v b.
  const double det = cross(cell.a, cell.b);
  auto lattice = [&](P2 p) { return P2{cross(p, cell.b) / det, cross(cell.a, p) / det}; };
  double reach = 0;  // how far (in lattice coordinates) the cell's tiles reach from its origin
  for (const Tile& t : cell.tiles)
    for (const P2& p : t) {
      const P2 l = lattice(p);
      reach = std::max({reach, std::abs(l.x), std::abs(l.y)});
    }
  double u0 = std::numeric_limits<double>::infinity(), u1 = -u0, v0 = u0, v1 = -u0;
  for (const P2 corner : {P2{x0, y0}, P2{x1, y0}, P2{x1, y1}, P2{x0, y1}}) {
    const P2 l = lattice(corner);
    u0 = std::min(u0, l.x), u1 = std::max(u1, l.x), v0 = std::min(v0, l.y), v1 = std::max(v1, l.y);
  }
  const auto extra = static_cast<long>(std::ceil(reach)) + 1;
  Patch patch;
  Welder welder;
  for (long j = static_cast<long>(std::floor(v0)) - extra;
       j <= static_cast<long>(std::ceil(v1)) + extra; ++j)
    for (long i = static_cast<long>(std::floor(u0)) - extra;
         i <= static_cast<long>(std::ceil(u1)) + extra; ++i) {
      const P2 offset = static_cast<double>(i) * cell.a + static_cast<double>(j) * cell.b;
      for (const Tile& t : cell.tiles) {
        double bx0 = std::numeric_limits<double>::infinity(), bx1 = -bx0, by0 = bx0, by1 = -bx0;
        for (const P2& p : t) {
          bx0 = std::min(bx0, p.x + offset.x), bx1 = std::max(bx1, p.x + offset.x);
          by0 = std::min(by0, p.y + offset.y), by1 = std::max(by1, p.y + offset.y);
        }
        if (bx1 < x0 || bx0 > x1 || by1 < y0 || by0 > y1) continue;
        std::vector<int> ids;
        P2 c;
        for (const P2& p : t) {
          ids.push_back(welder.add(p + offset));
          c = c + (p + offset);
        }
        patch.tiles.push_back(std::move(ids));
        patch.centroids.push_back((1.0 / static_cast<double>(t.size())) * c);
      }
    }
  patch.points = welder.points();
  patch.around.resize(patch.points.size());
  for (std::size_t t = 0; t < patch.tiles.size(); ++t)
    for (int v : patch.tiles[t]) patch.around[v].push_back(static_cast<int>(t));
  patch.complete.resize(patch.points.size());
  for (std::size_t v = 0; v < patch.points.size(); ++v) {
    auto& ts = patch.around[v];
    const P2 p = patch.points[v];
    auto angle_of = [&](int t) {
      const P2 d = patch.centroids[t] - p;
      return dmath::atan2(d.y, d.x);
    };
    std::sort(ts.begin(), ts.end(), [&](int a, int b) { return angle_of(a) < angle_of(b); });
    double sum = 0;
    for (int t : ts) {
      const auto& ids = patch.tiles[t];
      const auto n = ids.size();
      const auto k = static_cast<std::size_t>(
          std::find(ids.begin(), ids.end(), static_cast<int>(v)) - ids.begin());
      sum += corner_angle(patch.points[ids[(k + n - 1) % n]], p, patch.points[ids[(k + 1) % n]]);
    }
    patch.complete[v] = std::abs(sum - 2 * std::numbers::pi) < 1e-6;
  }
  return patch;
}

/// Adds tiles to `chosen` until every vertex of a chosen tile sees its chosen tiles as one
/// contiguous fan and no unchosen tile is enclosed by chosen ones. Returns false if a chosen
/// tile reached the edge of the patch.
bool close_to_disk(const Patch& patch, std::vector<char>& chosen) {
  const std::size_t nt = patch.tiles.size(), nv = patch.points.size();
  // Tiles across each side of each tile (-1: none in the patch).
  std::vector<std::vector<int>> across(nt);
  for (std::size_t t = 0; t < nt; ++t) {
    const auto& ids = patch.tiles[t];
    for (std::size_t k = 0; k < ids.size(); ++k) {
      const int a = ids[k], b = ids[(k + 1) % ids.size()];
      int other = -1;
      for (int u : patch.around[a])
        if (u != static_cast<int>(t) &&
            std::find(patch.tiles[u].begin(), patch.tiles[u].end(), b) != patch.tiles[u].end())
          other = u;
      across[t].push_back(other);
    }
  }
  for (bool changed = true; changed;) {
    changed = false;
    for (std::size_t v = 0; v < nv; ++v) {
      const auto& ts = patch.around[v];
      int runs = 0, count = 0;
      for (std::size_t k = 0; k < ts.size(); ++k) {
        count += chosen[ts[k]];
        runs += chosen[ts[k]] && !chosen[ts[(k + ts.size() - 1) % ts.size()]];
      }
      if (count == 0) continue;
      if (!patch.complete[v]) return false;
      if (runs > 1) {
        for (int t : ts) chosen[t] = 1;
        changed = true;
      }
    }
    // Unchosen tiles reachable from the patch's edge across unchosen tiles are outside.
    std::vector<char> outside(nt, 0);
    std::vector<int> stack;
    for (std::size_t t = 0; t < nt; ++t)
      if (!chosen[t] && std::find(across[t].begin(), across[t].end(), -1) != across[t].end())
        outside[t] = 1, stack.push_back(static_cast<int>(t));
    while (!stack.empty()) {
      const int t = stack.back();
      stack.pop_back();
      for (int u : across[t])
        if (u >= 0 && !chosen[u] && !outside[u]) outside[u] = 1, stack.push_back(u);
    }
    for (std::size_t t = 0; t < nt; ++t)
      if (!chosen[t] && !outside[t]) chosen[t] = 1, changed = true;
  }
  return true;
}

constexpr double kMaxTiles = 2e6;

}  // namespace

std::vector<ArchimedeanTiling> archimedean_tilings() {
  std::vector<ArchimedeanTiling> all;
  for (const Entry& e : entries()) all.push_back(to_tiling(e));
  return all;
}

std::vector<std::string> archimedean_tiling_names() {
  std::vector<std::string> names;
  for (const Entry& e : entries()) names.emplace_back(e.name);
  return names;
}

ArchimedeanTiling find_archimedean_tiling(std::string_view name) {
  return to_tiling(find_entry(name));
}

PolyMesh archimedean_tiling(std::string_view name, double width, double height) {
  const Entry& entry = find_entry(name);
  if (!(std::isfinite(width) && width > 0))
    throw std::invalid_argument(
        fmt::format("tiling width must be a positive number, got {}", width));
  if (!(std::isfinite(height) && height > 0))
    throw std::invalid_argument(
        fmt::format("tiling height must be a positive number, got {}", height));
  const Cell cell = entry.cell();
  double d = 0;
  for (const Tile& t : cell.tiles) d = std::max(d, diameter(t));
  const double density = static_cast<double>(cell.tiles.size()) / std::abs(cross(cell.a, cell.b));
  const double estimate = density * (width + 2 * d) * (height + 2 * d);
  if (!(estimate <= kMaxTiles))
    throw std::invalid_argument(
        fmt::format("a {} x {} {} tiling has about {:.3g} tiles, more than the limit of 2 million",
                    width, height, entry.name, estimate));
  const double margin = 4 * d;
  const Patch patch = make_patch(cell, -margin, -margin, width + margin, height + margin);
  std::vector<char> chosen(patch.tiles.size());
  Tile corners;
  for (std::size_t t = 0; t < patch.tiles.size(); ++t) {
    corners.clear();
    for (int v : patch.tiles[t]) corners.push_back(patch.points[v]);
    chosen[t] = interior_meets_rectangle(corners, width, height);
  }
  if (!close_to_disk(patch, chosen))
    throw std::logic_error(
        fmt::format("{} tiling of {} x {}: the tiles around the rectangle left the patch",
                    entry.name, width, height));
  PolyMesh mesh;
  std::vector<int> index(patch.points.size(), -1);
  for (std::size_t t = 0; t < patch.tiles.size(); ++t) {
    if (!chosen[t]) continue;
    std::vector<int> face;
    for (int v : patch.tiles[t]) {
      if (index[v] < 0) {
        index[v] = static_cast<int>(mesh.vertices.size());
        mesh.vertices.push_back({patch.points[v].x, patch.points[v].y, 0});
      }
      face.push_back(index[v]);
    }
    mesh.faces.push_back(std::move(face));
  }
  return mesh;
}

}  // namespace voussoir
