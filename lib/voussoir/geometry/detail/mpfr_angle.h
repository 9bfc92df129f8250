// MPFR helpers of the exact angles (internal): an RAII MPFR number, enclosures of MPFR values,
// and the correctly rounded angle with its high-precision value for summing.
#pragma once

#include <mpfr.h>

#include "voussoir/geometry/certified.h"
#include "voussoir/geometry/exact_vector.h"

namespace voussoir::detail {

/// An MPFR number of a given precision, freed on scope exit.
struct MpfrFloat {
  mpfr_t v;
  explicit MpfrFloat(mpfr_prec_t precision) { mpfr_init2(v, precision); }
  ~MpfrFloat() { mpfr_clear(v); }
  MpfrFloat(const MpfrFloat&) = delete;
  MpfrFloat& operator=(const MpfrFloat&) = delete;
};

/// A certified double-double enclosure of a number known to `correct_bits` relative bits
/// (|x - exact| <= 2^-correct_bits |x|).
certified::ApproxDD to_enclosure(mpfr_srcptr x, mpfr_prec_t correct_bits);

/// angle_degrees(u, w), and in `out` (if not null) the angle with at least `out`'s precision
/// minus 4 correct bits (for summing).
double angle_degrees(const ExactVec3& u, const ExactVec3& w, mpfr_ptr out);

}  // namespace voussoir::detail
