#include "voussoir/geometry/rational.h"

#include <mpfr.h>

namespace voussoir {

double round_to_nearest(const Rational& q) {
  mpfr_t r;
  mpfr_init2(r, 53);
  mpfr_set_q(r, q.get_mpq_t(), MPFR_RNDN);  // one correct rounding to 53 bits
  const double d = mpfr_get_d(r, MPFR_RNDN);  // exact: r already has 53 bits
  mpfr_clear(r);
  return d;
}

std::string to_string(const Rational& q) {
  Rational c(q);
  c.canonicalize();
  return c.get_str();
}

}  // namespace voussoir
