// Helpers shared by several test files: temporary directories, reading files, and small
// hand-built shell structures (boxes over the two-square and grid base meshes).
#pragma once

#include <unistd.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <system_error>
#include <utility>
#include <vector>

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

}  // namespace voussoir::testing
