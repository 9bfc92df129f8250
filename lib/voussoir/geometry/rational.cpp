#include "voussoir/geometry/rational.h"

#include <mpfr.h>

#include <cmath>

namespace voussoir {

double round_to_nearest(const Rational& q) {
  mpfr_t r;
  mpfr_init2(r, 53);
  mpfr_set_q(r, q.get_mpq_t(), MPFR_RNDN);    // one correct rounding to 53 bits
  const double d = mpfr_get_d(r, MPFR_RNDN);  // exact: r already has 53 bits
  mpfr_clear(r);
  return d;
}

certified::ApproxDD to_enclosure(const Rational& q) {
  const double h = q.get_d();  // truncation: |q - h| < ulp(h)
  const Rational r = q - Rational(h);
  if (r == 0) return certified::ApproxDD(h);  // q is a double
  const double l = r.get_d();
  certified::DD v;
  certified::two_sum(h, l, v.hi, v.lo);
  // |q - (h + l)| = |r - l| < ulp(l) <= 2^-52 |l|.
  return certified::ApproxDD(v, std::fabs(l) * 0x1p-51 + certified::kTiny);
}

std::string to_string(const Rational& q) {
  Rational c(q);
  c.canonicalize();
  return c.get_str();
}

}  // namespace voussoir
