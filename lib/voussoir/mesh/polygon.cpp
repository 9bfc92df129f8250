#include "voussoir/mesh/polygon.h"

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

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

std::pair<Vec3, Vec3> bounding_box(std::span<const Vec3> points) {
  Vec3 lo = points[0], hi = points[0];
  for (const Vec3& p : points) {
    lo = {std::min(lo.x, p.x), std::min(lo.y, p.y), std::min(lo.z, p.z)};
    hi = {std::max(hi.x, p.x), std::max(hi.y, p.y), std::max(hi.z, p.z)};
  }
  return {lo, hi};
}

FittedPlane best_fit_plane(std::span<const Vec3> loop) {
  const Vec3 c = vertex_centroid(loop);
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (const Vec3& p : loop) {
    const Eigen::Vector3d d(p.x - c.x, p.y - c.y, p.z - c.z);
    cov += d * d.transpose();
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(cov);
  if (eig.info() != Eigen::Success)
    throw std::runtime_error("best_fit_plane: eigen-decomposition failed");
  const Eigen::Vector3d v = eig.eigenvectors().col(0);  // smallest eigenvalue first
  Vec3 n = normalized(Vec3{v.x(), v.y(), v.z()});
  if (dot(n, newell_normal(loop)) < 0) n = -n;
  return {c, n};
}

namespace {
double point_segment_distance(Vec3 p, Vec3 a, Vec3 b) {
  const Vec3 d = b - a;
  const double len2 = dot(d, d);
  const double t = len2 > 0 ? std::clamp(dot(p - a, d) / len2, 0.0, 1.0) : 0.0;
  return norm(p - (a + t * d));
}
}  // namespace

double point_polygon_distance(Vec3 p, std::span<const Vec3> loop) {
  const Vec3 n = newell_normal(loop), c = vertex_centroid(loop);
  const double h = dot(p - c, n);
  const Vec3 q = p - h * n;  // projection onto the plane
  bool inside = true;
  for (std::size_t k = 0; k < loop.size() && inside; ++k) {
    const Vec3 a = loop[k], b = loop[(k + 1) % loop.size()];
    if (dot(cross(b - a, q - a), n) < 0) inside = false;
  }
  if (inside) return std::fabs(h);
  double d = std::numeric_limits<double>::infinity();
  for (std::size_t k = 0; k < loop.size(); ++k)
    d = std::min(d, point_segment_distance(p, loop[k], loop[(k + 1) % loop.size()]));
  return d;
}

}  // namespace voussoir
