// The rotation step of Kabsch's alignment, shared by geometry/rigid.cpp and the solver's
// polygon-shape constraints (internal, not installed).
#pragma once

#include <Eigen/Core>
#include <Eigen/SVD>

namespace voussoir::detail {

/// The rotation R (never a reflection) maximising trace(R H) for the cross-covariance
/// H = sum from_i to_i^T of two centred point sets: R from_i best matches to_i.
inline Eigen::Matrix3d rotation_from_covariance(const Eigen::Matrix3d& h) {
  Eigen::JacobiSVD<Eigen::Matrix3d> svd(h, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d d = Eigen::Matrix3d::Identity();
  if ((svd.matrixV() * svd.matrixU().transpose()).determinant() < 0) d(2, 2) = -1;  // no reflection
  return svd.matrixV() * d * svd.matrixU().transpose();
}

}  // namespace voussoir::detail
