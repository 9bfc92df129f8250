// Benchmarks of exact convex-polytope intersection + volume on real contacts, and of the
// whole metric evaluation of a shell.
//
// Contacts: the 867 contacts of the authors' optimized Igloo shell (fig. 14, 458
// elements), read with voussoir::read_structure. Three ways of computing the exact volume
// of the intersection of the two elements of a contact, on the same contact list:
//
//   (a) CGAL::Nef_polyhedron_3 over Epeck. The elements' Polyhedron_3<Epeck> (convex_hull_3
//       of the element vertices) are built once in setup; timed per contact: both Nef
//       constructions, the intersection, conversion to a Surface_mesh and its exact volume
//       (fan of tetrahedra, CGAL::volume, CGAL::exact on the sum). Slow, so only every 8th
//       contact is used.
//   (b) CGAL::halfspace_intersection_3 of the Epeck face planes of both elements (planes
//       from three points of each face, built in setup) with an interior point computed in
//       setup, plus the same exact volume. halfspace_intersection_3 needs a 3-dimensional
//       intersection and a strictly interior point, so contacts whose intersection is
//       empty or lower-dimensional are skipped.
//   (c) voussoir: volume(intersect(a.body, b.body)), the correctly rounded exact volume.
//
// Each benchmark iteration is one pass over its contact list; the counter per_contact is the
// CPU time per contact. Ratios (a)/(c) and (b)/(c) are computed from the median per-contact
// CPU times of runs on the same subsets ((c) is also run on each subset) and printed at the
// end, with the real-time ratios beside them (CPU time of the benchmark thread is the
// primary measure: it is unaffected by other load on the machine; all variants are
// single-threaded). Before timing, the three variants are checked to give the same exact
// volume (abort otherwise), on every contact each of (a) and (b) is timed on.
//
// Also: the whole rigorous and upstream evaluation (voussoir::evaluate) of the Cylinder
// shell (fig. 14, 475 elements) with TBB limited to one thread, reading excluded, and
// read_structure of the same shell (also with one thread).
//
// Data: the authors' (support::data_dir_from_environment(): $VOUSSOIR_DATA_DIR, else
// data/upstream from scripts/get-data, else ../shared/data/upstream); benchmarks are skipped
// with an error message when it is missing. Run through scripts/bench.
#include <CGAL/Convex_hull_3/dual/halfspace_intersection_3.h>
#include <CGAL/Convex_hull_3/dual/halfspace_intersection_interior_point_3.h>
#include <CGAL/Exact_predicates_exact_constructions_kernel.h>
#include <CGAL/Nef_polyhedron_3.h>
#include <CGAL/Polyhedron_3.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/boost/graph/convert_nef_polyhedron_to_polygon_mesh.h>
#include <CGAL/convex_hull_3.h>
#include <benchmark/benchmark.h>
#include <tbb/global_control.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <optional>
#include <sstream>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "support/cgal_reference.h"
#include "support/data_dirs.h"
#include "voussoir/geometry/convex_polytope.h"
#include "voussoir/metrics/metrics.h"
#include "voussoir/shell/structure.h"

namespace fs = std::filesystem;

namespace {

using namespace voussoir::support::cgal;

constexpr int kNefStride = 8;  // (a) uses contacts 0, 8, 16, ...

KPoint kp(voussoir::Vec3 v) { return to_point(v); }

[[noreturn]] void fail(const std::string& message) {
  std::fprintf(stderr, "polytope_bench: %s\n", message.c_str());
  std::fflush(stderr);
  std::abort();
}

// ---- data ---------------------------------------------------------------------------------

/// The authors' data directory: $VOUSSOIR_DATA_DIR, else data/upstream (scripts/get-data), else
/// ../shared/data/upstream beside the source tree. Sets `error` when it is missing.
std::optional<fs::path> data_dir(std::string& error) {
  const fs::path dir = voussoir::support::data_dir_from_environment().value_or(
      voussoir::support::default_data_dir());
  if (!fs::is_directory(dir)) {
    error =
        "upstream data not found at '" + dir.string() + "': " + voussoir::support::kDataAbsentHint;
    return std::nullopt;
  }
  return dir;
}

struct ShellFiles {
  fs::path structure, base;
};

std::optional<ShellFiles> shell_files(const char* name, std::string& error) {
  auto dir = data_dir(error);
  if (!dir) return std::nullopt;
  const fs::path d = *dir / "result" / "fig_14_curvature" / name;
  ShellFiles f{d / "shell_structure_optimized.obj", d / "base_mesh_optimized.obj"};
  for (const fs::path& p : {f.structure, f.base})
    if (!fs::is_regular_file(p)) {
      error = "missing data file '" + p.string() + "'";
      return std::nullopt;
    }
  return f;
}

// ---- the timed operations -------------------------------------------------------------------

/// (a): Nef(A) * Nef(B), to a surface mesh, exact volume (0 unless the result is a solid).
ExactFT nef_volume(const Polyhedron& a, const Polyhedron& b) {
  return voussoir::support::cgal::nef_volume(Nef(a) * Nef(b));
}

/// (b): halfspace_intersection_3 of the planes (negative sides) around an interior point.
ExactFT halfspace_volume(const std::vector<KPlane>& planes, const KPoint& interior) {
  KMesh m;
  CGAL::halfspace_intersection_3(planes.begin(), planes.end(), m, boost::make_optional(interior));
  return mesh_volume(m);
}

/// (c): voussoir, the correctly rounded exact volume.
double voussoir_volume(const voussoir::Element& a, const voussoir::Element& b) {
  return voussoir::volume(voussoir::intersect(a.body, b.body));
}

// ---- the Igloo contacts ---------------------------------------------------------------------

struct HalfspaceCase {
  int contact = -1;
  std::vector<KPlane> planes;  // faces of both elements, the elements on their negative sides
  KPoint interior;             // strictly inside every plane
};

enum class Subset { kAll, kNef, kSolid };

struct Igloo {
  std::string error;  // non-empty: the benchmarks are skipped with this message
  voussoir::Structure structure;
  std::vector<int> all, nef, solid;   // contact indices: all, every kNefStride-th, 3-d intersection
  std::array<int, 5> dims{};          // histogram of the intersection dimensions -1..3
  std::vector<Polyhedron> polyhedra;  // per element, for (a)
  std::vector<HalfspaceCase> halfspace_cases;  // per solid contact, for (b)
  int interior_from_lp = 0;  // interior points that needed halfspace_intersection_interior_point_3

  const std::vector<int>& subset(Subset s) const {
    return s == Subset::kAll ? all : s == Subset::kNef ? nef : solid;
  }
};

/// The outward face planes of an element: through three non-collinear vertices of each face,
/// oriented so that the element lies on the negative side.
std::vector<KPlane> element_planes(const voussoir::ConvexPolytope& p) {
  std::vector<KPoint> v;
  for (std::size_t i = 0; i < p.vertex_count(); ++i) v.push_back(kp(p.vertex(i)));
  std::vector<KPlane> planes;
  for (std::size_t f = 0; f < p.face_count(); ++f) {
    const auto& c = p.face(f);
    const KPoint& a = v[c[0]];
    std::size_t j = 1;
    while (j + 1 < c.size() && CGAL::collinear(a, v[c[j]], v[c[j + 1]])) ++j;
    if (j + 1 >= c.size()) fail("an element face has no three non-collinear vertices");
    KPlane h(a, v[c[j]], v[c[j + 1]]);
    for (const KPoint& q : v) {  // orient by a vertex off the plane
      const CGAL::Oriented_side s = h.oriented_side(q);
      if (s == CGAL::ON_ORIENTED_BOUNDARY) continue;
      if (s == CGAL::ON_POSITIVE_SIDE) h = h.opposite();
      break;
    }
    planes.push_back(h);
  }
  return planes;
}

bool strictly_inside(const std::vector<KPlane>& planes, const KPoint& x) {
  for (const KPlane& h : planes)
    if (h.oriented_side(x) != CGAL::ON_NEGATIVE_SIDE) return false;
  return true;
}

std::string contact_name(const Igloo& d, int c) {
  const auto& ct = d.structure.contacts[c];
  return "contact " + std::to_string(c) + " (elements " + std::to_string(ct.element[0]) + ", " +
         std::to_string(ct.element[1]) + ")";
}

/// Checks that (a), (b) and (c) agree exactly; aborts with a message otherwise.
void verify(const Igloo& d) {
  int checked_b = 0, checked_a = 0;
  auto check = [&](int c, const ExactFT& got, const char* what) {
    const auto& ct = d.structure.contacts[c];
    const voussoir::ConvexPolytope x = voussoir::intersect(
        d.structure.elements[ct.element[0]].body, d.structure.elements[ct.element[1]].body);
    voussoir::Rational want = voussoir::exact_volume(x);
    want.canonicalize();
    const voussoir::Rational have = to_rational(got);
    if (have != want)
      fail(std::string(what) + " and voussoir disagree on " + contact_name(d, c) +
           ": exact volume " + voussoir::to_string(have) + " vs " + voussoir::to_string(want));
    const double rounded =
        voussoir_volume(d.structure.elements[ct.element[0]], d.structure.elements[ct.element[1]]);
    if (rounded != voussoir::round_to_nearest(want))
      fail("voussoir::volume is not the correctly rounded exact volume on " + contact_name(d, c));
  };
  // (b) against (c) on every contact it handles (a few seconds).
  for (const HalfspaceCase& h : d.halfspace_cases) {
    check(h.contact, halfspace_volume(h.planes, h.interior), "halfspace_intersection_3");
    ++checked_b;
  }
  // (a) against (c) on every contact of its subset (about as long as one timed pass).
  int solid = 0, other = 0;
  for (int c : d.nef) {
    const auto& ct = d.structure.contacts[c];
    const bool is_solid = voussoir::intersect(d.structure.elements[ct.element[0]].body,
                                              d.structure.elements[ct.element[1]].body)
                              .dimension() == 3;
    (is_solid ? solid : other)++;
    check(c, nef_volume(d.polyhedra[ct.element[0]], d.polyhedra[ct.element[1]]),
          "Nef_polyhedron_3");
    ++checked_a;
  }
  std::printf(
      "[setup] exact volumes agree: (b) = (c) on all %d contacts of (b); (a) = (c) on all %d "
      "contacts of (a) (%d with a 3-d intersection, %d without); (c) correctly rounded\n",
      checked_b, checked_a, solid, other);
}

Igloo load_igloo() {
  Igloo d;
  const auto files = shell_files("Igloo", d.error);
  if (!files) return d;
  d.structure = voussoir::read_structure(files->structure, files->base);
  const auto& s = d.structure;
  for (const voussoir::Element& e : s.elements) {
    std::vector<KPoint> pts;
    for (std::size_t i = 0; i < e.body.vertex_count(); ++i) pts.push_back(kp(e.body.vertex(i)));
    Polyhedron p;
    CGAL::convex_hull_3(pts.begin(), pts.end(), p);
    d.polyhedra.push_back(std::move(p));
  }
  std::vector<std::vector<KPlane>> planes;
  for (const voussoir::Element& e : s.elements) planes.push_back(element_planes(e.body));

  for (int c = 0; c < static_cast<int>(s.contacts.size()); ++c) {
    d.all.push_back(c);
    if (c % kNefStride == 0) d.nef.push_back(c);
    const auto& ct = s.contacts[c];
    const voussoir::ConvexPolytope x =
        voussoir::intersect(s.elements[ct.element[0]].body, s.elements[ct.element[1]].body);
    ++d.dims[x.dimension() + 1];
    if (x.dimension() != 3) continue;
    HalfspaceCase h;
    h.contact = c;
    h.planes = planes[ct.element[0]];
    h.planes.insert(h.planes.end(), planes[ct.element[1]].begin(), planes[ct.element[1]].end());
    voussoir::Vec3 g{};
    for (std::size_t i = 0; i < x.vertex_count(); ++i) g += x.vertex(i);
    h.interior = kp(g / static_cast<double>(x.vertex_count()));
    if (!strictly_inside(h.planes, h.interior)) {
      const auto lp =
          CGAL::halfspace_intersection_interior_point_3(h.planes.begin(), h.planes.end());
      if (!lp || !strictly_inside(h.planes, *lp))
        fail("no interior point found for the 3-d intersection of " + contact_name(d, c));
      h.interior = *lp;
      ++d.interior_from_lp;
    }
    d.solid.push_back(c);
    d.halfspace_cases.push_back(std::move(h));
  }
  std::printf(
      "[setup] Igloo: %zu elements, %zu contacts; intersection dimension -1: %d, 0: %d, "
      "1: %d, 2: %d, 3: %d\n",
      s.elements.size(), s.contacts.size(), d.dims[0], d.dims[1], d.dims[2], d.dims[3], d.dims[4]);
  std::printf("[setup] (a) Nef: every %dth contact, %zu contacts, none skipped\n", kNefStride,
              d.nef.size());
  std::printf(
      "[setup] (b) halfspace_intersection_3: %zu contacts with a 3-d intersection; %zu "
      "skipped (empty or lower-dimensional intersection: not supported by "
      "halfspace_intersection_3); %d interior points from the LP fallback\n",
      d.solid.size(), s.contacts.size() - d.solid.size(), d.interior_from_lp);
  std::fflush(stdout);
  verify(d);
  std::fflush(stdout);
  return d;
}

const Igloo& igloo() {
  static const Igloo d = load_igloo();
  return d;
}

void set_per_contact(benchmark::State& state, std::size_t n) {
  state.SetItemsProcessed(static_cast<int64_t>(state.iterations()) * static_cast<int64_t>(n));
  state.counters["contacts"] = static_cast<double>(n);
  state.counters["per_contact"] =
      benchmark::Counter(static_cast<double>(n), benchmark::Counter::kIsIterationInvariantRate |
                                                     benchmark::Counter::kInvert);
}

void BM_a_Nef(benchmark::State& state) {
  const Igloo& d = igloo();
  if (!d.error.empty()) return state.SkipWithError(d.error.c_str());
  const auto& s = d.structure;
  for (auto _ : state)
    for (int c : d.nef) {
      const auto& ct = s.contacts[c];
      benchmark::DoNotOptimize(nef_volume(d.polyhedra[ct.element[0]], d.polyhedra[ct.element[1]]));
    }
  set_per_contact(state, d.nef.size());
}

void BM_b_Halfspace(benchmark::State& state) {
  const Igloo& d = igloo();
  if (!d.error.empty()) return state.SkipWithError(d.error.c_str());
  for (auto _ : state)
    for (const HalfspaceCase& h : d.halfspace_cases)
      benchmark::DoNotOptimize(halfspace_volume(h.planes, h.interior));
  set_per_contact(state, d.halfspace_cases.size());
}

void BM_c_Voussoir(benchmark::State& state, Subset subset) {
  const Igloo& d = igloo();
  if (!d.error.empty()) return state.SkipWithError(d.error.c_str());
  const auto& s = d.structure;
  const std::vector<int>& list = d.subset(subset);
  for (auto _ : state)
    for (int c : list) {
      const auto& ct = s.contacts[c];
      benchmark::DoNotOptimize(
          voussoir_volume(s.elements[ct.element[0]], s.elements[ct.element[1]]));
    }
  set_per_contact(state, list.size());
}

// ---- the Cylinder evaluation ----------------------------------------------------------------

struct Cylinder {
  std::string error;
  ShellFiles files;
  voussoir::Structure structure;
};

const Cylinder& cylinder() {
  static const Cylinder d = [] {
    Cylinder c;
    const auto files = shell_files("Cylinder", c.error);
    if (!files) return c;
    c.files = *files;
    c.structure = voussoir::read_structure(files->structure, files->base);
    std::printf("[setup] Cylinder: %zu elements, %zu contacts\n", c.structure.elements.size(),
                c.structure.contacts.size());
    std::fflush(stdout);
    return c;
  }();
  return d;
}

void BM_Cylinder_evaluate(benchmark::State& state, voussoir::MetricDefinition definition) {
  const Cylinder& d = cylinder();
  if (!d.error.empty()) return state.SkipWithError(d.error.c_str());
  const tbb::global_control one_thread(tbb::global_control::max_allowed_parallelism, 1);
  voussoir::MetricOptions options;
  options.definition = definition;
  int exact_contacts = 0;
  for (auto _ : state) {
    const voussoir::Metrics m = voussoir::evaluate(d.structure, options);
    exact_contacts = m.exact_contacts;
    benchmark::DoNotOptimize(m.errors.c_avg);
  }
  state.counters["contacts"] = static_cast<double>(d.structure.contacts.size());
  state.counters["exact_contacts"] = exact_contacts;
}

void BM_Cylinder_read(benchmark::State& state) {
  const Cylinder& d = cylinder();
  if (!d.error.empty()) return state.SkipWithError(d.error.c_str());
  const tbb::global_control one_thread(tbb::global_control::max_allowed_parallelism, 1);
  for (auto _ : state) {
    voussoir::Structure s = voussoir::read_structure(d.files.structure, d.files.base);
    benchmark::DoNotOptimize(s.contacts.data());
  }
}

BENCHMARK(BM_a_Nef)->Name("igloo/a_nef/every8th")->Unit(benchmark::kMillisecond);
BENCHMARK(BM_b_Halfspace)->Name("igloo/b_halfspace/solid")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_c_Voussoir, all, Subset::kAll)
    ->Name("igloo/c_voussoir/all")
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_c_Voussoir, every8th, Subset::kNef)
    ->Name("igloo/c_voussoir/every8th")
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_c_Voussoir, solid, Subset::kSolid)
    ->Name("igloo/c_voussoir/solid")
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Cylinder_evaluate, rigorous, voussoir::MetricDefinition::kRigorous)
    ->Name("cylinder/evaluate/rigorous/1thread")
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Cylinder_evaluate, upstream, voussoir::MetricDefinition::kUpstream)
    ->Name("cylinder/evaluate/upstream/1thread")
    ->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Cylinder_read)->Name("cylinder/read_structure/1thread")->Unit(benchmark::kMillisecond);

// ---- summary --------------------------------------------------------------------------------

/// The console reporter, also keeping the median (or, without repetitions, the single) real
/// time per iteration of each benchmark for the summary.
class SummaryReporter : public benchmark::ConsoleReporter {
 public:
  using benchmark::ConsoleReporter::ConsoleReporter;

  struct Result {
    double cpu = 0;   // CPU time per iteration, seconds
    double real = 0;  // real time per iteration, seconds
    double contacts = 0;
    bool median = false;
  };
  std::map<std::string, Result> results;

  void ReportRuns(const std::vector<Run>& reports) override {
    ConsoleReporter::ReportRuns(reports);
    for (const Run& r : reports) {
      if (r.error_occurred) continue;
      const bool median = r.run_type == Run::RT_Aggregate && r.aggregate_name == "median";
      if (!median && r.run_type != Run::RT_Iteration) continue;
      Result& out = results[r.run_name.function_name];
      if (out.median && !median) continue;
      out.cpu = r.GetAdjustedCPUTime() / benchmark::GetTimeUnitMultiplier(r.time_unit);
      out.real = r.GetAdjustedRealTime() / benchmark::GetTimeUnitMultiplier(r.time_unit);
      const auto it = r.counters.find("contacts");
      out.contacts = it == r.counters.end() ? 0 : it->second.value;
      out.median = median;
    }
  }

  const Result* get(const std::string& name) const {
    const auto it = results.find(name);
    return it == results.end() ? nullptr : &it->second;
  }
};

void print_summary(const SummaryReporter& rep) {
  if (rep.results.empty()) return;
  const bool median = std::all_of(rep.results.begin(), rep.results.end(),
                                  [](const auto& r) { return r.second.median; });
  std::printf(
      "\nSummary: %s CPU time of the benchmark thread (real time in brackets; they differ\n"
      "when the machine is loaded). Per-contact time = time per pass / contacts in the pass.\n",
      median ? "median over repetitions of the" : "single-run");
  struct PerContact {
    double cpu, real;
  };
  auto per_contact = [&](const std::string& name) -> std::optional<PerContact> {
    const auto* r = rep.get(name);
    if (!r || r->contacts <= 0) return std::nullopt;
    return PerContact{r->cpu / r->contacts, r->real / r->contacts};
  };
  struct Line {
    const char* name;
    const char* label;
  };
  const Line lines[] = {
      {"igloo/a_nef/every8th", "(a) CGAL Nef_polyhedron_3<Epeck>, every 8th contact"},
      {"igloo/b_halfspace/solid", "(b) CGAL halfspace_intersection_3<Epeck>, 3-d contacts"},
      {"igloo/c_voussoir/all", "(c) voussoir intersect+volume, all contacts"},
      {"igloo/c_voussoir/every8th", "(c) voussoir, every 8th contact (for a/c)"},
      {"igloo/c_voussoir/solid", "(c) voussoir, 3-d contacts (for b/c)"},
  };
  bool any_igloo = false;
  for (const Line& l : lines)
    if (const auto t = per_contact(l.name)) {
      any_igloo = true;
      std::printf("  %-56s %9.2f us/contact [%9.2f]  (%d contacts)\n", l.label, t->cpu * 1e6,
                  t->real * 1e6, static_cast<int>(rep.get(l.name)->contacts));
    }
  if (any_igloo) {
    const Igloo& d = igloo();
    if (d.error.empty())
      std::printf(
          "  Igloo contacts: %zu. (a) uses %zu (every %dth), skips 0. (b) uses %zu, skips %zu\n"
          "  (intersection empty: %d, a point: %d, a segment: %d, a polygon: %d; not handled by\n"
          "  halfspace_intersection_3). (c) uses all %zu (and each subset, for the ratios).\n",
          d.all.size(), d.nef.size(), kNefStride, d.solid.size(), d.all.size() - d.solid.size(),
          d.dims[0], d.dims[1], d.dims[2], d.dims[3], d.all.size());
  }
  const auto a = per_contact("igloo/a_nef/every8th"), c8 = per_contact("igloo/c_voussoir/every8th");
  const auto b = per_contact("igloo/b_halfspace/solid"), c3 = per_contact("igloo/c_voussoir/solid");
  if (a && c8)
    std::printf("  ratio (a)/(c) on the every-8th subset: %6.1f [%6.1f]\n", a->cpu / c8->cpu,
                a->real / c8->real);
  if (b && c3)
    std::printf("  ratio (b)/(c) on the 3-d subset:       %6.1f [%6.1f]\n", b->cpu / c3->cpu,
                b->real / c3->real);
  const Line cyl[] = {
      {"cylinder/evaluate/rigorous/1thread", "Cylinder evaluate, rigorous, 1 TBB thread"},
      {"cylinder/evaluate/upstream/1thread", "Cylinder evaluate, upstream, 1 TBB thread"},
      {"cylinder/read_structure/1thread", "Cylinder read_structure, 1 TBB thread"},
  };
  for (const Line& l : cyl)
    if (const auto* r = rep.get(l.name))
      std::printf("  %-56s %9.1f ms [%9.1f]\n", l.label, r->cpu * 1e3, r->real * 1e3);
  std::fflush(stdout);
}

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  SummaryReporter reporter(isatty(fileno(stdout)) ? benchmark::ConsoleReporter::OO_Color
                                                  : benchmark::ConsoleReporter::OO_None);
  benchmark::RunSpecifiedBenchmarks(&reporter);
  print_summary(reporter);
  benchmark::Shutdown();
  return 0;
}
