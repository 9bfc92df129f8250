// Internal: certified multiple-precision numbers (MPFR through Boost.Multiprecision, stack
// storage), the middle tier between double-doubles and exact rationals. Used where a
// double-double enclosure is too loose — slivers whose vertices are ill-conditioned
// intersections of nearly coplanar planes — at a fraction of the cost of exact arithmetic.
#pragma once

#include <boost/multiprecision/mpfr.hpp>

#include <cmath>
#include <optional>

#include "voussoir/geometry/certified.h"
#include "voussoir/geometry/rational.h"

namespace voussoir::detail {

/// About 250 bits, every operation correctly rounded to nearest.
using MpFloat = boost::multiprecision::number<
    boost::multiprecision::mpfr_float_backend<75, boost::multiprecision::allocate_stack>,
    boost::multiprecision::et_off>;

/// An MpFloat v with a bound e: the exact value lies in [v - e, v + e].
struct ApproxMP {
  MpFloat v;
  double e = 0;

  ApproxMP() : v(0) {}
  ApproxMP(double x) : v(x), e(0) {}  // NOLINT: an exact double
  ApproxMP(MpFloat x, double err) : v(std::move(x)), e(err) {}

  /// Relative rounding error of one operation (round to nearest at this precision).
  static double unit() {
    static const double u =
        std::ldexp(1.0, 1 - static_cast<int>(mpfr_get_prec(MpFloat(0).backend().data())));
    return u;
  }
  /// A power of two >= |v| (0 for v = 0): cheap, from the exponent.
  double abs_bound_v() const { return magnitude(v); }
  std::optional<int> sign() const {
    const int s = v.sign();
    if (e == 0 || s == 0) return e == 0 ? std::optional<int>(s) : std::nullopt;
    if (0.5 * magnitude(v) > e * certified::kInflate) return s;  // |v| >= half that power
    return std::nullopt;
  }

  static double magnitude(const MpFloat& x) {
    if (x.sign() == 0) return 0;
    return std::ldexp(1.0, static_cast<int>(mpfr_get_exp(x.backend().data())));
  }
};

inline ApproxMP operator+(const ApproxMP& a, const ApproxMP& b) {
  MpFloat s = a.v + b.v;
  const double mag = ApproxMP::magnitude(s);
  return {std::move(s),
          (a.e + b.e + ApproxMP::unit() * mag) * certified::kInflate + certified::kTiny};
}
inline ApproxMP operator-(const ApproxMP& a) { return {MpFloat(-a.v), a.e}; }
inline ApproxMP operator-(const ApproxMP& a, const ApproxMP& b) { return a + (-b); }
inline ApproxMP operator*(const ApproxMP& a, const ApproxMP& b) {
  MpFloat p = a.v * b.v;
  const double ma = a.abs_bound_v(), mb = b.abs_bound_v();
  const double err = ma * b.e + mb * a.e + a.e * b.e + ApproxMP::unit() * ma * mb;
  return {std::move(p), err * certified::kInflate + certified::kTiny};
}

/// Certified quotient; nullopt when b's enclosure contains zero.
inline std::optional<ApproxMP> divide(const ApproxMP& a, const ApproxMP& b) {
  const double bmag = 0.5 * ApproxMP::magnitude(b.v);  // <= |b.v|
  const double blow = (bmag - b.e * certified::kInflate) * (1 - 4 * certified::kU);
  if (!(blow > 0)) return std::nullopt;
  MpFloat q = a.v / b.v;
  const double qmag = ApproxMP::magnitude(q);
  const double err = (a.e + qmag * b.e) * certified::kInflate / blow + ApproxMP::unit() * qmag;
  return ApproxMP(std::move(q), err * certified::kInflate + certified::kTiny);
}

/// A rational as an enclosure (one correct rounding).
inline ApproxMP to_approx_mp(const Rational& q) {
  MpFloat x;
  mpfr_set_q(x.backend().data(), q.get_mpq_t(), MPFR_RNDN);
  const double mag = ApproxMP::magnitude(x);
  return {std::move(x), ApproxMP::unit() * mag + certified::kTiny};
}

/// The enclosure as a double-double (the value split into two doubles, the rest added to e).
inline certified::ApproxDD to_approx_dd(const ApproxMP& x) {
  const double hi = x.v.convert_to<double>();
  const MpFloat rest = x.v - MpFloat(hi);
  const double lo = rest.convert_to<double>();
  certified::DD d;
  certified::two_sum(hi, lo, d.hi, d.lo);
  const double err = x.e + std::fabs(lo) * 0x1p-52 + certified::kTiny;
  return {d, err * certified::kInflate};
}

}  // namespace voussoir::detail
