// ConvexPolytope: intersection, construction from halfspaces, membership and volume.
#include "voussoir/geometry/convex_polytope.h"

#include <cmath>
#include <stdexcept>
#include <type_traits>

#include "voussoir/geometry/detail/approx_mp.h"
#include "voussoir/geometry/detail/clip.h"
#include "voussoir/geometry/detail/polytope_data.h"

namespace voussoir {

using certified::ApproxDD;
using detail::PolytopeData;

namespace {
const std::shared_ptr<const PolytopeData>& empty_data() {
  static const auto e = std::make_shared<const PolytopeData>();
  return e;
}
}  // namespace

ConvexPolytope::ConvexPolytope() : data_(empty_data()) {}
ConvexPolytope::ConvexPolytope(std::shared_ptr<const PolytopeData> data) : data_(std::move(data)) {}

int ConvexPolytope::dimension() const { return data_->dim; }
std::size_t ConvexPolytope::vertex_count() const { return data_->vertices.size(); }
Vec3 ConvexPolytope::vertex(std::size_t i) const { return data_->vertices.at(i).p; }

std::array<Rational, 3> ConvexPolytope::exact_vertex(std::size_t i) const {
  const detail::ExactPoint& e = detail::exact_point(*data_, data_->vertices.at(i));
  return {detail::exact_coordinate(e, 0), detail::exact_coordinate(e, 1),
          detail::exact_coordinate(e, 2)};
}

std::size_t ConvexPolytope::face_count() const { return data_->dim >= 2 ? data_->faces.size() : 0; }
std::span<const int> ConvexPolytope::face(std::size_t f) const {
  const auto& c = data_->faces.at(f).cycle;
  return {c.data(), c.size()};
}

int face_of_halfspace(const ConvexPolytope& p, const Halfspace& h) {
  const PolytopeData& d = detail::PolytopeAccess::data(p);
  if (d.dim < 3) return -1;
  for (std::size_t f = 0; f < d.faces.size(); ++f) {
    const detail::PlaneRec& pl = d.planes[d.faces[f].plane];
    if (pl.kind == detail::PlaneRec::Kind::kCoefficients && !pl.negated && pl.pts[0] == h.normal &&
        pl.pts[1].x == h.offset)
      return static_cast<int>(f);
  }
  return -1;
}

std::array<Rational, 3> exact_face_normal(const ConvexPolytope& p, std::size_t f) {
  const PolytopeData& d = detail::PolytopeAccess::data(p);
  const detail::PlaneRec& pl = d.planes.at(d.faces.at(f).plane);
  const detail::ExactPlane& e = detail::exact_plane(pl);
  std::array<Rational, 3> n{Rational(e.a), Rational(e.b), Rational(e.c)};
  if (pl.negated)
    for (auto& x : n) x = -x;
  return n;
}

bool faces_coplanar(const ConvexPolytope& a, std::size_t fa, const ConvexPolytope& b,
                    std::size_t fb) {
  auto on_plane = [](const ConvexPolytope& of, std::size_t f, const ConvexPolytope& pts,
                     std::size_t g) {
    const PolytopeData& d = detail::PolytopeAccess::data(of);
    const detail::PlaneRec& pl = d.planes.at(d.faces.at(f).plane);
    const PolytopeData& q = detail::PolytopeAccess::data(pts);
    for (int v : q.faces.at(g).cycle)
      if (detail::side_of(pl, q, q.vertices[v]) != 0) return false;
    return true;
  };
  return on_plane(a, fa, b, fb) && on_plane(b, fb, a, fa);
}

ConvexPolytope intersect(const ConvexPolytope& a, const ConvexPolytope& b) {
  if (a.is_empty() || b.is_empty()) return ConvexPolytope();
  // Clip the lower-dimensional operand by the halfspaces of the other.
  const bool a_low = a.dimension() <= b.dimension();
  const PolytopeData& low =
      a_low ? detail::PolytopeAccess::data(a) : detail::PolytopeAccess::data(b);
  const PolytopeData& high =
      a_low ? detail::PolytopeAccess::data(b) : detail::PolytopeAccess::data(a);
  auto r = std::make_shared<PolytopeData>(low);
  auto clip_by = [&](const detail::PlaneRec& plane) {
    detail::clip(*r, plane);
    return r->dim >= 0;
  };
  if (high.dim == 3) {  // the facets, without copying them first
    for (const auto& f : high.faces)
      if (!clip_by(high.planes[f.plane])) return ConvexPolytope();
  } else {
    for (const auto& plane : detail::halfspace_description(high))
      if (!clip_by(plane)) return ConvexPolytope();
  }
  return detail::PolytopeAccess::make(std::move(r));
}

std::vector<ConvexPolytope> difference_pieces(const ConvexPolytope& a, const ConvexPolytope& b) {
  if (a.dimension() < 3) return {};
  if (b.dimension() < 3) return {a};
  // Piece k = a ∩ {outside facet k of b} ∩ {inside facets 0..k-1 of b}.
  const std::vector<detail::PlaneRec> facets =
      detail::halfspace_description(detail::PolytopeAccess::data(b));
  std::vector<ConvexPolytope> pieces;
  const PolytopeData& ad = detail::PolytopeAccess::data(a);
  for (std::size_t k = 0; k < facets.size(); ++k) {
    // a ∩ {outside facet k} has no volume unless some vertex of a is strictly outside it.
    if (std::none_of(ad.vertices.begin(), ad.vertices.end(), [&](const detail::VertexRec& v) {
          return detail::side_of(facets[k], ad, v) > 0;
        }))
      continue;
    auto r = std::make_shared<PolytopeData>(ad);
    detail::clip(*r, detail::negated(facets[k]));
    for (std::size_t j = 0; j < k && r->dim == 3; ++j) detail::clip(*r, facets[j]);
    if (r->dim == 3) pieces.push_back(detail::PolytopeAccess::make(std::move(r)));
  }
  return pieces;
}

ConvexPolytope polytope_from_halfspaces(std::span<const Halfspace> halfspaces) {
  std::vector<detail::PlaneRec> planes;
  planes.reserve(halfspaces.size());
  double reach = 1;  // a length scale: the distance of the planes from the origin
  for (const auto& h : halfspaces) {
    planes.push_back(detail::coefficient_plane(h.normal, h.offset));
    const double nmax =
        std::fmax(std::fabs(h.normal.x), std::fmax(std::fabs(h.normal.y), std::fabs(h.normal.z)));
    reach = std::fmax(reach, std::fabs(h.offset) / nmax);
  }
  // Clip a large box; if the result still touches it, the box was too small or the
  // intersection is unbounded. Grow the box a few times before concluding the latter.
  double b = std::ldexp(1.0, std::ilogb(reach) + 10);
  for (int attempt = 0; attempt < 4 && b <= 0x1p200; ++attempt, b *= 0x1p48) {
    auto r = std::make_shared<PolytopeData>(detail::box(b));
    for (const auto& p : planes) {
      detail::clip(*r, p);
      if (r->dim < 0) return ConvexPolytope();
    }
    bool touches_box = false;
    for (const auto& v : r->vertices) {
      if (v.kind == detail::VertexRec::Kind::kPoint) touches_box = true;
      for (int i : v.planes)
        if (i >= 0 && i < 6) touches_box = true;
    }
    if (!touches_box) return detail::PolytopeAccess::make(std::move(r));
  }
  throw std::invalid_argument("the halfspaces do not bound a polytope (unbounded intersection)");
}

bool contains(const ConvexPolytope& p, Vec3 point) {
  if (p.is_empty()) return false;
  const detail::VertexRec v = detail::point_vertex(point);
  for (const auto& plane : detail::halfspace_description(detail::PolytopeAccess::data(p)))
    if (detail::side_of(plane, detail::PolytopeAccess::data(p), v) > 0) return false;
  return true;
}

namespace {

/// Certified coordinates of every vertex in number type T (the double-double ones are the
/// per-vertex cached values; other precisions share a plane cache for this call).
template <class T>
std::vector<std::array<T, 3>> vertex_enclosures(const PolytopeData& p) {
  std::vector<std::array<T, 3>> x;
  x.reserve(p.vertices.size());
  if constexpr (std::is_same_v<T, ApproxDD>) {
    for (const auto& v : p.vertices) x.push_back(detail::vertex_enclosure_dd(p, v));
  } else {
    std::vector<std::optional<std::array<T, 4>>> plane_cache(p.planes.size());
    for (const auto& v : p.vertices) x.push_back(detail::vertex_enclosure<T>(p, v, plane_cache));
  }
  return x;
}

/// 6 × volume as a certified enclosure in number type T: a fan of tetrahedra from one vertex.
template <class T>
T six_volume(const PolytopeData& p) {
  const std::vector<std::array<T, 3>> x = vertex_enclosures<T>(p);
  const int o = p.faces[0].cycle[0];
  T sum(0.0);
  for (const auto& f : p.faces) {
    const auto& c = f.cycle;
    if (std::find(c.begin(), c.end(), o) != c.end()) continue;
    std::array<T, 3> a;
    for (int t = 0; t < 3; ++t) a[t] = x[c[0]][t] - x[o][t];
    for (std::size_t k = 1; k + 1 < c.size(); ++k) {
      std::array<T, 3> b, d;
      for (int t = 0; t < 3; ++t) {
        b[t] = x[c[k]][t] - x[o][t];
        d[t] = x[c[k + 1]][t] - x[o][t];
      }
      sum = sum + (a[0] * (b[1] * d[2] - b[2] * d[1]) + a[1] * (b[2] * d[0] - b[0] * d[2]) +
                   a[2] * (b[0] * d[1] - b[1] * d[0]));
    }
  }
  return sum;
}

}  // namespace

ApproxDD volume_enclosure(const ConvexPolytope& p, EnclosurePrecision precision) {
  if (p.dimension() < 3) return ApproxDD(0.0);
  // Dividing by the exact 6 cannot fail.
  if (precision == EnclosurePrecision::kDoubleDouble)
    return *certified::divide(six_volume<ApproxDD>(detail::PolytopeAccess::data(p)), ApproxDD(6.0));
  return detail::to_approx_dd(*detail::divide(
      six_volume<detail::ApproxMP>(detail::PolytopeAccess::data(p)), detail::ApproxMP(6.0)));
}

Rational exact_volume(const ConvexPolytope& p) {
  if (p.dimension() < 3) return Rational(0);
  // Homogeneous integer vertices (x/w, y/w, z/w): the fan's tetrahedra are 4x4 integer
  // determinants over products of w's, summed over the common denominator
  // w_o * prod(w_v, v != o) without any gcd until the final fraction.
  const PolytopeData& d = detail::PolytopeAccess::data(p);
  std::vector<const detail::ExactPoint*> xp;
  xp.reserve(d.vertices.size());
  for (const auto& v : d.vertices) xp.push_back(&detail::exact_point(d, v));
  auto x = [&](int i) -> const detail::ExactPoint& { return *xp[i]; };
  const int o = d.faces[0].cycle[0];
  mpz_class common(1);  // prod over v != o of w_v
  for (int v = 0; v < static_cast<int>(xp.size()); ++v)
    if (v != o) common *= x(v).w;
  auto det4 = [&](int a, int b, int c) {
    // det of rows [X Y Z W] for o, a, b, c, expanded along the W column is the same as
    // W-weighted 3x3 minors; compute via differences scaled to a common w.
    const auto& P = x(o);
    const auto& A = x(a);
    const auto& B = x(b);
    const auto& C = x(c);
    // (A/wa - P/wp) * wa*wp = A*wp - P*wa, etc.
    const mpz_class ax = A.x * P.w - P.x * A.w, ay = A.y * P.w - P.y * A.w,
                    az = A.z * P.w - P.z * A.w;
    const mpz_class bx = B.x * P.w - P.x * B.w, by = B.y * P.w - P.y * B.w,
                    bz = B.z * P.w - P.z * B.w;
    const mpz_class cx = C.x * P.w - P.x * C.w, cy = C.y * P.w - P.y * C.w,
                    cz = C.z * P.w - P.z * C.w;
    // det3 of the differences = this / (wa wb wc wp^3)
    return mpz_class(ax * (by * cz - bz * cy) + ay * (bz * cx - bx * cz) +
                     az * (bx * cy - by * cx));
  };
  mpz_class sum(0);
  for (const auto& f : d.faces) {
    const auto& c = f.cycle;
    if (std::find(c.begin(), c.end(), o) != c.end()) continue;
    for (std::size_t k = 1; k + 1 < c.size(); ++k) {
      // term = det4 / (wa wb wc wp^3); over the denominator common * wp^3 it is
      // det4 * common / (wa wb wc).
      mpz_class rest = common;
      mpz_divexact(rest.get_mpz_t(), rest.get_mpz_t(), x(c[0]).w.get_mpz_t());
      mpz_divexact(rest.get_mpz_t(), rest.get_mpz_t(), x(c[k]).w.get_mpz_t());
      mpz_divexact(rest.get_mpz_t(), rest.get_mpz_t(), x(c[k + 1]).w.get_mpz_t());
      sum += det4(c[0], c[k], c[k + 1]) * rest;
    }
  }
  const mpz_class wp = x(o).w;
  Rational v(sum, common * wp * wp * wp * 6);
  v.canonicalize();
  return v;
}

double volume(const ConvexPolytope& p) {
  if (p.dimension() < 3) return 0.0;
  for (auto precision : {EnclosurePrecision::kDoubleDouble, EnclosurePrecision::kHigh})
    if (auto v = certified::round_certified(volume_enclosure(p, precision))) return *v;
  return round_to_nearest(exact_volume(p));
}

}  // namespace voussoir
