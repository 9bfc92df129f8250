// Agreement of voussoir's exact polytope intersection with CGAL's exact reference:
// CGAL::Nef_polyhedron_3 over the exact-constructions kernel (Epeck).
//
// For seeded random pairs (P, Q) in several families — generic overlaps, halfspace-built
// polytopes, and the degenerate contacts the clipper must get exactly right (shared faces,
// edges and vertices, nesting, integer-grid coincidences) — the intersection computed by
// voussoir must have the same dimension, the same exact vertex set, the same number of
// facets and the same exact volume as Nef(P) * Nef(Q), in both argument orders; its rounded
// volume must be the correctly rounded exact one and its certified enclosure must contain
// it. The reference polyhedra are built independently of voussoir: convex_hull_3 of the
// same points as Epeck points, halfspace_intersection_3 of Epeck planes with the same
// double coefficients, or (for degenerate integer halfspaces) exact vertex enumeration.
// Each family prints its pair count and the histogram of intersection dimensions.
// VOUSSOIR_NEF_PAIRS_SCALE=K runs K times as many pairs (the long suite: ~10^5 in all).
#include <CGAL/Convex_hull_3/dual/halfspace_intersection_3.h>
#include <CGAL/Exact_predicates_exact_constructions_kernel.h>
#include <CGAL/Nef_polyhedron_3.h>
#include <CGAL/Polyhedron_3.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/boost/graph/convert_nef_polyhedron_to_polygon_mesh.h>
#include <CGAL/convex_hull_3.h>
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <optional>
#include <random>
#include <sstream>
#include <string>
#include <type_traits>
#include <vector>

#include "fixtures.h"
#include "support/cgal_reference.h"
#include "voussoir/geometry/convex_polytope.h"
#include "voussoir/geometry/dmath.h"

namespace voussoir {
namespace {

using namespace support::cgal;
using QPoint = std::array<Rational, 3>;
using Rng = std::mt19937_64;

KPoint kp(Vec3 v) { return to_point(v); }

// ---- exact numbers ------------------------------------------------------------------

Rational canonical(Rational q) {
  q.canonicalize();
  return q;
}

bool qless(const QPoint& a, const QPoint& b) {
  for (int k = 0; k < 3; ++k) {
    if (a[k] < b[k]) return true;
    if (b[k] < a[k]) return false;
  }
  return false;
}

std::string qstr(const QPoint& p) {
  std::string s = "(";
  s += to_string(p[0]);
  s += ", ";
  s += to_string(p[1]);
  s += ", ";
  s += to_string(p[2]);
  return s += ")";
}

// ---- descriptions for reproducers (hex floats) ----------------------------------------

std::string hex(double x) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%a", x);
  return buf;
}

std::string describe_points(const std::vector<Vec3>& pts) {
  std::string s = "hull of {";
  for (std::size_t i = 0; i < pts.size(); ++i) {
    s += i ? ", {" : "{";
    s += hex(pts[i].x);
    s += ", ";
    s += hex(pts[i].y);
    s += ", ";
    s += hex(pts[i].z);
    s += "}";
  }
  return s += "}";
}

std::string describe_halfspaces(const std::vector<Halfspace>& hs) {
  std::string s = "halfspaces n.x + d <= 0 {";
  for (std::size_t i = 0; i < hs.size(); ++i) {
    s += i ? ", {{" : "{{";
    s += hex(hs[i].normal.x);
    s += ", ";
    s += hex(hs[i].normal.y);
    s += ", ";
    s += hex(hs[i].normal.z);
    s += "}, ";
    s += hex(hs[i].offset);
    s += "}";
  }
  return s += "}";
}

// ---- exact affine dimension and reference polyhedra -----------------------------------

/// Affine dimension of a point set (exact), and up to four affinely independent points.
int affine_dimension(const std::vector<KPoint>& pts, std::vector<KPoint>* basis = nullptr) {
  if (pts.empty()) return -1;
  std::vector<KPoint> b{pts[0]};
  for (const KPoint& p : pts) {
    if (b.size() == 1 && p != b[0])
      b.push_back(p);
    else if (b.size() == 2 && !CGAL::collinear(b[0], b[1], p))
      b.push_back(p);
    else if (b.size() == 3 && !CGAL::coplanar(b[0], b[1], b[2], p))
      b.push_back(p);
  }
  if (basis) *basis = b;
  return static_cast<int>(b.size()) - 1;
}

Nef nef_of_solid(const std::vector<KPoint>& pts) {
  Polyhedron poly;
  CGAL::convex_hull_3(pts.begin(), pts.end(), poly);
  return Nef(poly);
}

/// Nef polyhedron of the convex hull of the points, of any dimension (empty for no points).
/// A polygon is built as the common face of two pyramids over it (Nef over Epeck has no
/// plane primitives).
Nef nef_of_kpoints(const std::vector<KPoint>& pts) {
  std::vector<KPoint> b;
  const int dim = affine_dimension(pts, &b);
  switch (dim) {
    case 3:
      return nef_of_solid(pts);
    case 2: {
      const K::Vector_3 n = CGAL::cross_product(b[1] - b[0], b[2] - b[0]);
      const KPoint g = CGAL::centroid(b[0], b[1], b[2]);
      std::vector<KPoint> up = pts, down = pts;
      up.push_back(g + n);
      down.push_back(g - n);
      return nef_of_solid(up) * nef_of_solid(down);
    }
    case 1: {
      const auto [lo, hi] = std::minmax_element(pts.begin(), pts.end());
      return Nef(K::Segment_3(*lo, *hi));
    }
    case 0:
      return Nef(pts[0]);
    default:
      return Nef(Nef::EMPTY);
  }
}

Nef nef_of_points(const std::vector<Vec3>& in) {
  std::vector<KPoint> pts;
  for (Vec3 v : in) pts.push_back(kp(v));
  return nef_of_kpoints(pts);
}

/// Reference for a bounded intersection of halfspaces that may be degenerate (several
/// planes through a vertex, repeated planes, lower-dimensional or empty results), where
/// halfspace_intersection_3 does not apply: every vertex is the unique common point of
/// three of the planes satisfying all halfspaces, so enumerate all triples exactly and
/// take the hull of the feasible points.
Nef nef_of_halfspaces_by_enumeration(const std::vector<Halfspace>& hs) {
  std::vector<KPlane> planes;
  for (const auto& h : hs) planes.emplace_back(h.normal.x, h.normal.y, h.normal.z, h.offset);
  std::vector<KPoint> pts;
  const std::size_t n = planes.size();
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = i + 1; j < n; ++j)
      for (std::size_t k = j + 1; k < n; ++k) {
        const auto r = CGAL::intersection(planes[i], planes[j], planes[k]);
        if (!r) continue;
        const KPoint* x = boost::get<KPoint>(&*r);
        if (!x) continue;
        if (std::all_of(planes.begin(), planes.end(), [&](const KPlane& h) {
              return h.oriented_side(*x) != CGAL::ON_POSITIVE_SIDE;
            }))
          pts.push_back(*x);
      }
  std::sort(pts.begin(), pts.end());
  pts.erase(std::unique(pts.begin(), pts.end()), pts.end());
  return nef_of_kpoints(pts);
}

// ---- facts about a polytope, from either side -----------------------------------------

struct Facts {
  int dim = -1;
  std::vector<QPoint> vertices;  // sorted
  std::size_t faces = 0;         // facets of a solid, 1 for a polygon, 0 otherwise
  Rational volume{0};
};

// nef_dimension() (support/cgal_reference.h) is checked on simple cases in
// NefAgreement.ReferenceSanity.

Facts nef_facts(const Nef& n) {
  Facts f;
  f.dim = nef_dimension(n);
  for (auto v = n.vertices_begin(); v != n.vertices_end(); ++v) {
    const KPoint& p = v->point();
    f.vertices.push_back({to_rational(CGAL::exact(p.x())), to_rational(CGAL::exact(p.y())),
                          to_rational(CGAL::exact(p.z()))});
  }
  std::sort(f.vertices.begin(), f.vertices.end(), qless);
  f.faces = f.dim >= 2 ? n.number_of_facets() : 0;
  if (f.dim == 3) f.volume = to_rational(nef_volume(n));
  return f;
}

Facts voussoir_facts(const ConvexPolytope& p) {
  Facts f;
  f.dim = p.dimension();
  for (std::size_t i = 0; i < p.vertex_count(); ++i) {
    auto v = p.exact_vertex(i);
    for (auto& c : v) c.canonicalize();
    f.vertices.push_back(v);
  }
  std::sort(f.vertices.begin(), f.vertices.end(), qless);
  f.faces = p.face_count();
  f.volume = canonical(exact_volume(p));
  return f;
}

/// Empty if voussoir's polytope agrees with the reference, else a description.
std::string compare(const ConvexPolytope& p, const Facts& want, const std::string& what) {
  std::ostringstream out;
  const Facts got = voussoir_facts(p);
  if (got.dim != want.dim)
    out << "\n  " << what << ": dimension " << got.dim << ", Nef " << want.dim;
  if (got.vertices != want.vertices) {
    out << "\n  " << what << ": " << got.vertices.size() << " vertices, Nef "
        << want.vertices.size();
    std::vector<QPoint> only_got, only_want;
    std::set_difference(got.vertices.begin(), got.vertices.end(), want.vertices.begin(),
                        want.vertices.end(), std::back_inserter(only_got), qless);
    std::set_difference(want.vertices.begin(), want.vertices.end(), got.vertices.begin(),
                        got.vertices.end(), std::back_inserter(only_want), qless);
    for (std::size_t i = 0; i < only_got.size() && i < 4; ++i)
      out << "\n    only voussoir " << qstr(only_got[i]);
    for (std::size_t i = 0; i < only_want.size() && i < 4; ++i)
      out << "\n    only Nef      " << qstr(only_want[i]);
  }
  if (got.faces != want.faces)
    out << "\n  " << what << ": " << got.faces << " faces, Nef " << want.faces;
  if (got.volume != want.volume)
    out << "\n  " << what << ": exact volume " << to_string(got.volume) << ", Nef "
        << to_string(want.volume);
  // Rounded volume and certified enclosure, against the reference value.
  const double rounded = volume(p);
  if (rounded != round_to_nearest(want.volume))
    out << "\n  " << what << ": volume() " << hex(rounded) << ", correctly rounded "
        << hex(round_to_nearest(want.volume));
  const certified::ApproxDD e = volume_enclosure(p);
  Rational dev = want.volume - Rational(e.v.hi) - Rational(e.v.lo);
  if (dev < 0) dev = -dev;
  if (!(e.e >= 0) || dev > Rational(e.e))
    out << "\n  " << what << ": enclosure " << hex(e.v.hi) << " + " << hex(e.v.lo) << " +- "
        << hex(e.e) << " misses the exact volume";
  return out.str();
}

// ---- operands and pair checks ---------------------------------------------------------

struct Operand {
  ConvexPolytope poly;
  Nef nef;
  std::string desc;
  std::vector<Vec3> points;   // hull operands: the input points
  std::vector<Halfspace> hs;  // halfspace operands: the halfspaces
};

struct Stats {
  int pairs = 0;
  std::array<int, 5> dims{};  // dimension -1..3
  int failures = 0;
  int bad_operands = 0;
  int reference_crashes = 0;  // pairs on which CGAL's Nef intersection crashed (left out)
};

Operand hull_operand(const std::vector<Vec3>& pts) {
  Operand o;
  o.points = pts;
  o.desc = describe_points(pts);
  o.poly = convex_hull(pts);
  o.nef = nef_of_points(pts);
  return o;
}

/// An operand must itself agree with its reference before its intersections are compared.
void check_operand(const Operand& o, Stats& st, const std::string& label) {
  std::string bad;
  try {
    bad = compare(o.poly, nef_facts(o.nef), "operand");
  } catch (const std::exception& ex) {
    bad = std::string("\n  exception: ") + ex.what();
  }
  if (!bad.empty()) {
    ++st.bad_operands;
    ADD_FAILURE() << label << ": operand disagrees with its Nef reference" << bad << "\n  "
                  << o.desc;
  }
}

/// Compares intersect(a, b) and intersect(b, a) with Nef(a) * Nef(b). Returns the
/// reference dimension.
/// Facts as text: dim, faces, volume, then the vertices' coordinates (exact rationals).
std::string facts_text(const Facts& f) {
  std::ostringstream s;
  s << f.dim << ' ' << f.faces << ' ' << f.volume.get_str() << ' ' << f.vertices.size();
  for (const QPoint& v : f.vertices)
    for (const Rational& c : v) s << ' ' << c.get_str();
  return s.str();
}

Facts facts_of_text(const std::string& text) {
  std::istringstream s(text);
  Facts f;
  std::string q;
  std::size_t n = 0;
  s >> f.dim >> f.faces >> q >> n;
  f.volume = Rational(q);
  f.vertices.resize(n);
  for (QPoint& v : f.vertices)
    for (Rational& c : v) s >> q, c = Rational(q), c.canonicalize();
  return f;
}

/// nef_facts(a.nef * b.nef) computed in a child process, or nothing when the child dies:
/// CGAL's Nef overlay crashes (SIGSEGV in SNC_SM_overlayer::simplify) on rare degenerate
/// pairs of the integer-grid family (one in about 10^4 at the long suite's scale), and a
/// reference that crashes must not take the suite down.
std::optional<Facts> reference_in_child(const Operand& a, const Operand& b) {
  int fds[2];
  if (::pipe(fds) != 0) return nef_facts(a.nef * b.nef);
  const pid_t pid = ::fork();
  if (pid == 0) {
    ::close(fds[0]);
    const std::string text = facts_text(nef_facts(a.nef * b.nef));
    std::size_t done = 0;
    while (done < text.size()) {
      const ssize_t w = ::write(fds[1], text.data() + done, text.size() - done);
      if (w <= 0) ::_exit(2);
      done += static_cast<std::size_t>(w);
    }
    ::_exit(0);
  }
  ::close(fds[1]);
  std::string text;
  char buffer[4096];
  for (ssize_t r; (r = ::read(fds[0], buffer, sizeof buffer)) > 0;) text.append(buffer, r);
  ::close(fds[0]);
  int status = 0;
  ::waitpid(pid, &status, 0);
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) return std::nullopt;
  return facts_of_text(text);
}

int check_pair(const Operand& a, const Operand& b, Stats& st, const std::string& label) {
  // The long suite (VOUSSOIR_NEF_PAIRS_SCALE) runs the reference in a child process.
  const bool isolated = std::getenv("VOUSSOIR_NEF_PAIRS_SCALE") != nullptr;
  const std::optional<Facts> reference =
      isolated ? reference_in_child(a, b) : std::optional<Facts>(nef_facts(a.nef * b.nef));
  if (!reference) {
    ++st.reference_crashes;
    std::cout << "[NefAgreement] " << label << ": CGAL's Nef intersection crashed; pair left out"
              << "\n  P = " << a.desc << "\n  Q = " << b.desc << std::endl;
    return -2;
  }
  const Facts& want = *reference;
  std::string bad;
  try {
    bad += compare(intersect(a.poly, b.poly), want, "intersect(P,Q)");
    bad += compare(intersect(b.poly, a.poly), want, "intersect(Q,P)");
  } catch (const std::exception& ex) {
    bad += std::string("\n  exception: ") + ex.what();
  }
  ++st.pairs;
  ++st.dims[want.dim + 1];
  if (!bad.empty()) {
    ++st.failures;
    std::ostringstream msg;
    msg << label << ": voussoir disagrees with Nef" << bad;
    if (st.failures <= 5) msg << "\n  P = " << a.desc << "\n  Q = " << b.desc;
    ADD_FAILURE() << msg.str();
  }
  return want.dim;
}

void report(const char* family, const Stats& st) {
  std::ostringstream s;
  s << "[NefAgreement] " << family << ": " << st.pairs << " pairs; dimension -1: " << st.dims[0]
    << ", 0: " << st.dims[1] << ", 1: " << st.dims[2] << ", 2: " << st.dims[3]
    << ", 3: " << st.dims[4] << "; disagreements: " << st.failures;
  if (st.reference_crashes) s << "; reference crashes (left out): " << st.reference_crashes;
  std::cout << s.str() << std::endl;
  ::testing::Test::RecordProperty("pairs", st.pairs);
  const char* names[] = {"dim_empty", "dim0", "dim1", "dim2", "dim3"};
  for (int d = 0; d < 5; ++d) ::testing::Test::RecordProperty(names[d], st.dims[d]);
  EXPECT_EQ(st.bad_operands, 0);
}

// ---- random generation ----------------------------------------------------------------

double uniform(Rng& g, double lo, double hi) {
  return std::uniform_real_distribution<double>(lo, hi)(g);
}
int uniform_int(Rng& g, int lo, int hi) { return std::uniform_int_distribution<int>(lo, hi)(g); }
double log_uniform(Rng& g, double lo, double hi) {
  return dmath::exp(uniform(g, dmath::log(lo), dmath::log(hi)));
}
Vec3 in_unit_ball(Rng& g) {
  for (;;) {
    const Vec3 v{uniform(g, -1, 1), uniform(g, -1, 1), uniform(g, -1, 1)};
    if (dot(v, v) <= 1 && dot(v, v) > 1e-6) return v;
  }
}
Vec3 on_unit_sphere(Rng& g) { return normalized(in_unit_ball(g)); }

/// n points uniform in a ball (full-dimensional hull guaranteed).
std::vector<Vec3> ball_points(Rng& g, Vec3 centre, double radius, int n) {
  for (;;) {
    std::vector<Vec3> p;
    for (int i = 0; i < n; ++i) p.push_back(centre + radius * in_unit_ball(g));
    std::vector<KPoint> k;
    for (Vec3 v : p) k.push_back(kp(v));
    if (affine_dimension(k) == 3) return p;
  }
}

Operand random_hull(Rng& g, Vec3 centre, double radius, int n) {
  return hull_operand(ball_points(g, centre, radius, n));
}

/// Tangent planes of a sphere with random double coefficients, kept only if the sphere
/// centre lies strictly inside every halfspace and the intersection is bounded (the origin
/// strictly inside the hull of the normals), both decided exactly.
Operand random_halfspace_polytope(Rng& g, Vec3 centre, double radius) {
  for (;;) {
    const int n = uniform_int(g, 6, 14);
    std::vector<Halfspace> hs;
    std::vector<KPoint> normals;
    bool ok = true;
    for (int i = 0; i < n; ++i) {
      const Vec3 nn = uniform(g, 0.25, 4) * in_unit_ball(g);
      const double d = -(dot(nn, centre) + radius * norm(nn));
      hs.push_back({nn, d});
      normals.push_back(kp(nn));
      const Rational at_centre = Rational(nn.x) * centre.x + Rational(nn.y) * centre.y +
                                 Rational(nn.z) * centre.z + Rational(d);
      if (!(at_centre < 0)) ok = false;
    }
    std::vector<KPoint> basis;
    if (!ok || affine_dimension(normals, &basis) < 3) continue;
    KMesh hull;
    CGAL::convex_hull_3(normals.begin(), normals.end(), hull);
    const KPoint inner = CGAL::centroid(basis[0], basis[1], basis[2], basis[3]);
    for (auto f : hull.faces()) {
      std::vector<KPoint> c;
      for (auto v : CGAL::vertices_around_face(hull.halfedge(f), hull)) c.push_back(hull.point(v));
      const auto so = CGAL::orientation(c[0], c[1], c[2], CGAL::ORIGIN + K::Vector_3(0, 0, 0));
      if (so == CGAL::COPLANAR || so != CGAL::orientation(c[0], c[1], c[2], inner)) ok = false;
    }
    if (!ok) continue;

    Operand o;
    o.desc = describe_halfspaces(hs);
    o.poly = polytope_from_halfspaces(hs);
    std::vector<KPlane> planes;
    for (const auto& h : hs) planes.emplace_back(h.normal.x, h.normal.y, h.normal.z, h.offset);
    Polyhedron poly;
    CGAL::halfspace_intersection_3(planes.begin(), planes.end(), poly, kp(centre));
    o.nef = Nef(poly);
    return o;
  }
}

/// The exact supporting planes of a hull operand's faces, with the side of its interior.
struct FacePlanes {
  std::vector<std::array<KPoint, 3>> tri;
  std::vector<CGAL::Orientation> inside;

  explicit FacePlanes(const ConvexPolytope& p) {
    for (std::size_t f = 0; f < p.face_count(); ++f) {
      const auto& c = p.face(f);
      const std::array<KPoint, 3> t{kp(p.vertex(c[0])), kp(p.vertex(c[1])), kp(p.vertex(c[2]))};
      CGAL::Orientation in = CGAL::COPLANAR;
      for (std::size_t i = 0; i < p.vertex_count() && in == CGAL::COPLANAR; ++i)
        in = CGAL::orientation(t[0], t[1], t[2], kp(p.vertex(i)));
      tri.push_back(t);
      inside.push_back(in);
    }
  }
  /// -1 strictly inside face f's halfspace, 0 on its plane, +1 strictly outside.
  int side(std::size_t f, Vec3 x) const {
    const auto o = CGAL::orientation(tri[f][0], tri[f][1], tri[f][2], kp(x));
    return o == CGAL::COPLANAR ? 0 : (o == inside[f] ? -1 : 1);
  }
  bool strictly_inside(Vec3 x) const {
    for (std::size_t f = 0; f < tri.size(); ++f)
      if (side(f, x) >= 0) return false;
    return true;
  }
};

Vec3 centroid_of(const ConvexPolytope& p) {
  Vec3 c{};
  for (std::size_t i = 0; i < p.vertex_count(); ++i) c += p.vertex(i);
  return c / static_cast<double>(p.vertex_count());
}

bool full_dimensional(const std::vector<Vec3>& pts) {
  std::vector<KPoint> k;
  for (Vec3 v : pts) k.push_back(kp(v));
  return affine_dimension(k) == 3;
}

/// P for the contact families: a generic hull, sometimes at another scale or far from the
/// origin.
Operand random_p(Rng& g, int i) {
  const double scale = i % 3 == 2 ? log_uniform(g, 1e-3, 1e3) : 1.0;
  const Vec3 centre = (i % 4 == 3 ? 1e4 * scale : 4.0 * scale) * in_unit_ball(g);
  return random_hull(g, centre, scale * uniform(g, 0.5, 1.5), uniform_int(g, 6, 20));
}

std::string label(const char* family, int i) {
  return std::string(family) + " pair " + std::to_string(i);
}

/// Adds random points beyond `x` as seen from `c` (x + s (x - c), s log-uniform in
/// [1e-4, 1.5], jittered by up to s |x - c| / 2), keeping those `keep` accepts, until `pts`
/// holds at least `count` points and is full-dimensional.
template <class Keep>
void add_points_beyond(Rng& g, std::vector<Vec3>& pts, int count, Vec3 x, Vec3 c, Keep keep) {
  while (static_cast<int>(pts.size()) < count || !full_dimensional(pts)) {
    const double s = log_uniform(g, 1e-4, 1.5);
    const Vec3 t = x + s * (x - c) + (s * uniform(g, 0, 0.5) * norm(x - c)) * in_unit_ball(g);
    if (keep(t)) pts.push_back(t);
  }
}

/// check_pair(p, q), or check_pair(q, p) if `swap`: the contact families try both orders.
int check_pair_ordered(const Operand& p, const Operand& q, bool swap, Stats& st,
                       const std::string& label) {
  return swap ? check_pair(q, p, st, label) : check_pair(p, q, st, label);
}

// ---- the reference itself --------------------------------------------------------------

/// The corners of the box [lo, hi] as hull input (corner i as in testing::box_corners).
std::vector<Vec3> box_points(Vec3 lo, Vec3 hi) {
  const auto corners = testing::box_corners(lo, hi);
  return std::vector<Vec3>(corners.begin(), corners.end());
}

TEST(NefAgreement, ReferenceSanity) {
  // The dimension mapping, vertex extraction and volume of the Nef reference on cases with
  // known answers: unit cube against translated cubes.
  const Nef cube = nef_of_points(box_points({0, 0, 0}, {1, 1, 1}));
  const Facts c = nef_facts(cube);
  EXPECT_EQ(cube.number_of_volumes(), 2u);  // outer volume + the cube
  EXPECT_EQ(c.dim, 3);
  EXPECT_EQ(c.vertices.size(), 8u);
  EXPECT_EQ(c.faces, 6u);
  EXPECT_EQ(c.volume, Rational(1));
  const Facts half = nef_facts(cube * nef_of_points(box_points({0.5, 0.25, -1}, {2, 2, 2})));
  EXPECT_EQ(half.dim, 3);
  EXPECT_EQ(half.volume, Rational(3, 8));
  const Nef face = cube * nef_of_points(box_points({1, 0.25, 0.5}, {2, 1.25, 1.5}));
  EXPECT_EQ(face.number_of_volumes(), 1u);
  EXPECT_EQ(face.number_of_facets(), 1u);
  EXPECT_EQ(nef_dimension(face), 2);
  EXPECT_EQ(nef_facts(face).vertices.size(), 4u);
  const Nef edge = cube * nef_of_points(box_points({1, 1, 0.5}, {2, 2, 1.5}));
  EXPECT_EQ(edge.number_of_facets(), 0u);
  EXPECT_EQ(edge.number_of_edges(), 1u);
  EXPECT_EQ(nef_dimension(edge), 1);
  EXPECT_EQ(nef_facts(edge).vertices.size(), 2u);
  const Nef vertex = cube * nef_of_points(box_points({1, 1, 1}, {2, 2, 2}));
  EXPECT_EQ(vertex.number_of_edges(), 0u);
  EXPECT_EQ(vertex.number_of_vertices(), 1u);
  EXPECT_EQ(nef_dimension(vertex), 0);
  EXPECT_EQ(nef_facts(vertex).vertices,
            (std::vector<QPoint>{{Rational(1), Rational(1), Rational(1)}}));
  const Nef none = cube * nef_of_points(box_points({1.5, 0, 0}, {2, 1, 1}));
  EXPECT_TRUE(none.is_empty());
  EXPECT_EQ(nef_dimension(none), -1);
  // Tetrahedron: volume 1/6 regardless of the fan's apex.
  EXPECT_EQ(nef_facts(nef_of_points({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}})).volume,
            Rational(1, 6));
  // Lower-dimensional references: polygon, segment, point.
  const Facts sq =
      nef_facts(nef_of_points({{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, {0.5, 0.5, 0}}));
  EXPECT_EQ(sq.dim, 2);
  EXPECT_EQ(sq.vertices.size(), 4u);
  EXPECT_EQ(sq.faces, 1u);
  const Facts seg = nef_facts(nef_of_points({{0, 0, 0}, {1, 1, 1}, {0.5, 0.5, 0.5}}));
  EXPECT_EQ(seg.dim, 1);
  EXPECT_EQ(seg.vertices.size(), 2u);
  EXPECT_EQ(nef_facts(nef_of_points({{1, 2, 3}, {1, 2, 3}})).dim, 0);
  // The comparison notices a wrong answer.
  EXPECT_FALSE(compare(convex_hull(box_points({0, 0, 0}, {1, 1, 1})), half, "cube").empty());
  EXPECT_FALSE(compare(convex_hull(box_points({0, 0, 0}, {1, 1, 2})), c, "cube").empty());
  // And voussoir on the same cases.
  Stats st;
  const Operand unit = hull_operand(box_points({0, 0, 0}, {1, 1, 1}));
  EXPECT_EQ(check_pair(unit, hull_operand(box_points({1, 0.25, 0.5}, {2, 1.25, 1.5})), st, "face"),
            2);
  EXPECT_EQ(check_pair(unit, hull_operand(box_points({1, 1, 0.5}, {2, 2, 1.5})), st, "edge"), 1);
  EXPECT_EQ(check_pair(unit, hull_operand(box_points({1, 1, 1}, {2, 2, 2})), st, "vertex"), 0);
  EXPECT_EQ(check_pair(unit, hull_operand(box_points({1.5, 0, 0}, {2, 1, 1})), st, "none"), -1);
  EXPECT_EQ(check_pair(unit, hull_operand(box_points({0.5, 0.25, -1}, {2, 2, 2})), st, "half"), 3);
}

// ---- the families ---------------------------------------------------------------------

/// n, times VOUSSOIR_NEF_PAIRS_SCALE when set (the long suite's NefAgreementLong and
/// scripts/nef-agreement run ~10^5 pairs this way; the first n pairs are the default's).
int scaled(int n) {
  const char* s = std::getenv("VOUSSOIR_NEF_PAIRS_SCALE");
  const int factor = s ? std::atoi(s) : 1;
  return n * std::max(factor, 1);
}

// (a) Hulls of 6-20 random points in balls with random centre offsets: partial overlaps,
// some disjoint pairs.
TEST(NefAgreement, GenericHulls) {
  Rng g(0x5eed0001);
  Stats st;
  for (int i = 0; i < scaled(300); ++i) {
    // Mostly unit scale near the origin; every third pair at a random scale, every fourth
    // far from the origin (coordinates ~1e4 with unit-size polytopes: coarse doubles, so the
    // floating-point filters fail more often and exact fallbacks run).
    const double scale = i % 3 == 2 ? log_uniform(g, 1e-3, 1e3) : 1.0;
    const double ra = scale * uniform(g, 0.5, 1.5), rb = scale * uniform(g, 0.5, 1.5);
    const Vec3 ca = (i % 4 == 3 ? 1e4 * scale : 4.0 * scale) * in_unit_ball(g);
    const Vec3 cb = ca + uniform(g, 0, 0.75 * (ra + rb)) * on_unit_sphere(g);
    const Operand p = random_hull(g, ca, ra, uniform_int(g, 6, 20));
    const Operand q = random_hull(g, cb, rb, uniform_int(g, 6, 20));
    if (i < 40) {
      check_operand(p, st, label("generic", i));
      check_operand(q, st, label("generic", i));
    }
    check_pair(p, q, st, label("generic", i));
  }
  report("a generic hulls", st);
  EXPECT_GT(st.dims[4], 150);
  EXPECT_GT(st.dims[0], 10);
}

// (b) Polytopes from 6-14 tangent planes of a sphere (polytope_from_halfspaces), reference
// from halfspace_intersection_3 of the same planes.
TEST(NefAgreement, HalfspacePolytopes) {
  Rng g(0x5eed0002);
  Stats st;
  for (int i = 0; i < scaled(250); ++i) {
    const double scale = i % 3 == 2 ? log_uniform(g, 1e-3, 1e3) : 1.0;
    const double ra = scale * uniform(g, 0.5, 1.5), rb = scale * uniform(g, 0.5, 1.5);
    const Vec3 ca = (i % 4 == 3 ? 1e3 * scale : 4.0 * scale) * in_unit_ball(g);
    const Vec3 cb = ca + uniform(g, 0, 1.6 * (ra + rb)) * on_unit_sphere(g);
    const Operand p = random_halfspace_polytope(g, ca, ra);
    const Operand q = random_halfspace_polytope(g, cb, rb);
    if (i < 40) {
      check_operand(p, st, label("halfspace", i));
      check_operand(q, st, label("halfspace", i));
    }
    check_pair(p, q, st, label("halfspace", i));
  }
  report("b halfspace-built", st);
  EXPECT_GT(st.dims[4], 100);
  EXPECT_GT(st.dims[0], 10);
}

// (c) Q shares part of a face of P: Q = hull of >= 3 vertices of a face of P and points
// strictly beyond that face's plane (some within 1e-12 of it). P ∩ Q is a polygon.
TEST(NefAgreement, TouchingFaces) {
  Rng g(0x5eed0003);
  Stats st;
  int pair = 0;
  for (int i = 0; i < scaled(100); ++i) {
    const Operand p = random_p(g, i);
    check_operand(p, st, label("touching-face", pair));
    const FacePlanes planes(p.poly);
    const Vec3 pc = centroid_of(p.poly);
    double size = 0;  // circumradius about the vertex centroid
    for (std::size_t v = 0; v < p.poly.vertex_count(); ++v)
      size = std::fmax(size, norm(p.poly.vertex(v) - pc));
    for (int j = 0; j < 3; ++j) {
      const std::size_t f = uniform_int(g, 0, static_cast<int>(p.poly.face_count()) - 1);
      const auto& cyc = p.poly.face(f);
      std::vector<Vec3> pts;
      // A random subset of >= 3 face vertices (in cycle order).
      const int keep = uniform_int(g, 3, static_cast<int>(cyc.size()));
      std::vector<int> idx(cyc.begin(), cyc.end());
      std::shuffle(idx.begin(), idx.end(), g);
      idx.resize(keep);
      Vec3 fc{};
      for (int v : idx) {
        pts.push_back(p.poly.vertex(v));
        fc += p.poly.vertex(v);
      }
      fc = fc / static_cast<double>(keep);
      const Vec3 a = p.poly.vertex(cyc[0]), b = p.poly.vertex(cyc[1]), c = p.poly.vertex(cyc[2]);
      Vec3 n = normalized(cross(b - a, c - a));
      if (dot(n, pc - a) > 0) n = -n;
      const int extra = uniform_int(g, 1, 4);
      for (int added = 0; added < extra;) {
        const Vec3 t = fc + (size * log_uniform(g, 1e-12, 1.0)) * n +
                       (size * uniform(g, 0, 0.6)) * in_unit_ball(g);
        if (planes.side(f, t) > 0) {
          pts.push_back(t);
          ++added;
        }
      }
      const Operand q = hull_operand(pts);
      const int d = check_pair_ordered(p, q, j == 1, st, label("touching-face", pair++));
      EXPECT_EQ(d, 2);
    }
  }
  report("c touching faces", st);
}

// (d) Q shares an edge of P: Q = hull of the edge's endpoints and points beyond both faces
// of the edge. P ∩ Q is the edge.
TEST(NefAgreement, SharedEdges) {
  Rng g(0x5eed0004);
  Stats st;
  int pair = 0;
  for (int i = 0; i < scaled(100); ++i) {
    const Operand p = random_p(g, i);
    check_operand(p, st, label("shared-edge", pair));
    const FacePlanes planes(p.poly);
    const Vec3 c = centroid_of(p.poly);
    for (int j = 0; j < 3; ++j) {
      const std::size_t f = uniform_int(g, 0, static_cast<int>(p.poly.face_count()) - 1);
      const auto& cyc = p.poly.face(f);
      const std::size_t k = uniform_int(g, 0, static_cast<int>(cyc.size()) - 1);
      const int u = cyc[k], w = cyc[(k + 1) % cyc.size()];
      std::size_t f2 = f;  // the face on the other side: it contains w -> u
      for (std::size_t h = 0; h < p.poly.face_count(); ++h) {
        const auto& d = p.poly.face(h);
        for (std::size_t t = 0; t < d.size(); ++t)
          if (d[t] == w && d[(t + 1) % d.size()] == u) f2 = h;
      }
      ASSERT_NE(f2, f);
      const Vec3 m = 0.5 * (p.poly.vertex(u) + p.poly.vertex(w));
      std::vector<Vec3> pts{p.poly.vertex(u), p.poly.vertex(w)};
      const int extra = uniform_int(g, 2, 5);
      add_points_beyond(g, pts, 2 + extra, m, c,
                        [&](Vec3 t) { return planes.side(f, t) > 0 && planes.side(f2, t) > 0; });
      const Operand q = hull_operand(pts);
      const int d = check_pair_ordered(p, q, j == 1, st, label("shared-edge", pair++));
      EXPECT_EQ(d, 1);
    }
  }
  report("d shared edges", st);
}

// (e) Q shares a vertex of P: Q = hull of the vertex and points beyond every face at it.
// P ∩ Q is the vertex.
TEST(NefAgreement, SharedVertices) {
  Rng g(0x5eed0005);
  Stats st;
  int pair = 0;
  for (int i = 0; i < scaled(100); ++i) {
    const Operand p = random_p(g, i);
    check_operand(p, st, label("shared-vertex", pair));
    const FacePlanes planes(p.poly);
    const Vec3 c = centroid_of(p.poly);
    for (int j = 0; j < 3; ++j) {
      const int vi = uniform_int(g, 0, static_cast<int>(p.poly.vertex_count()) - 1);
      const Vec3 v = p.poly.vertex(vi);
      std::vector<std::size_t> at_v;
      for (std::size_t h = 0; h < p.poly.face_count(); ++h) {
        const auto& d = p.poly.face(h);
        if (std::find(d.begin(), d.end(), vi) != d.end()) at_v.push_back(h);
      }
      ASSERT_GE(at_v.size(), 3u);
      std::vector<Vec3> pts{v};
      const int extra = uniform_int(g, 3, 6);
      add_points_beyond(g, pts, 1 + extra, v, c, [&](Vec3 t) {
        return std::all_of(at_v.begin(), at_v.end(),
                           [&](std::size_t h) { return planes.side(h, t) > 0; });
      });
      const Operand q = hull_operand(pts);
      const int d = check_pair_ordered(p, q, j == 1, st, label("shared-vertex", pair++));
      EXPECT_EQ(d, 0);
    }
  }
  report("e shared vertices", st);
}

// (f) Q strictly inside P: points (v + c)/2 perturbed, or v + t (c - v) with t down to
// 1e-9 (Q nearly fills P), kept only if strictly inside; both argument orders.
TEST(NefAgreement, Nested) {
  Rng g(0x5eed0006);
  Stats st;
  int pair = 0;
  for (int i = 0; i < scaled(100); ++i) {
    const Operand p = random_p(g, i);
    check_operand(p, st, label("nested", pair));
    const FacePlanes planes(p.poly);
    const Vec3 c = centroid_of(p.poly);
    for (int j = 0; j < 3; ++j) {
      const bool near_boundary = j == 2;
      std::vector<Vec3> pts;
      while (pts.size() < p.poly.vertex_count() || !full_dimensional(pts)) {
        const Vec3 v =
            p.poly.vertex(uniform_int(g, 0, static_cast<int>(p.poly.vertex_count()) - 1));
        const double t = near_boundary ? log_uniform(g, 1e-9, 1e-2) : 0.5;
        const Vec3 x = v + t * (c - v) + (0.2 * t * norm(c - v)) * in_unit_ball(g);
        if (planes.strictly_inside(x)) pts.push_back(x);
      }
      const Operand q = hull_operand(pts);
      const bool swap = (pair % 2) == 1;
      const int d = check_pair_ordered(p, q, swap, st, label("nested", pair++));
      EXPECT_EQ(d, 3);
      try {  // and the intersection is Q itself
        EXPECT_EQ(exact_volume(intersect(p.poly, q.poly)), exact_volume(q.poly)) << q.desc;
      } catch (const std::exception& ex) {
        ADD_FAILURE() << label("nested", pair - 1) << ": exception " << ex.what();
      }
    }
  }
  report("f nested", st);
}

// (g) Integer-grid degeneracies: hulls of random points with integer coordinates in
// [0, 4] and boxes with integer corners: coplanar faces, shared faces, edges and vertices,
// identical polytopes, containment, disjointness. Some operands are lower-dimensional
// (points, segments, polygons) to exercise clipping of every dimension.
std::vector<Vec3> grid_points(Rng& g, int n) {
  std::vector<Vec3> p;
  for (int i = 0; i < n; ++i)
    p.push_back(
        {double(uniform_int(g, 0, 4)), double(uniform_int(g, 0, 4)), double(uniform_int(g, 0, 4))});
  return p;
}

/// A box with integer corners [lo, hi] in [0, 4]^3, possibly flat in some axes.
void grid_box(Rng& g, Vec3& lo, Vec3& hi, int min_extent) {
  for (int k = 0; k < 3; ++k) {
    const int a = uniform_int(g, 0, 4 - min_extent), b = uniform_int(g, a + min_extent, 4);
    (k == 0 ? lo.x : k == 1 ? lo.y : lo.z) = a;
    (k == 0 ? hi.x : k == 1 ? hi.y : hi.z) = b;
  }
}

Operand halfspace_operand_exact_reference(const std::vector<Halfspace>& hs) {
  Operand o;
  o.hs = hs;
  o.desc = describe_halfspaces(hs);
  o.poly = polytope_from_halfspaces(hs);
  o.nef = nef_of_halfspaces_by_enumeration(hs);
  return o;
}

/// A random grid operand: mostly boxes and hulls of grid points; sometimes a polygon,
/// segment or point; sometimes a grid box cut by planes with small integer coefficients
/// through grid points (many planes through common vertices, possibly flat or empty).
Operand grid_operand(Rng& g) {
  const int kind = uniform_int(g, 0, 19);
  if (kind < 7) {  // a box with integer corners
    Vec3 lo, hi;
    grid_box(g, lo, hi, 1);
    return hull_operand(box_points(lo, hi));
  }
  if (kind < 15) {  // a solid hull of 4-12 grid points
    for (;;) {
      auto p = grid_points(g, uniform_int(g, 4, 12));
      if (full_dimensional(p)) return hull_operand(p);
    }
  }
  if (kind < 17) {  // integer halfspaces
    Vec3 lo, hi;
    grid_box(g, lo, hi, 0);
    std::vector<Halfspace> hs = {{{1, 0, 0}, -hi.x}, {{-1, 0, 0}, lo.x}, {{0, 1, 0}, -hi.y},
                                 {{0, -1, 0}, lo.y}, {{0, 0, 1}, -hi.z}, {{0, 0, -1}, lo.z}};
    const int cuts = uniform_int(g, 1, 5);
    while (static_cast<int>(hs.size()) < 6 + cuts) {
      const Vec3 n{double(uniform_int(g, -2, 2)), double(uniform_int(g, -2, 2)),
                   double(uniform_int(g, -2, 2))};
      if (n == Vec3{}) continue;
      // Through a grid point of the box, so the result is never empty (it may be flat).
      const Vec3 through{double(uniform_int(g, int(lo.x), int(hi.x))),
                         double(uniform_int(g, int(lo.y), int(hi.y))),
                         double(uniform_int(g, int(lo.z), int(hi.z)))};
      hs.push_back({n, -dot(n, through)});
      if (uniform_int(g, 0, 5) == 0) hs.push_back({2 * n, -2 * dot(n, through)});  // same plane
    }
    std::shuffle(hs.begin(), hs.end(), g);
    return halfspace_operand_exact_reference(hs);
  }
  if (kind == 17) {  // a polygon: grid points on an axis plane or a diagonal plane
    for (;;) {
      auto p = grid_points(g, uniform_int(g, 3, 7));
      const int axis = uniform_int(g, 0, 3), level = uniform_int(g, 0, 4);
      for (Vec3& v : p) {
        if (axis == 0) v.x = level;
        if (axis == 1) v.y = level;
        if (axis == 2) v.z = level;
        if (axis == 3) v.z = std::clamp(double(level) - v.x + v.y, 0.0, 4.0);
      }
      std::vector<KPoint> k;
      for (Vec3 v : p) k.push_back(kp(v));
      if (affine_dimension(k) == 2) return hull_operand(p);
    }
  }
  if (kind == 18) {  // a segment
    for (;;) {
      auto p = grid_points(g, 2);
      if (!(p[0] == p[1])) return hull_operand(p);
    }
  }
  return hull_operand(grid_points(g, 1));  // a point
}

/// The same polytope as o, from a shuffled copy of its points or halfspaces.
Operand shuffled_copy(Rng& g, const Operand& o) {
  if (!o.points.empty()) {
    std::vector<Vec3> p = o.points;
    std::shuffle(p.begin(), p.end(), g);
    return hull_operand(p);
  }
  std::vector<Halfspace> hs = o.hs;
  std::shuffle(hs.begin(), hs.end(), g);
  return halfspace_operand_exact_reference(hs);
}

TEST(NefAgreement, IntegerGrid) {
  Rng g(0x5eed0007);
  Stats st;
  int identical = 0, from_halfspaces = 0;
  std::array<int, 5> operand_dims{};
  for (int i = 0; i < scaled(600); ++i) {
    const Operand p = grid_operand(g);
    const bool same = uniform_int(g, 0, 9) == 0;
    const Operand q = same ? shuffled_copy(g, p) : grid_operand(g);
    identical += same;
    from_halfspaces += !p.hs.empty();
    from_halfspaces += !q.hs.empty();
    ++operand_dims[p.poly.dimension() + 1];
    ++operand_dims[q.poly.dimension() + 1];
    // Every operand that is not a plain hull of generic points is checked against its
    // reference (cheap), hulls in the first 100 pairs.
    if (i < 100 || !p.hs.empty()) check_operand(p, st, label("grid", i));
    if (i < 100 || !q.hs.empty()) check_operand(q, st, label("grid", i));
    check_pair(p, q, st, label("grid", i));
  }
  report("g integer grid", st);
  std::cout << "[NefAgreement] g integer grid: " << identical << " identical pairs, "
            << from_halfspaces
            << " operands from integer halfspaces; operand dimension -1: " << operand_dims[0]
            << ", 0: " << operand_dims[1] << ", 1: " << operand_dims[2]
            << ", 2: " << operand_dims[3] << ", 3: " << operand_dims[4] << std::endl;
  for (int d = 0; d < 5; ++d) EXPECT_GT(st.dims[d], 20) << "dimension " << d - 1;
}

}  // namespace
}  // namespace voussoir
