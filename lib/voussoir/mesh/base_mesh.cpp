#include "voussoir/mesh/base_mesh.h"

#include <fmt/format.h>

#include <algorithm>
#include <array>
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

/// "face N", counted from 1 as in an OBJ file.
std::string face_name(int f) { return "face " + std::to_string(f + 1); }

/// Rejects faces with fewer than three vertices, an out-of-range vertex index or a vertex
/// used twice (the topology would not be meaningful for them).
void check_indices(const PolyMesh& mesh) {
  const int vertex_count = static_cast<int>(mesh.vertices.size());
  for (std::size_t f = 0; f < mesh.faces.size(); ++f) {
    const auto& face = mesh.faces[f];
    if (face.size() < 3)
      throw BaseMeshError(int(f), "base mesh: " + face_name(int(f)) + " has fewer than 3 vertices");
    for (std::size_t k = 0; k < face.size(); ++k) {
      if (face[k] < 0 || face[k] >= vertex_count)
        throw BaseMeshError(int(f), "base mesh: " + face_name(int(f)) + " uses vertex index " +
                                        std::to_string(face[k]) + ", out of range [0, " +
                                        std::to_string(vertex_count) + ")");
      for (std::size_t m = 0; m < k; ++m)
        if (face[m] == face[k])
          throw BaseMeshError(int(f), "base mesh: " + face_name(int(f)) + " uses vertex " +
                                          std::to_string(face[k] + 1) + " twice");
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
      throw BaseMeshError(int(f), "base mesh: " + face_name(int(f)) +
                                      " is degenerate (zero area: its vertices are on one line); "
                                      "remove it or move its vertices apart");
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
          throw BaseMeshError(
              g, "base mesh is not orientable (Moebius-like component): " + face_name(g) +
                     " conflicts with " + face_name(f) + " across the edge between vertices " +
                     std::to_string(e.v[0] + 1) + " and " + std::to_string(e.v[1] + 1) +
                     " (component of " + face_name(int(root)) +
                     "); a shell needs a consistent inside and outside: cut the strip open");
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

namespace {

/// Adjacent faces whose dihedral angle is within this of 0° or 360° are folded onto each other.
constexpr double kFoldDeg = 1.0;
/// Two faces are in one plane when their normals are within this angle of parallel (or
/// opposite) and every vertex of each lies within kPlaneDistance mean edge lengths of the
/// other's plane.
constexpr double kCoplanarDeg = 1.0;
constexpr double kPlaneDistance = 1e-3;
/// Coplanar faces overlap when they share more than this fraction of the smaller one's area.
constexpr double kOverlapFraction = 1e-6;

struct P2 {
  double x, y;
};

/// Twice the signed area of the triangle (a, b, c): positive when counter-clockwise.
double cross2(P2 a, P2 b, P2 c) { return (b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x); }

/// Area of a convex polygon given counter-clockwise.
double convex_area(const std::vector<P2>& p) {
  double a = 0;
  for (std::size_t k = 2; k < p.size(); ++k) a += cross2(p[0], p[k - 1], p[k]);
  return 0.5 * a;
}

/// The part of the convex polygon `p` on the left of the directed line (a, b).
std::vector<P2> clip_left(const std::vector<P2>& p, P2 a, P2 b) {
  std::vector<P2> out;
  for (std::size_t k = 0; k < p.size(); ++k) {
    const P2 u = p[k], w = p[(k + 1) % p.size()];
    const double su = cross2(a, b, u), sw = cross2(a, b, w);
    if (su >= 0) out.push_back(u);
    if ((su < 0) != (sw < 0)) {
      const double t = su / (su - sw);
      out.push_back({u.x + t * (w.x - u.x), u.y + t * (w.y - u.y)});
    }
  }
  return out;
}

/// Area of the intersection of two counter-clockwise triangles.
double triangle_overlap(const std::array<P2, 3>& s, const std::array<P2, 3>& t) {
  std::vector<P2> p(s.begin(), s.end());
  for (int k = 0; k < 3 && p.size() >= 3; ++k) p = clip_left(p, t[k], t[(k + 1) % 3]);
  return p.size() >= 3 ? convex_area(p) : 0.0;
}

/// The fan triangles of a polygon from its first vertex, each counter-clockwise, with the
/// sign of its orientation: their signed sum is the polygon's indicator function, convex or
/// not.
std::vector<std::pair<std::array<P2, 3>, double>> signed_fan(const std::vector<P2>& p) {
  std::vector<std::pair<std::array<P2, 3>, double>> fan;
  for (std::size_t k = 2; k < p.size(); ++k) {
    const double turn = cross2(p[0], p[k - 1], p[k]);
    if (turn > 0) fan.push_back({{p[0], p[k - 1], p[k]}, 1.0});
    if (turn < 0) fan.push_back({{p[0], p[k], p[k - 1]}, -1.0});
  }
  return fan;
}

/// Area of the intersection of two simple polygons in the plane.
double polygon_overlap(const std::vector<P2>& p, const std::vector<P2>& q) {
  double area = 0;
  for (const auto& [s, sign_s] : signed_fan(p))
    for (const auto& [t, sign_t] : signed_fan(q)) area += sign_s * sign_t * triangle_overlap(s, t);
  return area;
}

/// The face's vertices in the 2-D frame (origin c, axes u and v) of a plane.
std::vector<P2> in_plane(const BaseMesh& b, int f, Vec3 c, Vec3 u, Vec3 v) {
  std::vector<P2> out;
  for (int k : b.mesh.faces[f]) {
    const Vec3 d = b.mesh.vertices[k] - c;
    out.push_back({dot(d, u), dot(d, v)});
  }
  return out;
}

/// Whether every vertex of face g lies within `tol` of face f's plane.
bool on_plane_of(const BaseMesh& b, int f, int g, double tol) {
  for (int k : b.mesh.faces[g])
    if (!(std::fabs(dot(b.mesh.vertices[k] - b.centroid[f], b.normal[f])) <= tol)) return false;
  return true;
}

/// The area that faces f and g share, when they lie in one plane; 0 otherwise.
double coplanar_overlap(const BaseMesh& b, int f, int g) {
  const Vec3 n = b.normal[f];
  const double tol = kPlaneDistance * b.mean_edge_length;
  if (!(std::fabs(dot(n, b.normal[g])) >= dmath::sincos_deg(kCoplanarDeg).cos) ||
      !on_plane_of(b, f, g, tol) || !on_plane_of(b, g, f, tol))
    return 0.0;
  const Vec3 helper = std::fabs(n.x) < 0.9 ? Vec3{1, 0, 0} : Vec3{0, 1, 0};
  const Vec3 u = normalized(cross(n, helper)), v = cross(n, u);
  const Vec3 c = b.centroid[f];
  return polygon_overlap(in_plane(b, f, c, u, v), in_plane(b, g, c, u, v));
}

/// Throws for an interior edge whose faces are folded back onto each other.
void check_no_folds(const BaseMesh& b) {
  for (std::size_t e = 0; e < b.topology.edges.size(); ++e) {
    const double alpha = b.dihedral_deg[e];
    if (!(alpha < kFoldDeg || alpha > 360 - kFoldDeg)) continue;  // NaN: a boundary edge
    const MeshEdge& edge = b.topology.edges[e];
    throw BaseMeshError(
        edge.face[1],
        "base mesh: " + face_name(edge.face[0]) + " and " + face_name(edge.face[1]) +
            " are folded back onto each other across the edge between vertices " +
            std::to_string(edge.v[0] + 1) + " and " + std::to_string(edge.v[1] + 1) +
            fmt::format(" (dihedral angle {:.3g}°, 180° is flat): the base mesh overlaps "
                        "itself; unfold or remove one of them",
                        alpha));
  }
}

/// The faces in order of their lowest x, with their bounding boxes, for a sweep.
struct FaceBoxes {
  std::vector<std::pair<Vec3, Vec3>> box;
  std::vector<int> by_x;
};

FaceBoxes face_boxes(const BaseMesh& b) {
  FaceBoxes out;
  for (std::size_t f = 0; f < b.mesh.faces.size(); ++f)
    out.box.push_back(bounding_box(face_points(b.mesh, b.mesh.faces[f])));
  out.by_x.resize(out.box.size());
  for (std::size_t f = 0; f < out.by_x.size(); ++f) out.by_x[f] = static_cast<int>(f);
  std::sort(out.by_x.begin(), out.by_x.end(),
            [&](int f, int g) { return out.box[f].first.x < out.box[g].first.x; });
  return out;
}

/// Whether two boxes overlap in y and z, each widened by `slack`.
bool boxes_meet_yz(const std::pair<Vec3, Vec3>& a, const std::pair<Vec3, Vec3>& c, double slack) {
  return a.first.y <= c.second.y + slack && c.first.y <= a.second.y + slack &&
         a.first.z <= c.second.z + slack && c.first.z <= a.second.z + slack;
}

/// Throws for two faces in one plane that overlap (a sweep over the faces' boxes along x).
void check_no_coplanar_overlaps(const BaseMesh& b) {
  const FaceBoxes boxes = face_boxes(b);
  const double slack = kPlaneDistance * b.mean_edge_length;
  for (std::size_t i = 0; i < boxes.by_x.size(); ++i) {
    const int f = boxes.by_x[i];
    for (std::size_t k = i + 1; k < boxes.by_x.size(); ++k) {
      const int g = boxes.by_x[k];
      if (boxes.box[g].first.x > boxes.box[f].second.x + slack) break;
      if (!boxes_meet_yz(boxes.box[f], boxes.box[g], slack)) continue;
      const double shared = coplanar_overlap(b, f, g);
      const double smaller =
          0.5 * std::min(norm(vector_area2(face_points(b.mesh, b.mesh.faces[f]))),
                         norm(vector_area2(face_points(b.mesh, b.mesh.faces[g]))));
      if (!(shared > kOverlapFraction * smaller)) continue;
      const int first = std::min(f, g), second = std::max(f, g);
      throw BaseMeshError(second, "base mesh: " + face_name(first) + " and " + face_name(second) +
                                      " lie in one plane and overlap (by " +
                                      fmt::format("{:.3g}", shared / smaller) +
                                      " of the smaller one's area): the base mesh overlaps "
                                      "itself; faces may only meet along their edges");
    }
  }
}

}  // namespace

void check_faces_do_not_overlap(const BaseMesh& b) {
  check_no_folds(b);
  check_no_coplanar_overlaps(b);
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
