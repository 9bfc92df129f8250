// Procedural guiding surfaces: concentric-ring disks and rectangular patches, mapped to 3D.
#include "voussoir/remesh/surfaces.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include "voussoir/geometry/dmath.h"

namespace voussoir {

namespace {

constexpr double kPi = std::numbers::pi;
constexpr int kMaxResolution = 1000;

double radians(double deg) { return deg * kPi / 180; }

void require_positive(const char* surface, const char* name, double v) {
  if (!(v > 0) || !std::isfinite(v))
    throw std::invalid_argument(
        fmt::format("{}: {} must be a positive number, got {}", surface, name, v));
}

void require_non_negative(const char* surface, const char* name, double v) {
  if (!(v >= 0) || !std::isfinite(v))
    throw std::invalid_argument(
        fmt::format("{}: {} must be a non-negative number, got {}", surface, name, v));
}

void require_resolution(const char* surface, int resolution, int minimum) {
  if (resolution < minimum || resolution > kMaxResolution)
    throw std::invalid_argument(fmt::format("{}: resolution must be an integer in [{}, {}], got {}",
                                            surface, minimum, kMaxResolution, resolution));
}

/// A map from the unit disk in polar form (rho in [0, 1], phi in [0, 2π)) to 3D that keeps
/// the counter-clockwise orientation of (rho, phi) about the surface normal.
using DiskMap = std::function<Vec3(double rho, double phi)>;

/// Concentric-ring triangulation of the unit disk mapped by `map`: the centre, then `rings`
/// rings at rho = k / rings; ring k has 6 j vertices (j >= 1) with 6 j the closest multiple of
/// 6 to (3D length of the ring) / (3D distance to the previous ring), so that in-ring and
/// across-ring spacings match. Consecutive rings are stitched by merging their angle
/// sequences, so every triangle spans one step of either ring.
PolyMesh ring_disk(int rings, const DiskMap& map) {
  PolyMesh mesh;
  mesh.vertices.push_back(map(0, 0));
  constexpr int kSamples = 360;  // per ring, to measure its length and spacing
  std::vector<int> first{0}, count{1};
  for (int k = 1; k <= rings; ++k) {
    const double rho = double(k) / rings, prev = double(k - 1) / rings;
    double length = 0, spacing = 0;
    for (int s = 0; s < kSamples; ++s) {
      const double phi = 2 * kPi * s / kSamples, next = 2 * kPi * (s + 1) / kSamples;
      length += norm(map(rho, next) - map(rho, phi));
      spacing += norm(map(rho, phi) - map(prev, phi)) / kSamples;
    }
    const int n = 6 * std::max(1, static_cast<int>(std::lround(length / spacing / 6)));
    first.push_back(static_cast<int>(mesh.vertices.size()));
    count.push_back(n);
    for (int j = 0; j < n; ++j) mesh.vertices.push_back(map(rho, 2 * kPi * j / n));
  }
  for (int k = 1; k <= rings; ++k) {
    const int m = count[k - 1], n = count[k];
    auto inner = [&](int i) { return first[k - 1] + i % m; };
    auto outer = [&](int j) { return first[k] + j % n; };
    if (k == 1) {  // fan around the centre
      for (int j = 0; j < n; ++j) mesh.faces.push_back({0, outer(j), outer(j + 1)});
      continue;
    }
    // Inner vertex i sits at angle i / m, outer vertex j at j / n (turns); advance the ring
    // whose next vertex comes first (exact integer comparison, ties advance the inner ring).
    int i = 0, j = 0;
    while (i < m || j < n) {
      const bool advance_outer =
          i == m || (j < n && static_cast<long>(j + 1) * m < static_cast<long>(i + 1) * n);
      if (advance_outer) {
        mesh.faces.push_back({inner(i), outer(j), outer(j + 1)});
        ++j;
      } else {
        mesh.faces.push_back({inner(i), outer(j), inner(i + 1)});
        ++i;
      }
    }
  }
  return mesh;
}

/// An nu x nv grid over the unit square mapped by `map` (u, v in [0, 1], counter-clockwise
/// about the normal); each cell split along the diagonal that alternates like a checkerboard.
PolyMesh grid_patch(int nu, int nv, const std::function<Vec3(double u, double v)>& map) {
  PolyMesh mesh;
  for (int j = 0; j <= nv; ++j)
    for (int i = 0; i <= nu; ++i) mesh.vertices.push_back(map(double(i) / nu, double(j) / nv));
  auto v = [nu](int i, int j) { return j * (nu + 1) + i; };
  for (int j = 0; j < nv; ++j)
    for (int i = 0; i < nu; ++i) {
      const int a = v(i, j), b = v(i + 1, j), c = v(i + 1, j + 1), d = v(i, j + 1);
      if ((i + j) % 2 == 0) {
        mesh.faces.push_back({a, b, c});
        mesh.faces.push_back({a, c, d});
      } else {
        mesh.faces.push_back({a, b, d});
        mesh.faces.push_back({b, c, d});
      }
    }
  return mesh;
}

/// Segments along a straight extrusion of `length` for a cross-section of arc length `arc`
/// cut into `resolution` segments: the same spacing, at least one segment.
int extrusion_segments(double length, double arc, int resolution) {
  const double n = std::round(length / (arc / resolution));
  return static_cast<int>(std::clamp(n, 1.0, 4.0 * kMaxResolution));
}

/// The catenary parameter a > 0 with a (cosh(half_span / a) - 1) = rise (the left side
/// decreases monotonically from +inf to 0 as a grows): bisection on log a.
double catenary_parameter(double half_span, double rise) {
  auto sag = [&](double a) { return a * (dmath::cosh(half_span / a) - 1) - rise; };
  double lo = half_span * 1e-3, hi = half_span;
  while (sag(lo) < 0) lo *= 0.5;  // rise very large relative to the span
  while (sag(hi) > 0) hi *= 2;    // rise very small
  for (int it = 0; it < 200 && hi - lo > 1e-15 * hi; ++it) {
    const double mid = std::sqrt(lo * hi);
    (sag(mid) > 0 ? lo : hi) = mid;
  }
  return std::sqrt(lo * hi);
}

}  // namespace

PolyMesh dome_surface(double radius, double cap_angle_deg, int resolution) {
  require_positive("dome", "radius", radius);
  if (!(cap_angle_deg > 0 && cap_angle_deg < 180))
    throw std::invalid_argument(
        fmt::format("dome: cap-angle must be in (0, 180) degrees, got {}", cap_angle_deg));
  require_resolution("dome", resolution, 1);
  const double cap = radians(cap_angle_deg), zc = -radius * dmath::cos(cap);
  return ring_disk(resolution, [&](double rho, double phi) {
    const double theta = rho * cap;
    return Vec3{radius * dmath::sin(theta) * dmath::cos(phi),
                radius * dmath::sin(theta) * dmath::sin(phi), zc + radius * dmath::cos(theta)};
  });
}

PolyMesh disk_surface(double radius, int resolution) {
  require_positive("disk", "radius", radius);
  require_resolution("disk", resolution, 1);
  return ring_disk(resolution, [&](double rho, double phi) {
    return Vec3{radius * rho * dmath::cos(phi), radius * rho * dmath::sin(phi), 0};
  });
}

PolyMesh barrel_vault_surface(double radius, double length, int resolution) {
  require_positive("barrel-vault", "radius", radius);
  require_positive("barrel-vault", "length", length);
  require_resolution("barrel-vault", resolution, 2);
  const int nv = extrusion_segments(length, kPi * radius, resolution);
  return grid_patch(resolution, nv, [&](double u, double v) {
    const double phi = (u - 0.5) * kPi;
    return Vec3{radius * dmath::sin(phi), v * length, radius * dmath::cos(phi)};
  });
}

PolyMesh catenary_vault_surface(double span, double rise, double depth, int resolution) {
  require_positive("catenary-vault", "span", span);
  require_positive("catenary-vault", "rise", rise);
  require_positive("catenary-vault", "depth", depth);
  require_resolution("catenary-vault", resolution, 2);
  const double h = span / 2, a = catenary_parameter(h, rise);
  const double half_arc = a * dmath::sinh(h / a);  // arc length from the crown to a foot
  const int nv = extrusion_segments(depth, 2 * half_arc, resolution);
  return grid_patch(resolution, nv, [&](double u, double v) {
    // Equal arc length: s = a sinh(x / a) from the crown.
    const double s = (2 * u - 1) * half_arc;
    const double x = u == 0 ? -h : u == 1 ? h : a * dmath::asinh(s / a);
    const double z = u == 0 || u == 1 ? 0.0 : a * (dmath::cosh(h / a) - dmath::cosh(x / a));
    return Vec3{x, v * depth, z};
  });
}

PolyMesh hypar_surface(double size, double height, int resolution) {
  require_positive("hypar", "size", size);
  require_non_negative("hypar", "height", height);
  require_resolution("hypar", resolution, 1);
  const double k = 4 * height / (size * size);
  return grid_patch(resolution, resolution, [&](double u, double v) {
    const double x = (u - 0.5) * size, y = (v - 0.5) * size;
    return Vec3{x, y, k * x * y};
  });
}

PolyMesh monkey_saddle_surface(double radius, double height, int resolution) {
  require_positive("monkey-saddle", "radius", radius);
  require_non_negative("monkey-saddle", "height", height);
  require_resolution("monkey-saddle", resolution, 1);
  const double k = height / (radius * radius * radius);
  return ring_disk(resolution, [&](double rho, double phi) {
    const double x = radius * rho * dmath::cos(phi), y = radius * rho * dmath::sin(phi);
    return Vec3{x, y, k * (x * x * x - 3 * x * y * y)};
  });
}

const std::vector<SurfaceKind>& surface_kinds() {
  static const std::vector<SurfaceKind> kinds = {
      {"dome",
       "spherical cap, rim on z = 0",
       {{"radius", 10, "sphere radius (model units)"},
        {"cap-angle", 60, "polar angle from the apex to the rim, in (0, 180) degrees"},
        {"resolution", 24, "rings of vertices around the apex (>= 1)", true}}},
      {"disk",
       "flat disk in the plane z = 0",
       {{"radius", 5, "disk radius (model units)"},
        {"resolution", 24, "rings of vertices around the centre (>= 1)", true}}},
      {"barrel-vault",
       "half cylinder about the y axis, springing lines on z = 0",
       {{"radius", 5, "cylinder radius (model units)"},
        {"length", 10, "length along y (model units)"},
        {"resolution", 48, "segments along the half circle (>= 2)", true}}},
      {"catenary-vault",
       "catenary arch in the xz plane extruded along y, feet on z = 0",
       {{"span", 10, "distance between the feet (model units)"},
        {"rise", 5, "height of the crown (model units)"},
        {"depth", 10, "length along y (model units)"},
        {"resolution", 48, "segments along the arch (>= 2)", true}}},
      {"hypar",
       "hyperbolic paraboloid z = k x y over a square, corners at z = +-height",
       {{"size", 10, "side of the square (model units)"},
        {"height", 2, "height of the corners (model units, >= 0)"},
        {"resolution", 40, "squares per side (>= 1)", true}}},
      {"monkey-saddle",
       "monkey saddle z = k (x^3 - 3 x y^2) over a disk, |z| <= height",
       {{"radius", 5, "disk radius (model units)"},
        {"height", 1.5, "largest |z| on the rim (model units, >= 0)"},
        {"resolution", 24, "rings of vertices around the centre (>= 1)", true}}},
  };
  return kinds;
}

PolyMesh make_surface(std::string_view name, const SurfaceParameters& parameters) {
  const auto& kinds = surface_kinds();
  const auto kind = std::find_if(kinds.begin(), kinds.end(),
                                 [&](const SurfaceKind& k) { return k.name == name; });
  if (kind == kinds.end()) {
    std::string known;
    for (const auto& k : kinds) known += (known.empty() ? "" : ", ") + k.name;
    throw std::invalid_argument(fmt::format("unknown surface '{}' (known: {})", name, known));
  }
  std::string names;
  for (const auto& p : kind->parameters) names += (names.empty() ? "" : ", ") + p.name;
  for (const auto& [key, value] : parameters)
    if (std::none_of(kind->parameters.begin(), kind->parameters.end(),
                     [&](const SurfaceParameter& p) { return p.name == key; }))
      throw std::invalid_argument(
          fmt::format("surface '{}' has no parameter '{}' (its parameters: {})", name, key, names));
  auto get = [&](const std::string& key) {
    const auto p = std::find_if(kind->parameters.begin(), kind->parameters.end(),
                                [&](const SurfaceParameter& q) { return q.name == key; });
    const auto it = parameters.find(key);
    const double value = it == parameters.end() ? p->default_value : it->second;
    if (p->integer &&
        (!std::isfinite(value) || value != std::floor(value) || std::abs(value) > 1e9))
      throw std::invalid_argument(
          fmt::format("{}: {} must be an integer, got {}", name, key, value));
    return value;
  };
  auto integer = [&](const std::string& key) { return static_cast<int>(get(key)); };
  if (name == "dome") return dome_surface(get("radius"), get("cap-angle"), integer("resolution"));
  if (name == "disk") return disk_surface(get("radius"), integer("resolution"));
  if (name == "barrel-vault")
    return barrel_vault_surface(get("radius"), get("length"), integer("resolution"));
  if (name == "catenary-vault")
    return catenary_vault_surface(get("span"), get("rise"), get("depth"), integer("resolution"));
  if (name == "hypar") return hypar_surface(get("size"), get("height"), integer("resolution"));
  return monkey_saddle_surface(get("radius"), get("height"), integer("resolution"));
}

}  // namespace voussoir
