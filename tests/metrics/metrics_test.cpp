// Contact, gap and overlap errors on constructed structures with exact expected values, both
// definitions; thresholds; determinism across repeats and thread counts; JSON and CSV.
#include "voussoir/metrics/metrics.h"

#include <gtest/gtest.h>
#include <mpfr.h>
#include <tbb/global_control.h>

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "fixtures.h"
#include "metrics_compare.h"
#include "voussoir/geometry/dmath.h"
#include "voussoir/io/input_error.h"
#include "voussoir/metrics/detail/error_json.h"
#include "voussoir/metrics/report.h"

namespace voussoir {
namespace {

using testing::add_box;
using testing::add_hexahedron;
using testing::box_corners;
using testing::grid;
using testing::two_squares;

// --- constructed structures -------------------------------------------------------------

/// The unit cube [0,1]^3 and a second element given by its 8 corners.
Structure two_elements(const std::array<Vec3, 8>& second) {
  PolyMesh m;
  add_box(m, {0, 0, 0}, {1, 1, 1});
  add_hexahedron(m, second, 0b011010);
  return make_structure(m, two_squares(), "s.obj", "b.obj");
}

/// The unit cube and the unit cube [1, 2] x [0, 1]^2 shifted by dx along x.
Structure two_cubes(double dx) { return two_elements(box_corners({1 + dx, 0, 0}, {2 + dx, 1, 1})); }

/// The unit cube and the element whose facing face is tilted: the hull of
/// (7/8, y, 0), (9/8, y, 1), (2, y, 0), (2, y, 1) for y in {0, 1}.
Structure tilted() {
  std::array<Vec3, 8> p = box_corners({1, 0, 0}, {2, 1, 1});
  for (Vec3& v : p)
    if (v.x == 1) v.x = v.z == 0 ? 0.875 : 1.125;
  return two_elements(p);
}

MetricOptions upstream() {
  MetricOptions o;
  o.definition = MetricDefinition::kUpstream;
  return o;
}

/// The correctly rounded value of atan(0.25) in degrees (MPFR, 256 bits).
double atan_quarter_degrees() {
  mpfr_t a, pi;
  mpfr_inits2(256, a, pi, (mpfr_ptr) nullptr);
  mpfr_set_d(a, 0.25, MPFR_RNDN);
  mpfr_atan(a, a, MPFR_RNDN);
  mpfr_mul_ui(a, a, 180, MPFR_RNDN);
  mpfr_const_pi(pi, MPFR_RNDN);
  mpfr_div(a, a, pi, MPFR_RNDN);
  const double d = mpfr_get_d(a, MPFR_RNDN);
  mpfr_clears(a, pi, (mpfr_ptr) nullptr);
  return d;
}

double over7(long num, long den) { return round_to_nearest(Rational(num, den) / 7); }

void expect_all_pass(const Metrics& m) {
  EXPECT_TRUE(m.pass.c_avg);
  EXPECT_TRUE(m.pass.c_max);
  EXPECT_TRUE(m.pass.g_avg);
  EXPECT_TRUE(m.pass.g_max);
  EXPECT_TRUE(m.pass.o_avg);
  EXPECT_TRUE(m.pass.o_max);
  EXPECT_TRUE(m.pass.all());
}

// --- two cubes --------------------------------------------------------------------------

TEST(MetricsTwoCubes, TouchingExactly) {
  const Structure s = two_cubes(0);
  const Metrics m = evaluate(s);
  EXPECT_EQ(m.definition, MetricDefinition::kRigorous);
  EXPECT_EQ(m.element_count, 2);
  EXPECT_EQ(m.contact_count, 1);
  EXPECT_EQ(m.base_edge_count, 7);
  EXPECT_EQ(m.mean_element_volume, 1.0);
  EXPECT_EQ(m.errors.c_avg, 0.0);
  EXPECT_EQ(m.errors.c_max, 0.0);
  EXPECT_EQ(m.errors.g_avg, 0.0);
  EXPECT_EQ(m.errors.g_max, 0.0);
  EXPECT_EQ(m.errors.o_avg, 0.0);
  EXPECT_EQ(m.errors.o_max, 0.0);
  ASSERT_EQ(m.contacts.size(), 1u);
  EXPECT_EQ(m.contacts[0].base_edge, 1);
  EXPECT_EQ(m.contacts[0].element, (std::array<int, 2>{0, 1}));
  EXPECT_EQ(m.contacts[0].contact_deg, 0.0);
  EXPECT_EQ(m.contacts[0].gap, 0.0);
  EXPECT_EQ(m.contacts[0].overlap, 0.0);
  expect_all_pass(m);

  const Metrics u = evaluate(s, upstream());
  EXPECT_EQ(u.definition, MetricDefinition::kUpstream);
  EXPECT_EQ(u.mean_element_volume, 1.0);
  EXPECT_EQ(u.errors.c_avg, 0.0);
  EXPECT_EQ(u.errors.c_max, 0.0);
  EXPECT_EQ(u.errors.g_avg, 0.0);
  EXPECT_EQ(u.errors.g_max, 0.0);
  EXPECT_EQ(u.errors.o_avg, 0.0);
  EXPECT_EQ(u.errors.o_max, 0.0);
  expect_all_pass(u);
}

TEST(MetricsTwoCubes, Overlap) {
  const Structure s = two_cubes(-0.25);
  const Metrics m = evaluate(s);
  EXPECT_EQ(m.mean_element_volume, 1.0);
  EXPECT_EQ(m.errors.c_max, 0.0);
  EXPECT_EQ(m.errors.o_avg, 0.25);
  EXPECT_EQ(m.errors.o_max, 0.25);
  // The hull of the two facing faces, [0.75, 1] x [0, 1]^2, lies inside the union.
  EXPECT_EQ(m.errors.g_avg, 0.0);
  EXPECT_EQ(m.errors.g_max, 0.0);
  ASSERT_EQ(m.contacts.size(), 1u);
  EXPECT_EQ(m.contacts[0].overlap, 0.25);
  EXPECT_EQ(m.contacts[0].gap, 0.0);
  EXPECT_FALSE(m.pass.o_avg);
  EXPECT_FALSE(m.pass.o_max);
  EXPECT_TRUE(m.pass.g_avg && m.pass.g_max && m.pass.c_avg && m.pass.c_max);

  const Metrics u = evaluate(s, upstream());
  EXPECT_EQ(u.errors.c_max, 0.0);
  EXPECT_EQ(u.errors.o_max, 0.25);
  EXPECT_EQ(u.errors.o_avg, over7(1, 4));  // averaged over all 7 base edges
  EXPECT_EQ(u.errors.g_max, 0.0);
  EXPECT_EQ(u.errors.g_avg, 0.0);
}

TEST(MetricsTwoCubes, Gap) {
  const Structure s = two_cubes(0.25);
  const Metrics m = evaluate(s);
  EXPECT_EQ(m.mean_element_volume, 1.0);
  EXPECT_EQ(m.errors.c_max, 0.0);
  EXPECT_EQ(m.errors.g_avg, 0.25);
  EXPECT_EQ(m.errors.g_max, 0.25);
  EXPECT_EQ(m.errors.o_avg, 0.0);
  EXPECT_EQ(m.errors.o_max, 0.0);
  EXPECT_FALSE(m.pass.g_avg);
  EXPECT_FALSE(m.pass.g_max);
  EXPECT_TRUE(m.pass.o_avg && m.pass.o_max && m.pass.c_avg && m.pass.c_max);

  // Upstream: the hexahedron between the cap corners nearest the edge's ends is the box
  // [1, 1.25] x [0, 1]^2.
  const Metrics u = evaluate(s, upstream());
  EXPECT_EQ(u.errors.g_max, 0.25);
  EXPECT_EQ(u.errors.g_avg, over7(1, 4));
  EXPECT_EQ(u.errors.o_max, 0.0);
  EXPECT_EQ(u.errors.o_avg, 0.0);
  EXPECT_EQ(u.errors.c_max, 0.0);
}

TEST(MetricsTwoCubes, GapScalesWithMeanVolume) {
  // Twice as tall: elements of volume 2, a gap of volume 0.5, G = 0.25 of V̄.
  PolyMesh m;
  add_box(m, {0, 0, -0.5}, {1, 1, 1.5});
  add_box(m, {1.25, 0, -0.5}, {2.25, 1, 1.5});
  const Metrics r = evaluate(make_structure(m, two_squares(), "s.obj", "b.obj"));
  EXPECT_EQ(r.mean_element_volume, 2.0);
  EXPECT_EQ(r.errors.g_max, 0.25);
  EXPECT_EQ(r.errors.o_max, 0.0);
}

TEST(MetricsTwoCubes, TiltedFacingFaceRigorous) {
  const Structure s = tilted();
  ASSERT_EQ(exact_volume(s.elements[1].body), Rational(1));
  const Metrics m = evaluate(s);
  EXPECT_EQ(m.mean_element_volume, 1.0);
  // A crossing contact: overlap below z = 1/2, gap above, each a triangle of 1/8 x 1/2.
  EXPECT_EQ(m.errors.o_max, 0.03125);
  EXPECT_EQ(m.errors.o_avg, 0.03125);
  EXPECT_EQ(m.errors.g_max, 0.03125);
  EXPECT_EQ(m.errors.g_avg, 0.03125);
  const double expected_deg = atan_quarter_degrees();
  EXPECT_DOUBLE_EQ(m.errors.c_max, dmath::atan(0.25) * 180 / std::numbers::pi);
  EXPECT_EQ(m.errors.c_max, expected_deg);
  EXPECT_EQ(m.errors.c_avg, expected_deg);
  ASSERT_EQ(m.contacts.size(), 1u);
  EXPECT_EQ(m.contacts[0].contact_deg, expected_deg);
  EXPECT_EQ(m.contacts[0].overlap, 0.03125);
  EXPECT_EQ(m.contacts[0].gap, 0.03125);
}

TEST(MetricsTwoCubes, TiltedFacingFaceUpstream) {
  const Metrics u = evaluate(tilted(), upstream());
  EXPECT_EQ(u.mean_element_volume, 1.0);
  // The minimum over all pairs of side faces finds the parallel y = 0 / y = 1 faces.
  EXPECT_EQ(u.errors.c_max, 0.0);
  EXPECT_EQ(u.errors.c_avg, 0.0);
  EXPECT_EQ(u.errors.o_max, 0.03125);
  EXPECT_EQ(u.errors.o_avg, over7(1, 32));
  EXPECT_EQ(u.errors.o_avg, round_to_nearest(Rational(1, 32) / 7));
  // No gap where there is overlap.
  EXPECT_EQ(u.errors.g_max, 0.0);
  EXPECT_EQ(u.errors.g_avg, 0.0);
  ASSERT_EQ(u.contacts.size(), 1u);
  EXPECT_EQ(u.contacts[0].gap, 0.0);
  EXPECT_EQ(u.contacts[0].overlap, 0.03125);
}

TEST(MetricsDefinition, Names) {
  EXPECT_EQ(to_string(MetricDefinition::kRigorous), "rigorous");
  EXPECT_EQ(to_string(MetricDefinition::kUpstream), "upstream");
  EXPECT_EQ(parse_metric_definition("rigorous"), MetricDefinition::kRigorous);
  EXPECT_EQ(parse_metric_definition("upstream"), MetricDefinition::kUpstream);
  EXPECT_FALSE(parse_metric_definition("Rigorous").has_value());
  EXPECT_FALSE(parse_metric_definition("").has_value());
}

// --- thresholds -------------------------------------------------------------------------

/// The six thresholds and flags in the order c_avg, c_max, g_avg, g_max, o_avg, o_max.
std::array<double*, 6> slots(Thresholds& t) {
  return {&t.c_avg, &t.c_max, &t.g_avg, &t.g_max, &t.o_avg, &t.o_max};
}
std::array<bool, 6> flags(const ThresholdCheck& p) {
  return {p.c_avg, p.c_max, p.g_avg, p.g_max, p.o_avg, p.o_max};
}
std::array<double, 6> values(const Metrics& m) {
  return {m.errors.c_avg, m.errors.c_max, m.errors.g_avg,
          m.errors.g_max, m.errors.o_avg, m.errors.o_max};
}

TEST(MetricsThresholds, Defaults) {
  const Thresholds t;
  EXPECT_EQ(t.c_avg, 2.0);
  EXPECT_EQ(t.c_max, 10.0);
  EXPECT_EQ(t.g_avg, 0.005);
  EXPECT_EQ(t.g_max, 0.05);
  EXPECT_EQ(t.o_avg, 0.005);
  EXPECT_EQ(t.o_max, 0.05);
  // The tilted case against the defaults: C 14° fails both, G = O = 1/32 fail the averages
  // only.
  const Metrics m = evaluate(tilted());
  EXPECT_EQ(flags(m.pass), (std::array<bool, 6>{false, false, false, true, false, true}));
  EXPECT_FALSE(m.pass.all());
}

TEST(MetricsThresholds, OnlyTheFailedThresholdIsFlagged) {
  const Structure s = tilted();  // all six values positive
  for (int k = 0; k < 6; ++k) {
    SCOPED_TRACE(k);
    MetricOptions o;
    for (double* t : slots(o.thresholds)) *t = 100;
    *slots(o.thresholds)[k] = 0.01;
    const Metrics m = evaluate(s, o);
    EXPECT_EQ(m.thresholds.c_avg, o.thresholds.c_avg);
    EXPECT_EQ(m.thresholds.o_max, o.thresholds.o_max);
    const auto f = flags(m.pass);
    for (int j = 0; j < 6; ++j) EXPECT_EQ(f[j], j != k) << "flag " << j;
    EXPECT_FALSE(m.pass.all());
  }
}

TEST(MetricsThresholds, ValueEqualToThresholdFails) {
  const Structure s = tilted();
  const auto v = values(evaluate(s));
  for (int k = 0; k < 6; ++k) {
    SCOPED_TRACE(k);
    MetricOptions o;
    for (double* t : slots(o.thresholds)) *t = 100;
    *slots(o.thresholds)[k] = v[k];
    auto f = flags(evaluate(s, o).pass);
    for (int j = 0; j < 6; ++j) EXPECT_EQ(f[j], j != k) << "flag " << j;
    // One ulp above, it passes.
    *slots(o.thresholds)[k] = std::nextafter(v[k], 1e300);
    EXPECT_TRUE(evaluate(s, o).pass.all());
  }
  // Zero errors against zero thresholds fail too (0 < 0 is false).
  MetricOptions zero;
  for (double* t : slots(zero.thresholds)) *t = 0;
  const auto f = flags(evaluate(two_cubes(0), zero).pass);
  for (int j = 0; j < 6; ++j) EXPECT_FALSE(f[j]) << j;
}

// --- determinism and agreement with an independent computation -----------------------------

/// The 3 x 3 grid's boxes, each rotated about its centre by a small random angle (at most
/// 0.03 rad) about a random axis. Seeded: the same structure every time.
Structure perturbed_grid(std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  auto uniform = [&rng] { return static_cast<double>(rng() >> 11) * 0x1p-53; };  // [0, 1)
  PolyMesh m;
  for (int j = 0; j < 3; ++j) {
    for (int i = 0; i < 3; ++i) {
      const Vec3 c{i + 0.5, j + 0.5, 0.5};
      Vec3 axis{2 * uniform() - 1, 2 * uniform() - 1, 2 * uniform() - 1};
      axis = normalized(axis);
      const double angle = 0.03 * (2 * uniform() - 1);
      const double co = dmath::cos(angle), si = dmath::sin(angle);
      std::array<Vec3, 8> p = box_corners({double(i), double(j), 0}, {i + 1.0, j + 1.0, 1});
      for (Vec3& v : p) {  // Rodrigues' rotation about the centre
        const Vec3 r = v - c;
        v = c + co * r + si * cross(axis, r) + (1 - co) * dot(axis, r) * axis;
      }
      add_hexahedron(m, p, static_cast<unsigned>(i + 3 * j) * 7u & 63u);
    }
  }
  return make_structure(m, grid(3), "s.obj", "b.obj");
}

std::uint64_t bits(double x) { return std::bit_cast<std::uint64_t>(x); }

void expect_bitwise_equal(const Metrics& a, const Metrics& b) {
  ASSERT_EQ(a.contacts.size(), b.contacts.size());
  for (std::size_t k = 0; k < a.contacts.size(); ++k) {
    SCOPED_TRACE(k);
    EXPECT_EQ(a.contacts[k].base_edge, b.contacts[k].base_edge);
    EXPECT_EQ(a.contacts[k].element, b.contacts[k].element);
    EXPECT_EQ(bits(a.contacts[k].contact_deg), bits(b.contacts[k].contact_deg));
    EXPECT_EQ(bits(a.contacts[k].gap), bits(b.contacts[k].gap));
    EXPECT_EQ(bits(a.contacts[k].overlap), bits(b.contacts[k].overlap));
  }
  const auto va = values(a), vb = values(b);
  for (int j = 0; j < 6; ++j) EXPECT_EQ(bits(va[j]), bits(vb[j])) << j;
  EXPECT_EQ(bits(a.mean_element_volume), bits(b.mean_element_volume));
}

TEST(MetricsDeterminism, RepeatsAndThreadCounts) {
  const Structure s = perturbed_grid(20230801);
  ASSERT_EQ(s.contacts.size(), 12u);
  for (const MetricOptions& o : {MetricOptions{}, upstream()}) {
    SCOPED_TRACE(std::string(to_string(o.definition)));
    const Metrics first = evaluate(s, o);
    const Metrics second = evaluate(s, o);
    Metrics serial;
    {
      tbb::global_control one(tbb::global_control::max_allowed_parallelism, 1);
      serial = evaluate(s, o);
    }
    expect_bitwise_equal(first, second);
    expect_bitwise_equal(first, serial);
    // A perturbed structure: some contacts really have gaps and overlaps.
    EXPECT_GT(first.errors.o_max, 0);
    EXPECT_GT(first.errors.c_max, 0);
  }
  // Rebuilding the structure from the same seed gives the same numbers.
  expect_bitwise_equal(evaluate(s), evaluate(perturbed_grid(20230801)));
}

TEST(MetricsDeterminism, OverlapAgreesWithIndependentExactComputation) {
  const Structure s = perturbed_grid(7);
  const Metrics r = evaluate(s);
  const Metrics u = evaluate(s, upstream());
  Rational total(0);
  for (const Element& e : s.elements) total += exact_volume(e.body);
  const Rational n(static_cast<long>(s.elements.size()));
  EXPECT_EQ(r.mean_element_volume, round_to_nearest(total / n));
  ASSERT_EQ(r.contacts.size(), s.contacts.size());
  Rational sum(0), sum_gap(0);
  double max = 0;
  int overlapping = 0;
  for (std::size_t k = 0; k < s.contacts.size(); ++k) {
    SCOPED_TRACE(k);
    const Contact& c = s.contacts[k];
    const Element& a = s.elements[c.element[0]];
    const Element& b = s.elements[c.element[1]];
    const Rational v = exact_volume(intersect(a.body, b.body));
    const double expected = round_to_nearest(v * n / total);
    EXPECT_EQ(r.contacts[k].overlap, expected);
    EXPECT_EQ(u.contacts[k].overlap, expected);
    overlapping += v > 0;
    sum += v;
    max = std::max(max, expected);
    // Rigorous gap: vol(H \ (a ∪ b)) = vol(H) - vol(H ∩ a) - vol(H ∩ b) + vol(H ∩ a ∩ b).
    std::vector<Vec3> hull_points = a.faces[c.face[0]].loop;
    for (const Vec3& p : b.faces[c.face[1]].loop) hull_points.push_back(p);
    const ConvexPolytope h = convex_hull(hull_points);
    const Rational g = exact_volume(h) - exact_volume(intersect(h, a.body)) -
                       exact_volume(intersect(h, b.body)) +
                       exact_volume(intersect(intersect(h, a.body), b.body));
    EXPECT_EQ(r.contacts[k].gap, round_to_nearest(g * n / total));
    sum_gap += g;
  }
  EXPECT_GT(overlapping, 0);
  // Mean angles: over the 12 contacts (rigorous) or all 24 base edges (upstream), correctly
  // rounded from the exact angles, so within an ulp or so of the mean of the rounded ones.
  double sum_r = 0, sum_u = 0;
  for (std::size_t k = 0; k < s.contacts.size(); ++k) {
    sum_r += r.contacts[k].contact_deg;
    sum_u += u.contacts[k].contact_deg;
    EXPECT_LE(u.contacts[k].contact_deg, r.contacts[k].contact_deg) << k;  // min over pairs
  }
  EXPECT_NEAR(r.errors.c_avg, sum_r / 12, 1e-13);
  EXPECT_NEAR(u.errors.c_avg, sum_u / 24, 1e-13);
  EXPECT_GT(r.errors.c_avg, 0);
  EXPECT_EQ(r.errors.o_max, max);
  EXPECT_EQ(r.errors.o_avg, round_to_nearest(sum * n / (total * Rational(12))));
  EXPECT_EQ(u.errors.o_avg, round_to_nearest(sum * n / (total * Rational(24))));  // all 24 edges
  EXPECT_EQ(r.errors.g_avg, round_to_nearest(sum_gap * n / (total * Rational(12))));
}

// --- JSON and CSV -----------------------------------------------------------------------

// --- non-convex elements (CGAL Nef polyhedra) -------------------------------------------------

/// The box [x0, 1.25] x [0,1]^2 and the box [1,2] x [0,1]^2 whose top is dented: four
/// triangles around (1.5, 0.5, 0.75), a pyramid of volume 1/12 cut out (element volume 11/12).
PolyMesh cube_and_dented_box() {
  PolyMesh m;
  add_box(m, {0, 0, 0}, {1.25, 1, 1});
  const int o = static_cast<int>(m.vertices.size());
  for (const Vec3& v : box_corners({1, 0, 0}, {2, 1, 1})) m.vertices.push_back(v);
  m.vertices.push_back({1.5, 0.5, 0.75});
  for (int f : {0, 2, 3, 4, 5}) {
    std::vector<int> g;
    for (int v : testing::kBoxFaces[f]) g.push_back(o + v);
    m.faces.push_back(g);
  }
  const auto& top = testing::kBoxFaces[1];
  for (int k = 0; k < 4; ++k) m.faces.push_back({o + top[k], o + top[(k + 1) % 4], o + 8});
  return m;
}

TEST(MetricsSolids, NonConvexElementOverlapHasItsClosedForm) {
  const PolyMesh m = cube_and_dented_box();
  // The overlap is [1, 1.25] x [0,1]^2 less the part of the dent there: at height z the
  // dent is a square of half-width s = 2 (z - 0.75) about x = 1.5, reaching x < 1.25 when
  // s > 1/4, so the part is the integral over s in [1/4, 1/2] of (s - 1/4) s ds = 5/384.
  // Overlap 1/4 - 5/384 = 91/384; V̄ = (5/4 + 11/12) / 2 = 13/12; O = 7/32.
  // By default the dented box is star-shaped convex pieces; as a Nef polyhedron, the same.
  const Structure s = make_structure(m, two_squares(), "s.obj", "b.obj");
  EXPECT_TRUE(s.elements[0].pieces.empty());
  EXPECT_FALSE(s.elements[1].solid);
  EXPECT_EQ(s.elements[1].pieces.size(), 8u);  // coned from a bottom corner: 12 - 4 triangles
  StructureReadOptions nef;
  nef.elements = ElementReading::kNef;
  const Structure sn = make_structure(m, two_squares(), "s.obj", "b.obj", {}, nef);
  ASSERT_TRUE(sn.elements[1].solid);
  EXPECT_EQ(volume(*sn.elements[1].solid), Rational(11, 12));
  for (const MetricOptions& o : {MetricOptions{}, upstream()}) {
    const Metrics e = evaluate(s, o), en = evaluate(sn, o);
    EXPECT_EQ(e.solid_elements, 1);
    EXPECT_EQ(e.nef_elements, 0);
    EXPECT_EQ(en.nef_elements, 2);
    EXPECT_EQ(e.mean_element_volume, round_to_nearest(Rational(13, 12)));
    EXPECT_EQ(e.errors.o_max, 7.0 / 32);
    EXPECT_EQ(e.errors.g_max, 0.0);  // the cube fills the hull of the facing faces
    EXPECT_EQ(e.errors.c_max, 0.0);
    testing::expect_same_metrics(e, en);
  }
  // Read as its convex hull (a box), the overlap would be 1/4 of V̄ = 9/8: 2/9.
  StructureReadOptions hull;
  hull.max_concavity = 1;
  const Metrics h = evaluate(make_structure(m, two_squares(), "s.obj", "b.obj", {}, hull));
  EXPECT_EQ(h.solid_elements, 0);
  EXPECT_EQ(h.errors.o_max, round_to_nearest(Rational(2, 9)));
  // Convex elements only: refused, naming the element.
  StructureReadOptions convex;
  convex.elements = ElementReading::kConvex;
  try {
    make_structure(m, two_squares(), "s.obj", "b.obj", {}, convex);
    ADD_FAILURE() << "a non-convex element was accepted as convex";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("element 2 is not convex"), std::string::npos);
  }
}

/// A 3 x 3 grid of hexahedra with exactly planar faces: boxes whose sides are moved by
/// multiples of 1/1024 (gaps and overlaps) and whose x-faces lean by such multiples (contact
/// angles). Their hulls are exactly the solids their faces bound.
Structure leaning_grid(std::uint64_t seed, const StructureReadOptions& read) {
  std::mt19937_64 rng(seed);
  auto step = [&rng](int range) {
    return static_cast<double>(static_cast<int>(rng() % (2 * range + 1)) - range) / 1024;
  };
  PolyMesh m;
  for (int j = 0; j < 3; ++j)
    for (int i = 0; i < 3; ++i) {
      std::array<Vec3, 8> p =
          box_corners({i + step(8), j + step(8), 0}, {i + 1 + step(8), j + 1 + step(8), 1});
      const double lean_lo = step(16), lean_hi = step(16);
      for (Vec3& v : p)
        if (v.z == 1) v.x += (v.x < i + 0.5 ? lean_lo : lean_hi);
      add_hexahedron(m, p, static_cast<unsigned>(i + 3 * j) * 5u & 63u);
    }
  return make_structure(m, grid(3), "s.obj", "b.obj", {}, read);
}

TEST(MetricsSolids, NefReadingOfConvexElementsGivesTheConvexKernelsNumbers) {
  StructureReadOptions convex, nef;
  convex.elements = ElementReading::kConvex;
  nef.elements = ElementReading::kNef;
  const Structure a = leaning_grid(17, convex), b = leaning_grid(17, nef);
  for (const Element& e : b.elements) EXPECT_TRUE(e.solid);
  for (const MetricOptions& o : {MetricOptions{}, upstream()}) {
    SCOPED_TRACE(std::string(to_string(o.definition)));
    const Metrics ma = evaluate(a, o), mb = evaluate(b, o);
    EXPECT_EQ(ma.solid_elements, 0);
    EXPECT_EQ(mb.solid_elements, 9);
    expect_bitwise_equal(ma, mb);
    EXPECT_GT(ma.errors.o_max, 0);
    EXPECT_GT(ma.errors.g_max, 0);
    // (The upstream contact error is the best-aligned pair of sides, here parallel y-faces.)
    if (o.definition == MetricDefinition::kRigorous) {
      EXPECT_GT(ma.errors.c_max, 0);
    }
  }
}

TEST(MetricsReport, JsonParsesWithEverySection) {
  const Metrics m = evaluate(tilted());
  const nlohmann::json j = nlohmann::json::parse(metrics_to_json(m));
  EXPECT_EQ(j.at("definition"), "rigorous");
  EXPECT_EQ(j.at("element_count"), 2);
  EXPECT_EQ(j.at("contact_count"), 1);
  EXPECT_EQ(j.at("base_edge_count"), 7);
  EXPECT_EQ(j.at("mean_element_volume").get<double>(), 1.0);
  ASSERT_TRUE(j.contains("summary"));
  ASSERT_TRUE(j.contains("thresholds"));
  ASSERT_TRUE(j.contains("pass"));
  ASSERT_TRUE(j.contains("contacts"));
  const char* names[] = {"C_avg_deg", "C_max_deg", "G_avg", "G_max", "O_avg", "O_max"};
  const auto v = values(m);
  const auto f = flags(m.pass);
  Thresholds t;
  const auto ts = slots(t);
  for (int k = 0; k < 6; ++k) {
    EXPECT_EQ(j["summary"].at(names[k]).get<double>(), v[k]) << names[k];  // round trip
    EXPECT_EQ(j["thresholds"].at(names[k]).get<double>(), *ts[k]) << names[k];
    EXPECT_EQ(j["pass"].at(names[k]).get<bool>(), f[k]) << names[k];
  }
  EXPECT_EQ(j["pass"].at("eq3").get<bool>(), m.pass.all());
  ASSERT_EQ(j["contacts"].size(), static_cast<std::size_t>(m.contact_count));
  const auto& c = j["contacts"][0];
  EXPECT_EQ(c.at("base_edge"), 1);
  EXPECT_EQ(c.at("elements"), nlohmann::json::array({0, 1}));
  EXPECT_EQ(c.at("C_deg").get<double>(), m.contacts[0].contact_deg);
  EXPECT_EQ(c.at("G").get<double>(), 0.03125);
  EXPECT_EQ(c.at("O").get<double>(), 0.03125);

  const nlohmann::json g =
      nlohmann::json::parse(metrics_to_json(evaluate(perturbed_grid(3), upstream())));
  EXPECT_EQ(g.at("definition"), "upstream");
  EXPECT_EQ(g.at("contacts").size(), 12u);
  EXPECT_EQ(g.at("base_edge_count"), 24);
}

std::vector<std::string> split(const std::string& s, char sep) {
  std::vector<std::string> out;
  std::stringstream in(s);
  for (std::string item; std::getline(in, item, sep);) out.push_back(item);
  return out;
}

TEST(MetricsReport, CsvHasHeaderAndOneRowPerContact) {
  const Metrics m = evaluate(perturbed_grid(11));
  const std::string csv = contacts_to_csv(m);
  ASSERT_FALSE(csv.empty());
  EXPECT_EQ(csv.back(), '\n');
  const auto lines = split(csv, '\n');
  ASSERT_EQ(lines.size(), 1 + m.contacts.size());
  EXPECT_EQ(lines[0],
            "base_edge,element_i,element_j,contact_deg,gap,overlap,component_i,component_j,"
            "face_i,face_j,x,y,z");
  for (std::size_t k = 0; k < m.contacts.size(); ++k) {
    SCOPED_TRACE(k);
    const auto fields = split(lines[k + 1], ',');
    ASSERT_EQ(fields.size(), 13u);
    const ContactMetrics& c = m.contacts[k];
    EXPECT_EQ(std::stoi(fields[8]), c.face[0]);
    EXPECT_EQ(std::stod(fields[12]), c.position.z);
    EXPECT_EQ(std::stoi(fields[0]), c.base_edge);
    EXPECT_EQ(std::stoi(fields[1]), c.element[0]);
    EXPECT_EQ(std::stoi(fields[2]), c.element[1]);
    EXPECT_EQ(std::stod(fields[3]), c.contact_deg);  // shortest round-trip form
    EXPECT_EQ(std::stod(fields[4]), c.gap);
    EXPECT_EQ(std::stod(fields[5]), c.overlap);
  }
}

TEST(MetricsReport, TableMentionsEq3) {
  const std::string ok = metrics_table(evaluate(two_cubes(0)));
  EXPECT_NE(ok.find("Eq. 3: satisfied"), std::string::npos) << ok;
  const std::string bad = metrics_table(evaluate(two_cubes(0.25)));
  EXPECT_NE(bad.find("Eq. 3: NOT satisfied"), std::string::npos) << bad;
}

TEST(ErrorTable, EveryRowNamesItsOwnMembersKeyAndQuantity) {
  // Distinct values per member, so a row pointing at another member is seen.
  ErrorSummary e;
  Thresholds t;
  e.c_avg = 1, e.c_max = 2, e.g_avg = 3, e.g_max = 4, e.o_avg = 5, e.o_max = 6;
  const std::vector<std::string> keys = {"C_avg_deg", "C_max_deg", "G_avg",
                                         "G_max",     "O_avg",     "O_max"};
  const std::vector<double> paper = {2, 10, 0.005, 0.05, 0.005, 0.05};
  const nlohmann::ordered_json j = detail::error_json(e);
  ASSERT_EQ(kErrors.size(), keys.size());
  std::size_t k = 0;
  for (auto it = j.begin(); it != j.end() && k < keys.size(); ++it, ++k) {
    SCOPED_TRACE(keys[k]);
    EXPECT_EQ(it.key(), keys[k]);
    EXPECT_EQ(kErrors[k].json_key, keys[k]);
    EXPECT_EQ(e.*kErrors[k].value, static_cast<double>(k + 1));
    EXPECT_EQ(it.value().get<double>(), static_cast<double>(k + 1));
    EXPECT_EQ(t.*kErrors[k].threshold, paper[k]);
    const ErrorQuantity& q = kErrorQuantities[kErrors[k].quantity];
    EXPECT_EQ(k % 2 == 0 ? q.average : q.largest, kErrors[k].kind);
    EXPECT_EQ(std::string(q.symbol), keys[k].substr(0, 1));
  }
  const ErrorSummary back = detail::error_summary_from_json(nlohmann::json::parse(j.dump()));
  for (const ErrorDefinition& d : kErrors) EXPECT_EQ(back.*d.value, e.*d.value) << d.name;
  // Each row decides its own condition of Eq. 3, and the ratio is the largest.
  for (const ErrorDefinition& d : kErrors) {
    SCOPED_TRACE(std::string(d.name));
    Thresholds loose;
    for (const ErrorDefinition& other : kErrors) loose.*other.threshold = 100;
    loose.*d.threshold = e.*d.value;  // equal: fails (strict)
    const ThresholdCheck c = check_thresholds(e, loose);
    for (const ErrorDefinition& other : kErrors) EXPECT_EQ(c.*other.pass, &other != &d);
    EXPECT_FALSE(c.all());
    EXPECT_EQ(largest_threshold_ratio(e, loose), 1.0);
  }
  EXPECT_EQ(errors_text(e), "C 1.000/2.000 G 3.0000/4.0000 O 5.0000/6.0000");
}

}  // namespace
}  // namespace voussoir
