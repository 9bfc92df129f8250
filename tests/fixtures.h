// Helpers shared by several test files: temporary directories, reading files, and small
// hand-built shell structures (boxes over the two-square and grid base meshes).
#pragma once

#include <unistd.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <sstream>
#include <stdexcept>
#include <string>
#include <system_error>
#include <utility>
#include <vector>

#include "voussoir/geometry/dmath.h"
#include "voussoir/geometry/vec3.h"
#include "voussoir/mesh/poly_mesh.h"

namespace voussoir::testing {

// --- files ----------------------------------------------------------------------------------

/// A unique, empty directory under the system temp directory, removed on destruction.
class TempDir {
 public:
  /// Creates `<temp>/<prefix>_<pid>_<clock>_<counter>`; the prefix names the test file.
  explicit TempDir(const std::string& prefix) {
    static std::atomic<unsigned> counter{0};
    const auto stamp = std::chrono::steady_clock::now().time_since_epoch().count();
    path_ = std::filesystem::temp_directory_path() /
            (prefix + "_" + std::to_string(::getpid()) + "_" + std::to_string(stamp) + "_" +
             std::to_string(counter++));
    std::filesystem::create_directories(path_);
  }
  /// Removes the directory and everything in it (errors are ignored).
  ~TempDir() {
    std::error_code ignored;
    std::filesystem::remove_all(path_, ignored);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;

  /// The directory.
  const std::filesystem::path& path() const { return path_; }
  /// The entry `name` in the directory.
  std::filesystem::path operator/(const std::string& name) const { return path_ / name; }

 private:
  std::filesystem::path path_;
};

/// The whole content of the file at `path`, read as binary (empty if it cannot be read).
inline std::string read_text(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream out;
  out << in.rdbuf();
  return out.str();
}

// --- building structures by hand ----------------------------------------------------------

/// Corner i of the box [lo, hi]: bit 0 selects x, bit 1 y, bit 2 z.
inline std::array<Vec3, 8> box_corners(Vec3 lo, Vec3 hi) {
  std::array<Vec3, 8> p;
  for (int i = 0; i < 8; ++i)
    p[i] = {(i & 1) ? hi.x : lo.x, (i & 2) ? hi.y : lo.y, (i & 4) ? hi.z : lo.z};
  return p;
}

/// The six quads of a box over box_corners, outward (counter-clockwise seen from outside):
/// -z, +z, -y, +y, -x, +x.
inline constexpr std::array<std::array<int, 4>, 6> kBoxFaces = {
    {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}}};

/// Appends a hexahedral element with the box's face structure (kBoxFaces) over `corners`.
/// Bit f of `inward` reverses face f (elements in files need not be consistently
/// oriented); faces listed in `skip` are left out.
inline void add_hexahedron(PolyMesh& m, const std::array<Vec3, 8>& corners, unsigned inward = 0,
                           const std::vector<int>& skip = {}) {
  const int base = static_cast<int>(m.vertices.size());
  for (const Vec3& p : corners) m.vertices.push_back(p);
  for (int f = 0; f < 6; ++f) {
    if (std::find(skip.begin(), skip.end(), f) != skip.end()) continue;
    std::vector<int> face;
    for (int v : kBoxFaces[f]) face.push_back(base + v);
    if (inward & (1u << f)) std::reverse(face.begin(), face.end());
    m.faces.push_back(std::move(face));
  }
}

/// Appends the box [lo, hi] as a hexahedral element; bit f of `inward` reverses face f.
inline void add_box(PolyMesh& m, Vec3 lo, Vec3 hi, unsigned inward = 0) {
  add_hexahedron(m, box_corners(lo, hi), inward);
}

/// Two unit squares at z = 0.5 sharing the edge x = 1.
inline PolyMesh two_squares() {
  PolyMesh b;
  b.vertices = {{0, 0, .5}, {1, 0, .5}, {1, 1, .5}, {0, 1, .5}, {2, 0, .5}, {2, 1, .5}};
  b.faces = {{0, 1, 2, 3}, {1, 4, 5, 2}};
  return b;
}

/// An n x n grid of unit squares at z = 0.5; face j * n + i is [i, i+1] x [j, j+1].
inline PolyMesh grid(int n) {
  PolyMesh b;
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i) b.vertices.push_back({double(i), double(j), .5});
  auto v = [n](int i, int j) { return j * (n + 1) + i; };
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i)
      b.faces.push_back({v(i, j), v(i + 1, j), v(i + 1, j + 1), v(i, j + 1)});
  return b;
}

// --- procedural base meshes ---------------------------------------------------------------

/// Builds a polygon mesh from faces given as point loops; points closer than `tolerance` are
/// one vertex (the first position given is kept, so shared vertices are exactly shared).
class MeshBuilder {
 public:
  explicit MeshBuilder(double tolerance = 1e-7) : tolerance_(tolerance) {}
  /// The index of the vertex at p (added if there is none within the tolerance).
  int vertex(Vec3 p) {
    for (std::size_t i = 0; i < mesh_.vertices.size(); ++i)
      if (norm(mesh_.vertices[i] - p) <= tolerance_) return static_cast<int>(i);
    mesh_.vertices.push_back(p);
    return static_cast<int>(mesh_.vertices.size()) - 1;
  }
  /// Appends the face with these corners, in this order.
  void add_face(const std::vector<Vec3>& loop) {
    std::vector<int> face;
    for (const Vec3& p : loop) face.push_back(vertex(p));
    mesh_.faces.push_back(std::move(face));
  }
  const PolyMesh& mesh() const { return mesh_; }

 private:
  double tolerance_;
  PolyMesh mesh_;
};

/// The regular polygon with `sides` corners around `centre` in the plane z = 0, counter-
/// clockwise about +z, corner k at angle first_deg + k * 360° / sides, circumradius r.
inline std::vector<Vec3> regular_polygon(Vec3 centre, int sides, double r, double first_deg) {
  std::vector<Vec3> p;
  for (int k = 0; k < sides; ++k) {
    const double a = (first_deg + 360.0 * k / sides) * std::numbers::pi / 180;
    p.push_back(centre + Vec3{r * dmath::cos(a), r * dmath::sin(a), 0});
  }
  return p;
}

/// Whether two meshes have the same faces and bit-identical vertices.
inline bool same_mesh(const PolyMesh& a, const PolyMesh& b) {
  if (a.faces != b.faces || a.vertices.size() != b.vertices.size()) return false;
  for (std::size_t v = 0; v < a.vertices.size(); ++v)
    if (a.vertices[v].x != b.vertices[v].x || a.vertices[v].y != b.vertices[v].y ||
        a.vertices[v].z != b.vertices[v].z)
      return false;
  return true;
}

/// An nx x ny grid of w x h rectangles in the plane z = 0, counter-clockwise about +z; face
/// j * nx + i is [i w, (i+1) w] x [j h, (j+1) h], its vertex 0 at the lower left.
inline PolyMesh rect_grid(int nx, int ny, double w = 1, double h = 1) {
  PolyMesh b;
  for (int j = 0; j <= ny; ++j)
    for (int i = 0; i <= nx; ++i) b.vertices.push_back({i * w, j * h, 0});
  auto v = [nx](int i, int j) { return j * (nx + 1) + i; };
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i)
      b.faces.push_back({v(i, j), v(i + 1, j), v(i + 1, j + 1), v(i, j + 1)});
  return b;
}

/// A patch of the 4.8.8 tiling with edge length a: n x n regular octagons (faces 0 .. n²-1,
/// row by row) then the (n-1)² squares between them.
inline PolyMesh tiling_4_8_8(int n, double a = 1) {
  const double s = a * (1 + std::numbers::sqrt2);  // centre spacing of the octagons
  const double r8 = a / (2 * dmath::sin(std::numbers::pi / 8));
  MeshBuilder b;
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) b.add_face(regular_polygon({i * s, j * s, 0}, 8, r8, 22.5));
  for (int j = 0; j + 1 < n; ++j)
    for (int i = 0; i + 1 < n; ++i)
      b.add_face(
          regular_polygon({(i + 0.5) * s, (j + 0.5) * s, 0}, 4, a / std::numbers::sqrt2, -90));
  return b.mesh();
}

/// A patch of the 3.12.12 tiling with edge length a: n x n regular dodecagons on a rhombic
/// piece of a triangular lattice (faces 0 .. n²-1), then the triangles between every three
/// mutually adjacent dodecagons.
inline PolyMesh tiling_3_12_12(int n, double a = 1) {
  const double t = dmath::tan(std::numbers::pi / 12), r = a / (2 * t);  // inradius
  const double rc = a / (2 * dmath::sin(std::numbers::pi / 12));        // circumradius
  const Vec3 e1{2 * r, 0, 0}, e2{r, std::sqrt(3.0) * r, 0};
  auto centre = [&](int i, int j) { return double(i) * e1 + double(j) * e2; };
  MeshBuilder b;
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) b.add_face(regular_polygon(centre(i, j), 12, rc, 15));
  auto hole = [&](Vec3 g) {
    std::vector<Vec3> corners;
    for (const Vec3& p : b.mesh().vertices)
      if (norm(p - g) < 0.8 * a) corners.push_back(p);
    std::sort(corners.begin(), corners.end(), [&](Vec3 p, Vec3 q) {
      return dmath::atan2(p.y - g.y, p.x - g.x) < dmath::atan2(q.y - g.y, q.x - g.x);
    });
    b.add_face(corners);
  };
  for (int j = 0; j + 1 < n; ++j)
    for (int i = 0; i + 1 < n; ++i) {
      hole((centre(i, j) + centre(i + 1, j) + centre(i, j + 1)) / 3.0);
      hole((centre(i + 1, j) + centre(i, j + 1) + centre(i + 1, j + 1)) / 3.0);
    }
  return b.mesh();
}

/// A patch of regular hexagons (edge length a): n x n hexagons on a rhombic piece of the
/// honeycomb.
inline PolyMesh honeycomb(int n, double a = 1) {
  const Vec3 e1{std::sqrt(3.0) * a, 0, 0}, e2{std::sqrt(3.0) / 2 * a, 1.5 * a, 0};
  MeshBuilder b;
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i)
      b.add_face(regular_polygon(double(i) * e1 + double(j) * e2, 6, a, 30));
  return b.mesh();
}

/// A flat fan of convex polygons around the origin: sector k spans the angle
/// [k, k+1] * 360° / sizes.size() and is the polygon (origin, sizes[k] - 1 points on the
/// circle of radius r), so sizes[k] = 3 is a triangle, 4 a quad, and so on (each sector must
/// span less than 180°). Faces counter-clockwise about +z, vertex 0 at the origin.
inline PolyMesh polygon_fan(const std::vector<int>& sizes, double r = 1) {
  const int n = static_cast<int>(sizes.size());
  MeshBuilder b;
  for (int k = 0; k < n; ++k) {
    std::vector<Vec3> loop{{0, 0, 0}};
    const int m = sizes[k] - 2;  // arcs of the sector
    for (int i = 0; i <= m; ++i) {
      const double a = 2 * std::numbers::pi * (k + double(i) / m) / n;
      loop.push_back({r * dmath::cos(a), r * dmath::sin(a), 0});
    }
    b.add_face(loop);
  }
  return b.mesh();
}

/// A column of unit rhombi stacked along +y: rhombus j has the corners q, q + (1,0,0),
/// q + (1,0,0) + d, q + d with d = (cos a_j, sin a_j, 0), a_j = angles_deg[j], and
/// q the top-left corner of the rhombus below (its acute angle a_j at vertex 0).
inline PolyMesh rhombus_column(const std::vector<double>& angles_deg) {
  MeshBuilder b;
  Vec3 q{0, 0, 0};
  for (double a : angles_deg) {
    const double t = a * std::numbers::pi / 180;
    const Vec3 d{dmath::cos(t), dmath::sin(t), 0}, x{1, 0, 0};
    b.add_face({q, q + x, q + x + d, q + d});
    q = q + d;
  }
  return b.mesh();
}

/// An nu x nv grid of planar quads on the cylinder of radius r about the y axis: vertex
/// (i, j) at (r sin φ_i, j h, r cos φ_i), φ_i = (i / nu - 1/2) * span_deg. Normals point away
/// from the axis (it bends toward -N: dihedral angles below 180°).
inline PolyMesh cylinder_grid(int nu, int nv, double r, double span_deg, double h = 1) {
  PolyMesh b;
  for (int j = 0; j <= nv; ++j)
    for (int i = 0; i <= nu; ++i) {
      const double phi = (double(i) / nu - 0.5) * span_deg * std::numbers::pi / 180;
      b.vertices.push_back({r * dmath::sin(phi), j * h, r * dmath::cos(phi)});
    }
  auto v = [nu](int i, int j) { return j * (nu + 1) + i; };
  for (int j = 0; j < nv; ++j)
    for (int i = 0; i < nu; ++i)
      b.faces.push_back({v(i, j), v(i + 1, j), v(i + 1, j + 1), v(i, j + 1)});
  return b;
}

/// An n x n grid of planar quads on the translation surface z = -(kx x² + ky y²) / 2 over
/// [-n/2, n/2]² (step 1), counter-clockwise about +z: a dome for kx = ky > 0, a saddle for
/// kx = -ky. (Quads of a translation surface z = f(x) + g(y) are planar.)
inline PolyMesh translation_surface(int n, double kx, double ky) {
  PolyMesh b;
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i) {
      const double x = i - n / 2.0, y = j - n / 2.0;
      b.vertices.push_back({x, y, -(kx * x * x + ky * y * y) / 2});
    }
  auto v = [n](int i, int j) { return j * (n + 1) + i; };
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i)
      b.faces.push_back({v(i, j), v(i + 1, j), v(i + 1, j + 1), v(i, j + 1)});
  return b;
}

/// A latitude-longitude cap of the sphere of radius r about the +z pole, down to the polar
/// angle cap_deg: `segments` triangles at the pole (faces 0 .. segments-1), then rings - 1
/// rings of `segments` planar isosceles trapezoids, ring by ring outward. Normals outward.
inline PolyMesh sphere_cap(int rings, int segments, double r, double cap_deg) {
  PolyMesh b;
  b.vertices.push_back({0, 0, r});
  for (int i = 1; i <= rings; ++i) {
    const double theta = cap_deg * i / rings * std::numbers::pi / 180;
    for (int j = 0; j < segments; ++j) {
      const double phi = 2 * std::numbers::pi * j / segments;
      b.vertices.push_back({r * dmath::sin(theta) * dmath::cos(phi),
                            r * dmath::sin(theta) * dmath::sin(phi), r * dmath::cos(theta)});
    }
  }
  auto v = [segments](int i, int j) { return 1 + (i - 1) * segments + (j % segments); };
  for (int j = 0; j < segments; ++j) b.faces.push_back({0, v(1, j), v(1, j + 1)});
  for (int i = 2; i <= rings; ++i)
    for (int j = 0; j < segments; ++j)
      b.faces.push_back({v(i - 1, j), v(i, j), v(i, j + 1), v(i - 1, j + 1)});
  return b;
}

/// A strip of unit squares folded along lines parallel to y: the profile in the xz plane
/// starts along +x and turns by turns_deg[k] (positive = upward, toward the normal) after
/// square k, so the dihedral angle of fold k is 180° + turns_deg[k]. Width `width` along y;
/// `lengths` (optional) gives each face's length along the profile instead of 1.
inline PolyMesh folded_strip(const std::vector<double>& turns_deg, double width = 1,
                             const std::vector<double>& lengths = {}) {
  PolyMesh b;
  Vec3 p{0, 0, 0};
  double psi = 0;
  std::vector<Vec3> profile{p};
  for (std::size_t k = 0; k <= turns_deg.size(); ++k) {
    const double l = k < lengths.size() ? lengths[k] : 1;
    p = p + l * Vec3{dmath::cos(psi), 0, dmath::sin(psi)};
    profile.push_back(p);
    if (k < turns_deg.size()) psi += turns_deg[k] * std::numbers::pi / 180;
  }
  for (const Vec3& q : profile) {
    b.vertices.push_back(q);
    b.vertices.push_back(q + Vec3{0, width, 0});
  }
  for (int k = 0; k + 1 < static_cast<int>(profile.size()); ++k)
    b.faces.push_back({2 * k, 2 * k + 2, 2 * k + 3, 2 * k + 1});
  return b;
}

/// The mesh with the vertex list of face f rotated to start at its vertex (f * 5 + 3) % L —
/// the same polygons, different first vertices.
inline PolyMesh rotate_face_starts(PolyMesh m) {
  for (std::size_t f = 0; f < m.faces.size(); ++f) {
    auto& face = m.faces[f];
    std::rotate(face.begin(), face.begin() + (f * 5 + 3) % face.size(), face.end());
  }
  return m;
}

/// The message of the std::invalid_argument that `f` throws ("" if none).
template <class F>
std::string error_of(F f) {
  try {
    f();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

}  // namespace voussoir::testing
