// Clipping exact polytopes by planes: the core of intersection and of construction from
// halfspaces.
//
// Written by hand: CGAL offers exact intersection only through Nef polyhedra and
// halfspace_intersection_3, both two to three orders of magnitude slower on the small
// polytopes of a shell (see benchmarks/polytope_bench.cpp). Every side-of-plane decision is
// exact (detail::side_of), so the face structure produced here is the true one; degenerate
// configurations (vertices on the plane, faces touching, shared edges) follow from the
// signs alone.
#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "voussoir/geometry/detail/clip.h"

// GCC 12 reports impossible memcpy sizes inside boost::container::small_vector copies here
// (a known false positive of -Wstringop-overread with inline-storage vectors).
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Wstringop-overread"
#endif

namespace voussoir::detail {

namespace {

[[noreturn]] void broken(const char* what) {
  throw std::logic_error(std::string("polytope kernel invariant violated: ") + what);
}

/// Faces owning each directed edge, for a solid.
struct EdgeOwners {
  struct Entry {
    int u, w, face;
  };
  SmallVector<Entry, 48> entries;
  explicit EdgeOwners(const PolytopeData& p) {
    for (int f = 0; f < static_cast<int>(p.faces.size()); ++f) {
      const auto& c = p.faces[f].cycle;
      for (std::size_t k = 0; k < c.size(); ++k)
        entries.push_back({c[k], c[(k + 1) % c.size()], f});
    }
  }
  int owner(int u, int w) const {
    for (const auto& e : entries)
      if (e.u == u && e.w == w) return e.face;
    broken("directed edge without owner face");
  }
};

using Ids = SmallVector<int, 16>;

void make_empty(PolytopeData& p) {
  p.dim = -1;
  p.vertices.clear();
  p.faces.clear();
  p.edge_planes.clear();
}

/// Keeps the given vertices (in the given order) as the only ones.
void keep_only(PolytopeData& p, const Ids& ids) {
  SmallVector<VertexRec, 24> v;
  for (int i : ids) v.push_back(std::move(p.vertices[i]));
  p.vertices = std::move(v);
}

void make_point(PolytopeData& p, int v) {
  keep_only(p, {v});
  p.dim = 0;
  p.faces.clear();
  p.edge_planes.clear();
}

void make_segment(PolytopeData& p, int a, int b, int plane1, int plane2) {
  keep_only(p, {a, b});
  p.dim = 1;
  p.faces.clear();
  p.edge_planes = {plane1, plane2};
}

/// Replaces p by the polygon with the given support plane, cycle and edge planes.
void make_polygon(PolytopeData& p, int support, const Ids& cycle, const Ids& edge_planes) {
  keep_only(p, cycle);
  FaceRec f{support, {}};
  for (int i = 0; i < static_cast<int>(cycle.size()); ++i) f.cycle.push_back(i);
  p.dim = 2;
  p.faces.clear();
  p.faces.push_back(std::move(f));
  p.edge_planes.assign(edge_planes.begin(), edge_planes.end());
}

using Signs = SmallVector<signed char, 32>;

/// Clips a solid by plane q, given the side of every vertex (some strictly outside).
void clip_solid(PolytopeData& p, int q, const Signs& s) {
  const int n = static_cast<int>(p.vertices.size());
  int neg = 0;
  for (int v = 0; v < n; ++v) neg += s[v] < 0;
  const EdgeOwners owners(p);
  if (neg == 0) {
    // The solid lies in the closed positive side: what is left is its face on q.
    Ids zeros;
    for (int v = 0; v < n; ++v)
      if (s[v] == 0) zeros.push_back(v);
    if (zeros.empty()) return make_empty(p);
    if (zeros.size() == 1) return make_point(p, zeros[0]);
    if (zeros.size() == 2) {
      const int f = owners.owner(zeros[0], zeros[1]);  // they must share an edge
      const int g = owners.owner(zeros[1], zeros[0]);
      return make_segment(p, zeros[0], zeros[1], p.faces[f].plane, p.faces[g].plane);
    }
    for (const auto& face : p.faces) {
      if (std::all_of(face.cycle.begin(), face.cycle.end(), [&](int v) { return s[v] == 0; })) {
        Ids edge_planes;
        const auto& c = face.cycle;
        for (std::size_t k = 0; k < c.size(); ++k)
          edge_planes.push_back(p.faces[owners.owner(c[(k + 1) % c.size()], c[k])].plane);
        const int support = face.plane;
        const Ids cycle(c.begin(), c.end());
        return make_polygon(p, support, cycle, edge_planes);
      }
    }
    broken("vertices on a supporting plane do not form a face");
  }

  // General case: the plane crosses the solid. Faces are clipped in place (keeping their
  // storage); their planes are read from a copy since faces move while compacting.
  SmallVector<int, 16> face_plane;
  for (const auto& f : p.faces) face_plane.push_back(f.plane);
  struct NewVertex {
    int a, b, id;
  };
  SmallVector<NewVertex, 16> created;
  auto crossing = [&](int u, int w, int f) {
    const int a = std::min(u, w), b = std::max(u, w);
    for (const auto& c : created)
      if (c.a == a && c.b == b) return c.id;
    const int g = owners.owner(w, u);
    const int id = static_cast<int>(p.vertices.size());
    p.vertices.push_back(plane_vertex(p, face_plane[f], face_plane[g], q));
    created.push_back({a, b, id});
    return id;
  };
  auto on_plane = [&](int v) { return v >= n || s[v] == 0; };

  SmallVector<std::pair<int, int>, 16> cap_edges;
  Cycle clipped;
  const int face_total = static_cast<int>(p.faces.size());
  int kept = 0;
  for (int f = 0; f < face_total; ++f) {
    const Cycle& c = p.faces[f].cycle;
    clipped.clear();
    for (std::size_t k = 0; k < c.size(); ++k) {
      const int u = c[k], w = c[(k + 1) % c.size()];
      if (s[u] <= 0) clipped.push_back(u);
      if (s[u] * s[w] < 0) clipped.push_back(crossing(u, w, f));
    }
    if (clipped.size() < 3) continue;  // the face lay on the positive side
    for (std::size_t k = 0; k < clipped.size(); ++k) {
      const int a = clipped[k], b = clipped[(k + 1) % clipped.size()];
      if (on_plane(a) && on_plane(b)) cap_edges.emplace_back(b, a);
    }
    p.faces[f].cycle.assign(clipped.begin(), clipped.end());
    if (kept != f) p.faces[kept] = std::move(p.faces[f]);
    ++kept;
  }
  p.faces.resize(static_cast<std::size_t>(kept));
  if (cap_edges.size() < 3) broken("cap polygon has fewer than three edges");
  FaceRec cap{q, {}};
  int v = cap_edges[0].first;
  for (std::size_t step = 0; step < cap_edges.size(); ++step) {
    cap.cycle.push_back(v);
    auto it = std::find_if(cap_edges.begin(), cap_edges.end(),
                           [&](const auto& e) { return e.first == v; });
    if (it == cap_edges.end()) broken("open cap polygon");
    v = it->second;
  }
  if (v != cap.cycle[0]) broken("cap polygon does not close");
  p.faces.push_back(std::move(cap));

  SmallVector<char, 32> keep(p.vertices.size(), 0);
  for (const auto& f : p.faces)
    for (int x : f.cycle) keep[x] = 1;
  compact_vertices(p, {keep.data(), keep.size()});
}

void clip_polygon(PolytopeData& p, int q, const Signs& sv) {
  const auto& c = p.faces[0].cycle;
  const int n = static_cast<int>(c.size());
  SmallVector<signed char, 16> s(static_cast<std::size_t>(n));  // by position in the cycle
  int neg = 0;
  for (int k = 0; k < n; ++k) {
    s[k] = sv[c[k]];
    neg += s[k] < 0;
  }
  const int support = p.faces[0].plane;
  if (neg == 0) {
    Ids zeros;
    for (int k = 0; k < n; ++k)
      if (s[k] == 0) zeros.push_back(k);
    if (zeros.empty()) return make_empty(p);
    if (zeros.size() == 1) return make_point(p, c[zeros[0]]);
    if (zeros.size() > 2) broken("polygon with three vertices on a line");
    // Two zeros: an edge of the polygon.
    int k = zeros[0];
    if ((k + 1) % n != zeros[1]) k = zeros[1];
    if ((k + 1) % n != (k == zeros[0] ? zeros[1] : zeros[0])) broken("zeros not adjacent");
    return make_segment(p, c[k], c[(k + 1) % n], support, p.edge_planes[k]);
  }
  Ids cycle, edges;
  const Ids old(c.begin(), c.end());
  for (int k = 0; k < n; ++k) {
    const int u = old[k];
    const int su = s[k], sw = s[(k + 1) % n];
    const int e = p.edge_planes[k];
    if (su <= 0 && sw <= 0) {
      cycle.push_back(u);
      edges.push_back(e);
    } else if (su <= 0 && sw > 0) {
      cycle.push_back(u);
      if (su < 0) {
        edges.push_back(e);
        cycle.push_back(static_cast<int>(p.vertices.size()));
        p.vertices.push_back(plane_vertex(p, support, e, q));
      }
      edges.push_back(q);
    } else if (su > 0 && sw < 0) {
      cycle.push_back(static_cast<int>(p.vertices.size()));
      p.vertices.push_back(plane_vertex(p, support, e, q));
      edges.push_back(e);
    }
  }
  if (cycle.size() < 3) broken("clipped polygon has fewer than three vertices");
  make_polygon(p, support, cycle, edges);
}

void clip_segment(PolytopeData& p, int q, const Signs& sv) {
  const int sa = sv[0], sb = sv[1];
  if (sa >= 0 && sb >= 0) {
    if (sa == 0) return make_point(p, 0);
    if (sb == 0) return make_point(p, 1);
    return make_empty(p);
  }
  const int out = sa > 0 ? 0 : 1;
  p.vertices[out] = plane_vertex(p, p.edge_planes[0], p.edge_planes[1], q);
}

}  // namespace

void compact_vertices(PolytopeData& p, std::span<const char> keep) {
  SmallVector<int, 32> remap(p.vertices.size(), -1);
  std::size_t kept = 0;
  for (std::size_t i = 0; i < p.vertices.size(); ++i) {
    if (!keep[i]) continue;
    remap[i] = static_cast<int>(kept);
    if (kept != i) p.vertices[kept] = std::move(p.vertices[i]);
    ++kept;
  }
  p.vertices.resize(kept);
  for (auto& f : p.faces)
    for (int& x : f.cycle) x = remap[x];
}

void clip(PolytopeData& p, const PlaneRec& plane) {
  if (p.dim < 0) return;
  Signs s(p.vertices.size());
  bool outside = false;
  for (std::size_t v = 0; v < p.vertices.size(); ++v) {
    s[v] = static_cast<signed char>(side_of(plane, p, p.vertices[v]));
    outside |= s[v] > 0;
  }
  if (!outside) return;  // the halfspace contains the polytope: nothing changes
  p.planes.push_back(plane);
  const int q = static_cast<int>(p.planes.size()) - 1;
  switch (p.dim) {
    case 3:
      return clip_solid(p, q, s);
    case 2:
      return clip_polygon(p, q, s);
    case 1:
      return clip_segment(p, q, s);
    default:
      return make_empty(p);  // a point strictly outside
  }
}

namespace {

/// A plane through vertex v perpendicular to coordinate axis k, bounding the side that does
/// not contain `other`... oriented so that `other` lies on the negative side.
PlaneRec axis_plane_through(const PolytopeData& poly, const VertexRec& v, int k) {
  Vec3 n{k == 0 ? 1.0 : 0.0, k == 1 ? 1.0 : 0.0, k == 2 ? 1.0 : 0.0};
  if (v.kind == VertexRec::Kind::kPoint) return coefficient_plane(n, -v.p[k]);
  // x_k = X_k / W  <=>  W x_k - X_k = 0 (W > 0).
  const ExactPoint& e = exact_point(poly, v);
  const mpz_class zero(0);
  return exact_coefficient_plane({k == 0 ? e.w : zero, k == 1 ? e.w : zero, k == 2 ? e.w : zero,
                                  -(k == 0 ? e.x : (k == 1 ? e.y : e.z))});
}

}  // namespace

std::vector<PlaneRec> halfspace_description(const PolytopeData& p) {
  std::vector<PlaneRec> out;
  switch (p.dim) {
    case 3:
      for (const auto& f : p.faces) out.push_back(p.planes[f.plane]);
      break;
    case 2: {
      const PlaneRec& support = p.planes[p.faces[0].plane];
      out.push_back(support);
      out.push_back(negated(support));
      const auto& c = p.faces[0].cycle;
      const std::size_t n = c.size();
      for (std::size_t k = 0; k < n; ++k) {
        const PlaneRec& e = p.planes[p.edge_planes[k]];
        const int s = side_of(e, p, p.vertices[c[(k + 2) % n]]);
        if (s == 0) broken("edge plane contains a third polygon vertex");
        out.push_back(s < 0 ? e : negated(e));
      }
      break;
    }
    case 1: {
      for (int l : p.edge_planes) {
        out.push_back(p.planes[l]);
        out.push_back(negated(p.planes[l]));
      }
      for (int end = 0; end < 2; ++end) {
        const VertexRec& a = p.vertices[end];
        const VertexRec& b = p.vertices[1 - end];
        const Vec3 d = b.p - a.p;
        std::array<int, 3> axes{0, 1, 2};
        std::sort(axes.begin(), axes.end(),
                  [&](int i, int j) { return std::fabs(d[i]) > std::fabs(d[j]); });
        bool done = false;
        for (int k : axes) {
          PlaneRec cap = axis_plane_through(p, a, k);
          const int s = side_of(cap, p, b);
          if (s == 0) continue;
          out.push_back(s < 0 ? cap : negated(cap));
          done = true;
          break;
        }
        if (!done) broken("segment endpoints coincide");
      }
      break;
    }
    case 0: {
      const VertexRec& v = p.vertices[0];
      if (v.kind == VertexRec::Kind::kPoint) {
        for (int k = 0; k < 3; ++k) {
          PlaneRec a = axis_plane_through(p, v, k);
          out.push_back(a);
          out.push_back(negated(a));
        }
      } else {
        for (int i : v.planes) {
          out.push_back(p.planes[i]);
          out.push_back(negated(p.planes[i]));
        }
      }
      break;
    }
    default:
      break;
  }
  return out;
}

PolytopeData box(double b) {
  PolytopeData p;
  p.dim = 3;
  for (int i = 0; i < 8; ++i)
    p.vertices.push_back(point_vertex({(i & 1) ? b : -b, (i & 2) ? b : -b, (i & 4) ? b : -b}));
  // Faces: for each axis and sign, the four corners in counter-clockwise order seen from
  // outside (checked by the orientation of their cross product).
  for (int axis = 0; axis < 3; ++axis) {
    for (int sgn = -1; sgn <= 1; sgn += 2) {
      Vec3 n{};
      if (axis == 0) n.x = sgn;
      if (axis == 1) n.y = sgn;
      if (axis == 2) n.z = sgn;
      p.planes.push_back(coefficient_plane(n, -b));
      const int bit = 1 << axis, o1 = 1 << ((axis + 1) % 3), o2 = 1 << ((axis + 2) % 3);
      const int base = sgn > 0 ? bit : 0;
      Cycle c{base, base | o1, base | o1 | o2, base | o2};
      const Vec3 e1 = p.vertices[c[1]].p - p.vertices[c[0]].p;
      const Vec3 e2 = p.vertices[c[2]].p - p.vertices[c[0]].p;
      if (dot(cross(e1, e2), n) < 0) std::reverse(c.begin(), c.end());
      p.faces.push_back({static_cast<int>(p.planes.size()) - 1, c});
    }
  }
  return p;
}

}  // namespace voussoir::detail
