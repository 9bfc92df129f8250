// Exact vectors from double data, and correctly rounded angles between them.
#pragma once

#include <array>
#include <span>

#include "voussoir/geometry/rational.h"
#include "voussoir/geometry/vec3.h"

namespace voussoir {

/// A vector with exact rational components.
using ExactVec3 = std::array<Rational, 3>;

/// Twice the vector area of a closed loop, exactly: sum of p_k x p_{k+1}. For a planar
/// polygon it is exactly parallel to the plane's normal.
ExactVec3 exact_vector_area2(std::span<const Vec3> loop);

/// The angle between two non-zero exact vectors, in degrees, computed in MPFR until it can
/// be rounded correctly to the nearest double (Ziv's strategy).
double angle_degrees(const ExactVec3& u, const ExactVec3& w);

}  // namespace voussoir
