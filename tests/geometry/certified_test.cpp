// Certified arithmetic (certified.h) against exact rational arithmetic.
//
// Every ApproxD / ApproxDD stands for an exact real value: for an exact double that is the
// double itself, for a synthetic enclosure some chosen point of it (often an endpoint, the
// worst case), and for the result of an operation the exact result of the same operation
// on the exact values of the operands. For ~100 000 seeded random operand pairs (mixed
// magnitudes 1e-20..1e20, both signs, nearly cancelling pairs, chains of previous results)
// each of +, -, * and divide must enclose that exact value; sign() must never be wrong;
// divide must refuse divisors whose enclosure contains zero; round_certified must return
// either nothing or exactly the correctly rounded exact value. The error-free
// transformations must be error-free.
#include "voussoir/geometry/certified.h"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <iostream>
#include <limits>
#include <optional>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "voussoir/geometry/rational.h"

namespace voussoir::certified {
namespace {

using Rng = std::mt19937_64;
constexpr double kInf = std::numeric_limits<double>::infinity();

// ---- helpers --------------------------------------------------------------------------

std::string hex(double x) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%a", x);
  return buf;
}

Rational q(double x) { return Rational(x); }
Rational centre(const ApproxD& a) { return q(a.v); }
Rational centre(const ApproxDD& a) { return q(a.v.hi) + q(a.v.lo); }
double head(const ApproxD& a) { return a.v; }
double head(const ApproxDD& a) { return a.v.hi; }
bool finite(const ApproxD& a) { return std::isfinite(a.v) && std::isfinite(a.e); }
bool finite(const ApproxDD& a) {
  return std::isfinite(a.v.hi) && std::isfinite(a.v.lo) && std::isfinite(a.e);
}
std::string show(const ApproxD& a) { return hex(a.v) + " +- " + hex(a.e); }
std::string show(const ApproxDD& a) {
  return hex(a.v.hi) + " + " + hex(a.v.lo) + " +- " + hex(a.e);
}

/// Spacing of the doubles just above |x|.
double ulp_above(double x) {
  x = std::fabs(x);
  return std::nextafter(x, kInf) - x;
}

/// Does the enclosure contain x? (Exact; a non-finite or negative bound never does.)
template <class A>
bool encloses(const A& a, const Rational& x) {
  if (!finite(a) || !(a.e >= 0)) return false;
  return abs(x - centre(a)) <= q(a.e);
}

/// Does the enclosure contain zero?
template <class A>
bool contains_zero(const A& a) {
  return abs(centre(a)) <= q(a.e);
}

double uniform(Rng& g, double lo, double hi) {
  return std::uniform_real_distribution<double>(lo, hi)(g);
}
int uniform_int(Rng& g, int lo, int hi) { return std::uniform_int_distribution<int>(lo, hi)(g); }

/// A random double: mostly a full 53-bit mantissa with magnitude 2^-66..2^66 (about
/// 1e-20..1e20) and a random sign; sometimes a short mantissa (exact results and ties are
/// then common), sometimes zero.
double random_double(Rng& g) {
  const int kind = uniform_int(g, 0, 99);
  double x;
  if (kind == 0) return 0.0;
  if (kind < 12) {
    x = std::ldexp(double(uniform_int(g, 1, 64)), uniform_int(g, -20, 20));
  } else {
    const double m = 1.0 + double(g() >> 12) * 0x1p-52;  // exact: 52 random bits
    x = std::ldexp(m, uniform_int(g, -66, 66));
  }
  return (g() & 1) ? -x : x;
}

/// A double close to -x (nearly cancelling with x): a few ulps away, or a small relative
/// perturbation.
double nearly_negated(Rng& g, double x) {
  if (x == 0) return random_double(g);  // (ulps of zero would be subnormal)
  double y = -x;
  if (uniform_int(g, 0, 1) == 0) {
    const int k = uniform_int(g, -4, 4);
    for (int i = 0; i < std::abs(k); ++i) y = std::nextafter(y, k > 0 ? kInf : -kInf);
  } else {
    y = -(x + x * std::ldexp(uniform(g, -1, 1), -uniform_int(g, 1, 60)));
  }
  return y;
}

/// A normalised double-double hi + lo with a random low part.
DD random_dd(Rng& g, double hi) {
  if (hi == 0) return DD(0.0);
  const double l = hi * std::ldexp(uniform(g, -1, 1), -uniform_int(g, 53, 60));
  DD r;
  two_sum(hi, l, r.hi, r.lo);
  return r;
}

// ---- values with their exact meaning -------------------------------------------------

template <class A>
struct Tracked {
  A a;
  Rational x;     // the exact value a stands for
  int depth = 0;  // operations since the leaves
};

/// A synthetic inexact enclosure around a centre, standing for a point of it (an endpoint
/// half the time). The relative width spans many orders of magnitude; one in ten contains
/// zero.
template <class A>
Tracked<A> synthetic(Rng& g, const A& centre_only, int min_bits, int max_bits) {
  Tracked<A> t;
  t.a = centre_only;
  const Rational c = centre(centre_only);
  const double h = std::fabs(head(centre_only));
  double e;
  if (h == 0 || uniform_int(g, 0, 9) == 0) {
    e = (h == 0 ? 1.0 : h) * std::ldexp(uniform(g, 1, 4), uniform_int(g, -2, 2));  // may contain 0
  } else {
    e = h * std::ldexp(uniform(g, 0.5, 1), -uniform_int(g, min_bits, max_bits));
  }
  t.a.e = e;
  switch (uniform_int(g, 0, 3)) {
    case 0:
      t.x = c + q(e);
      break;
    case 1:
      t.x = c - q(e);
      break;
    case 2:
      t.x = c;
      break;
    default:
      t.x = c + q(e) * Rational(uniform_int(g, -1024, 1024), 1024);
      break;
  }
  return t;
}

enum class Op { kAdd, kSub, kMul, kDiv };
const char* op_name(Op op) {
  switch (op) {
    case Op::kAdd:
      return "+";
    case Op::kSub:
      return "-";
    case Op::kMul:
      return "*";
    default:
      return "/";
  }
}

struct Counters {
  long checked = 0;        // results checked
  long divisions = 0;      // divide calls
  long refused = 0;        // divide returned nullopt
  long zero_divisors = 0;  // divisor enclosure contains zero (must be refused)
  long rounded = 0;        // round_certified succeeded
  long round_attempts = 0;
  long sign_known = 0;
  long failures = 0;
};

/// Checks one result against its exact value; returns an empty string if all is well.
template <class A>
std::string check_value(const A& r, const Rational& x, Counters& c) {
  std::ostringstream out;
  ++c.checked;
  if (!finite(r) || !(r.e >= 0)) out << " non-finite or negative enclosure " << show(r) << ";";
  if (!encloses(r, x))
    out << " enclosure " << show(r) << " misses the exact value " << to_string(x) << ";";
  if (auto s = r.sign()) {
    ++c.sign_known;
    if (*s != sgn(x)) out << " sign() " << *s << " but the exact sign is " << sgn(x) << ";";
  }
  if constexpr (std::is_same_v<A, ApproxDD>) {
    if (r.v.hi == 0 ? r.v.lo != 0 : !(std::fabs(r.v.lo) <= 0.5 * ulp_above(r.v.hi)))
      out << " not normalised: " << show(r) << ";";
    ++c.round_attempts;
    if (auto d = round_certified(r)) {
      ++c.rounded;
      if (*d != round_to_nearest(x))
        out << " round_certified " << hex(*d) << " but the nearest double is "
            << hex(round_to_nearest(x)) << ";";
    }
  }
  return out.str();
}

/// Applies op to a and b, checks the result, and returns it if there is one.
template <class A>
std::optional<Tracked<A>> apply_and_check(Op op, const Tracked<A>& a, const Tracked<A>& b,
                                          Counters& c, std::string& failure) {
  Tracked<A> r;
  r.depth = std::max(a.depth, b.depth) + 1;
  switch (op) {
    case Op::kAdd:
      r.a = a.a + b.a;
      r.x = a.x + b.x;
      break;
    case Op::kSub:
      r.a = a.a - b.a;
      r.x = a.x - b.x;
      break;
    case Op::kMul:
      r.a = a.a * b.a;
      r.x = a.x * b.x;
      break;
    case Op::kDiv: {
      ++c.divisions;
      const std::optional<A> d = divide(a.a, b.a);
      const bool zero_inside = contains_zero(b.a);
      c.zero_divisors += zero_inside;
      if (!d) {
        ++c.refused;
        // Refusing is always allowed, but not for exact non-zero divisors or divisors whose
        // enclosure excludes zero by a factor two: divide must be useful.
        if (b.a.e == 0 && head(b.a) != 0) failure += " refused an exact non-zero divisor;";
        if (abs(centre(b.a)) > 2 * q(b.a.e)) failure += " refused a divisor well away from zero;";
        return std::nullopt;
      }
      if (zero_inside) failure += " accepted a divisor whose enclosure contains 0;";
      if (b.x == 0) {
        failure += " accepted a divisor whose exact value is 0;";
        return std::nullopt;
      }
      r.a = *d;
      r.x = a.x / b.x;
      break;
    }
  }
  failure += check_value(r.a, r.x, c);
  return r;
}

template <class A>
std::string describe(const Tracked<A>& t) {
  return show(t.a) + " standing for " + to_string(t.x) + " (depth " + std::to_string(t.depth) + ")";
}

/// The randomized test shared by ApproxD and ApproxDD: `pairs` operand pairs, each combined
/// with +, -, * and divide. Synthetic enclosures have relative widths 2^-min_bits ..
/// 2^-max_bits (and one in ten contains zero).
template <class A>
Counters random_operations(std::uint64_t seed, int pairs, int min_bits, int max_bits) {
  Rng g(seed);
  Counters c;
  std::vector<Tracked<A>> pool;  // previous results, inexact in general
  std::size_t next_slot = 0;
  constexpr std::size_t kPool = 2048;

  auto exact_leaf = [&](double d) {
    Tracked<A> t;
    t.a = A(d);
    t.x = q(d);
    return t;
  };
  auto make_centre = [&](double d) {
    if constexpr (std::is_same_v<A, ApproxDD>)
      return ApproxDD(random_dd(g, d), 0);
    else
      return ApproxD(d, 0);
  };
  auto fresh = [&]() -> Tracked<A> {
    const int kind = uniform_int(g, 0, 9);
    if (kind < 4 || pool.empty()) return exact_leaf(random_double(g));
    if (kind < 7) return synthetic(g, make_centre(random_double(g)), min_bits, max_bits);
    return pool[uniform_int(g, 0, static_cast<int>(pool.size()) - 1)];
  };
  // A partner nearly cancelling a (b ≈ -a, or b ≈ a for the subtraction), exact or not.
  auto partner = [&](const Tracked<A>& a) -> Tracked<A> {
    A b;
    if constexpr (std::is_same_v<A, ApproxDD>) {
      double lo = -a.a.v.lo;
      if (lo != 0 && uniform_int(g, 0, 1) == 0) {  // a few ulps of the low part away
        const int k = uniform_int(g, -4, 4);
        for (int i = 0; i < std::abs(k); ++i) lo = std::nextafter(lo, k > 0 ? kInf : -kInf);
      } else {  // a relative perturbation of 2^-53 .. 2^-104
        lo += a.a.v.hi * std::ldexp(uniform(g, -1, 1), -uniform_int(g, 53, 104));
      }
      DD v;
      two_sum(-a.a.v.hi, lo, v.hi, v.lo);
      b = ApproxDD(v, 0);
    } else {
      b = ApproxD(nearly_negated(g, a.a.v), 0);
    }
    Tracked<A> t = uniform_int(g, 0, 1) == 0 ? Tracked<A>{b, centre(b), 0}
                                             : synthetic(g, b, min_bits, max_bits);
    if (uniform_int(g, 0, 1) == 0) {  // b ≈ +a instead
      t.a = -t.a;
      t.x = -t.x;
    }
    return t;
  };

  for (int i = 0; i < pairs; ++i) {
    const Tracked<A> a = fresh();
    const Tracked<A> b = uniform_int(g, 0, 3) == 0 ? partner(a) : fresh();
    for (Op op : {Op::kAdd, Op::kSub, Op::kMul, Op::kDiv}) {
      std::string failure;
      const auto r = apply_and_check(op, a, b, c, failure);
      if (!failure.empty()) {
        ++c.failures;
        if (c.failures <= 10)
          ADD_FAILURE() << "pair " << i << ": a " << op_name(op) << " b:" << failure
                        << "\n  a = " << describe(a) << "\n  b = " << describe(b);
      }
      // Keep moderate results for later pairs (bounded depth keeps the rationals small and
      // the magnitudes far from overflow and underflow).
      if (r && r->depth < 4 && finite(r->a)) {
        const double h = std::fabs(head(r->a));
        if (h == 0 || (h > 1e-100 && h < 1e100)) {
          if (pool.size() < kPool)
            pool.push_back(*r);
          else
            pool[next_slot++ % kPool] = *r;
        }
      }
    }
  }
  return c;
}

void report(const char* what, const Counters& c) {
  std::cout << "[Certified] " << what << ": " << c.checked << " results checked, " << c.divisions
            << " divisions (" << c.zero_divisors << " divisors containing 0, " << c.refused
            << " refused), sign known for " << c.sign_known;
  if (c.round_attempts)
    std::cout << ", round_certified succeeded on " << c.rounded << " of " << c.round_attempts;
  std::cout << "; failures: " << c.failures << std::endl;
  testing::Test::RecordProperty("checked", static_cast<int>(c.checked));
  testing::Test::RecordProperty("zero_divisors", static_cast<int>(c.zero_divisors));
}

// ---- tests ----------------------------------------------------------------------------

TEST(Certified, ApproxDDOperationsEncloseExactResults) {
  const Counters c = random_operations<ApproxDD>(0xc0ffee01, 100000, 60, 110);
  report("ApproxDD", c);
  EXPECT_EQ(c.failures, 0);
  EXPECT_GT(c.zero_divisors, 1000);  // the refusal path is exercised
  EXPECT_GT(c.checked, 390000);
}

TEST(Certified, ApproxDOperationsEncloseExactResults) {
  const Counters c = random_operations<ApproxD>(0xc0ffee02, 100000, 8, 55);
  report("ApproxD", c);
  EXPECT_EQ(c.failures, 0);
  EXPECT_GT(c.zero_divisors, 1000);
  EXPECT_GT(c.checked, 390000);
}

TEST(Certified, ExactZeroResults) {
  // (x y) z - x (y z) and a - a are exactly zero but their enclosures need not be centred
  // on zero: they must contain it, sign() must not claim a non-zero sign, and dividing by
  // them must be refused.
  Rng g(0xc0ffee03);
  int refused_dd = 0, refused_d = 0;
  for (int i = 0; i < 20000; ++i) {
    const double x = random_double(g), y = random_double(g), z = random_double(g);
    const ApproxDD dd =
        (ApproxDD(x) * ApproxDD(y)) * ApproxDD(z) - ApproxDD(x) * (ApproxDD(y) * ApproxDD(z));
    const ApproxD d =
        (ApproxD(x) * ApproxD(y)) * ApproxD(z) - ApproxD(x) * (ApproxD(y) * ApproxD(z));
    const DD xd = random_dd(g, x);
    const ApproxDD w = ApproxDD(xd, std::fabs(y)) - ApproxDD(xd, std::fabs(y));
    for (const ApproxDD& v : {dd, w}) {
      ASSERT_TRUE(encloses(v, Rational(0))) << show(v);
      const auto s = v.sign();
      EXPECT_TRUE(!s || *s == 0) << show(v);
      const bool refused = !divide(ApproxDD(1.0), v);
      EXPECT_TRUE(refused) << show(v);
      refused_dd += refused;
      const auto r = round_certified(v);
      EXPECT_TRUE(!r || *r == 0.0) << show(v);
    }
    ASSERT_TRUE(encloses(d, Rational(0))) << show(d);
    const auto s = d.sign();
    EXPECT_TRUE(!s || *s == 0) << show(d);
    const bool refused = !divide(ApproxD(1.0), d);
    EXPECT_TRUE(refused) << show(d);
    refused_d += refused;
  }
  EXPECT_EQ(refused_dd, 40000);
  EXPECT_EQ(refused_d, 20000);
}

TEST(Certified, DivideRefusesDivisorsContainingZero) {
  // Enclosures that contain zero, including ones touching it exactly at an endpoint.
  Rng g(0xc0ffee04);
  for (int i = 0; i < 20000; ++i) {
    const double v = random_double(g);
    const double e = std::fabs(v) * (i % 3 == 0 ? 1.0 : uniform(g, 1, 8)) + (v == 0 ? 1.0 : 0.0);
    EXPECT_FALSE(divide(ApproxDD(random_double(g)), ApproxDD(DD(v), e)))
        << hex(v) << " +- " << hex(e);
    EXPECT_FALSE(divide(ApproxD(random_double(g)), ApproxD(v, e))) << hex(v) << " +- " << hex(e);
    EXPECT_FALSE(ApproxDD(DD(v), e).sign()) << hex(v) << " +- " << hex(e);
    EXPECT_FALSE(ApproxD(v, e).sign()) << hex(v) << " +- " << hex(e);
  }
  EXPECT_FALSE(divide(ApproxDD(1.0), ApproxDD(0.0)));
  EXPECT_FALSE(divide(ApproxD(1.0), ApproxD(0.0)));
  // Exact zero has a known sign.
  EXPECT_EQ(ApproxDD(0.0).sign(), 0);
  EXPECT_EQ(ApproxD(0.0).sign(), 0);
}

TEST(Certified, ErrorFreeTransformations) {
  Rng g(0xc0ffee05);
  for (int i = 0; i < 100000; ++i) {
    const double a = random_double(g);
    const double b = i % 4 == 0 ? nearly_negated(g, a) : random_double(g);
    double s, e;
    two_sum(a, b, s, e);
    ASSERT_EQ(s, a + b);
    ASSERT_EQ(q(s) + q(e), q(a) + q(b)) << hex(a) << " " << hex(b);
    ASSERT_LE(std::fabs(e), 0.5 * ulp_above(s)) << hex(a) << " " << hex(b);
    const double big = std::fabs(a) >= std::fabs(b) ? a : b, small = big == a ? b : a;
    fast_two_sum(big, small, s, e);
    ASSERT_EQ(q(s) + q(e), q(a) + q(b)) << hex(a) << " " << hex(b);
    double p;
    two_prod(a, b, p, e);
    ASSERT_EQ(p, a * b);
    ASSERT_EQ(q(p) + q(e), q(a) * q(b)) << hex(a) << " " << hex(b);
    // The double-word building blocks meet their stated bounds.
    const DD x = random_dd(g, a),
             y = i % 4 == 0 ? DD(-x.hi, nearly_negated(g, x.lo)) : random_dd(g, b);
    const Rational xy_sum = q(x.hi) + q(x.lo) + q(y.hi) + q(y.lo);
    const DD sum = dd_add(x, y);
    const double u = kU;
    ASSERT_LE(abs(q(sum.hi) + q(sum.lo) - xy_sum), abs(xy_sum) * q(3 * u * u + 13 * u * u * u))
        << hex(x.hi) << " " << hex(x.lo) << " " << hex(y.hi) << " " << hex(y.lo);
    const Rational xy_prod = (q(x.hi) + q(x.lo)) * (q(y.hi) + q(y.lo));
    const DD prod = dd_mul(x, y);
    ASSERT_LE(abs(q(prod.hi) + q(prod.lo) - xy_prod), abs(xy_prod) * q(16 * kU2))
        << hex(x.hi) << " " << hex(x.lo) << " " << hex(y.hi) << " " << hex(y.lo);
  }
}

TEST(Certified, RoundCertifiedEdgeCases) {
  // Exact doubles round to themselves.
  for (double d : {1.0, -3.5, 0x1p-1000, 0x1.fffffffffffffp+1023, 0.1})
    EXPECT_EQ(round_certified(ApproxDD(d)), d);
  // A tie (1 + 2^-53 is the midpoint between 1 and its successor) and enclosures
  // straddling a midpoint: nothing, or the correct answer.
  const ApproxDD tie(DD(1.0, 0x1p-53), 0);
  const auto t = round_certified(tie);
  EXPECT_TRUE(!t || *t == 1.0);
  const ApproxDD straddle(DD(1.0, 0x1p-53), 0x1p-80);
  EXPECT_FALSE(round_certified(straddle));
  // Just below a power of two the gap below is half the gap above: 1 - 2^-54 - 2^-60
  // rounds down to the predecessor of 1, 1 - 2^-55 up to 1.
  const Rational below = Rational(1) - q(0x1p-54) - q(0x1p-60);
  ApproxDD nb;
  two_sum(1.0, -0x1p-54 - 0x1p-60, nb.v.hi, nb.v.lo);
  ASSERT_EQ(centre(nb), below);
  EXPECT_EQ(round_certified(nb), 1 - 0x1p-53);  // below the midpoint 1 - 2^-54
  two_sum(1.0, -0x1p-55, nb.v.hi, nb.v.lo);
  EXPECT_EQ(round_certified(nb), 1.0);  // above it
  // Near-ties in both directions from random doubles: never a wrong answer.
  Rng g(0xc0ffee06);
  for (int i = 0; i < 20000; ++i) {
    const double h = random_double(g);
    if (h == 0) continue;
    // Half the gap to the next double of larger or of smaller magnitude (they differ at
    // powers of two), slightly perturbed: x is near a rounding boundary.
    const double up = 0.5 * ulp_above(h),
                 down = 0.5 * (std::fabs(h) - std::nextafter(std::fabs(h), 0.0));
    double off = (g() & 1) ? up : -down;
    off *= 1 + std::ldexp(uniform(g, -1, 1), -uniform_int(g, 1, 50));
    ApproxDD x;
    two_sum(h, h > 0 ? off : -off, x.v.hi, x.v.lo);
    x.e = uniform_int(g, 0, 1) ? 0.0 : std::fabs(h) * std::ldexp(1.0, -uniform_int(g, 60, 110));
    const Rational exact = centre(x) + (g() & 1 ? q(x.e) : -q(x.e));
    if (const auto d = round_certified(x)) {
      EXPECT_EQ(*d, round_to_nearest(exact)) << show(x);
    }
  }
}

TEST(Certified, RoundCertifiedIsUsefulOnGenericValues) {
  // Generic values — like the terms of a volume: 3x3 determinants of random doubles, and
  // chains of sums, products and quotients starting from a product of two random doubles
  // — must almost always round without an exact fallback. (Every success is also checked
  // against the exact rounding.) Plain sums of two doubles are not generic in this sense:
  // when their exponents are close the exact sum is often exactly halfway between two
  // doubles, which round_certified declines to decide; that rate is printed, not required.
  Rng g(0xc0ffee07);
  int ok = 0, total = 0, wrong = 0;
  auto count = [&](const ApproxDD& v, const Rational& x) {
    ++total;
    if (const auto r = round_certified(v)) {
      ++ok;
      wrong += *r != round_to_nearest(x);
    }
  };
  for (int i = 0; i < 50000; ++i) {
    std::array<double, 9> m;
    for (double& d : m) d = uniform(g, -1, 1);
    // (Explicit result types: gmpxx expression templates must not outlive their operands.)
    auto det = [&]<class T>(T) -> T {
      std::array<T, 9> e;
      for (int k = 0; k < 9; ++k) e[k] = T(m[k]);
      return e[0] * (e[4] * e[8] - e[5] * e[7]) - e[1] * (e[3] * e[8] - e[5] * e[6]) +
             e[2] * (e[3] * e[7] - e[4] * e[6]);
    };
    count(det(ApproxDD()), det(Rational()));
  }
  for (int i = 0; i < 50000; ++i) {
    const double d0 = uniform(g, 0.5, 2), d1 = uniform(g, 0.5, 2);
    ApproxDD v = ApproxDD(d0) * ApproxDD(d1);
    Rational x = q(d0) * q(d1);
    const int steps = uniform_int(g, 0, 5);
    for (int s = 0; s < steps; ++s) {
      const double d = uniform(g, 0.5, 2);  // positive: no cancellation
      switch (uniform_int(g, 0, 2)) {
        case 0:
          v = v + ApproxDD(d);
          x += q(d);
          break;
        case 1:
          v = v * ApproxDD(d);
          x *= q(d);
          break;
        default:
          v = *divide(v, ApproxDD(d));
          x /= q(d);
          break;
      }
    }
    count(v, x);
  }
  int sums_ok = 0;
  for (int i = 0; i < 10000; ++i)
    sums_ok +=
        round_certified(ApproxDD(uniform(g, 0.5, 2)) + ApproxDD(uniform(g, 0.5, 2))).has_value();
  std::cout << "[Certified] round_certified succeeded on " << ok << " of " << total
            << " generic values (and on " << sums_ok << " of 10000 sums of two doubles)"
            << std::endl;
  testing::Test::RecordProperty("round_certified_successes", ok);
  EXPECT_EQ(wrong, 0);
  EXPECT_GT(ok, total * 0.99);
}

TEST(Certified, UnderflowKeepsEnclosures) {
  // certified.h: "kTiny absorbs underflow (values below ~1e-290 never occur ..., but the
  // bound stays valid if they do)". Products whose exact value or rounding error lies below
  // the subnormal range must still be enclosed, and their sign must not be misreported.
  const double cases[][2] = {{0x1.0000000000001p-540, 0x1.0000000000001p-540},  // exact ~ 2^-1080
                             {0x1.0000000000001p-520, 0x1.0000000000001p-520},  // subnormal product
                             {0x1.fffffffffffffp-600, -0x1.0000000000001p-460},
                             {0x1p-537, 0x1p-537}};
  for (const auto& c : cases) {
    const Rational x = q(c[0]) * q(c[1]);
    const ApproxDD dd = ApproxDD(c[0]) * ApproxDD(c[1]);
    EXPECT_TRUE(encloses(dd, x)) << hex(c[0]) << " * " << hex(c[1]) << " = " << show(dd);
    const auto s = dd.sign();
    EXPECT_TRUE(!s || *s == sgn(x)) << hex(c[0]) << " * " << hex(c[1]) << ": sign " << *s;
    const auto r = round_certified(dd);
    EXPECT_TRUE(!r || *r == round_to_nearest(x))
        << hex(c[0]) << " * " << hex(c[1]) << ": " << hex(*r);
    const ApproxD d = ApproxD(c[0]) * ApproxD(c[1]);
    EXPECT_TRUE(encloses(d, x)) << hex(c[0]) << " * " << hex(c[1]) << " = " << show(d);
    const auto sd = d.sign();
    EXPECT_TRUE(!sd || *sd == sgn(x)) << hex(c[0]) << " * " << hex(c[1]) << ": sign " << *sd;
  }
}

}  // namespace
}  // namespace voussoir::certified
