// Exact vectors from double data, and correctly rounded angles between them.
#pragma once

#include <array>
#include <span>

#include <mpfr.h>

#include "voussoir/geometry/certified.h"
#include "voussoir/geometry/rational.h"
#include "voussoir/geometry/vec3.h"

namespace voussoir {

/// An MPFR number of a given precision, freed on scope exit.
struct MpfrFloat {
  mpfr_t v;
  explicit MpfrFloat(mpfr_prec_t precision) { mpfr_init2(v, precision); }
  ~MpfrFloat() { mpfr_clear(v); }
  MpfrFloat(const MpfrFloat&) = delete;
  MpfrFloat& operator=(const MpfrFloat&) = delete;
};

/// A vector with exact rational components.
using ExactVec3 = std::array<Rational, 3>;

/// Twice the vector area of a closed loop, exactly: sum of p_k x p_{k+1}. For a planar
/// polygon it is exactly parallel to the plane's normal.
ExactVec3 exact_vector_area2(std::span<const Vec3> loop);

/// A certified double-double enclosure of a number known to `correct_bits` relative bits
/// (|x - exact| <= 2^-correct_bits |x|).
certified::ApproxDD to_enclosure(mpfr_srcptr x, mpfr_prec_t correct_bits);

/// The angle between two non-zero exact vectors, in degrees, computed in MPFR until it can
/// be rounded correctly to the nearest double (Ziv's strategy). `out`, if given, receives
/// the angle with at least `out`'s precision minus 4 correct bits (for summing).
double angle_degrees(const ExactVec3& u, const ExactVec3& w, mpfr_ptr out = nullptr);

}  // namespace voussoir
