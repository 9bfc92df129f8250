// Deterministic elementary functions (geometry/dmath.h): accuracy against MPFR's correctly
// rounded values, exact degree reduction, hypot's edge cases, and the bits themselves.
#include "voussoir/geometry/dmath.h"

#include <gtest/gtest.h>
#include <mpfr.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>
#include <vector>

namespace voussoir {
namespace {

using Mpfr1 = int (*)(mpfr_ptr, mpfr_srcptr, mpfr_rnd_t);
using Mpfr2 = int (*)(mpfr_ptr, mpfr_srcptr, mpfr_srcptr, mpfr_rnd_t);

/// f(x) correctly rounded to a double (MPFR at 53 bits, round to nearest).
double correctly_rounded(Mpfr1 f, double x) {
  mpfr_t r, a;
  mpfr_inits2(53, r, a, static_cast<mpfr_ptr>(nullptr));
  mpfr_set_d(a, x, MPFR_RNDN);
  f(r, a, MPFR_RNDN);
  const double out = mpfr_get_d(r, MPFR_RNDN);
  mpfr_clears(r, a, static_cast<mpfr_ptr>(nullptr));
  return out;
}
double correctly_rounded(Mpfr2 f, double x, double y) {
  mpfr_t r, a, b;
  mpfr_inits2(53, r, a, b, static_cast<mpfr_ptr>(nullptr));
  mpfr_set_d(a, x, MPFR_RNDN);
  mpfr_set_d(b, y, MPFR_RNDN);
  f(r, a, b, MPFR_RNDN);
  const double out = mpfr_get_d(r, MPFR_RNDN);
  mpfr_clears(r, a, b, static_cast<mpfr_ptr>(nullptr));
  return out;
}

/// |a - b| in units of the last place of b.
double ulps(double a, double b) {
  if (a == b) return 0;
  return std::abs(a - b) /
         (std::nextafter(std::abs(b), std::numeric_limits<double>::infinity()) - std::abs(b));
}

/// Inputs from -r to r, irregularly spaced (not multiples of simple fractions).
std::vector<double> samples(double r, int n = 2000) {
  std::vector<double> x;
  for (int i = 0; i < n; ++i) x.push_back(r * (2.0 * i / (n - 1) - 1) + r * 1e-7 * (i % 7));
  return x;
}

TEST(Dmath, WithinOneUlpOfTheCorrectlyRoundedValue) {
  struct Case {
    const char* name;
    double (*f)(double);
    Mpfr1 reference;
    double range;
  };
  const Case cases[] = {
      {"sin", dmath::sin, mpfr_sin, 20},    {"cos", dmath::cos, mpfr_cos, 20},
      {"tan", dmath::tan, mpfr_tan, 1.5},   {"asin", dmath::asin, mpfr_asin, 1},
      {"acos", dmath::acos, mpfr_acos, 1},  {"atan", dmath::atan, mpfr_atan, 50},
      {"exp", dmath::exp, mpfr_exp, 50},    {"sinh", dmath::sinh, mpfr_sinh, 20},
      {"cosh", dmath::cosh, mpfr_cosh, 20}, {"asinh", dmath::asinh, mpfr_asinh, 1e3}};
  for (const Case& c : cases)
    for (double x : samples(c.range))
      if (std::abs(x) <= c.range)
        EXPECT_LE(ulps(c.f(x), correctly_rounded(c.reference, x)), 1.0)
            << c.name << "(" << x << ")";
  for (double x : samples(1e6))
    if (x > 0)
      EXPECT_LE(ulps(dmath::log(x), correctly_rounded(mpfr_log, x)), 1.0) << "log(" << x << ")";
  for (double y : samples(3, 60))
    for (double x : samples(3, 60)) {
      EXPECT_LE(ulps(dmath::atan2(y, x), correctly_rounded(mpfr_atan2, y, x)), 1.0)
          << "atan2(" << y << ", " << x << ")";
      EXPECT_LE(ulps(dmath::hypot(x, y), correctly_rounded(mpfr_hypot, x, y)), 1.0)
          << "hypot(" << x << ", " << y << ")";
      if (x > 0)
        EXPECT_LE(ulps(dmath::pow(x, y), correctly_rounded(mpfr_pow, x, y)), 1.0)
            << "pow(" << x << ", " << y << ")";
    }
}

TEST(Dmath, SincosMatchesSinAndCosToAnUlp) {
  for (double x : samples(30)) {
    const dmath::SinCos s = dmath::sincos(x);
    EXPECT_LE(ulps(s.sin, correctly_rounded(mpfr_sin, x)), 1.0) << x;
    EXPECT_LE(ulps(s.cos, correctly_rounded(mpfr_cos, x)), 1.0) << x;
  }
}

TEST(Dmath, DegreesReduceExactly) {
  // Multiples of 90° are exact, in any turn and either sign.
  const double expect[4][2] = {{0, 1}, {1, 0}, {0, -1}, {-1, 0}};  // sin, cos at 0, 90, 180, 270
  for (int turn = -3; turn <= 3; ++turn)
    for (int q = 0; q < 4; ++q) {
      const dmath::SinCos s = dmath::sincos_deg(360.0 * turn + 90.0 * q);
      EXPECT_EQ(s.sin, expect[q][0]) << 360 * turn + 90 * q;
      EXPECT_EQ(s.cos, expect[q][1]) << 360 * turn + 90 * q;
    }
  // Elsewhere, within an ulp of sin and cos of the exact angle in degrees.
  mpfr_t a, r;
  mpfr_inits2(200, a, r, static_cast<mpfr_ptr>(nullptr));
  for (double deg : samples(1000)) {
    const dmath::SinCos s = dmath::sincos_deg(deg);
    mpfr_const_pi(a, MPFR_RNDN);
    mpfr_mul_d(a, a, deg, MPFR_RNDN);
    mpfr_div_ui(a, a, 180, MPFR_RNDN);
    mpfr_sin(r, a, MPFR_RNDN);
    const double sin_ref = mpfr_get_d(r, MPFR_RNDN);
    mpfr_cos(r, a, MPFR_RNDN);
    const double cos_ref = mpfr_get_d(r, MPFR_RNDN);
    // Absolute tolerance of an ulp of 1 near the zeros, where the relative error of the
    // rounded angle is larger.
    EXPECT_LE(std::abs(s.sin - sin_ref), std::max(2 * 0x1p-52 * std::abs(sin_ref), 0x1p-53)) << deg;
    EXPECT_LE(std::abs(s.cos - cos_ref), std::max(2 * 0x1p-52 * std::abs(cos_ref), 0x1p-53)) << deg;
  }
  mpfr_clears(a, r, static_cast<mpfr_ptr>(nullptr));
  EXPECT_TRUE(std::isnan(dmath::sincos_deg(std::numeric_limits<double>::quiet_NaN()).sin));
}

TEST(Dmath, HypotHasNoOverflowOrUnderflowAndKeepsTheSpecialCases) {
  constexpr double inf = std::numeric_limits<double>::infinity(),
                   nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(dmath::hypot(3, 4), 5);
  EXPECT_EQ(dmath::hypot(-3, 4), 5);
  EXPECT_EQ(dmath::hypot(0, 0), 0);
  EXPECT_EQ(dmath::hypot(0, -2.5), 2.5);
  EXPECT_EQ(dmath::hypot(1e300, 1e300), correctly_rounded(mpfr_hypot, 1e300, 1e300));
  EXPECT_EQ(dmath::hypot(3e-310, 4e-310), correctly_rounded(mpfr_hypot, 3e-310, 4e-310));
  EXPECT_EQ(dmath::hypot(inf, nan), inf);
  EXPECT_EQ(dmath::hypot(nan, -inf), inf);
  EXPECT_TRUE(std::isnan(dmath::hypot(nan, 1)));
  EXPECT_EQ(dmath::hypot(1, 1e-200), 1);
}

TEST(Dmath, TheBitsAreSLEEFsDeterministicOnes) {
  // The same bits on every x86-64 CPU is what dmath is for; these pin them, so that a change
  // of SLEEF (or of the reduction code) that would change voussoir's results shows up here.
  auto bits = [](double x) { return std::bit_cast<std::uint64_t>(x); };
  EXPECT_EQ(bits(dmath::sin(1.0)), bits(0.8414709848078965));
  EXPECT_EQ(bits(dmath::cos(1.0)), bits(0.5403023058681398));
  EXPECT_EQ(bits(dmath::atan2(1.0, 3.0)), bits(0.3217505543966422));
  EXPECT_EQ(bits(dmath::exp(0.5)), bits(1.6487212707001282));
  EXPECT_EQ(bits(dmath::log(10.0)), bits(2.302585092994046));
  EXPECT_EQ(bits(dmath::sincos_deg(30).sin), bits(dmath::sin(30 * (std::numbers::pi / 180))));
}

// The unscaled fast path must give the bits of the power-of-two-scaled formula, which is what
// hypot computed before it existed: scaling changes no rounding while nothing under- or
// overflows.
TEST(Dmath, HypotFastPathHasTheBitsOfTheScaledFormula) {
  auto scaled = [](double x, double y) {
    x = std::fabs(x), y = std::fabs(y);
    if (x < y) std::swap(x, y);
    const int e = std::ilogb(x);
    const double xs = std::scalbn(x, -e), ys = std::scalbn(y, -e);
    return std::scalbn(std::sqrt(xs * xs + ys * ys), e);
  };
  std::uint64_t state = 0x9E3779B97F4A7C15ull;  // splitmix64: the same draws everywhere
  auto next = [&] {
    std::uint64_t z = (state += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  };
  for (int i = 0; i < 200000; ++i) {
    // Mantissa and exponent drawn separately: exponents from -420 to 420, around the bounds.
    const auto draw = [&] {
      const double m = 1 + static_cast<double>(next() >> 12) * 0x1p-52;
      return std::ldexp((next() & 1) ? m : -m, static_cast<int>(next() % 841) - 420);
    };
    const double x = draw(), y = i % 3 == 0 ? x * (1 + 0x1p-30) : draw();
    ASSERT_EQ(std::bit_cast<std::uint64_t>(dmath::hypot(x, y)),
              std::bit_cast<std::uint64_t>(scaled(x, y)))
        << std::hexfloat << x << ", " << y;
  }
}

}  // namespace
}  // namespace voussoir
