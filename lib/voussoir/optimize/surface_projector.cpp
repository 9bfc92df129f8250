// Closest points on a polygon surface and its boundary, through CGAL AABB trees.
#include "voussoir/optimize/surface_projector.h"

#include <CGAL/AABB_segment_primitive.h>
#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/AABB_triangle_primitive.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>

#include <cmath>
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

/// Closest point of `tree` to q, starting from `hint`. The AABB traversal only accepts a
/// primitive point strictly better than its current bound, so a hint off the surface that is
/// closer to q than the surface would come back unchanged. The hint is therefore paired with
/// the sentinel id `end` (no primitive): if no primitive replaced it, the hint is not known
/// to lie on the surface and the unhinted query decides.
template <class Tree, class Id>
P3 hinted_closest(const Tree& tree, Id end, const P3& q, Vec3 hint) {
  if (!is_finite(hint)) return tree.closest_point(q);
  const auto [point, id] = tree.closest_point_and_primitive(q, {to_cgal(hint), end});
  if (id == end) return tree.closest_point(q);
  return point;
}

}  // namespace

/// Owns the primitives and the trees that point into them; never moved once built (the
/// projector moves only its pointer), so the trees' iterators stay valid.
struct SurfaceProjector::Impl {
  Triangles triangles;
  Segments segments;
  TriangleTree triangle_tree;
  SegmentTree segment_tree;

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

Vec3 SurfaceProjector::closest_point(Vec3 p, Vec3 hint) const {
  return to_vec(
      hinted_closest(impl_->triangle_tree, impl_->triangles.cend(), checked_query(p), hint));
}

bool SurfaceProjector::has_boundary() const { return !impl_->segments.empty(); }

Vec3 SurfaceProjector::closest_boundary_point(Vec3 p) const {
  impl_->require_boundary();
  return to_vec(impl_->segment_tree.closest_point(checked_query(p)));
}

Vec3 SurfaceProjector::closest_boundary_point(Vec3 p, Vec3 hint) const {
  impl_->require_boundary();
  return to_vec(
      hinted_closest(impl_->segment_tree, impl_->segments.cend(), checked_query(p), hint));
}

int SurfaceProjector::triangle_count() const { return static_cast<int>(impl_->triangles.size()); }

int SurfaceProjector::boundary_segment_count() const {
  return static_cast<int>(impl_->segments.size());
}

}  // namespace voussoir
