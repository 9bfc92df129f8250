#include "voussoir/mesh/polygon.h"

#include <algorithm>
#include <cmath>

namespace voussoir {

Vec3 vector_area2(std::span<const Vec3> loop) {
  Vec3 n{};
  for (std::size_t k = 0; k < loop.size(); ++k) n += cross(loop[k], loop[(k + 1) % loop.size()]);
  return n;
}

Vec3 newell_normal(std::span<const Vec3> loop) {
  // Relative to the centroid, for accuracy far from the origin.
  const Vec3 c = vertex_centroid(loop);
  Vec3 n{};
  for (std::size_t k = 0; k < loop.size(); ++k)
    n += cross(loop[k] - c, loop[(k + 1) % loop.size()] - c);
  const double len = norm(n);
  return len > 0 ? n / len : n;
}

Vec3 vertex_centroid(std::span<const Vec3> loop) {
  Vec3 c{};
  for (const Vec3& p : loop) c += p;
  return loop.empty() ? c : c / static_cast<double>(loop.size());
}

double planarity_deviation(std::span<const Vec3> loop) {
  const Vec3 c = vertex_centroid(loop), n = newell_normal(loop);
  double d = 0;
  for (const Vec3& p : loop) d = std::max(d, std::fabs(dot(p - c, n)));
  return d;
}

}  // namespace voussoir
