// IncrementalEvaluator: after random element swaps, updates and reverts, metrics() equals
// evaluate() from scratch bit for bit (both definitions); update() evaluates exactly the
// contacts touching the changed elements; misuse of undo records and failed updates.
#include "voussoir/metrics/incremental.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <cstdint>
#include <random>
#include <set>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "fixtures.h"
#include "voussoir/build/build.h"
#include "voussoir/mesh/base_mesh.h"

namespace voussoir {
namespace {

using testing::sphere_cap;

/// Bit-for-bit equality of two doubles (distinguishes -0 and +0).
::testing::AssertionResult same_bits(const char* a_expr, const char* b_expr, double a, double b) {
  if (std::bit_cast<std::uint64_t>(a) == std::bit_cast<std::uint64_t>(b))
    return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure()
         << a_expr << " = " << a << " and " << b_expr << " = " << b << " differ in their bits";
}

/// Every value of the metrics except the diagnostics refined_contacts / exact_contacts.
void expect_identical(const Metrics& incremental, const Metrics& scratch) {
  const Metrics& a = incremental;
  const Metrics& b = scratch;
  EXPECT_EQ(a.definition, b.definition);
  EXPECT_EQ(a.element_count, b.element_count);
  EXPECT_EQ(a.contact_count, b.contact_count);
  EXPECT_EQ(a.base_edge_count, b.base_edge_count);
  EXPECT_PRED_FORMAT2(same_bits, a.mean_element_volume, b.mean_element_volume);
  EXPECT_PRED_FORMAT2(same_bits, a.errors.c_avg, b.errors.c_avg);
  EXPECT_PRED_FORMAT2(same_bits, a.errors.c_max, b.errors.c_max);
  EXPECT_PRED_FORMAT2(same_bits, a.errors.g_avg, b.errors.g_avg);
  EXPECT_PRED_FORMAT2(same_bits, a.errors.g_max, b.errors.g_max);
  EXPECT_PRED_FORMAT2(same_bits, a.errors.o_avg, b.errors.o_avg);
  EXPECT_PRED_FORMAT2(same_bits, a.errors.o_max, b.errors.o_max);
  EXPECT_EQ(a.pass.c_avg, b.pass.c_avg);
  EXPECT_EQ(a.pass.c_max, b.pass.c_max);
  EXPECT_EQ(a.pass.g_avg, b.pass.g_avg);
  EXPECT_EQ(a.pass.g_max, b.pass.g_max);
  EXPECT_EQ(a.pass.o_avg, b.pass.o_avg);
  EXPECT_EQ(a.pass.o_max, b.pass.o_max);
  ASSERT_EQ(a.contacts.size(), b.contacts.size());
  for (std::size_t k = 0; k < a.contacts.size(); ++k) {
    SCOPED_TRACE("contact " + std::to_string(k));
    EXPECT_EQ(a.contacts[k].base_edge, b.contacts[k].base_edge);
    EXPECT_EQ(a.contacts[k].element, b.contacts[k].element);
    EXPECT_PRED_FORMAT2(same_bits, a.contacts[k].contact_deg, b.contacts[k].contact_deg);
    EXPECT_PRED_FORMAT2(same_bits, a.contacts[k].gap, b.contacts[k].gap);
    EXPECT_PRED_FORMAT2(same_bits, a.contacts[k].overlap, b.contacts[k].overlap);
  }
}

/// Structures over one base mesh whose elements can be swapped into each other: M' of
/// builds with different K_E, K_D and thickness (the contacts are the same base edges; only
/// the facing faces' indices depend on the element).
struct Variants {
  std::vector<Structure> structures;
};

Variants sphere_cap_variants() {
  const PolyMesh mesh = sphere_cap(3, 8, 5, 50);
  const double edge = analyze_base_mesh(mesh).mean_edge_length;
  Variants v;
  struct Params {
    double thickness;
    int ke, kd;
  };
  for (const Params& p : {Params{0.25, 1, 1}, Params{0.25, 3, 2}, Params{0.35, 2, 1}}) {
    BuildOptions o;
    o.thickness = p.thickness * edge;
    o.edge_clusters = p.ke;
    o.dihedral_clusters = p.kd;
    v.structures.push_back(build_shell(mesh, o).replaced);
  }
  const Structure& first = v.structures.front();
  for (const Structure& s : v.structures) {
    EXPECT_EQ(s.elements.size(), first.elements.size());
    EXPECT_EQ(s.contacts.size(), first.contacts.size());
    for (std::size_t k = 0; k < std::min(s.contacts.size(), first.contacts.size()); ++k) {
      EXPECT_EQ(s.contacts[k].base_edge, first.contacts[k].base_edge);
      EXPECT_EQ(s.contacts[k].element, first.contacts[k].element);
    }
  }
  return v;
}

/// A structure made of elements taken from the variants: element e from variant source[e].
class MixedStructure {
 public:
  explicit MixedStructure(const Variants& v)
      : variants_(&v), structure_(v.structures.front()), source_(structure_.elements.size(), 0) {}

  Structure& structure() { return structure_; }
  int source(int e) const { return source_[e]; }
  int element_count() const { return static_cast<int>(source_.size()); }

  /// Puts element e of variant t in place of element e, with its facing-face indices.
  void set(int e, int t) {
    const Structure& from = variants_->structures[t];
    structure_.elements[e] = from.elements[e];
    for (std::size_t k = 0; k < structure_.contacts.size(); ++k)
      for (int side = 0; side < 2; ++side)
        if (structure_.contacts[k].element[side] == e)
          structure_.contacts[k].face[side] = from.contacts[k].face[side];
    source_[e] = t;
  }

 private:
  const Variants* variants_;
  Structure structure_;
  std::vector<int> source_;
};

/// The number of distinct contacts with one of `elements` on either side.
std::size_t incident_contacts(const Structure& s, const std::vector<int>& elements) {
  std::size_t count = 0;
  for (const Contact& c : s.contacts)
    count += std::find(elements.begin(), elements.end(), c.element[0]) != elements.end() ||
             std::find(elements.begin(), elements.end(), c.element[1]) != elements.end();
  return count;
}

/// A random walk of element swaps: each step either swaps 1-5 random elements for another
/// variant's and updates, or reverts the newest outstanding update (restoring the elements),
/// or accepts everything outstanding (drops the undo records); after every step metrics()
/// must equal evaluate() of the current structure.
void random_walk(const Variants& v, const MetricOptions& options, int steps, unsigned seed) {
  MixedStructure mixed(v);
  Structure& s = mixed.structure();
  IncrementalEvaluator inc(s, options);
  expect_identical(inc.metrics(), evaluate(s, options));
  ASSERT_EQ(inc.contacts_evaluated(), s.contacts.size());

  struct Outstanding {
    IncrementalEvaluator::Undo undo;
    std::vector<std::pair<int, int>> previous;  // (element, its previous source)
  };
  std::vector<Outstanding> stack;
  std::mt19937 rng(seed);
  const int n = mixed.element_count();
  const int variants = static_cast<int>(v.structures.size());
  int reverts = 0, accepts = 0;
  for (int step = 0; step < steps; ++step) {
    SCOPED_TRACE("step " + std::to_string(step));
    const int action = std::uniform_int_distribution<int>(0, 9)(rng);
    if (action < 3 && !stack.empty()) {
      Outstanding o = std::move(stack.back());
      stack.pop_back();
      for (auto it = o.previous.rbegin(); it != o.previous.rend(); ++it)
        mixed.set(it->first, it->second);
      inc.revert(std::move(o.undo));
      ++reverts;
    } else if (action == 3 && !stack.empty()) {
      stack.clear();
      ++accepts;
    } else {
      const int count = std::uniform_int_distribution<int>(1, 5)(rng);
      std::vector<int> changed;
      Outstanding o;
      for (int i = 0; i < count; ++i) {
        const int e = std::uniform_int_distribution<int>(0, n - 1)(rng);
        const int t =
            (mixed.source(e) + std::uniform_int_distribution<int>(1, variants - 1)(rng)) % variants;
        o.previous.emplace_back(e, mixed.source(e));
        mixed.set(e, t);
        changed.push_back(e);  // repeats are allowed
      }
      std::sort(changed.begin(), changed.end());
      changed.erase(std::unique(changed.begin(), changed.end()), changed.end());
      const std::size_t before = inc.contacts_evaluated();
      o.undo = inc.update(changed);
      EXPECT_EQ(inc.contacts_evaluated() - before, incident_contacts(s, changed));
      stack.push_back(std::move(o));
    }
    expect_identical(inc.metrics(), evaluate(s, options));
    if (::testing::Test::HasFailure()) return;
  }
  EXPECT_GT(reverts, 0);
  EXPECT_GT(accepts, 0);
}

class IncrementalEvaluatorTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { variants_ = new Variants(sphere_cap_variants()); }
  static void TearDownTestSuite() {
    delete variants_;
    variants_ = nullptr;
  }
  static const Variants& variants() { return *variants_; }

 private:
  static Variants* variants_;
};

Variants* IncrementalEvaluatorTest::variants_ = nullptr;

TEST_F(IncrementalEvaluatorTest, RandomUpdatesAndRevertsMatchEvaluateRigorous) {
  random_walk(variants(), MetricOptions{}, 60, 20230801);
}

TEST_F(IncrementalEvaluatorTest, RandomUpdatesAndRevertsMatchEvaluateUpstream) {
  MetricOptions o;
  o.definition = MetricDefinition::kUpstream;
  random_walk(variants(), o, 30, 7);
}

TEST_F(IncrementalEvaluatorTest, UpdateEvaluatesOnlyIncidentContacts) {
  MixedStructure mixed(variants());
  Structure& s = mixed.structure();
  IncrementalEvaluator inc(s);
  std::mt19937 rng(3);
  for (int trial = 0; trial < 8; ++trial) {
    std::vector<int> changed;
    const int count = std::uniform_int_distribution<int>(1, 5)(rng);
    std::uniform_int_distribution<int> element(0, mixed.element_count() - 1);
    for (int i = 0; i < count; ++i) changed.push_back(element(rng));
    for (int e : changed) mixed.set(e, (mixed.source(e) + 1) % 3);
    std::sort(changed.begin(), changed.end());
    changed.erase(std::unique(changed.begin(), changed.end()), changed.end());
    std::set<int> expected;
    for (std::size_t k = 0; k < s.contacts.size(); ++k)
      if (std::count(changed.begin(), changed.end(), s.contacts[k].element[0]) ||
          std::count(changed.begin(), changed.end(), s.contacts[k].element[1]))
        expected.insert(static_cast<int>(k));
    std::set<int> listed;
    for (int e : changed)
      for (int k : inc.contacts_of(e)) listed.insert(k);
    EXPECT_EQ(listed, expected);
    const std::size_t before = inc.contacts_evaluated();
    inc.update(changed);  // accepted: the undo record is dropped
    EXPECT_EQ(inc.contacts_evaluated() - before, expected.size());
  }
  // No change evaluates nothing.
  const std::size_t before = inc.contacts_evaluated();
  inc.revert(inc.update({}));
  EXPECT_EQ(inc.contacts_evaluated(), before);
  expect_identical(inc.metrics(), evaluate(s));
}

TEST_F(IncrementalEvaluatorTest, UndoMisuseIsRejected) {
  MixedStructure mixed(variants());
  Structure& s = mixed.structure();
  IncrementalEvaluator inc(s);
  const std::vector<int> one{1}, two{2};
  IncrementalEvaluator::Undo a = inc.update(one);
  IncrementalEvaluator::Undo b = inc.update(two);
  EXPECT_THROW(inc.revert(std::move(a)), std::logic_error);  // not the newest
  EXPECT_FALSE(a.empty());
  inc.revert(std::move(b));
  EXPECT_TRUE(b.empty());
  EXPECT_THROW(inc.revert(std::move(b)), std::invalid_argument);  // already reverted
  { IncrementalEvaluator::Undo dropped = inc.update(two); }
  EXPECT_THROW(inc.revert(std::move(a)), std::logic_error);  // past an accepted update
  IncrementalEvaluator other(s);
  IncrementalEvaluator::Undo c = other.update(one);
  EXPECT_THROW(inc.revert(std::move(c)), std::logic_error);  // another evaluator's
  other.revert(std::move(c));
  const std::vector<int> bad{static_cast<int>(s.elements.size())};
  EXPECT_THROW(inc.update(bad), std::out_of_range);
  expect_identical(inc.metrics(), evaluate(s));
}

TEST_F(IncrementalEvaluatorTest, FailedUpdateLeavesTheCacheUnchanged) {
  // Rigorous gaps between a face of an exact (seamless) element and a face of an element
  // read from points are not supported: evaluate() throws, so must update(), keeping the
  // cache of the structure as it was.
  const PolyMesh mesh = sphere_cap(3, 8, 5, 50);
  BuildOptions o;
  o.thickness = 0.25 * analyze_base_mesh(mesh).mean_edge_length;
  const BuildResult r = build_shell(mesh, o);
  Structure s = r.replaced;
  IncrementalEvaluator inc(s);
  const Metrics before = evaluate(s);
  const int e = s.contacts.front().element[0];
  const Structure kept = s;
  s.elements[e] = r.seamless.elements[e];
  for (std::size_t k = 0; k < s.contacts.size(); ++k)
    for (int side = 0; side < 2; ++side)
      if (s.contacts[k].element[side] == e)
        s.contacts[k].face[side] = r.seamless.contacts[k].face[side];
  const std::vector<int> changed{e};
  EXPECT_THROW(evaluate(s), std::logic_error);
  const std::size_t evaluated = inc.contacts_evaluated();
  EXPECT_THROW(inc.update(changed), std::logic_error);
  EXPECT_EQ(inc.contacts_evaluated(), evaluated);
  s.elements[e] = kept.elements[e];
  s.contacts = kept.contacts;
  expect_identical(inc.metrics(), before);
}

}  // namespace
}  // namespace voussoir
