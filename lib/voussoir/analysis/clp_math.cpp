// The elementary functions that CLP's and CoinUtils' objects call, renamed from glibc's
// (cmake/deterministic_clp.cmake), so that the LPs' results do not depend on the CPU: written
// here because CLP offers no hook for them.
#include "voussoir/geometry/dmath.h"

extern "C" {

double voussoir_clp_pow(double x, double y) { return voussoir::dmath::pow(x, y); }
double voussoir_clp_exp(double x) { return voussoir::dmath::exp(x); }
double voussoir_clp_log(double x) { return voussoir::dmath::log(x); }
double voussoir_clp_log10(double x) {
  return voussoir::dmath::log(x) * 0.43429448190325182765;  // 1 / ln 10
}
double voussoir_clp_sin(double x) { return voussoir::dmath::sin(x); }
double voussoir_clp_cos(double x) { return voussoir::dmath::cos(x); }
double voussoir_clp_atan(double x) { return voussoir::dmath::atan(x); }
}
