// Planes, vertices and the side-of-plane predicate of the exact polytope kernel.
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <optional>
#include <stdexcept>
#include <vector>

#include "voussoir/geometry/detail/approx_mp.h"
#include "voussoir/geometry/detail/orientation.h"
#include "voussoir/geometry/detail/polytope_data.h"

namespace voussoir::detail {

using certified::ApproxD;
using certified::ApproxDD;
using certified::divide;

namespace {

struct AVec {
  ApproxD x, y, z;
};
AVec sub(Vec3 a, Vec3 b) { return {ApproxD(a.x) - b.x, ApproxD(a.y) - b.y, ApproxD(a.z) - b.z}; }
AVec cross(const AVec& a, const AVec& b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
ApproxD dot(const AVec& a, const AVec& b) { return a.x * b.x + a.y * b.y + a.z * b.z; }

/// Integer vectors for the exact fallback.
struct ZVec {
  mpz_class x, y, z;
};
ZVec zcross(const ZVec& a, const ZVec& b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
mpz_class zdot(const ZVec& a, const ZVec& b) { return a.x * b.x + a.y * b.y + a.z * b.z; }

/// Doubles as integers times one common power of two: values[i] = out[i] * 2^exponent.
long to_common_integers(std::initializer_list<double> values, std::vector<mpz_class>& out) {
  long lowest = std::numeric_limits<long>::max();
  std::vector<std::pair<double, long>> parts;  // (53-bit integer mantissa, exponent)
  for (double v : values) {
    int e = 0;
    const double f = std::frexp(v, &e);  // v = f 2^e, 0.5 <= |f| < 1
    const double m = std::ldexp(f, 53);  // an integer
    parts.emplace_back(m, static_cast<long>(e) - 53);
    if (v != 0) lowest = std::min(lowest, static_cast<long>(e) - 53);
  }
  if (lowest == std::numeric_limits<long>::max()) lowest = 0;
  out.clear();
  for (const auto& [m, e] : parts) {
    mpz_class z(m);
    if (m != 0) mpz_mul_2exp(z.get_mpz_t(), z.get_mpz_t(), static_cast<mp_bitcnt_t>(e - lowest));
    out.push_back(std::move(z));
  }
  return lowest;
}

mpz_class pow2(long k) {
  mpz_class z(1);
  mpz_mul_2exp(z.get_mpz_t(), z.get_mpz_t(), static_cast<mp_bitcnt_t>(k));
  return z;
}

ApproxD to_approx(const Rational& q) {
  const double h = q.get_d();  // truncation: error below one ulp of h
  return ApproxD(h, std::fabs(h) * 0x1p-51 + certified::kTiny);
}

/// The coefficients of a positive multiple of an integer plane, as rationals scaled by a
/// power of two into double range (integer coefficients may have thousands of bits).
std::array<Rational, 4> scaled_into_double_range(const ExactPlane& e) {
  const long bits = static_cast<long>(
      std::max({mpz_sizeinbase(e.a.get_mpz_t(), 2), mpz_sizeinbase(e.b.get_mpz_t(), 2),
                mpz_sizeinbase(e.c.get_mpz_t(), 2), mpz_sizeinbase(e.d.get_mpz_t(), 2)}));
  const auto shift = static_cast<mp_bitcnt_t>(std::max(0L, bits - 60));
  std::array<Rational, 4> out{Rational(e.a), Rational(e.b), Rational(e.c), Rational(e.d)};
  for (auto& q : out) mpq_div_2exp(q.get_mpq_t(), q.get_mpq_t(), shift);
  return out;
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
  p.lazy = std::make_shared<PlaneLazy>();
  p.pts[0] = n;
  p.pts[1] = {d, 0, 0};
  set_approx(p, n.x, n.y, n.z, d);
  return p;
}

PlaneRec three_point_plane(Vec3 p0, Vec3 p1, Vec3 p2) {
  PlaneRec p;
  p.kind = PlaneRec::Kind::kThreePoints;
  p.lazy = std::make_shared<PlaneLazy>();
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
  p.lazy = std::make_shared<PlaneLazy>();
  p.lazy->exact.get([&] { return e; });
  const auto c = scaled_into_double_range(e);
  set_approx(p, to_approx(c[0]), to_approx(c[1]), to_approx(c[2]), to_approx(c[3]));
  return p;
}

PlaneRec negated(const PlaneRec& p) {
  PlaneRec q = p;  // shares the lazy caches, which hold the un-negated plane
  q.negated = !p.negated;
  q.a = -p.a;
  q.b = -p.b;
  q.c = -p.c;
  q.d = -p.d;
  return q;
}

namespace {

ExactPlane compute_exact_plane(const PlaneRec& p) {
  ExactPlane e;
  std::vector<mpz_class> z;
  if (p.kind == PlaneRec::Kind::kCoefficients) {
    to_common_integers({p.pts[0].x, p.pts[0].y, p.pts[0].z, p.pts[1].x}, z);
    e = {z[0], z[1], z[2], z[3]};
  } else {  // kThreePoints (kExact planes are filled on creation)
    const Vec3 &p0 = p.pts[0], &p1 = p.pts[1], &p2 = p.pts[2];
    const long k = to_common_integers({p0.x, p0.y, p0.z, p1.x, p1.y, p1.z, p2.x, p2.y, p2.z}, z);
    const ZVec P0{z[0], z[1], z[2]}, P1{z[3], z[4], z[5]}, P2{z[6], z[7], z[8]};
    // points = P 2^k: normal N 2^(2k), offset -N.P0 2^(3k); divide by 2^(2k) and clear 2^k.
    const ZVec n =
        zcross({P1.x - P0.x, P1.y - P0.y, P1.z - P0.z}, {P2.x - P0.x, P2.y - P0.y, P2.z - P0.z});
    mpz_class d = -zdot(n, P0);
    if (k >= 0) {
      e = {n.x, n.y, n.z, d * pow2(k)};
    } else {
      const mpz_class s = pow2(-k);
      e = {n.x * s, n.y * s, n.z * s, d};
    }
  }
  return e;
}

}  // namespace

const ExactPlane& exact_plane(const PlaneRec& p) {
  return p.lazy->exact.get([&] { return compute_exact_plane(p); });
}

namespace {

/// What the enclosure templates need of a number type beyond + - * and divide().
template <class T>
struct Num;
template <>
struct Num<ApproxDD> {
  static ApproxDD diff(double a, double b) { return certified::exact_difference(a, b); }
  static ApproxDD of(const Rational& q) { return to_enclosure(q); }
};
template <>
struct Num<ApproxMP> {
  static ApproxMP diff(double a, double b) { return ApproxMP(a) - ApproxMP(b); }
  static ApproxMP of(const Rational& q) { return to_approx_mp(q); }
};

}  // namespace

template <class T>
std::array<T, 4> plane_enclosure(const PlaneRec& p) {
  std::array<T, 4> r;
  switch (p.kind) {
    case PlaneRec::Kind::kCoefficients:
      r = {T(p.pts[0].x), T(p.pts[0].y), T(p.pts[0].z), T(p.pts[1].x)};
      break;
    case PlaneRec::Kind::kThreePoints: {
      const Vec3 &p0 = p.pts[0], &p1 = p.pts[1], &p2 = p.pts[2];
      const T ux = Num<T>::diff(p1.x, p0.x), uy = Num<T>::diff(p1.y, p0.y),
              uz = Num<T>::diff(p1.z, p0.z);
      const T vx = Num<T>::diff(p2.x, p0.x), vy = Num<T>::diff(p2.y, p0.y),
              vz = Num<T>::diff(p2.z, p0.z);
      const T nx = uy * vz - uz * vy, ny = uz * vx - ux * vz, nz = ux * vy - uy * vx;
      const T d = -(nx * T(p0.x) + ny * T(p0.y) + nz * T(p0.z));
      r = {nx, ny, nz, d};
      break;
    }
    case PlaneRec::Kind::kExact: {
      const auto c = scaled_into_double_range(exact_plane(p));  // the sign is applied below
      r = {Num<T>::of(c[0]), Num<T>::of(c[1]), Num<T>::of(c[2]), Num<T>::of(c[3])};
      break;
    }
  }
  if (p.negated)
    for (auto& x : r) x = -x;
  return r;
}

VertexRec point_vertex(Vec3 p) {
  VertexRec v;
  v.kind = VertexRec::Kind::kPoint;
  v.lazy = std::make_shared<VertexLazy>();
  v.p = p;
  return v;
}

namespace {

ExactPoint solve_exact(const ExactPlane& p1, const ExactPlane& p2, const ExactPlane& p3) {
  const ZVec n1{p1.a, p1.b, p1.c}, n2{p2.a, p2.b, p2.c}, n3{p3.a, p3.b, p3.c};
  const ZVec c23 = zcross(n2, n3), c31 = zcross(n3, n1), c12 = zcross(n1, n2);
  ExactPoint r{-(p1.d * c23.x + p2.d * c31.x + p3.d * c12.x),
               -(p1.d * c23.y + p2.d * c31.y + p3.d * c12.y),
               -(p1.d * c23.z + p2.d * c31.z + p3.d * c12.z), zdot(n1, c23)};
  if (r.w == 0) throw std::logic_error("polytope kernel: three planes do not meet in a point");
  if (r.w < 0) r = {-r.x, -r.y, -r.z, -r.w};
  return r;
}

Rational coordinate(const ExactPoint& p, int k) {
  Rational q(k == 0 ? p.x : (k == 1 ? p.y : p.z), p.w);
  q.canonicalize();
  return q;
}

}  // namespace

namespace {

/// Two distinct points through which both planes pass by construction, if any.
std::optional<std::array<Vec3, 2>> shared_points(const PlaneRec& a, const PlaneRec& b) {
  if (a.kind != PlaneRec::Kind::kThreePoints || b.kind != PlaneRec::Kind::kThreePoints)
    return std::nullopt;
  std::array<Vec3, 2> found;
  int n = 0;
  for (const Vec3& p : a.pts) {
    if (n == 1 && p == found[0]) continue;
    if (std::find(b.pts.begin(), b.pts.end(), p) != b.pts.end()) found[n++] = p;
    if (n == 2) return found;
  }
  return std::nullopt;
}

/// Value of the plane (a x + b y + c z + d) at a point, as a certified double.
ApproxD plane_at(const PlaneRec& pl, Vec3 x) {
  return ApproxD(pl.a, pl.en) * x.x + ApproxD(pl.b, pl.en) * x.y + ApproxD(pl.c, pl.en) * x.z +
         ApproxD(pl.d, pl.ed);
}

/// The vertex as line(a, b) ∩ plane: a + t (b - a), t = P(a) / (P(a) - P(b)).
bool line_vertex_approx(VertexRec& v, const PlaneRec& pl) {
  const Vec3 a = v.line[0], b = v.line[1];
  const ApproxD pa = plane_at(pl, a), pb = plane_at(pl, b);
  const auto t = certified::divide(pa, pa - pb);
  if (!t) return false;
  const ApproxD x = ApproxD(a.x) + *t * (ApproxD(b.x) - a.x);
  const ApproxD y = ApproxD(a.y) + *t * (ApproxD(b.y) - a.y);
  const ApproxD z = ApproxD(a.z) + *t * (ApproxD(b.z) - a.z);
  if (!std::isfinite(x.e + y.e + z.e)) return false;
  v.p = {x.v, y.v, z.v};
  v.err = std::fmax(x.e, std::fmax(y.e, z.e));
  return true;
}

}  // namespace

VertexRec plane_vertex(const PolytopeData& poly, int i, int j, int k) {
  VertexRec v;
  v.kind = VertexRec::Kind::kPlanes;
  v.lazy = std::make_shared<VertexLazy>();
  v.planes = {i, j, k};
  const PlaneRec &p1 = poly.planes[i], &p2 = poly.planes[j], &p3 = poly.planes[k];
  // Three planes through one common input point meet exactly there (typically a vertex of
  // one operand lying inside the other).
  if (p1.kind == PlaneRec::Kind::kThreePoints && p2.kind == PlaneRec::Kind::kThreePoints &&
      p3.kind == PlaneRec::Kind::kThreePoints)
    for (const Vec3& q : p1.pts)
      if (std::find(p2.pts.begin(), p2.pts.end(), q) != p2.pts.end() &&
          std::find(p3.pts.begin(), p3.pts.end(), q) != p3.pts.end())
        return point_vertex(q);
  const std::array<std::array<int, 3>, 3> pairs{{{i, j, k}, {j, k, i}, {k, i, j}}};
  for (const auto& [x, y, z] : pairs) {
    if (auto line = shared_points(poly.planes[x], poly.planes[y])) {
      v.line = *line;
      v.line_plane = z;
      if (line_vertex_approx(v, poly.planes[z])) return v;
      v.line_plane = -1;  // nearly parallel to the third plane: try another pair
    }
  }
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
  const ExactPoint& e = v.lazy->exact.get(
      [&] { return solve_exact(exact_plane(p1), exact_plane(p2), exact_plane(p3)); });
  v.p = {round_to_nearest(coordinate(e, 0)), round_to_nearest(coordinate(e, 1)),
         round_to_nearest(coordinate(e, 2))};
  v.err = std::fmax(std::fabs(v.p.x), std::fmax(std::fabs(v.p.y), std::fabs(v.p.z))) * 0x1p-52 +
          certified::kTiny;
  return v;
}

const ExactPoint& exact_point(const PolytopeData& poly, const VertexRec& v) {
  return v.lazy->exact.get([&]() -> ExactPoint {
    if (v.kind == VertexRec::Kind::kPoint) {
      std::vector<mpz_class> z;
      const long k = to_common_integers({v.p.x, v.p.y, v.p.z}, z);
      if (k >= 0) {
        const mpz_class s = pow2(k);
        return {z[0] * s, z[1] * s, z[2] * s, mpz_class(1)};
      }
      return {z[0], z[1], z[2], pow2(-k)};
    }
    if (v.line_plane >= 0) {
      // a = A/W, b = B/W; P(a) = pa/W, P(b) = pb/W with pa = n.A + d W; the point is
      // (pa B - pb A) / (W (pa - pb)).
      std::vector<mpz_class> z;
      const long k = to_common_integers(
          {v.line[0].x, v.line[0].y, v.line[0].z, v.line[1].x, v.line[1].y, v.line[1].z}, z);
      mpz_class w(1);
      if (k >= 0) {
        const mpz_class s = pow2(k);
        for (auto& c : z) c *= s;
      } else {
        w = pow2(-k);
      }
      const ExactPlane& e = exact_plane(poly.planes[v.line_plane]);
      const mpz_class pa = e.a * z[0] + e.b * z[1] + e.c * z[2] + e.d * w;
      const mpz_class pb = e.a * z[3] + e.b * z[4] + e.c * z[5] + e.d * w;
      ExactPoint r{pa * z[3] - pb * z[0], pa * z[4] - pb * z[1], pa * z[5] - pb * z[2],
                   w * (pa - pb)};
      if (r.w == 0) throw std::logic_error("polytope kernel: line parallel to plane");
      if (r.w < 0) r = {-r.x, -r.y, -r.z, -r.w};
      return r;
    }
    return solve_exact(exact_plane(poly.planes[v.planes[0]]), exact_plane(poly.planes[v.planes[1]]),
                       exact_plane(poly.planes[v.planes[2]]));
  });
}

Rational exact_coordinate(const ExactPoint& p, int k) { return coordinate(p, k); }

template <class T>
std::array<T, 3> vertex_enclosure(const PolytopeData& poly, const VertexRec& v,
                                  std::vector<std::optional<std::array<T, 4>>>& cache) {
  if (v.kind == VertexRec::Kind::kPoint) return {T(v.p.x), T(v.p.y), T(v.p.z)};
  auto plane = [&](int i) -> const std::array<T, 4>& {
    auto& slot = cache[i];
    if (!slot) slot = plane_enclosure<T>(poly.planes[i]);
    return *slot;
  };
  if (v.line_plane >= 0) {
    const auto& P = plane(v.line_plane);
    const Vec3 a = v.line[0], b = v.line[1];
    auto at = [&](Vec3 x) { return P[0] * T(x.x) + P[1] * T(x.y) + P[2] * T(x.z) + P[3]; };
    const T pa = at(a), pb = at(b);
    if (const auto t = divide(pa, pa - pb))
      return {T(a.x) + *t * Num<T>::diff(b.x, a.x), T(a.y) + *t * Num<T>::diff(b.y, a.y),
              T(a.z) + *t * Num<T>::diff(b.z, a.z)};
  }
  const auto& P1 = plane(v.planes[0]);
  const auto& P2 = plane(v.planes[1]);
  const auto& P3 = plane(v.planes[2]);
  auto cr = [](const std::array<T, 4>& a, const std::array<T, 4>& b) {
    return std::array<T, 3>{a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2],
                            a[0] * b[1] - a[1] * b[0]};
  };
  const auto c23 = cr(P2, P3), c31 = cr(P3, P1), c12 = cr(P1, P2);
  const T det = P1[0] * c23[0] + P1[1] * c23[1] + P1[2] * c23[2];
  std::array<T, 3> r;
  for (int t = 0; t < 3; ++t) {
    const auto q = divide(-(P1[3] * c23[t] + P2[3] * c31[t] + P3[3] * c12[t]), det);
    if (!q) {
      const ExactPoint& e = exact_point(poly, v);
      return {Num<T>::of(coordinate(e, 0)), Num<T>::of(coordinate(e, 1)),
              Num<T>::of(coordinate(e, 2))};
    }
    r[t] = *q;
  }
  return r;
}

template std::array<ApproxDD, 4> plane_enclosure<ApproxDD>(const PlaneRec&);
template std::array<ApproxMP, 4> plane_enclosure<ApproxMP>(const PlaneRec&);
template std::array<ApproxDD, 3> vertex_enclosure<ApproxDD>(
    const PolytopeData&, const VertexRec&, std::vector<std::optional<std::array<ApproxDD, 4>>>&);
template std::array<ApproxMP, 3> vertex_enclosure<ApproxMP>(
    const PolytopeData&, const VertexRec&, std::vector<std::optional<std::array<ApproxMP, 4>>>&);

std::array<ApproxDD, 3> vertex_enclosure_dd(const PolytopeData& poly, const VertexRec& v) {
  if (v.kind == VertexRec::Kind::kPoint) return {ApproxDD(v.p.x), ApproxDD(v.p.y), ApproxDD(v.p.z)};
  return v.lazy->enclosure.get([&] {
    thread_local std::vector<std::optional<std::array<ApproxDD, 4>>> cache;
    cache.assign(poly.planes.size(), std::nullopt);  // reuses its storage
    return vertex_enclosure<ApproxDD>(poly, v, cache);
  });
}

namespace {

std::optional<int> filtered_side(const PlaneRec& pl, const VertexRec& v) {
  const ApproxD a(pl.a, pl.en), b(pl.b, pl.en), c(pl.c, pl.en), d(pl.d, pl.ed);
  const ApproxD s =
      a * ApproxD(v.p.x, v.err) + b * ApproxD(v.p.y, v.err) + c * ApproxD(v.p.z, v.err) + d;
  return s.sign();
}

/// The plane's double-double coefficients, computed once per plane (shared by its copies).
std::array<ApproxDD, 4> cached_plane_enclosure(const PlaneRec& plane) {
  std::array<ApproxDD, 4> r = plane.lazy->enclosure.get([&] {
    PlaneRec positive = plane;
    positive.negated = false;
    return plane_enclosure<ApproxDD>(positive);
  });
  if (plane.negated)
    for (auto& x : r) x = -x;
  return r;
}

/// The sign at double-double precision, for a vertex the double filter could not place. In
/// the structures measured (Arch 4-8^2: 310 000 such calls in a build + merge) every one lay
/// near the plane but not on it (on-plane cases are caught by construction first), and this
/// decides them without exact arithmetic. Planes known only exactly are left to the exact test.
std::optional<int> refined_side(const PlaneRec& plane, const PolytopeData& poly,
                                const VertexRec& v) {
  if (plane.kind == PlaneRec::Kind::kExact) return std::nullopt;
  const std::array<ApproxDD, 3> x = vertex_enclosure_dd(poly, v);
  const std::array<ApproxDD, 4> q = cached_plane_enclosure(plane);
  return (q[0] * x[0] + q[1] * x[1] + q[2] * x[2] + q[3]).sign();
}

int exact_side(const PlaneRec& plane, const ExactPoint& x) {
  const ExactPlane& e = exact_plane(plane);
  const mpz_class s = e.a * x.x + e.b * x.y + e.c * x.z + e.d * x.w;  // w > 0
  return plane.negated ? -sgn(s) : sgn(s);
}

/// The exact predicate for the common case of an input point against a plane through three
/// input points; nullopt for other kinds.
std::optional<int> point_side(const PlaneRec& plane, const VertexRec& v) {
  if (plane.kind != PlaneRec::Kind::kThreePoints || v.kind != VertexRec::Kind::kPoint)
    return std::nullopt;
  const int s = orient3d(plane.pts[0], plane.pts[1], plane.pts[2], v.p);
  return plane.negated ? -s : s;
}

}  // namespace

bool contains_point(const PlaneRec& plane, Vec3 q) {
  return plane.kind == PlaneRec::Kind::kThreePoints &&
         std::find(plane.pts.begin(), plane.pts.end(), q) != plane.pts.end();
}

/// The same plane by construction (same three points, or the same coefficients), in either
/// orientation.
bool same_plane(const PlaneRec& a, const PlaneRec& b) {
  if (a.kind != b.kind) return false;
  if (a.kind == PlaneRec::Kind::kThreePoints)
    return std::all_of(a.pts.begin(), a.pts.end(), [&](Vec3 q) { return contains_point(b, q); });
  if (a.kind == PlaneRec::Kind::kCoefficients)
    return a.pts[0] == b.pts[0] && a.pts[1].x == b.pts[1].x;
  return a.lazy == b.lazy;
}

/// True when v lies on the plane by construction: one of its defining points or planes is
/// the plane's own (decided without arithmetic; degenerate contacts make this common).
bool on_plane_by_construction(const PlaneRec& plane, const PolytopeData& poly, const VertexRec& v) {
  if (v.kind == VertexRec::Kind::kPoint) return contains_point(plane, v.p);
  if (v.line_plane >= 0 && contains_point(plane, v.line[0]) && contains_point(plane, v.line[1]))
    return true;
  return std::any_of(v.planes.begin(), v.planes.end(),
                     [&](int i) { return same_plane(poly.planes[i], plane); });
}

int side_of(const PlaneRec& plane, const PolytopeData& poly, const VertexRec& v) {
  if (auto s = filtered_side(plane, v)) return *s;
  if (on_plane_by_construction(plane, poly, v)) return 0;
  if (auto s = point_side(plane, v)) return *s;
  if (auto s = refined_side(plane, poly, v)) return *s;
  return exact_side(plane, exact_point(poly, v));
}

}  // namespace voussoir::detail
