// Plain double-precision 3-vector used at the library's interfaces.
#pragma once

#include <cmath>

namespace voussoir {

/// A point or direction in model units (double precision, no hidden state).
struct Vec3 {
  /// The coordinates.
  ///@{
  double x = 0, y = 0, z = 0;
  ///@}

  /// Coordinate i: x, y, z for i = 0, 1, 2.
  constexpr double operator[](int i) const { return i == 0 ? x : (i == 1 ? y : z); }
  /// Componentwise arithmetic and equality.
  ///@{
  friend constexpr Vec3 operator+(Vec3 a, Vec3 b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
  friend constexpr Vec3 operator-(Vec3 a, Vec3 b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
  friend constexpr Vec3 operator-(Vec3 a) { return {-a.x, -a.y, -a.z}; }
  friend constexpr Vec3 operator*(double s, Vec3 a) { return {s * a.x, s * a.y, s * a.z}; }
  friend constexpr Vec3 operator*(Vec3 a, double s) { return s * a; }
  friend constexpr Vec3 operator/(Vec3 a, double s) { return {a.x / s, a.y / s, a.z / s}; }
  constexpr Vec3& operator+=(Vec3 b) { return *this = *this + b; }
  constexpr Vec3& operator-=(Vec3 b) { return *this = *this - b; }
  friend constexpr bool operator==(Vec3 a, Vec3 b) = default;
  ///@}
};

/// Dot product.
constexpr double dot(Vec3 a, Vec3 b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
/// Cross product.
constexpr Vec3 cross(Vec3 a, Vec3 b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
/// Euclidean length.
inline double norm(Vec3 a) { return std::sqrt(dot(a, a)); }
/// Unit vector in the direction of a (a must be non-zero).
inline Vec3 normalized(Vec3 a) { return a / norm(a); }

}  // namespace voussoir
