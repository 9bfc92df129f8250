#include "voussoir/build/build.h"

#include <fmt/format.h>

#include <chrono>
#include <cmath>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "voussoir/io/atomic_file.h"
#include "voussoir/io/detail/json_value.h"
#include "voussoir/io/obj.h"
#include "voussoir/metrics/report.h"
#include "voussoir/optimize/detail/fidelity_json.h"

namespace voussoir {

namespace {

class Stopwatch {
 public:
  double lap() {
    const auto now = std::chrono::steady_clock::now();
    const double s = std::chrono::duration<double>(now - last_).count();
    last_ = now;
    return s;
  }

 private:
  std::chrono::steady_clock::time_point last_ = std::chrono::steady_clock::now();
};

/// A structure as a mesh: each element's faces (its loops), one component per element.
PolyMesh structure_mesh(const Structure& s) {
  PolyMesh m;
  for (const Element& e : s.elements) {
    // Faces of elements built from planes share the body's vertices: write each once.
    const int first = static_cast<int>(m.vertices.size());
    for (std::size_t v = 0; v < e.body.vertex_count(); ++v) m.vertices.push_back(e.body.vertex(v));
    for (std::size_t f = 0; f < e.body.face_count(); ++f) {
      std::vector<int> cyc;
      for (int v : e.body.face(f)) cyc.push_back(first + v);
      m.faces.push_back(std::move(cyc));
    }
  }
  return m;
}

/// `o element_K` lines for a mesh of elements with the given face counts.
std::vector<std::pair<int, std::string>> element_objects(const std::vector<int>& face_counts) {
  std::vector<std::pair<int, std::string>> objects;
  int face = 0;
  for (std::size_t e = 0; e < face_counts.size(); ++e) {
    objects.emplace_back(face, fmt::format("element_{}", e + 1));
    face += face_counts[e];
  }
  return objects;
}

}  // namespace

BuildResult build_shell(const PolyMesh& base_mesh, const BuildOptions& options) {
  if (!(options.thickness > 0) || !std::isfinite(options.thickness))
    throw std::invalid_argument("the thickness must be a positive number");
  if (options.edge_clusters < 1 || options.dihedral_clusters < 1)
    throw std::invalid_argument("K_E and K_D must be at least 1");
  BuildResult r;
  r.options = options;
  Stopwatch clock;
  r.base = analyze_base_mesh(base_mesh);
  r.seconds.emplace_back("analyse", clock.lap());

  r.edges = kmeans1d(r.base.edge_length, options.edge_clusters);
  const std::vector<double> alphas = interior_dihedral_angles(r.base);
  if (alphas.empty()) throw std::invalid_argument("the base mesh has no interior edges");
  r.dihedrals = kmeans1d(alphas, options.dihedral_clusters);
  r.polygons = cluster_polygons(r.base, r.edges, options.polygons);
  r.angles = initial_angles(r.base, r.dihedrals, options.beta_deg);
  r.classes = cluster_elements(r.base, r.polygons, r.angles);
  r.seconds.emplace_back("cluster", clock.lap());

  r.planes = element_planes(r.base, r.angles, options.thickness);
  r.seamless = seamless_structure(r.base, r.planes);
  r.seconds.emplace_back("structure M", clock.lap());

  r.replacement = replace_by_templates(r.planes, r.classes);
  r.replaced = replaced_structure(r.base, r.replacement, r.classes);
  r.seconds.emplace_back("templates and M'", clock.lap());

  if (options.evaluate) {
    r.metrics = evaluate(r.replaced, options.metrics);
    r.seconds.emplace_back("evaluate", clock.lap());
  }
  return r;
}

std::string build_summary_line(const BuildResult& r) {
  const Metrics& m = r.metrics;
  const int n = static_cast<int>(r.base.mesh.faces.size());
  return fmt::format("N {}  K_E {}  K_D {}  K_F {}  K_S {}  N/K_S {:.1f}  {}  ({}; Eq. 3 {}){}", n,
                     r.edges.centroid.size(), r.dihedrals.centroid.size(), r.polygons.count,
                     r.classes.size(), static_cast<double>(n) / r.classes.size(),
                     errors_text(m.errors, "  "), to_string(m.definition),
                     m.errors.eq3 ? "satisfied" : "NOT satisfied",
                     r.fidelity ? "  " + fidelity_text(*r.fidelity) : "");
}

namespace {

using nlohmann::ordered_json;

// base_mesh.obj, structure_M.obj and structure_M_prime.obj (one object per element).
void write_build_meshes(const BuildResult& r, const std::filesystem::path& dir) {
  ObjWriteOptions base_options;
  base_options.comments = {"voussoir build: the base mesh (faces oriented consistently)"};
  write_obj(dir / "base_mesh.obj", r.base.mesh, base_options);

  ObjWriteOptions m_options;
  m_options.comments = {
      fmt::format("voussoir build: structure M (seamless), thickness {}", r.options.thickness),
      "vertices rounded to the nearest doubles of the exact elements"};
  std::vector<int> m_faces, mp_faces;
  for (const Element& e : r.seamless.elements)
    m_faces.push_back(static_cast<int>(e.body.face_count()));
  for (int c : r.classes.cls)
    mp_faces.push_back(static_cast<int>(r.replacement.templates[c].body.face_count()));
  m_options.objects = element_objects(m_faces);
  write_obj(dir / "structure_M.obj", structure_mesh(r.seamless), m_options);

  ObjWriteOptions mp_options;
  mp_options.comments = {fmt::format("voussoir build: structure M' ({} templates for {} elements)",
                                     r.classes.size(), r.base.mesh.faces.size())};
  mp_options.objects = element_objects(mp_faces);
  write_obj(dir / "structure_M_prime.obj", r.replacement.structure, mp_options);
}

// templates/template_NNN.obj in the canonical frame, stale ones of an earlier build removed;
// returns their JSON entries.
ordered_json write_templates(const BuildResult& r, const std::filesystem::path& dir) {
  ordered_json templates = ordered_json::array();
  for (int c = 0; c < r.classes.size(); ++c) {
    const Template& t = r.replacement.templates[c];
    PolyMesh tm;
    for (std::size_t v = 0; v < t.body.vertex_count(); ++v)
      tm.vertices.push_back(t.to_canonical.apply(t.body.vertex(v)));
    for (std::size_t f = 0; f < t.body.face_count(); ++f) {
      const auto cyc = t.body.face(f);
      tm.faces.emplace_back(cyc.begin(), cyc.end());
    }
    const std::string name = fmt::format("templates/template_{:03}.obj", c + 1);
    ObjWriteOptions to;
    to.comments = {fmt::format("voussoir build: template {} ({} elements), canonical frame", c + 1,
                               r.classes.count[c])};
    write_obj(dir / name, tm, to);
    templates.push_back({{"template", c},
                         {"file", name},
                         {"count", r.classes.count[c]},
                         {"reference_element", r.classes.reference[c]},
                         {"polygon_cluster", r.polygons.cluster[r.classes.reference[c]]},
                         {"volume", volume(t.body)}});
  }

  // Template files of an earlier build into the same directory beyond this K_S would be
  // mistaken for this build's: remove them (only files named like ours).
  for (int c = r.classes.size();; ++c) {
    const auto stale = dir / fmt::format("templates/template_{:03}.obj", c + 1);
    std::error_code ec;
    if (!std::filesystem::remove(stale, ec)) break;
  }
  return templates;
}

// One entry per element: its template and the transform from template to element.
ordered_json elements_json(const BuildResult& r) {
  ordered_json elements = ordered_json::array();
  for (std::size_t f = 0; f < r.base.mesh.faces.size(); ++f) {
    const int c = r.classes.cls[f];
    // canonical template coordinates -> element: placement ∘ (to_canonical)^-1
    const RigidTransform t =
        r.replacement.placement[f].after(r.replacement.templates[c].to_canonical.inverse());
    elements.push_back({{"element", f},
                        {"class", c},
                        {"template", c},
                        {"polygon_cluster", r.polygons.cluster[f]},
                        {"shift", r.classes.shift[f]},
                        {"transform", t.matrix()}});
  }
  return elements;
}

// build.json's parameters, counts, clustering and base-mesh sections.
void add_build_summary(const BuildResult& r, ordered_json& j) {
  j["parameters"] = {{"thickness", r.options.thickness},
                     {"K_E", r.options.edge_clusters},
                     {"K_D", r.options.dihedral_clusters},
                     {"beta_deg", r.options.beta_deg},
                     {"polygon_tolerance", detail::number_or_inf(r.options.polygons.tolerance)},
                     {"definition", std::string(to_string(r.options.metrics.definition))}};
  j["counts"] = {{"N", r.base.mesh.faces.size()},
                 {"K_E", r.edges.centroid.size()},
                 {"K_D", r.dihedrals.centroid.size()},
                 {"K_F", r.polygons.count},
                 {"K_S", r.classes.size()},
                 {"N_over_K_S", static_cast<double>(r.base.mesh.faces.size()) / r.classes.size()}};
  j["clustering"] = {{"E_edge", r.edges.energy},
                     {"E_dihed", r.dihedrals.energy},
                     {"edge_length_centroids", r.edges.centroid},
                     {"dihedral_centroids_deg", r.dihedrals.centroid},
                     {"unclustered_edges", r.angles.unclustered_edges}};
  j["base_mesh"] = {{"faces", r.base.mesh.faces.size()},
                    {"edges", r.base.topology.edges.size()},
                    {"flipped_faces", r.base.flipped_faces},
                    {"mean_edge_length", r.base.mean_edge_length},
                    {"worst_planarity", r.base.planarity[r.base.least_planar_face]},
                    {"worst_planarity_face", r.base.least_planar_face},
                    {"worst_convexity", r.base.convexity[r.base.least_convex_face]},
                    {"worst_convexity_face", r.base.least_convex_face}};
}

}  // namespace

void write_build_outputs(const BuildResult& r, const std::filesystem::path& dir) {
  write_build_meshes(r, dir);
  ordered_json templates = write_templates(r, dir);
  ordered_json j;
  add_build_summary(r, j);
  j["templates"] = std::move(templates);
  j["elements"] = elements_json(r);
  j["metrics"] = nlohmann::ordered_json::parse(metrics_to_json(r.metrics));
  // Not the diagnostics of which contacts needed wider arithmetic: after a merge they count
  // what earlier trials left in the exact data that the threads share, so they depend on the
  // thread count (the values never do).
  j["metrics"].erase("refined_contacts");
  j["metrics"].erase("exact_contacts");
  if (r.fidelity) j["fidelity"] = detail::fidelity_json(*r.fidelity, true);
  ordered_json times = ordered_json::object();
  for (const auto& [stage, s] : r.seconds) times[stage] = s;
  j["seconds"] = std::move(times);
  write_file_atomically(dir / "build.json", j.dump(1) + "\n");
}

}  // namespace voussoir
