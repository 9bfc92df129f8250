#include "voussoir/geometry/rigid.h"

#include <Eigen/Dense>

#include <stdexcept>

#include "voussoir/geometry/detail/kabsch.h"

namespace voussoir {

RigidTransform RigidTransform::inverse() const {
  RigidTransform inv;
  inv.r = {r[0], r[3], r[6], r[1], r[4], r[7], r[2], r[5], r[8]};  // transpose
  const Vec3 mt = -t;
  inv.t = {inv.r[0] * mt.x + inv.r[1] * mt.y + inv.r[2] * mt.z,
           inv.r[3] * mt.x + inv.r[4] * mt.y + inv.r[5] * mt.z,
           inv.r[6] * mt.x + inv.r[7] * mt.y + inv.r[8] * mt.z};
  return inv;
}

RigidTransform RigidTransform::after(const RigidTransform& o) const {
  RigidTransform c;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      c.r[3 * i + j] = r[3 * i] * o.r[j] + r[3 * i + 1] * o.r[3 + j] + r[3 * i + 2] * o.r[6 + j];
  c.t = apply(o.t);
  return c;
}

std::array<double, 16> RigidTransform::matrix() const {
  return {r[0], r[1], r[2], t.x, r[3], r[4], r[5], t.y, r[6], r[7], r[8], t.z, 0, 0, 0, 1};
}

RigidTransform best_rigid_transform(std::span<const Vec3> from, std::span<const Vec3> to) {
  if (from.size() != to.size() || from.size() < 3)
    throw std::invalid_argument("best_rigid_transform: need at least 3 corresponding points");
  Eigen::Vector3d cf = Eigen::Vector3d::Zero(), ct = Eigen::Vector3d::Zero();
  for (std::size_t i = 0; i < from.size(); ++i) {
    cf += Eigen::Vector3d(from[i].x, from[i].y, from[i].z);
    ct += Eigen::Vector3d(to[i].x, to[i].y, to[i].z);
  }
  cf /= static_cast<double>(from.size());
  ct /= static_cast<double>(to.size());
  Eigen::Matrix3d h = Eigen::Matrix3d::Zero();  // covariance of the centred point sets
  for (std::size_t i = 0; i < from.size(); ++i)
    h += (Eigen::Vector3d(from[i].x, from[i].y, from[i].z) - cf) *
         (Eigen::Vector3d(to[i].x, to[i].y, to[i].z) - ct).transpose();
  const Eigen::Matrix3d rot = detail::rotation_from_covariance(h);
  const Eigen::Vector3d tr = ct - rot * cf;
  RigidTransform out;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) out.r[3 * i + j] = rot(i, j);
  out.t = {tr.x(), tr.y(), tr.z()};
  return out;
}

double alignment_residual(const RigidTransform& t, std::span<const Vec3> from,
                          std::span<const Vec3> to) {
  double s = 0;
  for (std::size_t i = 0; i < from.size(); ++i) {
    const Vec3 d = t.apply(from[i]) - to[i];
    s += dot(d, d);
  }
  return s;
}

}  // namespace voussoir
