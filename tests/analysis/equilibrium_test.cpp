// Rigid-block equilibrium against closed forms: the minimum thickness of a semicircular arch
// (Milankovitch), a block sliding on an incline at tan φ = μ, a two-block tower tipping under
// horizontal load; equilibrium of the reported forces, compression only, supports, the
// assembly sequence, and clear errors.
#include "voussoir/analysis/equilibrium.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <optional>

#include "fixtures.h"
#include "voussoir/analysis/analyze.h"
#include "voussoir/analysis/requirement.h"
#include "voussoir/analysis/sequence.h"
#include "voussoir/build/build.h"
#include "voussoir/geometry/dmath.h"
#include "voussoir/io/input_error.h"
#include "voussoir/merge/merge_clusters.h"
#include "voussoir/shell/assembly.h"

namespace voussoir {
namespace {

using testing::add_box;
using testing::add_hexahedron;
using testing::box_corners;

/// A block [lo, hi] in the frame (u, v, w) at the origin: corner i is
/// (bit 0 ? hi.x : lo.x) u + (bit 1 ? hi.y : lo.y) v + (bit 2 ? hi.z : lo.z) w.
std::array<Vec3, 8> framed_box(Vec3 lo, Vec3 hi, Vec3 u, Vec3 v, Vec3 w) {
  std::array<Vec3, 8> out;
  const std::array<Vec3, 8> c = box_corners(lo, hi);
  for (int i = 0; i < 8; ++i) out[i] = c[i].x * u + c[i].y * v + c[i].z * w;
  return out;
}

/// The structure of the blocks of `mesh` (contacts from the geometry), the listed ones fixed.
EquilibriumModel model_of(const PolyMesh& mesh, const std::vector<int>& supports) {
  const Structure s = make_assembly(mesh, "test");
  std::vector<char> fixed(s.elements.size(), 0);
  for (int b : supports) fixed.at(b) = 1;
  return equilibrium_model(s, fixed);
}

/// A semicircular arch of n voussoirs (centre-line radius 1, thickness t, depth 0.2, radial
/// joints, symmetric to the bit) on two abutments (blocks 0 and 1, below the springings).
PolyMesh semicircular_arch(int n, double t) {
  PolyMesh m;
  const double d = 0.1, inner = 1 - t / 2, outer = 1 + t / 2;
  add_box(m, {inner - 0.2, -d, -0.3}, {outer + 0.2, d, 0});
  add_box(m, {-outer - 0.2, -d, -0.3}, {-inner + 0.2, d, 0});
  const auto joint = [&](int k) {  // cos and sin of joint k's angle, mirrored exactly
    if (2 * k > n) {
      const dmath::SinCos sc = dmath::sincos(std::numbers::pi * (n - k) / n);
      return dmath::SinCos{sc.sin, -sc.cos};
    }
    return dmath::sincos(std::numbers::pi * k / n);
  };
  for (int k = 0; k < n; ++k) {
    const dmath::SinCos a = joint(k), b = joint(k + 1);
    std::array<Vec3, 8> c;
    for (int i = 0; i < 8; ++i) {
      const dmath::SinCos& s = (i & 1) ? b : a;
      const double r = (i & 4) ? outer : inner, y = (i & 2) ? -d : d;
      c[i] = {r * s.cos, y, r * s.sin};
    }
    add_hexahedron(m, c);
  }
  return m;
}

bool arch_stands(int n, double t, const EquilibriumOptions& o) {
  return solve_equilibrium(model_of(semicircular_arch(n, t), {0, 1}), o).stands;
}

/// The least t at which the arch stands, by bisection to 1e-4.
double minimum_thickness(int n, const EquilibriumOptions& o) {
  double lo = 0.05, hi = 0.2;
  while (hi - lo > 1e-4) {
    const double mid = (lo + hi) / 2;
    (arch_stands(n, mid, o) ? hi : lo) = mid;
  }
  return hi;
}

TEST(Equilibrium, SemicircularArchStandsAboveMilankovitchsMinimumThicknessAndFailsBelow) {
  // Milankovitch's minimum for a semicircular arch of radial joints under self-weight is
  // t/R = 0.1075 (Heyman's 0.106 approximates the weight's distribution), without sliding.
  // With 60 voussoirs the hinges can form only at joints, which lowers the minimum by less
  // than the bisection's 1e-4 (10 voussoirs: 0.1071); the margin 5e-4 covers both and the
  // LP's feasibility tolerance.
  EquilibriumOptions o;
  o.friction = 1.0;
  const double t = minimum_thickness(60, o);
  EXPECT_NEAR(t, 0.1075, 5e-4);
  EXPECT_LE(minimum_thickness(10, o), t);  // fewer joints, fewer places for hinges
  EXPECT_TRUE(arch_stands(60, 0.11, o));
  EXPECT_FALSE(arch_stands(60, 0.104, o));
}

TEST(Equilibrium, ArchThrustNearlyHingesJustAboveTheMinimumThickness) {
  // At the minimum thickness the only line of thrust touches the intrados and the extrados
  // (four hinges); 0.5 % above it every admissible state still comes within a few percent of
  // some joint's edge.
  EquilibriumOptions o;
  o.friction = 1.0;
  const auto most_eccentric = [&](double t) {
    const EquilibriumState s = solve_equilibrium(model_of(semicircular_arch(60, t), {0, 1}), o);
    EXPECT_TRUE(s.stands) << t;
    double most = 0;
    for (const InterfaceResultant& r : s.resultants) most = std::max(most, r.eccentricity_ratio);
    return most;
  };
  EXPECT_GT(most_eccentric(0.108), 0.97);
  EXPECT_LE(most_eccentric(0.108), 1 + 1e-9);
}

/// A 0.4 x 0.4 x 0.3 block on a fixed slab inclined at tan φ = 3/4.
PolyMesh block_on_incline() {
  const Vec3 u{0.8, 0, 0.6}, v{0, 1, 0}, w{-0.6, 0, 0.8};
  PolyMesh m;
  add_hexahedron(m, framed_box({-1, -0.5, -0.2}, {1, 0.5, 0}, u, v, w));
  add_hexahedron(m, framed_box({-0.2, -0.2, 0}, {0.2, 0.2, 0.3}, u, v, w));
  return m;
}

TEST(Equilibrium, BlockOnAnInclineSlidesAtTanPhiEqualsMu) {
  const EquilibriumModel m = model_of(block_on_incline(), {0});
  EquilibriumOptions o;
  for (double mu : {0.7501, 0.76, 1.0}) {
    o.friction = mu;
    EXPECT_TRUE(solve_equilibrium(m, o).stands) << "μ " << mu;
  }
  for (double mu : {0.7499, 0.74, 0.3}) {
    o.friction = mu;
    EXPECT_FALSE(solve_equilibrium(m, o).stands) << "μ " << mu;
  }
  o.friction = 0.76;  // the contact carries the weight, in the cone, along the slope
  const EquilibriumState s = solve_equilibrium(m, o);
  ASSERT_EQ(s.resultants.size(), 1u);
  const double weight = o.density * o.gravity * 0.4 * 0.4 * 0.3;
  EXPECT_NEAR(s.resultants[0].force.z, weight, 1e-6 * weight);
  EXPECT_NEAR(s.resultants[0].normal_force, 0.8 * weight, 1e-6 * weight);
  EXPECT_NEAR(s.resultants[0].shear_force, 0.6 * weight, 1e-6 * weight);
}

/// Two blocks stacked on a fixed ground slab (block 0): b1 x b1 x h1, then b2 x b2 x h2.
PolyMesh tower(double b1, double h1, double b2, double h2) {
  PolyMesh m;
  add_box(m, {-2, -2, -0.5}, {2, 2, 0});
  add_box(m, {-b1 / 2, -b1 / 2, 0}, {b1 / 2, b1 / 2, h1});
  add_box(m, {-b2 / 2, -b2 / 2, h1}, {b2 / 2, b2 / 2, h1 + h2});
  return m;
}

TEST(Equilibrium, TwoBlockTowerTipsAtItsClosedFormLoadFactor) {
  EquilibriumOptions o;
  o.friction = 1.0;  // no sliding below λ = 1
  // Equal blocks b x b x h tip as one about the ground edge: λ (W h/2 + W 3h/2) = 2W b/2,
  // λ = b / (2h). A slender top block tips alone first: λ W2 h2/2 = W2 b2/2, λ = b2/h2.
  struct Case {
    double b1, h1, b2, h2, tipping;
  };
  for (const Case& c : {Case{0.5, 1, 0.5, 1, 0.25}, Case{1, 0.5, 0.3, 1, 0.3}}) {
    const EquilibriumModel m = model_of(tower(c.b1, c.h1, c.b2, c.h2), {0});
    for (const Vec3& d : {Vec3{1, 0, 0}, Vec3{0, -1, 0}})
      EXPECT_NEAR(largest_load_factor(m, o, d), c.tipping, 1e-6 * c.tipping);
    EXPECT_TRUE(solve_equilibrium(m, o, {0.99 * c.tipping, 0, 0}).stands);
    EXPECT_FALSE(solve_equilibrium(m, o, {1.01 * c.tipping, 0, 0}).stands);
  }
}

TEST(Equilibrium, TwoTowersApartTipAtTheWeakerOnesLoadFactor) {
  // Two towers on one ground slab share no interface: the load factor's rows are rewritten per
  // tree of blocks (confine_load_column), one tree per tower, and λ must load both. Along an
  // axis the equal-block tower tips first, at b / (2h) = 0.25 (the slender one at 0.3). Along
  // (0.6, 0.8), off the axes, where the program is left as it is: the line of the resultant
  // leaves the b x b base at λ h 0.8 = b/2, λ = 0.3125 (the slender one's top block at 0.375).
  // Each tower comes first once, so that a tree left without λ would show.
  for (const bool equal_first : {true, false}) {
    PolyMesh m;
    add_box(m, {-2, -2, -0.5}, {6, 2, 0});
    const auto add_equal = [&] {
      add_box(m, {-0.25, -0.25, 0}, {0.25, 0.25, 1});
      add_box(m, {-0.25, -0.25, 1}, {0.25, 0.25, 2});
    };
    const auto add_slender = [&] {
      add_box(m, {3.5, -0.5, 0}, {4.5, 0.5, 0.5});
      add_box(m, {3.85, -0.15, 0.5}, {4.15, 0.15, 1.5});
    };
    if (equal_first) add_equal();
    add_slender();
    if (!equal_first) add_equal();
    const EquilibriumModel model = model_of(m, {0});
    EquilibriumOptions o;
    o.friction = 1.0;
    for (const Vec3& d : load_directions(o.up))
      EXPECT_NEAR(largest_load_factor(model, o, d), 0.25, 1e-6) << equal_first;
    EXPECT_NEAR(largest_load_factor(model, o, {0.6, 0.8, 0}), 0.3125, 1e-6) << equal_first;
  }
}

TEST(Equilibrium, ABlockInAFixedSocketCarriesTheCappedLoadInEveryDirection) {
  // A block on a fixed slab between four fixed walls: any horizontal load presses it on a wall,
  // so λ reaches its cap, and exactly (the barrier stops within its tolerance of it), in all
  // four directions alike.
  PolyMesh m;
  add_box(m, {-2, -2, -0.5}, {2, 2, 0});
  add_box(m, {0, 0, 0}, {1, 1, 1});
  add_box(m, {-1, 0, 0}, {0, 1, 1});
  add_box(m, {1, 0, 0}, {2, 1, 1});
  add_box(m, {0, -1, 0}, {1, 0, 1});
  add_box(m, {0, 1, 0}, {1, 2, 1});
  const EquilibriumModel model = model_of(m, {0, 2, 3, 4, 5});
  const EquilibriumOptions o;
  for (const Vec3& d : load_directions(o.up)) {
    EXPECT_EQ(largest_load_factor(model, o, d), 100);
    EXPECT_EQ(largest_load_factor(model, o, d, 7.5), 7.5);
  }
}

TEST(Equilibrium, TheVerticalIsAnOption) {
  // The same tower standing along +y (the authors' models are mostly y-up): the same tipping
  // load factor along x and z, and upside down it falls.
  PolyMesh m;
  add_box(m, {-2, -0.5, -2}, {2, 0, 2});
  add_box(m, {-0.25, 0, -0.25}, {0.25, 1, 0.25});
  add_box(m, {-0.25, 1, -0.25}, {0.25, 2, 0.25});
  const EquilibriumModel model = model_of(m, {0});
  EquilibriumOptions o;
  o.friction = 1.0;
  o.up = {0, 1, 0};
  for (const Vec3& d : load_directions(o.up))
    EXPECT_NEAR(largest_load_factor(model, o, d), 0.25, 1e-6);
  o.up = {0, -1, 0};
  EXPECT_FALSE(solve_equilibrium(model, o).stands);
  o.up = {0, 0.6, 0.8};
  EXPECT_THROW(solve_equilibrium(model, o), std::invalid_argument);
  EXPECT_EQ(axis_name({0, -1, 0}), "-y");
  EXPECT_EQ(parse_axis("y"), std::optional<Vec3>(Vec3{0, 1, 0}));
  EXPECT_FALSE(parse_axis("w"));
}

TEST(Equilibrium, ReportedForcesBalanceEveryBlocksWeightAndAreCompressive) {
  EquilibriumOptions o;
  const EquilibriumModel m = model_of(semicircular_arch(12, 0.2), {0, 1});
  const EquilibriumState s = solve_equilibrium(m, o);
  ASSERT_TRUE(s.stands);
  std::vector<Vec3> force(m.blocks.size(), Vec3{0, 0, 0}), moment = force;
  for (const InterfaceResultant& r : s.resultants) {
    const Interface& in = m.interfaces[r.interface];
    EXPECT_GE(r.normal_force, 0);
    EXPECT_LE(r.shear_force, o.friction * r.normal_force * (1 + 1e-9));
    EXPECT_LE(r.eccentricity_ratio, 1 + 1e-9);
    // The force at `centre` and the torsion about the normal are the interface's wrench.
    for (int side = 0; side < 2; ++side) {
      const int b = in.element[side];
      const double sign = side == 1 ? 1.0 : -1.0;
      force[b] = force[b] + sign * r.force;
      moment[b] = moment[b] +
                  sign * (cross(r.centre - m.blocks[b].centroid, r.force) + r.torsion * in.normal);
    }
  }
  for (std::size_t b = 2; b < m.blocks.size(); ++b) {
    const double w = o.density * o.gravity * m.blocks[b].volume;
    EXPECT_NEAR(force[b].x, 0, 1e-6 * w);
    EXPECT_NEAR(force[b].y, 0, 1e-6 * w);
    EXPECT_NEAR(force[b].z, w, 1e-6 * w);
    EXPECT_NEAR(norm(moment[b]), 0, 1e-6 * w * m.blocks[b].size);
  }
}

TEST(Equilibrium, ABlockHangingUnderItsSupportFallsForContactsCarryNoTension) {
  PolyMesh m;
  add_box(m, {0, 0, 0}, {1, 1, 1});
  add_box(m, {0, 0, -1}, {1, 1, 0});
  const EquilibriumModel model = model_of(m, {0});
  EXPECT_FALSE(solve_equilibrium(model, {}).stands);
  EXPECT_LT(largest_load_factor(model, {}, {1, 0, 0}), 0);
  EXPECT_EQ(least_falsework(model, {}, {}).blocks, std::vector<int>{1});
  const EquilibriumModel on_top = model_of(m, {1});  // the same pair the other way up stands
  EXPECT_TRUE(solve_equilibrium(on_top, {}).stands);
}

TEST(Equilibrium, BlockMassIsExactOnABox) {
  PolyMesh m;
  add_box(m, {1, 2, 3}, {2, 4, 7});
  const Structure s = make_assembly(m, "box");
  const BlockMass b = block_mass(s.elements[0]);
  EXPECT_DOUBLE_EQ(b.volume, 8);
  EXPECT_DOUBLE_EQ(b.centroid.x, 1.5);
  EXPECT_DOUBLE_EQ(b.centroid.y, 3);
  EXPECT_DOUBLE_EQ(b.centroid.z, 5);
}

TEST(AssemblySequence, ArchNeedsFalseworkUntilItsKeystoneIsPlaced) {
  const EquilibriumModel m = model_of(semicircular_arch(10, 0.15), {0, 1});
  EquilibriumOptions o;
  const AssemblySequence s = assembly_sequence(m, o);
  ASSERT_EQ(s.steps.size(), 5u);  // pairs of voussoirs from the springings up
  for (const AssemblyStep& step : s.steps) EXPECT_EQ(step.placed.size(), 2u);
  EXPECT_TRUE(s.steps.back().falsework.blocks.empty());
  EXPECT_EQ(s.self_supporting_from, 5);
  EXPECT_FALSE(s.steps[3].falsework.blocks.empty());  // two half arches of four cantilever
  EXPECT_GT(s.steps[3].falsework.force, 0);
  std::vector<char> placed = m.support;
  for (int k = 0; k < 4; ++k)
    for (int b : s.steps[k].placed) placed[b] = 1;
  for (int b : s.steps[3].falsework.blocks) EXPECT_TRUE(placed[b]) << b;
}

TEST(AssemblySequence, TowerStandsAtEveryStep) {
  const EquilibriumModel m = model_of(tower(0.5, 1, 0.5, 1), {0});
  const AssemblySequence s = assembly_sequence(m, {});
  ASSERT_EQ(s.steps.size(), 2u);
  EXPECT_EQ(s.steps[0].placed, std::vector<int>{1});
  EXPECT_EQ(s.self_supporting_from, 1);
}

TEST(Equilibrium, OptionsOutOfRangeAreRefused) {
  const EquilibriumModel m = model_of(tower(0.5, 1, 0.5, 1), {0});
  for (auto set : {+[](EquilibriumOptions& o) { o.friction = -1; },
                   +[](EquilibriumOptions& o) { o.density = 0; },
                   +[](EquilibriumOptions& o) { o.cone_sides = 2; },
                   +[](EquilibriumOptions& o) { o.gravity = NAN; }}) {
    EquilibriumOptions o;
    set(o);
    EXPECT_THROW(solve_equilibrium(m, o), std::invalid_argument);
  }
}

TEST(Supports, BoundaryNeedsABaseMeshAndEveryRuleMustPickAnElement) {
  const Structure s = make_assembly(tower(0.5, 1, 0.5, 1), "tower");
  EXPECT_THROW(choose_supports(s, {}), InputError);
  SupportChoice below;
  below.rule = SupportRule::kBelow;
  below.height = -0.5;
  EXPECT_EQ(choose_supports(s, below), (std::vector<char>{1, 0, 0}));
  below.height = -1;
  EXPECT_THROW(choose_supports(s, below), InputError);
  SupportChoice list;
  list.rule = SupportRule::kList;
  list.elements = {4};
  EXPECT_THROW(choose_supports(s, list), InputError);
  list.elements = {1, 2};
  EXPECT_EQ(choose_supports(s, list), (std::vector<char>{1, 1, 0}));
  SupportChoice ground;  // a vertex within 2 % of the height (2.5) of the lowest point (-0.5)
  ground.rule = SupportRule::kGround;
  EXPECT_EQ(choose_supports(s, ground), (std::vector<char>{1, 0, 0}));
  EXPECT_EQ(choose_supports(s, ground, {0, 0, -1}), (std::vector<char>{0, 0, 1}));  // upside down
  SupportChoice abutment;  // fixes nothing: the boundary sides rest on it (needs a base mesh)
  abutment.rule = SupportRule::kAbutment;
  EXPECT_EQ(choose_supports(s, abutment), (std::vector<char>{0, 0, 0}));
  EquilibriumModel model = equilibrium_model(s, choose_supports(s, abutment));
  EXPECT_THROW(add_abutment(model, s), InputError);
}

TEST(Supports, AFootingCarriesTheSidesThatTouchTheLowestLevelOnly) {
  // A barrel vault of 6 x 4 quads over 120° of a cylinder about y (z up): its springings lie
  // on the lowest level, its gable ends rise from it. The footing takes the 2 x 4 springing
  // sides and the 4 gable sides that touch a springing; the abutment every boundary side.
  BuildOptions o;
  o.thickness = 0.3;
  const Structure s = build_shell(testing::cylinder_grid(6, 4, 4, 120), o).replaced;
  const auto abutment_sides = [&](std::optional<Vec3> footing) {
    EquilibriumModel m = equilibrium_model(s, std::vector<char>(s.elements.size(), 0));
    const int a = add_abutment(m, s, footing);
    return std::count_if(m.interfaces.begin(), m.interfaces.end(),
                         [&](const Interface& in) { return in.element[0] == a; });
  };
  EXPECT_EQ(abutment_sides(std::nullopt), 2 * 4 + 2 * 6);
  EXPECT_EQ(abutment_sides(Vec3{0, 0, 1}), 2 * 4 + 4);
  SupportChoice footing;
  footing.rule = SupportRule::kFooting;
  EXPECT_EQ(describe(footing), "footing");
  const Analysis a = analyze(s, {.supports = footing, .sequence = false});
  EXPECT_TRUE(a.state.stands);
  EXPECT_GT(a.safety_factor, 1);
  EXPECT_EQ(a.abutment, static_cast<int>(s.elements.size()));
  // Upside down (up -z) the lowest level is the crown line: only the two gable sides beside
  // it at each end touch it.
  EXPECT_EQ(abutment_sides(Vec3{0, 0, -1}), 2 * 2);
}

TEST(StandsByDesign, AMergeUnderTheRequirementLeavesAShellThatMeetsIt) {
  // A thin barrel vault on its footing, merged under the requirement of a geometric safety
  // factor it has before merging (and not 2 % more): M' keeps it.
  BuildOptions o;
  o.thickness = 0.1;  // t/R 0.025 over 18 voussoirs: a geometric factor of 1.75, K_S 5
  o.dihedral_clusters = 3;
  const PolyMesh vault = testing::cylinder_grid(18, 2, 4, 120);
  StandRequirement r;
  r.supports.rule = SupportRule::kFooting;
  BuildResult built = build_shell(vault, o);
  int abutment = -1;
  const double gsf = geometric_safety_factor(
      analysis_model(built.replaced, {.supports = r.supports}, abutment), r.equilibrium);
  ASSERT_GT(gsf, 1.05);
  ASSERT_LT(gsf, kSafetyCap) << "the vault must not be wedged for this test";
  r.min_safety_factor = gsf / 1.02;
  EXPECT_TRUE(meets(built.replaced, r));
  r.min_safety_factor = gsf * 1.02;
  EXPECT_FALSE(meets(built.replaced, r));
  r.min_safety_factor = gsf / 1.02;
  MergeOptions m;
  m.keeps_standing = stand_predicate(r);
  merge_clusters(built, m);
  EXPECT_TRUE(meets(built.replaced, r));
  EXPECT_TRUE(built.metrics.pass.all());
  r.min_safety_factor = 0.5;
  EXPECT_THROW(stand_predicate(r), std::invalid_argument);
}

// ---- Safety: Heyman's geometric safety factor, the most central state, where it fails ----

/// Heyman's geometric safety factor of semicircular_arch(n, t) from its line of thrust, written
/// here without the LP: by symmetry a horizontal thrust H at the crown joint, at height
/// 1 + e0; at each joint of the right half the resultant of H and the weight of the voussoirs
/// between the crown and it crosses the joint at a distance e from its centre. The arch stands
/// with its joints shrunk by 1/k when some H > 0 and e0 keep every |e| <= t / (2k): with
/// v = 1/H each bound is linear in (e0, v), so for given v the e0 that fit form an interval,
/// and the widest miss over v is convex (minimised by ternary search). Then k by bisection.
double thrust_line_safety_factor(int n, double t) {
  const double ri = 1 - t / 2, ro = 1 + t / 2;
  struct Joint {
    double cx, cy, ux, uy, weight, moment;  // centre, radial unit, weight and x-moment above it
  };
  std::vector<Joint> joints;
  double weight = 0, moment = 0;
  for (int j = 0; 2 * j <= n; ++j) {  // joint j at angle π j / n from the crown
    const dmath::SinCos a = dmath::sincos(std::numbers::pi * j / n);
    if (j > 0) {  // the voussoir between joints j - 1 and j, an annular sector
      const double d = std::numbers::pi / n;
      const dmath::SinCos mid = dmath::sincos(std::numbers::pi * (j - 0.5) / n);
      const double area = d * (ro * ro - ri * ri) / 2;
      const double r = 2.0 / 3 * (ro * ro * ro - ri * ri * ri) / (ro * ro - ri * ri) *
                       dmath::sincos(d / 2).sin / (d / 2);
      weight += area, moment += area * r * mid.sin;
    }
    joints.push_back({a.sin, a.cos, a.sin, a.cos, weight, moment});
  }
  const auto miss = [&](double k, double v) {  // max lower bound - min upper bound on e0
    const double tau = t / (2 * k);
    double lower = -1e300, upper = 1e300;
    for (const Joint& j : joints) {
      const double reach = tau * (j.ux * j.weight * v + j.uy);
      const double shift = (1 - j.cy) + (j.moment - j.cx * j.weight) * v;
      lower = std::max(lower, -reach - shift), upper = std::min(upper, reach - shift);
    }
    return lower - upper;
  };
  const auto stands = [&](double k) {
    double a = 0, b = 100 / weight;
    for (int i = 0; i < 300; ++i) {
      const double m1 = a + (b - a) / 3, m2 = b - (b - a) / 3;
      if (miss(k, m1) <= miss(k, m2))
        b = m2;
      else
        a = m1;
    }
    return miss(k, (a + b) / 2) <= 0;
  };
  double lo = 0.5, hi = 8;
  for (int i = 0; i < 60; ++i) {
    const double mid = std::sqrt(lo * hi);
    (stands(mid) ? lo : hi) = mid;
  }
  return lo;
}

TEST(Safety, GeometricSafetyFactorOfTheArchMatchesItsLineOfThrust) {
  // Heyman's factor: how much thinner the joints could be with the thrust still inside them.
  // The LP's (forces at the shrunk joints' corners) against the thrust line's, on the same 60
  // voussoirs, to 0.2 % (they agree to 1e-4; the bisections stop at 1e-3); and it is at least 1
  // exactly when the arch stands.
  EquilibriumOptions o;
  o.friction = 1.0;
  for (double t : {0.12, 0.15, 0.2}) {
    const EquilibriumModel m = model_of(semicircular_arch(60, t), {0, 1});
    const double expected = thrust_line_safety_factor(60, t);
    const double k = geometric_safety_factor(m, o);
    EXPECT_NEAR(k, expected, 0.002 * expected) << "t/R " << t;  // 1.1166, 1.3952, 1.8590
    EXPECT_GT(k, 1) << t;
  }
  EXPECT_NEAR(thrust_line_safety_factor(60, 0.1075), 1, 0.005);  // Milankovitch's minimum
  const EquilibriumModel thin = model_of(semicircular_arch(60, 0.104), {0, 1});
  const double k = geometric_safety_factor(thin, o);
  EXPECT_LT(k, 1);
  EXPECT_GT(k, 0.9);
  EXPECT_NEAR(k, thrust_line_safety_factor(60, 0.104), 0.01);
}

TEST(Safety, ABlockThatSlidesHasNoGeometricSafetyFactor) {
  // No size of interface keeps a block on a slope steeper than its friction angle.
  const EquilibriumModel m = model_of(block_on_incline(), {0});
  EquilibriumOptions o;
  o.friction = 0.5;
  EXPECT_EQ(geometric_safety_factor(m, o), 0);
  // Where it stands, its weight's line meets the interface 0.15 tan φ = 0.1125 down the slope
  // from the centroid, of 0.2 to the edge: k = 0.2 / 0.1125 = 16/9.
  o.friction = 0.76;
  EXPECT_NEAR(geometric_safety_factor(m, o), 16.0 / 9, 2e-3 * 16 / 9);
}

TEST(Safety, TheMostCentralStateKeepsEveryResultantWithinItsMargin) {
  // The central margin k: every resultant within 1/k of its interface's centroid-to-edge
  // distance and every shear within μ/k of its normal force; the forces still balance.
  EquilibriumOptions o;
  o.friction = 1.0;
  const EquilibriumModel m = model_of(semicircular_arch(30, 0.2), {0, 1});
  const CentralState c = central_state(m, o, geometric_safety_factor(m, o));
  EXPECT_GT(c.margin, 1);
  double eccentric = 0, sliding = 0;
  Vec3 total{0, 0, 0};
  for (const InterfaceResultant& r : c.resultants) {
    eccentric = std::max(eccentric, r.eccentricity_ratio);
    sliding = std::max(sliding, r.shear_force / r.normal_force);
    const Interface& in = m.interfaces[r.interface];
    if (in.element[0] < 2 && in.element[1] >= 2) total = total + r.force;  // onto the arch
  }
  EXPECT_LE(eccentric, 1 / c.margin * (1 + 1e-6));
  EXPECT_LE(sliding, o.friction / c.margin * (1 + 1e-6));
  EXPECT_GT(eccentric, 0.9 / c.margin);  // the margin is reached somewhere
  double weight = 0;
  for (std::size_t b = 2; b < m.blocks.size(); ++b)
    weight += o.density * o.gravity * m.blocks[b].volume;
  EXPECT_NEAR(total.z, weight, 1e-6 * weight);  // the supports carry the whole arch
  // A tower's blocks press through their centroids: the cap, no eccentricity at all.
  const EquilibriumModel t = model_of(tower(1, 1, 0.5, 0.5), {0});
  const CentralState tower_state = central_state(t, o, geometric_safety_factor(t, o));
  EXPECT_EQ(tower_state.margin, kSafetyCap);
  for (const InterfaceResultant& r : tower_state.resultants)
    EXPECT_LE(r.eccentricity_ratio, 1 / kSafetyCap + 1e-9);
}

TEST(Safety, FrictionBoundsTheCentralMarginOfABlockOnASlope) {
  // On tan φ = 3/4 with μ 0.76 the shear needs 0.75 of the normal force: μ/k >= 0.75 gives
  // k <= 0.76 / 0.75, well below the geometric factor 16/9 (friction does not shrink there).
  const EquilibriumModel m = model_of(block_on_incline(), {0});
  EquilibriumOptions o;
  o.friction = 0.76;
  const double gsf = geometric_safety_factor(m, o);
  const CentralState c = central_state(m, o, gsf);
  EXPECT_NEAR(c.margin, 0.76 / 0.75, 3e-3);
  ASSERT_EQ(c.resultants.size(), 1u);
  EXPECT_NEAR(c.resultants[0].shear_force / c.resultants[0].normal_force, 0.75, 1e-6);
}

TEST(Safety, WhereItFailsNamesTheInterfaceThatNeedsTensionAndHowMuch) {
  // A block hanging under its support needs its whole weight in tension at their interface.
  PolyMesh hanging;
  add_box(hanging, {0, 0, 0}, {1, 1, 1});
  add_box(hanging, {0, 0, -1}, {1, 1, 0});
  const EquilibriumOptions o;
  const Failure f = least_infeasible(model_of(hanging, {0}), o);
  const double w = o.density * o.gravity;
  ASSERT_EQ(f.interfaces.size(), 1u);
  EXPECT_NEAR(f.interfaces[0].tension, w, 1e-6 * w);
  EXPECT_NEAR(f.interfaces[0].friction_excess, 0, 1e-6 * w);
  EXPECT_NEAR(f.tension, w, 1e-6 * w);
  EXPECT_TRUE(f.falsework.blocks.empty());
}

TEST(Safety, WhereItFailsSaysHowMuchFrictionBeyondMuASlidingBlockNeeds) {
  // On a slope of tan φ = 3/4 with μ 0.5: normal force 0.8 W, friction up to 0.4 W, the slope
  // asks 0.6 W: 0.2 W beyond μ, and no tension.
  const EquilibriumModel m = model_of(block_on_incline(), {0});
  EquilibriumOptions o;
  o.friction = 0.5;
  const Failure f = least_infeasible(m, o);
  const double w = o.density * o.gravity * 0.4 * 0.4 * 0.3;
  ASSERT_EQ(f.interfaces.size(), 1u);
  EXPECT_NEAR(f.friction_excess, 0.2 * w, 1e-6 * w);
  EXPECT_NEAR(f.tension, 0, 1e-6 * w);
}

TEST(Safety, AnalyzeReportsTheFactorsAndWhereItFails) {
  EquilibriumOptions o;
  o.friction = 1.0;
  SupportChoice supports;
  supports.rule = SupportRule::kList;
  supports.elements = {1, 2};
  const Structure thin = make_assembly(semicircular_arch(20, 0.09), "arch");
  const Analysis a = analyze(thin, {.equilibrium = o, .supports = supports, .sequence = false});
  EXPECT_FALSE(a.state.stands);
  EXPECT_LT(a.safety_factor, 1);
  EXPECT_FALSE(a.failure.interfaces.empty());
  const std::string summary = analysis_summary(a);
  EXPECT_NE(summary.find("where it fails"), std::string::npos) << summary;
  EXPECT_NE(summary.find("geometric safety factor 0."), std::string::npos) << summary;
  const Analysis b = analyze(make_assembly(semicircular_arch(20, 0.2), "arch"),
                             {.equilibrium = o, .supports = supports, .sequence = false});
  EXPECT_TRUE(b.state.stands);
  EXPECT_GT(b.safety_factor, 1);
  EXPECT_GE(b.safety_factor, b.central_margin * 0.999);
  EXPECT_NE(analysis_summary(b).find("most central state"), std::string::npos);
}

}  // namespace
}  // namespace voussoir
