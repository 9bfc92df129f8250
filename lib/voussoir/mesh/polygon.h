// Small measurements of polygons given as vertex loops.
#pragma once

#include <span>
#include <utility>

#include "voussoir/geometry/vec3.h"

namespace voussoir {

/// Twice the vector area of a closed loop (Newell's method): parallel to the normal of a
/// planar polygon, with length twice its area; orientation follows the loop.
Vec3 vector_area2(std::span<const Vec3> loop);

/// Unit normal of a loop by Newell's method (the best-fit direction for non-planar loops).
Vec3 newell_normal(std::span<const Vec3> loop);

/// Average of the loop's vertices.
Vec3 vertex_centroid(std::span<const Vec3> loop);

/// The axis-aligned bounding box of the points, (lowest, highest) corner; the points must not
/// be empty.
std::pair<Vec3, Vec3> bounding_box(std::span<const Vec3> points);

/// The least-squares plane of a point set: its centroid and the unit normal of smallest
/// variance, oriented to agree with the Newell normal of the points taken as a loop.
struct FittedPlane {
  /// The centroid and the unit normal.
  ///@{
  Vec3 point, normal;
  ///@}
};
/// The least-squares plane of the loop's points (see FittedPlane).
FittedPlane best_fit_plane(std::span<const Vec3> loop);

/// Distance from a point to a (nearly planar, convex) polygon: to its plane if the point
/// projects inside it, otherwise to its boundary.
double point_polygon_distance(Vec3 p, std::span<const Vec3> loop);

}  // namespace voussoir
