// Exact rational numbers (GMP) and their correctly rounded conversion to double.
#pragma once

#include <gmpxx.h>

#include <string>

#include "voussoir/geometry/certified.h"

namespace voussoir {

/// An exact rational number. Every finite double converts to it exactly.
using Rational = mpq_class;

/// The double nearest to q (ties to even), computed with MPFR.
double round_to_nearest(const Rational& q);

/// A certified double-double enclosure of q (error about 2^-104 |q|).
certified::ApproxDD to_enclosure(const Rational& q);

/// Canonical text "p/q" (or "p" for integers) — equal strings mean equal values.
std::string to_string(const Rational& q);

}  // namespace voussoir
