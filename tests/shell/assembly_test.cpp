// Assemblies without a base mesh: contacts found from the geometry are exactly the base mesh's
// on constructed cases and on the authors' result shells, several interfaces per pair, the
// metrics then identical, and clear errors.
#include "voussoir/shell/assembly.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <map>
#include <set>
#include <tuple>

#include "fixtures.h"
#include "metrics_compare.h"
#include "test_data.h"
#include "voussoir/build/build.h"
#include "voussoir/io/input_error.h"
#include "voussoir/metrics/metrics.h"

namespace voussoir {
namespace {

/// (component i, component j, face loop of i, face loop of j) with i < j: a contact named by
/// what it is in the file, whatever the element order.
using Loop = std::vector<std::array<double, 3>>;
using ContactKey = std::tuple<int, int, Loop, Loop>;

Loop sorted_loop(const Element& e, int face) {
  Loop l;
  for (const Vec3& p : e.faces.at(face).loop) l.push_back({p.x, p.y, p.z});
  std::sort(l.begin(), l.end());
  return l;
}

std::set<ContactKey> keys(const Structure& s) {
  std::set<ContactKey> out;
  for (const Contact& c : s.contacts) {
    int i = s.source_component[c.element[0]], j = s.source_component[c.element[1]];
    Loop a = sorted_loop(s.elements[c.element[0]], c.face[0]),
         b = sorted_loop(s.elements[c.element[1]], c.face[1]);
    if (i > j) std::swap(i, j), std::swap(a, b);
    out.emplace(i, j, std::move(a), std::move(b));
  }
  return out;
}

/// Per contact: the two elements' file components (ascending) and the three errors.
std::vector<std::tuple<int, int, double, double, double>> per_contact(const Metrics& m,
                                                                      const Structure& s) {
  std::vector<std::tuple<int, int, double, double, double>> out;
  for (const ContactMetrics& c : m.contacts) {
    const int i = s.source_component[c.element[0]], j = s.source_component[c.element[1]];
    out.emplace_back(std::min(i, j), std::max(i, j), c.contact_deg, c.gap, c.overlap);
  }
  std::sort(out.begin(), out.end());
  return out;
}

/// The same errors, exactly, whatever the order of the elements and contacts (their base
/// edges aside).
void expect_same_errors(const Metrics& a, const Metrics& b, const Structure& sa,
                        const Structure& sb) {
  testing::expect_same_summary(a, b);
  EXPECT_EQ(per_contact(a, sa), per_contact(b, sb));
}

/// A base mesh's structure M' written as one mesh, read back both ways.
TEST(Assembly, ContactsOfABuiltShellAreTheBaseMeshEdges) {
  BuildOptions o;
  const PolyMesh base = testing::translation_surface(6, 0.08, -0.05);
  o.thickness = 0.3;
  o.dihedral_clusters = 3;
  const BuildResult r = build_shell(base, o);
  const Structure with_base = make_structure(r.replacement.structure, base, "M'", "base");
  const Structure alone = make_assembly(r.replacement.structure, "M'");
  EXPECT_EQ(alone.elements.size(), with_base.elements.size());
  EXPECT_EQ(keys(alone), keys(with_base));
  expect_same_errors(evaluate(alone), evaluate(with_base), alone, with_base);
}

TEST(Assembly, BlocksBesideAndOnTopOfEachOtherAndAcrossAGap) {
  PolyMesh m;
  auto box = [&](Vec3 lo, Vec3 hi) {
    const int b = static_cast<int>(m.vertices.size());
    for (int k = 0; k < 8; ++k)
      m.vertices.push_back({k & 1 ? hi.x : lo.x, k & 2 ? hi.y : lo.y, k & 4 ? hi.z : lo.z});
    const std::vector<std::vector<int>> faces{{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4},
                                              {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
    for (auto f : faces) {
      for (int& v : f) v += b;
      m.faces.push_back(f);
    }
  };
  box({0, 0, 0}, {1, 1, 1});
  box({1, 0, 0}, {2, 1, 1});  // beside the first
  box({0, 0, 1}, {2, 1, 2});  // on top of both: one contact with each
  box({5, 5, 5}, {6, 6, 6});  // unit cubes (diameter √3) 0.1 apart: within 0.1 √3
  box({5, 5, 6.1}, {6, 6, 7.1});
  box({8, 8, 8}, {9, 9, 9});  // 0.3 apart: beyond it
  box({8, 8, 9.3}, {9, 9, 10.3});
  box({2, 1, 0}, {3, 2, 1});  // touches block 1 along an edge only: no area
  const Structure s = make_assembly(m, "blocks");
  std::string found;
  for (const Contact& c : s.contacts)
    found += std::to_string(c.element[0]) + "-" + std::to_string(c.element[1]) + ":" +
             std::to_string(c.face[0]) + "/" + std::to_string(c.face[1]) + " ";

  ASSERT_EQ(s.contacts.size(), 4u) << found;
  EXPECT_EQ(s.contacts[0].element, (std::array<int, 2>{0, 1}));
  EXPECT_EQ(s.contacts[1].element, (std::array<int, 2>{0, 2}));
  EXPECT_EQ(s.contacts[2].element, (std::array<int, 2>{1, 2}));
  EXPECT_EQ(s.contacts[3].element, (std::array<int, 2>{3, 4}));
  EXPECT_EQ(s.contacts[1].ends[0], (Vec3{0.5, 0.5, 1}));
  const Metrics metrics = evaluate(s);
  EXPECT_EQ(metrics.errors.c_max, 0);
  EXPECT_EQ(metrics.errors.o_max, 0);
  // The gap of blocks 3 and 4 is a 1 x 1 x 0.1 slab; the 8 volumes are 1, 1, 2 and five
  // times 1 (mean 9/8); 6.1 and 7.1 are not exact doubles, hence the tolerance.
  EXPECT_NEAR(metrics.errors.g_max, 0.1 / (9.0 / 8.0), 1e-14);
  ContactSearchOptions near;
  near.max_distance = 0.05;  // 0.087: blocks 3 and 4 are now too far apart
  EXPECT_EQ(find_contacts(s.elements, near).size(), 3u);
}

TEST(Assembly, RefusesOptionsOutOfRangeAndUpstreamMetrics) {
  BuildOptions o;
  o.thickness = 0.3;
  const BuildResult r = build_shell(testing::translation_surface(3, 0.08, -0.05), o);
  const Structure s = make_assembly(r.replacement.structure, "M'");
  for (ContactSearchOptions bad :
       {ContactSearchOptions{.max_angle_deg = 90}, ContactSearchOptions{.max_distance = -1},
        ContactSearchOptions{.min_overlap = 0}})
    EXPECT_THROW(find_contacts(s.elements, bad), std::invalid_argument);
  MetricOptions upstream;
  upstream.definition = MetricDefinition::kUpstream;
  EXPECT_THROW(evaluate(s, upstream), std::invalid_argument);
  EXPECT_THROW(make_assembly(PolyMesh{}, "empty.obj"), InputError);
}

/// Every result shell of the authors' that comes with its base mesh.
std::vector<std::pair<std::string, std::string>> result_shells() {
  return {{"result/fig_1_teaser", "shell_structure_optimized.obj"},
          {"result/fig_14_curvature/Cylinder", "shell_structure_optimized.obj"},
          {"result/fig_14_curvature/Hyperbolic", "shell_structure_optimized.obj"},
          {"result/fig_14_curvature/Igloo", "shell_structure_optimized.obj"},
          {"result/fig_17_fabrication/Arch", "shell_structure_optimized.obj"},
          {"result/fig_17_fabrication/Dome", "shell_structure_optimized.obj"},
          {"result/fig_17_fabrication/Hyperbolic", "shell_structure_optimized.obj"},
          {"result/fig_17_fabrication/Roof", "shell_structure_optimized.obj"}};
}

TEST(Assembly, AuthorsResultShellsGiveTheBaseMeshContacts) {
  VOUSSOIR_REQUIRE_UPSTREAM_DATA(data);
  for (const auto& [dir, file] : result_shells()) {
    SCOPED_TRACE(dir);
    const auto shell = *data_opt / dir / file, base = *data_opt / dir / "base_mesh_optimized.obj";
    StructureReadOptions read;
    read.max_concavity = 1;  // as the Table 1 tests read them
    Structure with_base, alone;
    try {
      with_base = read_structure(shell, base, read);
    } catch (const InputError& e) {
      GTEST_LOG_(INFO) << dir << ": not readable with its base mesh: " << e.what();
      continue;
    }
    alone = read_assembly(shell, BlocksBy::kComponent, read);
    const std::set<ContactKey> a = keys(with_base), b = keys(alone);
    std::vector<ContactKey> only_base, only_geometry;
    std::set_difference(a.begin(), a.end(), b.begin(), b.end(), std::back_inserter(only_base));
    std::set_difference(b.begin(), b.end(), a.begin(), a.end(), std::back_inserter(only_geometry));
    std::set<std::pair<int, int>> pairs;
    for (const auto& k : a) pairs.emplace(std::get<0>(k), std::get<1>(k));
    for (const auto& k : only_base)
      ADD_FAILURE() << "only with the base mesh: components " << std::get<0>(k) + 1 << ", "
                    << std::get<1>(k) + 1;
    for (const auto& k : only_geometry)
      ADD_FAILURE() << "only from the geometry: components " << std::get<0>(k) + 1 << ", "
                    << std::get<1>(k) + 1
                    << (pairs.count({std::get<0>(k), std::get<1>(k)}) ? " (neighbours)"
                                                                      : " (not neighbours)")
                    << " faces of " << std::get<2>(k).size() << " and " << std::get<3>(k).size()
                    << " vertices";
    // The same contacts give the same rigorous metrics, bit for bit.
    expect_same_errors(evaluate(alone), evaluate(with_base), alone, with_base);
    GTEST_LOG_(INFO) << dir << ": " << a.size() << " contacts with the base mesh, " << b.size()
                     << " from the geometry";
  }
}

}  // namespace
}  // namespace voussoir
