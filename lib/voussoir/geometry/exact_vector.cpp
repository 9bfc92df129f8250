#include "voussoir/geometry/exact_vector.h"

#include "voussoir/geometry/detail/mpfr_angle.h"

#include <cmath>
#include <stdexcept>

namespace voussoir {

ExactVec3 exact_vector_area2(std::span<const Vec3> loop) {
  ExactVec3 n{Rational(0), Rational(0), Rational(0)};
  for (std::size_t k = 0; k < loop.size(); ++k) {
    const Vec3 a = loop[k], b = loop[(k + 1) % loop.size()];
    const Rational ax(a.x), ay(a.y), az(a.z), bx(b.x), by(b.y), bz(b.z);
    n[0] += ay * bz - az * by;
    n[1] += az * bx - ax * bz;
    n[2] += ax * by - ay * bx;
  }
  return n;
}

namespace detail {

certified::ApproxDD to_enclosure(mpfr_srcptr x, mpfr_prec_t correct_bits) {
  MpfrFloat rest(mpfr_get_prec(x));
  const double hi = mpfr_get_d(x, MPFR_RNDN);
  mpfr_sub_d(rest.v, x, hi, MPFR_RNDN);  // exact: hi is the leading part of x
  const double lo = mpfr_get_d(rest.v, MPFR_RNDN);
  certified::DD d;
  certified::two_sum(hi, lo, d.hi, d.lo);
  const double err =
      std::fabs(lo) * 0x1p-52 + std::ldexp(std::fabs(hi), -static_cast<int>(correct_bits) + 1);
  return certified::ApproxDD(d, err * certified::kInflate + certified::kTiny);
}

double angle_degrees(const ExactVec3& u, const ExactVec3& w, mpfr_ptr out) {
  const Rational dot = u[0] * w[0] + u[1] * w[1] + u[2] * w[2];
  const Rational cx = u[1] * w[2] - u[2] * w[1], cy = u[2] * w[0] - u[0] * w[2],
                 cz = u[0] * w[1] - u[1] * w[0];
  const Rational cross2 = cx * cx + cy * cy + cz * cz;
  const Rational u2 = u[0] * u[0] + u[1] * u[1] + u[2] * u[2];
  const Rational w2 = w[0] * w[0] + w[1] * w[1] + w[2] * w[2];
  if (u2 == 0 || w2 == 0) throw std::invalid_argument("angle of a zero vector");
  if (cross2 == 0) {  // parallel: exactly 0 or 180 degrees
    const double r = dot > 0 ? 0.0 : 180.0;
    if (out) mpfr_set_d(out, r, MPFR_RNDN);
    return r;
  }
  const mpfr_prec_t want = out ? mpfr_get_prec(out) + 8 : 0;
  for (mpfr_prec_t p = std::max<mpfr_prec_t>(128, want);; p *= 2) {
    // angle = atan2(|u x w|, u . w) * 180 / pi. Each step is correctly rounded; the total
    // relative error stays below 2^(4-p) (atan2 is well conditioned in relative terms).
    MpfrFloat y(p), x(p), a(p), pi(p);
    mpfr_set_q(y.v, cross2.get_mpq_t(), MPFR_RNDN);
    mpfr_sqrt(y.v, y.v, MPFR_RNDN);
    mpfr_set_q(x.v, dot.get_mpq_t(), MPFR_RNDN);
    mpfr_atan2(a.v, y.v, x.v, MPFR_RNDN);
    mpfr_mul_ui(a.v, a.v, 180, MPFR_RNDN);
    mpfr_const_pi(pi.v, MPFR_RNDN);
    mpfr_div(a.v, a.v, pi.v, MPFR_RNDN);
    if (mpfr_can_round(a.v, p - 4, MPFR_RNDN, MPFR_RNDZ, 53 + 1)) {
      if (out) mpfr_set(out, a.v, MPFR_RNDN);
      return mpfr_get_d(a.v, MPFR_RNDN);
    }
  }
}

}  // namespace detail

double angle_degrees(const ExactVec3& u, const ExactVec3& w) {
  return detail::angle_degrees(u, w, nullptr);
}

}  // namespace voussoir
