// Planes, vertices and the side-of-plane predicate of the exact polytope kernel.
#include <cmath>
#include <stdexcept>

#include "voussoir/geometry/detail/polytope_data.h"

namespace voussoir::detail {

using certified::ApproxD;
using certified::ApproxDD;

namespace {

struct AVec {
  ApproxD x, y, z;
};
AVec sub(Vec3 a, Vec3 b) { return {ApproxD(a.x) - b.x, ApproxD(a.y) - b.y, ApproxD(a.z) - b.z}; }
AVec cross(const AVec& a, const AVec& b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
ApproxD dot(const AVec& a, const AVec& b) { return a.x * b.x + a.y * b.y + a.z * b.z; }

struct QVec {
  Rational x, y, z;
};
QVec qsub(Vec3 a, Vec3 b) {
  return {Rational(a.x) - Rational(b.x), Rational(a.y) - Rational(b.y),
          Rational(a.z) - Rational(b.z)};
}
QVec qcross(const QVec& a, const QVec& b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
Rational qdot(const QVec& a, const QVec& b) { return a.x * b.x + a.y * b.y + a.z * b.z; }

/// A rational as a certified double-double (truncated twice, then renormalised).
ApproxDD to_dd(const Rational& q) {
  const double h = q.get_d();
  const Rational r = q - Rational(h);
  const double l = r.get_d();
  certified::DD v;
  certified::two_sum(h, l, v.hi, v.lo);
  // |q - (h + l)| = |r - l| < ulp(l) <= 2^-52 |l|.
  return ApproxDD(v, std::fabs(l) * 0x1p-51 + certified::kTiny);
}

ApproxD to_approx(const Rational& q) {
  const double h = q.get_d();  // truncation: error below one ulp of h
  return ApproxD(h, std::fabs(h) * 0x1p-51 + certified::kTiny);
}

void set_approx(PlaneRec& p, ApproxD a, ApproxD b, ApproxD c, ApproxD d) {
  const double s = p.negated ? -1.0 : 1.0;
  p.a = s * a.v;
  p.b = s * b.v;
  p.c = s * c.v;
  p.d = s * d.v;
  p.en = std::fmax(a.e, std::fmax(b.e, c.e));
  p.ed = d.e;
}

}  // namespace

PlaneRec coefficient_plane(Vec3 n, double d) {
  if (!std::isfinite(n.x) || !std::isfinite(n.y) || !std::isfinite(n.z) || !std::isfinite(d))
    throw std::invalid_argument("halfspace coefficients must be finite");
  if (n.x == 0 && n.y == 0 && n.z == 0)
    throw std::invalid_argument("halfspace normal must be non-zero");
  PlaneRec p;
  p.kind = PlaneRec::Kind::kCoefficients;
  p.pts[0] = n;
  p.pts[1] = {d, 0, 0};
  set_approx(p, n.x, n.y, n.z, d);
  return p;
}

PlaneRec three_point_plane(Vec3 p0, Vec3 p1, Vec3 p2) {
  PlaneRec p;
  p.kind = PlaneRec::Kind::kThreePoints;
  p.pts = {p0, p1, p2};
  const AVec n = cross(sub(p1, p0), sub(p2, p0));
  const ApproxD d = -dot(n, AVec{p0.x, p0.y, p0.z});
  set_approx(p, n.x, n.y, n.z, d);
  return p;
}

PlaneRec exact_coefficient_plane(const ExactPlane& e) {
  if (e.a == 0 && e.b == 0 && e.c == 0) throw std::invalid_argument("plane normal is zero");
  PlaneRec p;
  p.kind = PlaneRec::Kind::kExact;
  p.exact = std::make_shared<const ExactPlane>(e);
  set_approx(p, to_approx(e.a), to_approx(e.b), to_approx(e.c), to_approx(e.d));
  return p;
}

PlaneRec negated(const PlaneRec& p) {
  PlaneRec q = p;
  q.negated = !p.negated;
  q.a = -p.a;
  q.b = -p.b;
  q.c = -p.c;
  q.d = -p.d;
  if (p.exact) {
    const ExactPlane& e = *p.exact;
    q.exact = std::make_shared<const ExactPlane>(ExactPlane{-e.a, -e.b, -e.c, -e.d});
  }
  return q;
}

ExactPlane exact_plane(const PlaneRec& p) {
  if (p.exact) return *p.exact;
  ExactPlane e;
  if (p.kind == PlaneRec::Kind::kCoefficients) {
    e = {Rational(p.pts[0].x), Rational(p.pts[0].y), Rational(p.pts[0].z), Rational(p.pts[1].x)};
  } else {  // kThreePoints (kExact always has its cache)
    const QVec n = qcross(qsub(p.pts[1], p.pts[0]), qsub(p.pts[2], p.pts[0]));
    const QVec p0{Rational(p.pts[0].x), Rational(p.pts[0].y), Rational(p.pts[0].z)};
    e = {n.x, n.y, n.z, -qdot(n, p0)};
  }
  if (p.negated) e = {-e.a, -e.b, -e.c, -e.d};
  return e;
}

void cache_exact(PlaneRec& p) {
  if (!p.exact) p.exact = std::make_shared<const ExactPlane>(exact_plane(p));
}

std::array<ApproxDD, 4> plane_dd(const PlaneRec& p) {
  std::array<ApproxDD, 4> r;
  switch (p.kind) {
    case PlaneRec::Kind::kCoefficients:
      r = {ApproxDD(p.pts[0].x), ApproxDD(p.pts[0].y), ApproxDD(p.pts[0].z),
           ApproxDD(p.pts[1].x)};
      break;
    case PlaneRec::Kind::kThreePoints: {
      // Differences of doubles are exact as double-doubles.
      auto diff = [](double a, double b) {
        certified::DD d;
        certified::two_sum(a, -b, d.hi, d.lo);
        return ApproxDD(d, 0);
      };
      const Vec3 &p0 = p.pts[0], &p1 = p.pts[1], &p2 = p.pts[2];
      const ApproxDD ux = diff(p1.x, p0.x), uy = diff(p1.y, p0.y), uz = diff(p1.z, p0.z);
      const ApproxDD vx = diff(p2.x, p0.x), vy = diff(p2.y, p0.y), vz = diff(p2.z, p0.z);
      const ApproxDD nx = uy * vz - uz * vy, ny = uz * vx - ux * vz, nz = ux * vy - uy * vx;
      const ApproxDD d = -(nx * ApproxDD(p0.x) + ny * ApproxDD(p0.y) + nz * ApproxDD(p0.z));
      r = {nx, ny, nz, d};
      if (p.negated)
        for (auto& x : r) x = -x;
      return r;
    }
    case PlaneRec::Kind::kExact:
      // The cache already carries the sign.
      return {to_dd(p.exact->a), to_dd(p.exact->b), to_dd(p.exact->c), to_dd(p.exact->d)};
  }
  if (p.negated)
    for (auto& x : r) x = -x;
  return r;
}

VertexRec point_vertex(Vec3 p) {
  VertexRec v;
  v.kind = VertexRec::Kind::kPoint;
  v.p = p;
  return v;
}

namespace {

ExactPoint solve_exact(const ExactPlane& p1, const ExactPlane& p2, const ExactPlane& p3) {
  const QVec n1{p1.a, p1.b, p1.c}, n2{p2.a, p2.b, p2.c}, n3{p3.a, p3.b, p3.c};
  const QVec c23 = qcross(n2, n3), c31 = qcross(n3, n1), c12 = qcross(n1, n2);
  const Rational det = qdot(n1, c23);
  if (det == 0) throw std::logic_error("polytope kernel: three planes do not meet in a point");
  return {-(p1.d * c23.x + p2.d * c31.x + p3.d * c12.x) / det,
          -(p1.d * c23.y + p2.d * c31.y + p3.d * c12.y) / det,
          -(p1.d * c23.z + p2.d * c31.z + p3.d * c12.z) / det};
}

}  // namespace

VertexRec plane_vertex(const PolytopeData& poly, int i, int j, int k) {
  VertexRec v;
  v.kind = VertexRec::Kind::kPlanes;
  v.planes = {i, j, k};
  const PlaneRec &p1 = poly.planes[i], &p2 = poly.planes[j], &p3 = poly.planes[k];
  const AVec n1{ApproxD(p1.a, p1.en), ApproxD(p1.b, p1.en), ApproxD(p1.c, p1.en)};
  const AVec n2{ApproxD(p2.a, p2.en), ApproxD(p2.b, p2.en), ApproxD(p2.c, p2.en)};
  const AVec n3{ApproxD(p3.a, p3.en), ApproxD(p3.b, p3.en), ApproxD(p3.c, p3.en)};
  const ApproxD d1(p1.d, p1.ed), d2(p2.d, p2.ed), d3(p3.d, p3.ed);
  const AVec c23 = cross(n2, n3), c31 = cross(n3, n1), c12 = cross(n1, n2);
  const ApproxD det = dot(n1, c23);
  const ApproxD nx = d1 * c23.x + d2 * c31.x + d3 * c12.x;
  const ApproxD ny = d1 * c23.y + d2 * c31.y + d3 * c12.y;
  const ApproxD nz = d1 * c23.z + d2 * c31.z + d3 * c12.z;
  const auto x = certified::divide(-nx, det), y = certified::divide(-ny, det),
             z = certified::divide(-nz, det);
  if (x && y && z && std::isfinite(x->e + y->e + z->e)) {
    v.p = {x->v, y->v, z->v};
    v.err = std::fmax(x->e, std::fmax(y->e, z->e));
    return v;
  }
  // Ill-conditioned: compute exactly and round.
  const ExactPoint e = solve_exact(exact_plane(p1), exact_plane(p2), exact_plane(p3));
  v.exact = std::make_shared<const ExactPoint>(e);
  v.p = {round_to_nearest(e.x), round_to_nearest(e.y), round_to_nearest(e.z)};
  v.err = std::fmax(std::fabs(v.p.x), std::fmax(std::fabs(v.p.y), std::fabs(v.p.z))) * 0x1p-52 +
          certified::kTiny;
  return v;
}

ExactPoint exact_point(const PolytopeData& poly, const VertexRec& v) {
  if (v.kind == VertexRec::Kind::kPoint) return {Rational(v.p.x), Rational(v.p.y), Rational(v.p.z)};
  if (v.exact) return *v.exact;
  return solve_exact(exact_plane(poly.planes[v.planes[0]]), exact_plane(poly.planes[v.planes[1]]),
                     exact_plane(poly.planes[v.planes[2]]));
}

std::array<ApproxDD, 3> vertex_dd(const PolytopeData& poly, const VertexRec& v,
                                  std::vector<std::optional<std::array<ApproxDD, 4>>>& cache) {
  if (v.kind == VertexRec::Kind::kPoint) return {ApproxDD(v.p.x), ApproxDD(v.p.y), ApproxDD(v.p.z)};
  std::array<const std::array<ApproxDD, 4>*, 3> pl;
  for (int t = 0; t < 3; ++t) {
    auto& slot = cache[v.planes[t]];
    if (!slot) slot = plane_dd(poly.planes[v.planes[t]]);
    pl[t] = &*slot;
  }
  const auto& P1 = *pl[0];
  const auto& P2 = *pl[1];
  const auto& P3 = *pl[2];
  auto cr = [](const std::array<ApproxDD, 4>& a, const std::array<ApproxDD, 4>& b) {
    return std::array<ApproxDD, 3>{a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2],
                                   a[0] * b[1] - a[1] * b[0]};
  };
  const auto c23 = cr(P2, P3), c31 = cr(P3, P1), c12 = cr(P1, P2);
  const ApproxDD det = P1[0] * c23[0] + P1[1] * c23[1] + P1[2] * c23[2];
  std::array<ApproxDD, 3> r;
  for (int t = 0; t < 3; ++t) {
    const ApproxDD num = -(P1[3] * c23[t] + P2[3] * c31[t] + P3[3] * c12[t]);
    const auto q = certified::divide(num, det);
    if (!q) {
      const ExactPoint e = exact_point(poly, v);
      return {to_dd(e.x), to_dd(e.y), to_dd(e.z)};
    }
    r[t] = *q;
  }
  return r;
}

namespace {

std::optional<int> filtered_side(const PlaneRec& pl, const VertexRec& v) {
  const ApproxD a(pl.a, pl.en), b(pl.b, pl.en), c(pl.c, pl.en), d(pl.d, pl.ed);
  const ApproxD s = a * ApproxD(v.p.x, v.err) + b * ApproxD(v.p.y, v.err) +
                    c * ApproxD(v.p.z, v.err) + d;
  return s.sign();
}

int exact_side(const ExactPlane& e, const ExactPoint& x) {
  return sgn(e.a * x.x + e.b * x.y + e.c * x.z + e.d);
}

}  // namespace

int side(PolytopeData& poly, int pl, int vi) {
  PlaneRec& plane = poly.planes[pl];
  VertexRec& v = poly.vertices[vi];
  if (auto s = filtered_side(plane, v)) return *s;
  cache_exact(plane);
  if (v.kind == VertexRec::Kind::kPlanes && !v.exact)
    v.exact = std::make_shared<const ExactPoint>(exact_point(poly, v));
  return exact_side(*plane.exact, exact_point(poly, v));
}

int side_of(const PlaneRec& plane, const PolytopeData& poly, const VertexRec& v) {
  if (auto s = filtered_side(plane, v)) return *s;
  return exact_side(exact_plane(plane), exact_point(poly, v));
}

}  // namespace voussoir::detail
