// Deterministic elementary functions: the same bits on every x86-64 CPU.
//
// glibc chooses FMA/AVX2 versions of sin, cos, tan, asin, acos, atan, atan2, exp, expm1, log,
// log2 and pow (and so of sinh, cosh, ...) at run time, and their last bits differ between
// processors. A last-bit difference in the optimisation stages grows into different meshes,
// clusters and template counts. So no result of voussoir may depend on those functions:
// everything transcendental goes through this module instead (docs/determinism.md).
//
// Where each function comes from:
//   sin, cos, sincos, tan, asin, acos, atan, atan2, exp, log, pow, sinh, cosh, asinh
//       SLEEF 3.5 (Debian libsleef3), its deterministic scalar functions
//       Sleef_cinz_<f>d1_u10purec: portable C without FMA and without CPU dispatch, error
//       at most 1.0 ULP. They return the same bits on every x86-64 processor.
//   hypot
//       here: a power-of-two scaling (exact) and one correctly rounded square root, so it is
//       made of IEEE basic operations only (error below 1 ULP, no overflow or underflow).
// Correctly rounded values, where a reported number needs them (angles of the metrics), are
// computed with MPFR in geometry/exact_vector.h.
#pragma once

/// Deterministic elementary functions: the same bits on every x86-64 CPU.
namespace voussoir::dmath {

/// Sine of x radians.
double sin(double x);
/// Cosine of x radians.
double cos(double x);
/// Sine and cosine of x radians.
struct SinCos {
  /// sin x and cos x.
  ///@{
  double sin = 0, cos = 1;
  ///@}
};
/// Sine and cosine of x radians, at once.
SinCos sincos(double x);
/// Sine and cosine of an angle in degrees, reduced exactly to [-45°, 45°] first: multiples of
/// 90° give exactly 0 and ±1 (sincos(pi) cannot: pi is not a double).
SinCos sincos_deg(double degrees);
/// Tangent of x radians.
double tan(double x);
/// Arc sine in [-pi/2, pi/2] radians.
double asin(double x);
/// Arc cosine in [0, pi] radians.
double acos(double x);
/// Arc tangent in [-pi/2, pi/2] radians.
double atan(double x);
/// The angle of the point (x, y) in (-pi, pi] radians, as std::atan2(y, x).
double atan2(double y, double x);
/// e^x.
double exp(double x);
/// Natural logarithm.
double log(double x);
/// x^y, as std::pow.
double pow(double x, double y);
/// Hyperbolic sine.
double sinh(double x);
/// Hyperbolic cosine.
double cosh(double x);
/// Inverse hyperbolic sine.
double asinh(double x);
/// sqrt(x^2 + y^2) without intermediate overflow or underflow.
double hypot(double x, double y);

}  // namespace voussoir::dmath
