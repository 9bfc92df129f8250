// Closest points on a polygon surface and its boundary, through CGAL AABB trees.
#include "voussoir/optimize/surface_projector.h"

#include <CGAL/AABB_segment_primitive.h>
#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/AABB_triangle_primitive.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>

#include <algorithm>
#include <cmath>
#include <iterator>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "voussoir/mesh/topology.h"

namespace voussoir {

namespace {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;  // exact predicates on doubles
using P3 = K::Point_3;
using Triangles = std::vector<K::Triangle_3>;
using Segments = std::vector<K::Segment_3>;
using TriangleTree = CGAL::AABB_tree<
    CGAL::AABB_traits<K, CGAL::AABB_triangle_primitive<K, Triangles::const_iterator>>>;
using SegmentTree = CGAL::AABB_tree<
    CGAL::AABB_traits<K, CGAL::AABB_segment_primitive<K, Segments::const_iterator>>>;

P3 to_cgal(Vec3 v) { return {v.x, v.y, v.z}; }
Vec3 to_vec(const P3& p) { return {p.x(), p.y(), p.z()}; }

bool is_finite(Vec3 v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }

P3 checked_query(Vec3 p) {
  if (!is_finite(p)) throw std::invalid_argument("SurfaceProjector: query point is not finite");
  return to_cgal(p);
}

/// Validates indices and coordinates of `surface` (throws std::invalid_argument).
void validate(const PolyMesh& surface) {
  if (surface.faces.empty())
    throw std::invalid_argument("SurfaceProjector: the surface has no faces");
  for (std::size_t i = 0; i < surface.vertices.size(); ++i)
    if (!is_finite(surface.vertices[i]))
      throw std::invalid_argument("SurfaceProjector: vertex " + std::to_string(i) +
                                  " has a non-finite coordinate");
  const auto n = static_cast<long long>(surface.vertices.size());
  for (std::size_t f = 0; f < surface.faces.size(); ++f)
    for (int v : surface.faces[f])
      if (v < 0 || v >= n)
        throw std::invalid_argument("SurfaceProjector: face " + std::to_string(f) +
                                    " has vertex index " + std::to_string(v) +
                                    " out of range [0, " + std::to_string(n) + ")");
}

/// Every primitive of `tree` that meets the cube of half-width `radius` about q (so every one
/// within `radius` of q, and a few more), as indices into `primitives`, sorted. The radius is
/// enlarged by a relative 1e-9 (and an absolute 1e-300), far above the rounding of the cube's
/// corners; the test of a primitive against the cube is exact.
template <class Tree, class Primitives>
std::vector<int> primitives_near(const Tree& tree, const Primitives& primitives, const P3& q,
                                 double radius) {
  const double r = radius * (1 + 1e-9) + 1e-300;
  const CGAL::Bbox_3 cube(q.x() - r, q.y() - r, q.z() - r, q.x() + r, q.y() + r, q.z() + r);
  std::vector<typename Primitives::const_iterator> hits;
  tree.all_intersected_primitives(cube, std::back_inserter(hits));
  std::vector<int> out;
  out.reserve(hits.size());
  for (const auto& it : hits) out.push_back(static_cast<int>(it - primitives.cbegin()));
  std::sort(out.begin(), out.end());
  return out;
}

/// A primitive's bounding sphere, its radius enlarged by a relative 1e-9 so that the test
/// that skips it (centre distance minus radius beyond the best distance) never skips one that
/// is as close as the best.
struct Bound {
  P3 centre;
  double radius = 0;
};

template <class Primitive>
Bound bounding_sphere(const Primitive& t, int vertices) {
  double x = 0, y = 0, z = 0;
  for (int k = 0; k < vertices; ++k)
    x += t.vertex(k).x(), y += t.vertex(k).y(), z += t.vertex(k).z();
  const P3 c(x / vertices, y / vertices, z / vertices);
  double r2 = 0;
  for (int k = 0; k < vertices; ++k) r2 = std::max(r2, CGAL::squared_distance(c, t.vertex(k)));
  return {c, std::sqrt(r2) * (1 + 1e-9) + 1e-300};
}

/// Closest point of q on the listed primitives: the first of equally close ones (CGAL's exact
/// distance comparison of the projected points, as the tree's own traversal).
template <class Primitives>
P3 closest_among(const Primitives& primitives, const std::vector<Bound>& bounds, const P3& q,
                 const std::vector<int>& list) {
  const auto project = K().construct_projected_point_3_object();
  const auto compare = K().compare_distance_3_object();
  P3 best = project(primitives[list.front()], q);
  double best_distance = std::sqrt(CGAL::squared_distance(q, best));
  for (std::size_t k = 1; k < list.size(); ++k) {
    const Bound& b = bounds[list[k]];
    if (std::sqrt(CGAL::squared_distance(q, b.centre)) - b.radius > best_distance * (1 + 1e-9))
      continue;
    const P3 candidate = project(primitives[list[k]], q);
    if (compare(q, candidate, best) == CGAL::SMALLER) {
      best = candidate;
      best_distance = std::sqrt(CGAL::squared_distance(q, best));
    }
  }
  return best;
}

}  // namespace

/// Owns the primitives and the trees that point into them; never moved once built (the
/// projector moves only its pointer), so the trees' iterators stay valid.
struct SurfaceProjector::Impl {
  Triangles triangles;
  Segments segments;
  TriangleTree triangle_tree;
  SegmentTree segment_tree;
  std::vector<Bound> triangle_bounds, segment_bounds;

  explicit Impl(const PolyMesh& surface) {
    validate(surface);
    for (const auto& face : surface.faces) {
      if (face.size() < 3) continue;
      const P3 a = to_cgal(surface.vertices[face[0]]);
      for (std::size_t k = 1; k + 1 < face.size(); ++k) {
        const P3 b = to_cgal(surface.vertices[face[k]]);
        const P3 c = to_cgal(surface.vertices[face[k + 1]]);
        if (!CGAL::collinear(a, b, c)) triangles.emplace_back(a, b, c);  // exact test
      }
    }
    if (triangles.empty())
      throw std::invalid_argument("SurfaceProjector: every triangle of the surface has zero area");

    const MeshTopology topology = build_topology(surface);
    for (const MeshEdge& edge : topology.edges) {
      if (!edge.is_boundary()) continue;
      const P3 a = to_cgal(surface.vertices[edge.v[0]]);
      const P3 b = to_cgal(surface.vertices[edge.v[1]]);
      if (a != b) segments.emplace_back(a, b);
    }

    for (const auto& t : triangles) triangle_bounds.push_back(bounding_sphere(t, 3));
    for (const auto& g : segments) segment_bounds.push_back(bounding_sphere(g, 2));
    // Build both trees and their KD-trees now, so that later const queries never build.
    triangle_tree.rebuild(triangles.cbegin(), triangles.cend());
    triangle_tree.accelerate_distance_queries();
    if (!segments.empty()) {
      segment_tree.rebuild(segments.cbegin(), segments.cend());
      segment_tree.accelerate_distance_queries();
    }
  }
  Impl(const Impl&) = delete;
  Impl& operator=(const Impl&) = delete;

  void require_boundary() const {
    if (segments.empty()) throw std::logic_error("SurfaceProjector: the surface has no boundary");
  }
};

SurfaceProjector::SurfaceProjector(const PolyMesh& surface)
    : impl_(std::make_unique<const Impl>(surface)) {}
SurfaceProjector::~SurfaceProjector() = default;
SurfaceProjector::SurfaceProjector(SurfaceProjector&&) noexcept = default;
SurfaceProjector& SurfaceProjector::operator=(SurfaceProjector&&) noexcept = default;

Vec3 SurfaceProjector::closest_point(Vec3 p) const {
  return to_vec(impl_->triangle_tree.closest_point(checked_query(p)));
}

bool SurfaceProjector::has_boundary() const { return !impl_->segments.empty(); }

Vec3 SurfaceProjector::closest_boundary_point(Vec3 p) const {
  impl_->require_boundary();
  return to_vec(impl_->segment_tree.closest_point(checked_query(p)));
}

std::vector<int> SurfaceProjector::triangles_near(Vec3 p, double radius) const {
  return primitives_near(impl_->triangle_tree, impl_->triangles, checked_query(p), radius);
}

std::vector<int> SurfaceProjector::segments_near(Vec3 p, double radius) const {
  impl_->require_boundary();
  return primitives_near(impl_->segment_tree, impl_->segments, checked_query(p), radius);
}

Vec3 SurfaceProjector::closest_point_among(Vec3 p, const std::vector<int>& triangles) const {
  if (triangles.empty()) throw std::invalid_argument("SurfaceProjector: no triangles to search");
  return to_vec(
      closest_among(impl_->triangles, impl_->triangle_bounds, checked_query(p), triangles));
}

Vec3 SurfaceProjector::closest_boundary_point_among(Vec3 p,
                                                    const std::vector<int>& segments) const {
  if (segments.empty()) throw std::invalid_argument("SurfaceProjector: no segments to search");
  return to_vec(closest_among(impl_->segments, impl_->segment_bounds, checked_query(p), segments));
}

int SurfaceProjector::triangle_count() const { return static_cast<int>(impl_->triangles.size()); }

int SurfaceProjector::boundary_segment_count() const {
  return static_cast<int>(impl_->segments.size());
}

TrackedClosestPoints::TrackedClosestPoints(const SurfaceProjector& projector, bool boundary,
                                           int count, double skin)
    : projector_(&projector), boundary_(boundary), skin_(skin), points_(count) {
  if (boundary && !projector.has_boundary())
    throw std::logic_error("TrackedClosestPoints: the surface has no boundary");
  if (!(skin > 0) || !std::isfinite(skin))
    throw std::invalid_argument("TrackedClosestPoints: the skin must be positive and finite");
}

Vec3 TrackedClosestPoints::closest_point(int i, Vec3 p) {
  Tracked& t = points_.at(i);
  if (t.near.empty() || !(norm(p - t.anchor) <= skin_)) {
    const Vec3 q = boundary_ ? projector_->closest_boundary_point(p) : projector_->closest_point(p);
    // q only sizes the list; the answer comes from the list below, so that it does not
    // depend on whether the list was just gathered.
    const double reach = norm(p - q) + 2 * skin_;
    t.near = boundary_ ? projector_->segments_near(p, reach) : projector_->triangles_near(p, reach);
    t.anchor = p;
  }
  return boundary_ ? projector_->closest_boundary_point_among(p, t.near)
                   : projector_->closest_point_among(p, t.near);
}

}  // namespace voussoir
