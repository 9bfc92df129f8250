// Rigid motions: the best rotation and translation between corresponding point sets.
#pragma once

#include <array>
#include <span>

#include "voussoir/geometry/vec3.h"

namespace voussoir {

/// x -> R x + t with R a rotation (row-major).
struct RigidTransform {
  /// The rotation R, row-major.
  std::array<double, 9> r{1, 0, 0, 0, 1, 0, 0, 0, 1};
  /// The translation t.
  Vec3 t;

  /// R p + t.
  Vec3 apply(Vec3 p) const {
    return {r[0] * p.x + r[1] * p.y + r[2] * p.z + t.x, r[3] * p.x + r[4] * p.y + r[5] * p.z + t.y,
            r[6] * p.x + r[7] * p.y + r[8] * p.z + t.z};
  }
  /// The inverse motion.
  RigidTransform inverse() const;
  /// this ∘ other (apply other first).
  RigidTransform after(const RigidTransform& other) const;
  /// The 4x4 homogeneous matrix, row-major.
  std::array<double, 16> matrix() const;
};

/// The rotation and translation minimising sum |R from_i + t - to_i|^2 over corresponding
/// points (Kabsch / Arun et al. 1987), never a reflection. Needs at least 3 points.
RigidTransform best_rigid_transform(std::span<const Vec3> from, std::span<const Vec3> to);

/// Sum of squared distances |T(from_i) - to_i|^2.
double alignment_residual(const RigidTransform& t, std::span<const Vec3> from,
                          std::span<const Vec3> to);

}  // namespace voussoir
