// ConvexPolytope: intersection, construction from halfspaces, membership and volume.
#include "voussoir/geometry/convex_polytope.h"

#include <cmath>
#include <stdexcept>

#include "voussoir/geometry/detail/clip.h"
#include "voussoir/geometry/detail/polytope_data.h"

namespace voussoir {

using certified::ApproxDD;
using detail::PolytopeData;

namespace {
const std::shared_ptr<const PolytopeData>& empty_data() {
  static const auto e = std::make_shared<const PolytopeData>();
  return e;
}
}  // namespace

ConvexPolytope::ConvexPolytope() : data_(empty_data()) {}
ConvexPolytope::ConvexPolytope(std::shared_ptr<const PolytopeData> data) : data_(std::move(data)) {}

int ConvexPolytope::dimension() const { return data_->dim; }
std::size_t ConvexPolytope::vertex_count() const { return data_->vertices.size(); }
Vec3 ConvexPolytope::vertex(std::size_t i) const { return data_->vertices.at(i).p; }

std::array<Rational, 3> ConvexPolytope::exact_vertex(std::size_t i) const {
  const detail::ExactPoint e = detail::exact_point(*data_, data_->vertices.at(i));
  return {e.x, e.y, e.z};
}

std::size_t ConvexPolytope::face_count() const {
  return data_->dim >= 2 ? data_->faces.size() : 0;
}
const std::vector<int>& ConvexPolytope::face(std::size_t f) const { return data_->faces.at(f).cycle; }

PolyMesh ConvexPolytope::to_mesh() const {
  PolyMesh m;
  for (const auto& v : data_->vertices) m.vertices.push_back(v.p);
  if (data_->dim >= 2)
    for (const auto& f : data_->faces) m.faces.push_back(f.cycle);
  return m;
}

ConvexPolytope intersect(const ConvexPolytope& a, const ConvexPolytope& b) {
  if (a.is_empty() || b.is_empty()) return ConvexPolytope();
  // Clip the lower-dimensional operand by the halfspaces of the other.
  const bool a_low = a.dimension() <= b.dimension();
  const PolytopeData& low = a_low ? a.data() : b.data();
  const PolytopeData& high = a_low ? b.data() : a.data();
  auto r = std::make_shared<PolytopeData>(low);
  for (auto& plane : detail::halfspace_description(high)) {
    r->planes.push_back(std::move(plane));
    detail::clip(*r, static_cast<int>(r->planes.size()) - 1);
    if (r->dim < 0) return ConvexPolytope();
  }
  return ConvexPolytope(std::move(r));
}

ConvexPolytope polytope_from_halfspaces(std::span<const Halfspace> halfspaces) {
  std::vector<detail::PlaneRec> planes;
  planes.reserve(halfspaces.size());
  double reach = 1;  // a length scale: the distance of the planes from the origin
  for (const auto& h : halfspaces) {
    planes.push_back(detail::coefficient_plane(h.normal, h.offset));
    const double nmax = std::fmax(std::fabs(h.normal.x), std::fmax(std::fabs(h.normal.y), std::fabs(h.normal.z)));
    reach = std::fmax(reach, std::fabs(h.offset) / nmax);
  }
  // Clip a large box; if the result still touches it, the box was too small or the
  // intersection is unbounded. Grow the box a few times before concluding the latter.
  double b = std::ldexp(1.0, std::ilogb(reach) + 10);
  for (int attempt = 0; attempt < 4 && b <= 0x1p200; ++attempt, b *= 0x1p48) {
    auto r = std::make_shared<PolytopeData>(detail::box(b));
    for (const auto& p : planes) {
      r->planes.push_back(p);
      detail::clip(*r, static_cast<int>(r->planes.size()) - 1);
      if (r->dim < 0) return ConvexPolytope();
    }
    bool touches_box = false;
    for (const auto& v : r->vertices) {
      if (v.kind == detail::VertexRec::Kind::kPoint) touches_box = true;
      for (int i : v.planes)
        if (i >= 0 && i < 6) touches_box = true;
    }
    if (!touches_box) return ConvexPolytope(std::move(r));
  }
  throw std::invalid_argument("the halfspaces do not bound a polytope (unbounded intersection)");
}

bool contains(const ConvexPolytope& p, Vec3 point) {
  if (p.is_empty()) return false;
  const detail::VertexRec v = detail::point_vertex(point);
  for (const auto& plane : detail::halfspace_description(p.data()))
    if (detail::side_of(plane, p.data(), v) > 0) return false;
  return true;
}

namespace {

/// 6 × volume as a certified enclosure: a fan of tetrahedra from one vertex.
ApproxDD six_volume_dd(const PolytopeData& p) {
  std::vector<std::optional<std::array<ApproxDD, 4>>> plane_cache(p.planes.size());
  std::vector<std::array<ApproxDD, 3>> x;
  x.reserve(p.vertices.size());
  for (const auto& v : p.vertices) x.push_back(detail::vertex_dd(p, v, plane_cache));
  const int o = p.faces[0].cycle[0];
  ApproxDD sum(0.0);
  for (const auto& f : p.faces) {
    const auto& c = f.cycle;
    if (std::find(c.begin(), c.end(), o) != c.end()) continue;
    std::array<ApproxDD, 3> a;
    for (int t = 0; t < 3; ++t) a[t] = x[c[0]][t] - x[o][t];
    for (std::size_t k = 1; k + 1 < c.size(); ++k) {
      std::array<ApproxDD, 3> b, d;
      for (int t = 0; t < 3; ++t) {
        b[t] = x[c[k]][t] - x[o][t];
        d[t] = x[c[k + 1]][t] - x[o][t];
      }
      sum = sum + a[0] * (b[1] * d[2] - b[2] * d[1]) + a[1] * (b[2] * d[0] - b[0] * d[2]) +
            a[2] * (b[0] * d[1] - b[1] * d[0]);
    }
  }
  return sum;
}

}  // namespace

ApproxDD volume_enclosure(const ConvexPolytope& p) {
  if (p.dimension() < 3) return ApproxDD(0.0);
  const ApproxDD six = six_volume_dd(p.data());
  if (auto v = certified::divide(six, ApproxDD(6.0))) return *v;
  return ApproxDD(certified::DD(round_to_nearest(exact_volume(p))), 0x1p-52 * std::fabs(six.v.hi));
}

Rational exact_volume(const ConvexPolytope& p) {
  if (p.dimension() < 3) return Rational(0);
  const PolytopeData& d = p.data();
  std::vector<detail::ExactPoint> x;
  x.reserve(d.vertices.size());
  for (const auto& v : d.vertices) x.push_back(detail::exact_point(d, v));
  const int o = d.faces[0].cycle[0];
  Rational sum(0);
  for (const auto& f : d.faces) {
    const auto& c = f.cycle;
    if (std::find(c.begin(), c.end(), o) != c.end()) continue;
    const Rational ax = x[c[0]].x - x[o].x, ay = x[c[0]].y - x[o].y, az = x[c[0]].z - x[o].z;
    for (std::size_t k = 1; k + 1 < c.size(); ++k) {
      const auto &B = x[c[k]], &D = x[c[k + 1]];
      const Rational bx = B.x - x[o].x, by = B.y - x[o].y, bz = B.z - x[o].z;
      const Rational dx = D.x - x[o].x, dy = D.y - x[o].y, dz = D.z - x[o].z;
      sum += ax * (by * dz - bz * dy) + ay * (bz * dx - bx * dz) + az * (bx * dy - by * dx);
    }
  }
  return sum / 6;
}

double volume(const ConvexPolytope& p) {
  if (p.dimension() < 3) return 0.0;
  if (auto v = certified::round_certified(volume_enclosure(p))) return *v;
  return round_to_nearest(exact_volume(p));
}

}  // namespace voussoir
