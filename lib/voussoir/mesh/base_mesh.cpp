#include "voussoir/mesh/base_mesh.h"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <deque>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string>

#include "voussoir/geometry/dmath.h"
#include "voussoir/mesh/polygon.h"

namespace voussoir {

namespace {

/// A face whose doubled vector area is below this fraction of its squared perimeter is
/// degenerate (a square has 1/8, a sliver triangle of height 1e-6 × base still ~2.5e-7).
constexpr double kDegenerateAreaRatio = 1e-12;

std::string face_name(int f) { return "face " + std::to_string(f); }

/// Rejects faces with fewer than three vertices, an out-of-range vertex index or a vertex
/// used twice (the topology would not be meaningful for them).
void check_indices(const PolyMesh& mesh) {
  const int vertex_count = static_cast<int>(mesh.vertices.size());
  for (std::size_t f = 0; f < mesh.faces.size(); ++f) {
    const auto& face = mesh.faces[f];
    if (face.size() < 3)
      throw std::invalid_argument("base mesh: " + face_name(int(f)) + " has fewer than 3 vertices");
    for (std::size_t k = 0; k < face.size(); ++k) {
      if (face[k] < 0 || face[k] >= vertex_count)
        throw std::invalid_argument("base mesh: " + face_name(int(f)) + " uses vertex index " +
                                    std::to_string(face[k]) + ", out of range [0, " +
                                    std::to_string(vertex_count) + ")");
      for (std::size_t m = 0; m < k; ++m)
        if (face[m] == face[k])
          throw std::invalid_argument("base mesh: " + face_name(int(f)) + " uses vertex " +
                                      std::to_string(face[k]) + " twice");
    }
  }
}

/// Twice the vector area of a loop, summed about its vertex centroid for accuracy.
Vec3 centred_area2(const std::vector<Vec3>& p, Vec3 c) {
  Vec3 n{};
  for (std::size_t k = 0; k < p.size(); ++k) n += cross(p[k] - c, p[(k + 1) % p.size()] - c);
  return n;
}

/// Throws for a face of (near) zero area relative to its perimeter.
void check_area(const PolyMesh& mesh) {
  for (std::size_t f = 0; f < mesh.faces.size(); ++f) {
    const std::vector<Vec3> p = face_points(mesh, mesh.faces[f]);
    double perimeter = 0;
    for (std::size_t k = 0; k < p.size(); ++k) perimeter += norm(p[(k + 1) % p.size()] - p[k]);
    const double area2 = norm(centred_area2(p, vertex_centroid(p)));
    if (!(area2 > kDegenerateAreaRatio * perimeter * perimeter))
      throw std::invalid_argument("base mesh: " + face_name(int(f)) + " is degenerate (zero area)");
  }
}

/// Whether the two faces of an interior edge traverse it in the same direction (so that one
/// of them must be flipped for a consistent orientation).
bool same_direction(const PolyMesh& mesh, const MeshEdge& e) {
  return mesh.faces[e.face[1]][e.side[1]] == e.v[0];
}

/// Which faces to reverse: a breadth-first search over interior edges from the lowest-index
/// face of each connected component, which keeps its orientation. Throws for a component
/// that is not orientable.
std::vector<char> orientation_flips(const PolyMesh& mesh, const MeshTopology& topology) {
  const std::size_t n = mesh.faces.size();
  std::vector<char> flip(n, 0), seen(n, 0);
  std::deque<int> queue;
  for (std::size_t root = 0; root < n; ++root) {
    if (seen[root]) continue;
    seen[root] = 1;
    queue.push_back(static_cast<int>(root));
    while (!queue.empty()) {
      const int f = queue.front();
      queue.pop_front();
      for (int ei : topology.face_edges[f]) {
        const MeshEdge& e = topology.edges[ei];
        if (e.is_boundary()) continue;
        const int g = e.face[0] == f ? e.face[1] : e.face[0];
        const char want = static_cast<char>(flip[f] ^ (same_direction(mesh, e) ? 1 : 0));
        if (!seen[g]) {
          seen[g] = 1;
          flip[g] = want;
          queue.push_back(g);
        } else if (flip[g] != want) {
          throw std::invalid_argument(
              "base mesh is not orientable (Moebius-like component): " + face_name(g) +
              " conflicts with " + face_name(f) + " across the edge between vertices " +
              std::to_string(e.v[0]) + " and " + std::to_string(e.v[1]) + " (component of " +
              face_name(int(root)) + ")");
        }
      }
    }
  }
  return flip;
}

/// Reverses a face's cycle keeping its first vertex: (v0, v1, ..., vL-1) → (v0, vL-1, ..., v1).
void reverse_face(std::vector<int>& face) { std::reverse(face.begin() + 1, face.end()); }

/// The component of v perpendicular to the unit vector n.
Vec3 reject(Vec3 v, Vec3 n) { return v - dot(v, n) * n; }

/// Unit vector in the plane of a face (normal n, centroid c), perpendicular to the edge
/// direction d along which the face traverses the edge, pointing into the face: the face is
/// counter-clockwise about n, so its interior lies to the left of d, i.e. along n × d. (For a
/// convex face this is also the side of its centroid; for a non-convex face the centroid may
/// lie beyond the edge, whereas n × d is always locally inward.) If n is (nearly) parallel
/// to d, which only a wildly non-planar face can produce, the centroid offset from the edge
/// midpoint m, made perpendicular to d, stands in.
Vec3 inward(Vec3 n, Vec3 d, Vec3 c, Vec3 m) {
  const Vec3 u = cross(n, d);
  const double len = norm(u);
  if (len > 1e-9) return u / len;
  const Vec3 w = reject(c - m, d);
  const double wl = norm(w);
  return wl > 0 ? w / wl : Vec3{std::numeric_limits<double>::quiet_NaN(), 0, 0};
}

}  // namespace

/// Steps: validate indices → topology of the input (non-manifold edges throw there) →
/// degenerate faces → orientation flips (BFS) → reoriented mesh and its topology →
/// per-face plane, planarity, convexity → per-edge length and dihedral angle.
///
/// Dihedral angle: with d the unit direction in which face i = edge.face[0] traverses the
/// edge (face j traverses it along -d after reorientation), u_i = n_i × d and
/// u_j = n_j × (-d) point into the faces, and
///   alpha = atan2(d · (u_j × u_i), u_i · u_j)  mapped to [0°, 360°).
/// This is the angle from u_i to u_j measured in the plane perpendicular to the edge, rotating
/// through the side of -n (the bottom side): u_i is turned toward -n_i by the rotation of
/// -90° about d. Swapping the roles of i and j replaces d by -d and u_j × u_i by u_i × u_j, so
/// both factors change sign and alpha is unchanged (exactly, in floating point too). The
/// formula is continuous through 180° (coplanar faces); it agrees with
/// "acos(u_i · u_j) if (u_i + u_j) · (n_i + n_j) < 0, else 360° − acos(u_i · u_j)" wherever
/// that test is decisive.
BaseMesh analyze_base_mesh(const PolyMesh& input) {
  check_indices(input);
  const MeshTopology input_topology = build_topology(input);
  check_area(input);
  const std::vector<char> flip = orientation_flips(input, input_topology);

  BaseMesh b;
  b.mesh = input;
  for (std::size_t f = 0; f < flip.size(); ++f)
    if (flip[f]) {
      reverse_face(b.mesh.faces[f]);
      ++b.flipped_faces;
    }
  b.topology = build_topology(b.mesh);

  const std::size_t face_count = b.mesh.faces.size();
  b.normal.resize(face_count);
  b.centroid.resize(face_count);
  b.planarity.resize(face_count);
  b.convexity.resize(face_count);
  for (std::size_t f = 0; f < face_count; ++f) {
    const std::vector<Vec3> p = face_points(b.mesh, b.mesh.faces[f]);
    const FittedPlane fit = best_fit_plane(p);
    const Vec3 c = fit.point, n = fit.normal;
    b.centroid[f] = c;
    b.normal[f] = n;

    double deviation = 0;
    for (const Vec3& q : p) deviation = std::max(deviation, std::fabs(dot(q - c, n)));
    b.planarity[f] = deviation;

    double convexity = std::numeric_limits<double>::infinity();
    const std::size_t L = p.size();
    for (std::size_t k = 0; k < L; ++k) {
      const Vec3 e_in = reject(p[k] - p[(k + L - 1) % L], n);
      const Vec3 e_out = reject(p[(k + 1) % L] - p[k], n);
      const double lengths = norm(e_in) * norm(e_out);
      const double s = lengths > 0 ? dot(cross(e_in, e_out), n) / lengths : 0.0;
      convexity = std::min(convexity, s);
    }
    b.convexity[f] = convexity;

    if (b.least_planar_face < 0 || deviation > b.planarity[b.least_planar_face])
      b.least_planar_face = static_cast<int>(f);
    if (b.least_convex_face < 0 || convexity < b.convexity[b.least_convex_face])
      b.least_convex_face = static_cast<int>(f);
  }

  const std::size_t edge_count = b.topology.edges.size();
  b.edge_length.resize(edge_count);
  b.dihedral_deg.assign(edge_count, std::numeric_limits<double>::quiet_NaN());
  double total_length = 0;
  for (std::size_t ei = 0; ei < edge_count; ++ei) {
    const MeshEdge& e = b.topology.edges[ei];
    const Vec3 a = b.mesh.vertices[e.v[0]], z = b.mesh.vertices[e.v[1]];
    const Vec3 along = z - a;
    const double length = norm(along);
    b.edge_length[ei] = length;
    total_length += length;
    if (e.is_boundary()) continue;

    const int i = e.face[0], j = e.face[1];
    const Vec3 d = along / length;  // face i traverses the edge along d, face j along -d
    const Vec3 m = 0.5 * (a + z);
    const Vec3 u_i = inward(b.normal[i], d, b.centroid[i], m);
    const Vec3 u_j = inward(b.normal[j], -d, b.centroid[j], m);
    const double x = dot(u_i, u_j);
    const double y = dot(d, cross(u_j, u_i));
    double alpha = dmath::atan2(y, x) * (180.0 / std::numbers::pi);
    if (alpha < 0) alpha += 360.0;
    b.dihedral_deg[ei] = alpha + 0.0;  // no negative zero
  }
  b.mean_edge_length = edge_count > 0 ? total_length / static_cast<double>(edge_count) : 0.0;
  return b;
}

std::vector<double> fan_diagonals(const PolyMesh& mesh, int f, int start) {
  if (f < 0 || f >= static_cast<int>(mesh.faces.size()))
    throw std::out_of_range("fan_diagonals: face " + std::to_string(f) + " out of range");
  const auto& face = mesh.faces[f];
  const int L = static_cast<int>(face.size());
  std::vector<double> lengths;
  if (L < 4) return lengths;
  const int s = ((start % L) + L) % L;
  const Vec3 origin = mesh.vertices.at(face[s]);
  lengths.reserve(L - 3);
  for (int k = 2; k <= L - 2; ++k)
    lengths.push_back(norm(mesh.vertices.at(face[(s + k) % L]) - origin));
  return lengths;
}

}  // namespace voussoir
