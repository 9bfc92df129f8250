#include "voussoir/geometry/dmath.h"

#include <sleef.h>

#include <cmath>
#include <numbers>
#include <utility>

namespace voussoir::dmath {

double sin(double x) { return Sleef_cinz_sind1_u10purec(x); }
double cos(double x) { return Sleef_cinz_cosd1_u10purec(x); }
SinCos sincos(double x) {
  const Sleef_double_2 r = Sleef_cinz_sincosd1_u10purec(x);
  return {r.x, r.y};
}
SinCos sincos_deg(double degrees) {
  if (!std::isfinite(degrees)) return sincos(degrees);  // NaN
  double r = std::fmod(degrees, 360.0);                 // exact
  const double quadrant = std::nearbyint(r / 90);       // r - 90 q is exact: |r| < 360
  r -= 90 * quadrant;
  const SinCos a = sincos(r * (std::numbers::pi / 180));
  switch (((static_cast<int>(quadrant) % 4) + 4) % 4) {
    case 0:
      return a;
    case 1:
      return {a.cos, -a.sin};
    case 2:
      return {-a.sin, -a.cos};
    default:
      return {-a.cos, a.sin};
  }
}
double tan(double x) { return Sleef_cinz_tand1_u10purec(x); }
double asin(double x) { return Sleef_cinz_asind1_u10purec(x); }
double acos(double x) { return Sleef_cinz_acosd1_u10purec(x); }
double atan(double x) { return Sleef_cinz_atand1_u10purec(x); }
double atan2(double y, double x) { return Sleef_cinz_atan2d1_u10purec(y, x); }
double exp(double x) { return Sleef_cinz_expd1_u10purec(x); }
double log(double x) { return Sleef_cinz_logd1_u10purec(x); }
double pow(double x, double y) { return Sleef_cinz_powd1_u10purec(x, y); }
double sinh(double x) { return Sleef_cinz_sinhd1_u10purec(x); }
double cosh(double x) { return Sleef_cinz_coshd1_u10purec(x); }
double asinh(double x) { return Sleef_cinz_asinhd1_u10purec(x); }

// Written here: SLEEF's deterministic hypot is accurate to 3.5 ULP only, and glibc's, though
// not CPU-dispatched today, would break the simple rule that tests/tools/determinism_test.cpp
// checks (no libm function but the exactly specified ones). Scale by a power of two (exact),
// take one correctly rounded square root, scale back.
double hypot(double x, double y) {
  x = std::fabs(x);
  y = std::fabs(y);
  if (std::isinf(x) || std::isinf(y)) return INFINITY;
  if (std::isnan(x) || std::isnan(y)) return x + y;
  if (x < y) std::swap(x, y);
  if (y == 0) return x;
  // Within [2^-400, 2^400] no square under- or overflows, so scaling by a power of two would
  // change no rounding: the unscaled formula gives the same bits, faster.
  constexpr double lo = 0x1p-400, hi = 0x1p400;
  if (x <= hi && y >= lo) return std::sqrt(x * x + y * y);
  const int e = std::ilogb(x);
  const double xs = std::scalbn(x, -e), ys = std::scalbn(y, -e);  // xs in [1, 2)
  return std::scalbn(std::sqrt(xs * xs + ys * ys), e);
}

}  // namespace voussoir::dmath
