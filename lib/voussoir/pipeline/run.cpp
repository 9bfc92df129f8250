#include "voussoir/pipeline/run.h"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "voussoir/geometry/dmath.h"
#include "voussoir/io/atomic_file.h"
#include "voussoir/io/input_error.h"
#include "voussoir/io/obj.h"
#include "voussoir/merge/merge_by_shape.h"
#include "voussoir/merge/merge_report.h"
#include "voussoir/mesh/polygon.h"
#include "voussoir/metrics/detail/error_json.h"
#include "voussoir/metrics/report.h"
#include "voussoir/optimize/detail/fidelity_json.h"
#include "voussoir/optimize/mesh_report.h"
#include "voussoir/remesh/holes.h"
#include "voussoir/remesh/remesh.h"
#include "voussoir/remesh/tilings.h"

namespace voussoir {

namespace {

using Clock = std::chrono::steady_clock;

double since(Clock::time_point t) {
  return std::chrono::duration<double>(Clock::now() - t).count();
}

void add_seconds(std::vector<std::pair<std::string, double>>& s, const std::string& stage,
                 double seconds) {
  for (auto& [name, v] : s)
    if (name == stage) {
      v += seconds;
      return;
    }
  s.emplace_back(stage, seconds);
}

}  // namespace

std::pair<int, int> outer_loop_clusters(int attempt) {
  int ke = 1, kd = 1;
  for (int k = 0; k < attempt; ++k) {
    if (kd < 2 * ke) {
      ++kd;
    } else {
      ++ke;
    }
  }
  return {ke, kd};
}

namespace {

void check_run_options(const RunOptions& o) {
  if (!(o.thickness > 0) || !std::isfinite(o.thickness))
    throw std::invalid_argument("the thickness must be a positive number");
  if ((o.edge_clusters == 0) != (o.dihedral_clusters == 0))
    throw std::invalid_argument(
        "give both K_E and K_D, or neither (the outer loop then chooses them)");
  if (o.edge_clusters < 0 || o.dihedral_clusters < 0)
    throw std::invalid_argument("K_E and K_D must be positive");
  if (o.max_attempts < 1) throw std::invalid_argument("the outer loop needs at least one attempt");
  if (!(o.time_budget_seconds > 0)) throw std::invalid_argument("the time budget must be positive");
  if (!(o.max_surface_distance > 0))
    throw std::invalid_argument("the largest surface distance must be positive");
}

void report(Progress* progress, const std::string& stage, const std::string& message,
            bool final = true) {
  if (progress) progress->report({stage, 0, 0, message}, final);
}

/// Stage 1, remesh: ARAP parameterization of the surface, the tiling mapped through it.
void remesh(const RunOptions& o, RunResult& r, Progress* progress) {
  const auto t = Clock::now();
  if (o.surface.faces.empty()) throw std::invalid_argument("no surface and no base mesh given");
  if (!has_tiling(o.tiling)) throw std::invalid_argument("no tiling given");
  report(progress, "remesh", "parameterizing the surface (ARAP)", false);
  PreparedSurface prepared = prepare_surface(o.surface);
  r.surface_holes = prepared.filled.holes;
  PlacedTiling placed = place_tiling(prepared, o.tiling, o.placement);
  r.parameterization = std::move(prepared.parameterization);
  r.tiling_placed = std::move(placed.tiling_placed);
  r.remeshed = std::move(placed.mapped);
  r.base_mesh = r.remeshed->mesh;
  add_seconds(r.seconds, "remesh", since(t));
  report(progress, "remesh",
         fmt::format("{} polygons kept, {} outside the surface, {} disconnected or pinched; "
                     "distortion σ {:.3f}..{:.3f}, {} flipped triangles",
                     r.remeshed->kept, r.remeshed->dropped_outside,
                     r.remeshed->dropped_disconnected + r.remeshed->dropped_nonmanifold,
                     r.parameterization->distortion.sigma_min,
                     r.parameterization->distortion.sigma_max,
                     r.parameterization->flipped_triangles.size()));
}

/// What one attempt of the outer loop made.
struct AttemptStages {
  std::optional<MeshOptimizationResult> optimized;
  BuildResult build;
};

/// The mesh optimisation's options of an attempt with (K_E, K_D), without the time budget.
MeshOptimizationOptions attempt_mesh_options(const RunOptions& o, int ke, int kd) {
  MeshOptimizationOptions mo = o.mesh;
  mo.edge_clusters = ke;
  mo.dihedral_clusters = kd;
  mo.max_surface_distance = o.max_surface_distance;  // enforced by the solver, then checked
  return mo;
}

/// One attempt of the outer loop with (K_E, K_D): optimise the base mesh (unless asked not
/// to) and build, into `made`; r collects the times and whether the budget stopped it.
/// Throws what the stages throw.
RunAttempt attempt(const RunOptions& o, const PolyMesh& surface, RunAttempt a, RunResult& r,
                   AttemptStages& made, Clock::time_point start, Progress* progress) {
  const auto t = Clock::now();
  const int ke = a.edge_clusters, kd = a.dihedral_clusters;
  PolyMesh base = r.base_mesh;
  if (o.optimize_mesh) {
    const auto t1 = Clock::now();
    MeshOptimizationOptions mo = attempt_mesh_options(o, ke, kd);
    if (std::isfinite(o.time_budget_seconds))  // what is left of it, a little at least
      mo.time_budget_seconds = std::max(o.time_budget_seconds - since(start), 1e-3);
    made.optimized = optimize_mesh(r.base_mesh, surface, mo, progress);
    r.stopped_by_budget = r.stopped_by_budget || made.optimized->stopped_by_time_budget;
    base = made.optimized->mesh;
    a.fidelity = made.optimized->after.fidelity;
    add_seconds(r.seconds, "optimize mesh", since(t1));
  } else {
    a.fidelity = measure_fidelity(base, surface, &r.base_mesh);  // its boundary: the input's
  }
  a.close_to_surface = made.optimized ? made.optimized->valid()
                                      : a.fidelity.max_distance <= o.max_surface_distance &&
                                            a.fidelity.worst_planarity <= o.mesh.max_planarity;
  const auto t2 = Clock::now();
  BuildOptions bo = o.build;
  bo.thickness = o.thickness;
  bo.edge_clusters = ke;
  bo.dihedral_clusters = kd;
  made.build = build_shell(base, bo);
  made.build.fidelity = a.fidelity;
  add_seconds(r.seconds, "build", since(t2));
  a.polygon_clusters = made.build.polygons.count;
  a.templates = made.build.classes.size();
  a.errors = made.build.metrics.errors;
  if (o.require_stand) a.stands = meets(made.build.replaced, *o.require_stand);
  a.seconds = since(t);
  return a;
}

/// An attempt that stops the loop: Eq. 3 met close to the surface (and standing, when
/// required).
bool accepted(const RunAttempt& a) {
  return a.failure.empty() && a.errors.eq3 && a.close_to_surface && a.stands.value_or(true);
}

/// Ranks built attempts for the result when none is accepted: Eq. 3 first, then standing (when
/// required), then closeness.
int rank(const RunAttempt& a) {
  return (a.errors.eq3 ? 4 : 0) + (a.stands.value_or(true) ? 2 : 0) + (a.close_to_surface ? 1 : 0);
}

/// Runs attempt k of the outer loop; one that cannot be built (the stages throw
/// std::invalid_argument or InputError on the mesh it made) gets its reason and is skipped.
/// Keeps its stages in r when it is the best so far.
void run_attempt(const RunOptions& o, const PolyMesh& surface, int k, RunResult& r,
                 Clock::time_point start, Progress* progress) {
  const bool fixed = o.edge_clusters > 0;
  RunAttempt a;
  std::tie(a.edge_clusters, a.dihedral_clusters) =
      fixed ? std::make_pair(o.edge_clusters, o.dihedral_clusters) : outer_loop_clusters(k);
  AttemptStages made;
  const auto t = Clock::now();
  try {
    a = attempt(o, surface, a, r, made, start, progress);
  } catch (const std::invalid_argument& e) {
    a.failure = e.what();
  } catch (const InputError& e) {
    a.failure = e.what();
  }
  if (!a.failure.empty()) {
    a.seconds = since(t);
    r.attempts.push_back(a);
    report(progress, "run",
           fmt::format("attempt {}: K_E {} K_D {}: cannot be built, skipped: {}", k + 1,
                       a.edge_clusters, a.dihedral_clusters, a.failure));
    return;
  }
  report(progress, "run",
         fmt::format("attempt {}: K_E {} K_D {}: K_F {} K_S {}, {}, Eq. 3 {}, {}{}{}", k + 1,
                     a.edge_clusters, a.dihedral_clusters, a.polygon_clusters, a.templates,
                     errors_text(a.errors), a.errors.eq3 ? "holds" : "fails",
                     fidelity_text(a.fidelity), a.close_to_surface ? "" : " (beyond the bound)",
                     !a.stands   ? ""
                     : *a.stands ? ", stands as required"
                                 : ", does not stand as required"));
  r.attempts.push_back(a);
  // Among equals the later attempt (closer to Eq. 3 or the surface), except among attempts
  // that meet both and fail only the stand requirement: there the first, as without it.
  const auto better = [&](const RunAttempt& best) {
    const bool only_unstable = a.errors.eq3 && a.close_to_surface;
    return rank(a) > rank(best) || (rank(a) == rank(best) && !only_unstable);
  };
  if (r.result_attempt < 0 || better(r.attempts[r.result_attempt])) {
    r.result_attempt = static_cast<int>(r.attempts.size()) - 1;
    r.optimized = std::move(made.optimized);
    r.build = std::move(made.build);
  }
}

}  // namespace

/// 4. The equilibrium of the final M' (a failure, e.g. supports that pick no element, is
/// recorded: the shell is still the run's result).
void analyze_result(const RunOptions& o, RunResult& r, Progress* progress) {
  const auto t = Clock::now();
  report(progress, "analyze", "equilibrium of M' and its assembly sequence", false);
  try {
    r.analysis = analyze(r.build.replaced, o.analysis);
  } catch (const std::invalid_argument& e) {
    r.analysis_failure = e.what();
  } catch (const InputError& e) {
    r.analysis_failure = e.what();
  }
  add_seconds(r.seconds, "analyze", since(t));
  report(progress, "analyze",
         r.analysis ? (r.analysis->state.stands ? "stands" : "does not stand")
                    : "could not be analysed");
}

namespace {

/// run_pipeline() on a surface of triangles.
RunResult run_stages(const RunOptions& o, Progress* progress) {
  const auto start = Clock::now();
  check_run_options(o);
  RunResult r;
  const PolyMesh* surface = &o.surface;
  if (o.base_mesh) {
    r.base_mesh = *o.base_mesh;
    if (o.surface.faces.empty()) surface = &r.base_mesh;
  } else {
    remesh(o, r, progress);
  }

  // A fixed template count the base mesh cannot have is refused before any work on it.
  if (o.merge_clusters && o.merge.target_templates > 0)
    check_target_templates(r.base_mesh, o.merge.target_templates);

  // 2. The outer loop: optimise and build for growing (K_E, K_D) until Eq. 3 holds.
  const bool fixed = o.edge_clusters > 0;
  const int attempts = fixed ? 1 : o.max_attempts;
  for (int k = 0; k < attempts; ++k) {
    if (k > 0 && since(start) >= o.time_budget_seconds) {
      r.stopped_by_budget = true;
      break;
    }
    run_attempt(o, *surface, k, r, start, progress);
    if (accepted(r.attempts.back())) break;
  }
  if (r.result_attempt < 0)
    throw std::invalid_argument(
        r.attempts.size() == 1
            ? r.attempts.back().failure
            : fmt::format("none of the {} attempts of the outer loop could be built; the last: {}",
                          r.attempts.size(), r.attempts.back().failure));

  // 3. Merge (§5.2) when Eq. 3 holds (a merge keeps it) or K_E, K_D were given.
  if (o.merge_clusters && (r.build.metrics.errors.eq3 || fixed)) {
    const auto t = Clock::now();
    const MergeOptions merge = o.require_stand ? requiring(o.merge, *o.require_stand) : o.merge;
    r.merge = merge_clusters(r.build, merge, progress);
    add_seconds(r.seconds, "merge", since(t));
  }
  if (o.analyze) analyze_result(o, r, progress);
  return r;
}

}  // namespace

RunResult run_pipeline(const RunOptions& o, Progress* progress) {
  // A polygon surface (a quad mesh from a modelling tool) is split into triangles once, here,
  // so that the parameterization, the mesh optimisation and the fidelity see one surface.
  if (std::none_of(o.surface.faces.begin(), o.surface.faces.end(),
                   [](const std::vector<int>& f) { return f.size() > 3; }))
    return run_stages(o, progress);
  RunOptions triangles = o;
  triangles.surface = triangulated(o.surface);
  return run_stages(triangles, progress);
}

std::string run_summary_line(const RunResult& r) {
  std::string times;
  double total = 0;
  for (const auto& [stage, s] : r.seconds) {
    times += fmt::format("{}{} {:.1f} s", times.empty() ? "" : ", ", stage, s);
    total += s;
  }
  return fmt::format("{}  [{}; total {:.1f} s]", build_summary_line(r.build), times, total);
}

namespace {

/// What became of each face of tiling_placed.obj: "face,fate" rows (kept, outside, over_hole,
/// disconnected).
std::string tiling_fate_csv(const MappedBaseMesh& m) {
  static constexpr const char* kNames[] = {"kept", "outside", "over_hole", "disconnected"};
  std::string s = "face,fate\n";
  for (std::size_t f = 0; f < m.tiling_fate.size(); ++f)
    s += fmt::format("{},{}\n", f, kNames[m.tiling_fate[f]]);
  return s;
}

}  // namespace

void write_run_outputs(const RunOptions& o, const RunResult& r, const std::filesystem::path& dir) {
  using nlohmann::ordered_json;
  std::filesystem::create_directories(dir);
  ObjWriteOptions w;
  if (r.remeshed) {
    w.comments = {"voussoir run: the input surface"};
    write_obj(dir / "surface.obj", o.surface, w);
    w.comments = {
        "voussoir run: the tiling as placed in the surface's parameter domain (uv as x, y)"};
    write_obj(dir / "tiling_placed.obj", r.tiling_placed, w);
    write_file_atomically(dir / "tiling_fate.csv", tiling_fate_csv(*r.remeshed));
  }
  w.comments = {r.remeshed ? "voussoir run: the tiling mapped onto the surface (ARAP)"
                           : "voussoir run: the input base mesh"};
  write_obj(dir / "base_mesh_remeshed.obj", r.base_mesh, w);
  if (r.optimized) {
    const RunAttempt& a = r.attempts.at(r.result_attempt);
    write_mesh_optimization_outputs(
        *r.optimized, attempt_mesh_options(o, a.edge_clusters, a.dihedral_clusters), dir);
  }
  write_build_outputs(r.build, dir);
  if (r.merge) write_merge_report(dir, *r.merge, o.merge, r.build.metrics);
  // Reports of an earlier run into the same directory that this one does not write (only
  // these: the meshes an earlier run wrote may be this run's inputs).
  std::error_code ec;
  if (!r.merge) std::filesystem::remove(dir / "merge.json", ec);
  if (!r.remeshed) std::filesystem::remove(dir / "tiling_placed.obj", ec);
  if (!r.remeshed) std::filesystem::remove(dir / "tiling_fate.csv", ec);
  if (r.analysis)
    write_file_atomically(dir / "analysis.json", analysis_to_json(*r.analysis));
  else
    std::filesystem::remove(dir / "analysis.json", ec);

  ordered_json j;
  j["thickness"] = o.thickness;
  j["outer_loop"] = o.edge_clusters == 0;
  j["max_surface_distance_h"] = o.max_surface_distance;
  j["max_planarity_h"] = o.mesh.max_planarity;
  j["require_stand"] = o.require_stand ? ordered_json(describe(*o.require_stand)) : nullptr;
  if (r.remeshed) {
    const auto& d = r.parameterization->distortion;
    j["remesh"] = {{"placement",
                    {{"scale", o.placement.scale},
                     {"rotation_deg", o.placement.rotation_deg},
                     {"offset", {o.placement.offset[0], o.placement.offset[1]}}}},
                   {"polygons_kept", r.remeshed->kept},
                   {"dropped_outside", r.remeshed->dropped_outside},
                   {"dropped_disconnected", r.remeshed->dropped_disconnected},
                   {"dropped_nonmanifold", r.remeshed->dropped_nonmanifold},
                   {"uncovered_fraction", r.remeshed->uncovered_fraction},
                   {"distortion",
                    {{"sigma_min", d.sigma_min},
                     {"sigma_max", d.sigma_max},
                     {"area_ratio_min", d.area_ratio_min},
                     {"area_ratio_max", d.area_ratio_max}}},
                   {"flipped_triangles", r.parameterization->flipped_triangles.size()}};
    if (r.surface_holes > 0) {  // (absent for disks, as before holes were handled)
      j["remesh"]["surface_holes"] = r.surface_holes;
      j["remesh"]["dropped_holes"] = r.remeshed->dropped_holes;
    }
  }
  ordered_json attempts = ordered_json::array();
  for (const RunAttempt& a : r.attempts) {
    ordered_json x = {{"K_E", a.edge_clusters},
                      {"K_D", a.dihedral_clusters},
                      {"K_F", a.polygon_clusters},
                      {"K_S", a.templates}};
    if (a.failure.empty()) {
      x.update(detail::error_json(a.errors));
      x["fidelity"] = detail::fidelity_json(a.fidelity);
      x["close_to_surface"] = a.close_to_surface;
      if (a.stands) x["stands_as_required"] = *a.stands;
    } else {
      x = {{"K_E", a.edge_clusters}, {"K_D", a.dihedral_clusters}, {"failure", a.failure}};
    }
    x["seconds"] = a.seconds;
    attempts.push_back(std::move(x));
  }
  j["attempts"] = std::move(attempts);
  j["result_attempt"] = r.result_attempt + 1;
  const Metrics& m = r.build.metrics;
  const int n = static_cast<int>(r.build.base.mesh.faces.size());
  j["result"] = {{"N", n},
                 {"K_E", r.build.edges.centroid.size()},
                 {"K_D", r.build.dihedrals.centroid.size()},
                 {"K_F", r.build.polygons.count},
                 {"K_S", r.build.classes.size()},
                 {"N_over_K_S", static_cast<double>(n) / r.build.classes.size()},
                 {"definition", std::string(to_string(m.definition))}};
  j["result"].update(detail::error_json(m.errors));
  if (r.build.fidelity) j["result"]["fidelity"] = detail::fidelity_json(*r.build.fidelity);
  if (r.merge && r.merge->before_joins)  // the paper's rule, before the joins by shape
    j["result"]["K_S_before_joins"] = r.merge->before_joins->templates;
  if (r.analysis) {
    const auto [least, direction] = margin(*r.analysis);
    int falsework_steps = 0;
    for (const AssemblyStep& s : r.analysis->sequence.steps)
      falsework_steps += s.falsework.blocks.empty() ? 0 : 1;
    j["equilibrium"] = {
        {"supports", describe(o.analysis.supports)},
        {"stands", r.analysis->state.stands},
        {"geometric_safety_factor",
         o.analysis.safety ? ordered_json(r.analysis->safety_factor) : ordered_json(nullptr)},
        {"load_factor", least >= 0 ? ordered_json(least) : ordered_json(nullptr)},
        {"load_direction",
         least >= 0 ? ordered_json(axis_name(load_directions(o.analysis.equilibrium.up)[direction]))
                    : ordered_json(nullptr)},
        {"courses", r.analysis->sequence.steps.size()},
        {"steps_with_falsework", falsework_steps},
        {"self_supporting_from", r.analysis->sequence.self_supporting_from > 0
                                     ? ordered_json(r.analysis->sequence.self_supporting_from)
                                     : ordered_json(nullptr)}};
  } else if (!r.analysis_failure.empty()) {
    j["equilibrium"] = {{"failure", r.analysis_failure}};
  }
  ordered_json seconds;
  for (const auto& [stage, s] : r.seconds) seconds[stage] = s;
  j["seconds"] = std::move(seconds);
  j["stopped_by_budget"] = r.stopped_by_budget;
  write_file_atomically(dir / "run.json", j.dump(1) + "\n");
}

}  // namespace voussoir
