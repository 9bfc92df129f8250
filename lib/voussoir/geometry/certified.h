// Certified floating-point arithmetic: doubles and double-doubles that carry a rigorous
// bound on their distance to the exact real value they stand for.
//
// Written by hand: no Debian-packaged library offers double-double arithmetic with
// rigorous running error bounds (CGAL's Interval_nt is double precision only; MPFR is two
// orders of magnitude slower for the few hundred operations a polytope volume needs).
//
// Requirements on the build: IEEE-754 binary64 with round-to-nearest, and no contraction of
// a*b+c into fused multiply-adds (the project compiles with -ffp-contract=off); the
// error-free transformations below rely on every operation being rounded as written.
//
// Error bounds follow Joldes, Muller and Popescu, "Tight and rigorous error bounds for basic
// building blocks of double-word arithmetic", ACM TOMS 44(2), 2017, with generous safety
// factors; bounds are themselves computed in double and then inflated by kInflate, which
// dominates the rounding errors of the few operations that compute them. kTiny absorbs
// underflow (values below ~1e-290 never occur in geometry measured in model units, but the
// bound stays valid if they do).
#pragma once

#include <array>
#include <cmath>
#include <limits>
#include <optional>

/// Certified double and double-double arithmetic with rigorous error bounds.
namespace voussoir::certified {

inline constexpr double kU = 0x1p-53;              ///< unit roundoff of binary64
inline constexpr double kU2 = 0x1p-106;            ///< its square
inline constexpr double kInflate = 1.0 + 0x1p-48;  ///< covers rounding in the bound itself
inline constexpr double kTiny = 0x1p-1000;         ///< absolute slack for underflow

/// s + e == a + b exactly, s = fl(a + b).
inline void two_sum(double a, double b, double& s, double& e) {
  s = a + b;
  const double bb = s - a;
  e = (a - (s - bb)) + (b - bb);
}

/// s + e == a + b exactly, provided |a| >= |b| or a == 0.
inline void fast_two_sum(double a, double b, double& s, double& e) {
  s = a + b;
  e = b - (s - a);
}

/// p + e == a * b exactly (barring overflow/underflow).
inline void two_prod(double a, double b, double& p, double& e) {
  p = a * b;
#if defined(__FMA__)
  e = std::fma(a, b, -p);
#else
  constexpr double kSplit = 134217729.0;  // 2^27 + 1 (Dekker/Veltkamp splitting)
  const double ca = kSplit * a, cb = kSplit * b;
  const double ah = ca - (ca - a), al = a - ah;
  const double bh = cb - (cb - b), bl = b - bh;
  e = ((ah * bh - p) + ah * bl + al * bh) + al * bl;
#endif
}

/// A double v together with a bound e: the exact value lies in [v - e, v + e]. Used for
/// the fast filters of geometric predicates.
struct ApproxD {
  double v = 0;  ///< the approximation
  double e = 0;  ///< the bound on its error

  ApproxD() = default;
  /// An exact double: x, error 0.
  constexpr ApproxD(double x) : v(x), e(0) {}  // NOLINT: an exact double
  /// x with error at most err.
  constexpr ApproxD(double x, double err) : v(x), e(err) {}

  /// Upper bound on the magnitude of the exact value.
  double abs_bound() const { return std::fabs(v) + e; }
  /// Sign if certain, otherwise nullopt.
  std::optional<int> sign() const {
    if (e == 0) return v > 0 ? 1 : (v < 0 ? -1 : 0);
    if (std::fabs(v) > e * kInflate) return v > 0 ? 1 : -1;
    return std::nullopt;
  }
};

/// Certified arithmetic: the result's bound covers the operands' bounds and the rounding.
///@{
inline ApproxD operator+(ApproxD a, ApproxD b) {
  const double s = a.v + b.v;
  return {s, (a.e + b.e + kU * std::fabs(s)) * kInflate + kTiny};
}
inline ApproxD operator-(ApproxD a) { return {-a.v, a.e}; }
inline ApproxD operator-(ApproxD a, ApproxD b) { return a + (-b); }
inline ApproxD operator*(ApproxD a, ApproxD b) {
  const double p = a.v * b.v;
  if ((a.v == 0 && a.e == 0) || (b.v == 0 && b.e == 0)) return {0.0, 0};
  const double err = std::fabs(a.v) * b.e + std::fabs(b.v) * a.e + a.e * b.e + kU * std::fabs(p);
  return {p, err * kInflate + kTiny};
}
///@}
/// Certified quotient; nullopt when b's enclosure contains zero.
inline std::optional<ApproxD> divide(ApproxD a, ApproxD b) {
  const double blow = (std::fabs(b.v) - b.e * kInflate) * (1 - 4 * kU);
  if (!(blow > 0)) return std::nullopt;
  if (a.v == 0 && a.e == 0) return ApproxD(0.0);  // exactly zero
  const double q = a.v / b.v;
  const double err = (a.e + std::fabs(q) * b.e) * kInflate / blow + kU * std::fabs(q);
  return ApproxD(q, err * kInflate + kTiny);
}

/// An unevaluated sum hi + lo with |lo| <= ulp(hi)/2 (a "double-word" number).
struct DD {
  /// The leading part and the remainder.
  ///@{
  double hi = 0, lo = 0;
  ///@}
  DD() = default;
  /// The double h, exactly.
  constexpr DD(double h) : hi(h), lo(0) {}  // NOLINT: implicit by design
  /// h + l (with |l| <= ulp(h)/2).
  constexpr DD(double h, double l) : hi(h), lo(l) {}
  /// Upper bound on |hi + lo|.
  double abs_bound() const { return (std::fabs(hi) + std::fabs(lo)) * kInflate; }
  /// hi + lo rounded to a double.
  double to_double() const { return hi + lo; }
};

/// Accurate double-word addition (relative error <= 3u^2 + 13u^3).
inline DD dd_add(DD x, DD y) {
  double sh, sl, th, tl;
  two_sum(x.hi, y.hi, sh, sl);
  two_sum(x.lo, y.lo, th, tl);
  sl += th;
  fast_two_sum(sh, sl, sh, sl);
  sl += tl;
  fast_two_sum(sh, sl, sh, sl);
  return {sh, sl};
}

/// The negation of a double-word number (exact).
inline DD dd_neg(DD x) { return {-x.hi, -x.lo}; }

/// Double-word multiplication (absolute error well below 16u^2 |x||y|).
inline DD dd_mul(DD x, DD y) {
  double ch, cl;
  two_prod(x.hi, y.hi, ch, cl);
  cl += x.hi * y.lo + x.lo * y.hi;
  fast_two_sum(ch, cl, ch, cl);
  return {ch, cl};
}

/// A double-double value v together with a bound e: the exact value lies in [v - e, v + e].
struct ApproxDD {
  DD v;          ///< the approximation
  double e = 0;  ///< the bound on its error

  ApproxDD() = default;
  /// An exact double: x, error 0.
  ApproxDD(double x) : v(x), e(0) {}  // NOLINT: an exact double
  /// x with error at most err.
  ApproxDD(DD x, double err) : v(x), e(err) {}

  /// Upper bound on the magnitude of the exact value.
  double abs_bound() const { return v.abs_bound() + e; }
  /// Sign if certain, otherwise nullopt.
  std::optional<int> sign() const {
    const double m = v.hi;  // |lo| <= ulp(hi)/2 so the sign of hi is the sign of v unless hi == 0
    if (e == 0) return m > 0 ? 1 : (m < 0 ? -1 : 0);
    if (std::fabs(m) * (1 - 4 * kU) > e * kInflate) return m > 0 ? 1 : -1;
    return std::nullopt;
  }
};

/// True if x is a plain double known exactly.
inline bool is_exact_double(const ApproxDD& x) { return x.e == 0 && x.v.lo == 0; }

/// Certified double-double arithmetic: the result's bound covers the operands' and the rounding.
///@{
inline ApproxDD operator+(const ApproxDD& a, const ApproxDD& b) {
  const DD s = dd_add(a.v, b.v);
  if (is_exact_double(a) && is_exact_double(b)) return {s, 0};  // two_sum is error-free
  const double err = a.e + b.e + 8 * kU2 * s.abs_bound();
  return {s, err * kInflate + kTiny};
}
inline ApproxDD operator-(const ApproxDD& a) { return {dd_neg(a.v), a.e}; }
inline ApproxDD operator-(const ApproxDD& a, const ApproxDD& b) { return a + (-b); }
inline ApproxDD operator*(const ApproxDD& a, const ApproxDD& b) {
  const DD p = dd_mul(a.v, b.v);
  // two_prod is error-free unless the product's rounding error underflows.
  if (is_exact_double(a) && is_exact_double(b) && std::fabs(p.hi) >= 0x1p-968) return {p, 0};
  if ((is_exact_double(a) && a.v.hi == 0) || (is_exact_double(b) && b.v.hi == 0))
    return {DD(0.0), 0};
  const double ma = a.v.abs_bound(), mb = b.v.abs_bound();
  const double err = ma * b.e + mb * a.e + a.e * b.e + 16 * kU2 * ma * mb;
  return {p, err * kInflate + kTiny};
}
///@}

/// Certified quotient a / b; nullopt when b's enclosure contains zero.
inline std::optional<ApproxDD> divide(const ApproxDD& a, const ApproxDD& b) {
  const double bmag = std::fabs(b.v.hi) * (1 - 4 * kU);
  if (!(bmag > b.e * kInflate) || b.v.hi == 0) return std::nullopt;
  if (is_exact_double(a) && a.v.hi == 0) return ApproxDD(0.0);  // exactly zero
  const double blow = (bmag - b.e * kInflate) * (1 - 4 * kU);   // lower bound on |b|, |b*|
  // Quotient of the centres: two Newton-like correction steps, then an a-posteriori bound
  // from the certified residual a - q b (a, b taken as exact here).
  const double q0 = a.v.hi / b.v.hi;
  const ApproxDD ac(a.v, 0), bc(b.v, 0);
  const ApproxDD r0 = ac - bc * ApproxDD(q0);
  const double q1 = r0.v.hi / b.v.hi;
  DD q;
  two_sum(q0, q1, q.hi, q.lo);
  const ApproxDD qq(q, 0);
  const ApproxDD res = ac - bc * qq;
  const double centre_err = (res.v.abs_bound() + res.e) * kInflate / blow;  // |a/b - q|
  const double qmag = q.abs_bound() + centre_err;                           // >= |a/b|
  const double prop_err = (a.e + qmag * b.e) * kInflate / blow;             // |a*/b* - a/b|
  return ApproxDD(q, (centre_err + prop_err) * kInflate + kTiny);
}

/// a - b exactly, as a double-double (TwoSum is error-free).
inline ApproxDD exact_difference(double a, double b) {
  DD d;
  two_sum(a, -b, d.hi, d.lo);
  return ApproxDD(d, 0);
}

/// The triple product a . (b x c), certified.
inline ApproxDD triple_product(const std::array<ApproxDD, 3>& a, const std::array<ApproxDD, 3>& b,
                               const std::array<ApproxDD, 3>& c) {
  return a[0] * (b[1] * c[2] - b[2] * c[1]) + a[1] * (b[2] * c[0] - b[0] * c[2]) +
         a[2] * (b[0] * c[1] - b[1] * c[0]);
}

/// The double nearest to the exact value enclosed by x, when that is certain (the enclosure
/// lies strictly inside one rounding interval); nullopt otherwise.
inline std::optional<double> round_certified(const ApproxDD& x) {
  double s, r;
  two_sum(x.v.hi, x.v.lo, s, r);  // s + r == hi + lo exactly, s = RN(hi + lo)
  if (x.e == 0 && r == 0) return s;
  if (s == 0) return std::nullopt;
  constexpr double inf = std::numeric_limits<double>::infinity();
  const double gap = std::fmin(s - std::nextafter(s, -inf), std::nextafter(s, inf) - s);
  const double half_gap = gap * 0.5;  // exact: a power of two times a gap
  if ((std::fabs(r) + x.e) * kInflate < half_gap) return s;
  return std::nullopt;
}

}  // namespace voussoir::certified
