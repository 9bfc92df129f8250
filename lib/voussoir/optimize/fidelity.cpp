#include "voussoir/optimize/fidelity.h"

#include <algorithm>
#include <stdexcept>

#include <fmt/format.h>

#include "voussoir/mesh/base_mesh.h"
#include "voussoir/optimize/detail/fidelity_json.h"

namespace voussoir {

namespace {

/// Which vertices lie on a boundary edge.
std::vector<bool> boundary_vertices(const BaseMesh& b) {
  std::vector<bool> on(b.mesh.vertices.size(), false);
  for (const MeshEdge& e : b.topology.edges)
    if (e.is_boundary()) on[e.v[0]] = on[e.v[1]] = true;
  return on;
}

}  // namespace

Fidelity measure_fidelity(const PolyMesh& mesh, const SurfaceProjector& surface,
                          const SurfaceProjector* boundary) {
  const BaseMesh b = analyze_base_mesh(mesh);
  Fidelity f;
  const double h = b.mean_edge_length;
  f.mean_edge_length = h;
  const std::vector<bool> on_boundary = boundary_vertices(b);
  const bool use_boundary = boundary != nullptr && boundary->has_boundary();
  const std::size_t n = mesh.vertices.size();
  f.vertex_distance.resize(n);
  double sum = 0;
  for (std::size_t v = 0; v < n; ++v) {
    const Vec3 p = mesh.vertices[v];
    f.vertex_distance[v] = norm(p - surface.closest_point(p)) / h;
    f.max_distance = std::max(f.max_distance, f.vertex_distance[v]);
    sum += f.vertex_distance[v];
    if (use_boundary && on_boundary[v])
      f.max_boundary_distance =
          std::max(f.max_boundary_distance, norm(p - boundary->closest_boundary_point(p)) / h);
  }
  f.mean_distance = n > 0 ? sum / static_cast<double>(n) : 0;
  double planarity_sum = 0;
  int polygons = 0;
  for (std::size_t i = 0; i < mesh.faces.size(); ++i) {
    double worst = 0;
    for (int v : mesh.faces[i]) worst = std::max(worst, f.vertex_distance[v]);
    f.face_distance.push_back(worst);
    const double planarity = mesh.faces[i].size() > 3 ? b.planarity[i] / h : 0;
    f.face_planarity.push_back(planarity);
    f.worst_planarity = std::max(f.worst_planarity, planarity);
    if (mesh.faces[i].size() > 3) planarity_sum += planarity, ++polygons;
  }
  f.mean_planarity = polygons > 0 ? planarity_sum / polygons : 0;
  return f;
}

Fidelity measure_fidelity(const PolyMesh& mesh, const PolyMesh& surface, const PolyMesh* input) {
  if (input && (input->vertices.size() != mesh.vertices.size() || input->faces != mesh.faces))
    throw std::invalid_argument(
        "the input mesh must have the mesh's vertices and faces (the mesh it was optimised from)");
  const SurfaceProjector s(surface);
  if (!input) return measure_fidelity(mesh, s);
  const SurfaceProjector in(*input);
  return measure_fidelity(mesh, s, &in);
}

std::string fidelity_text(const Fidelity& f) {
  return fmt::format("distance {:.2f}/{:.2f} h  planarity {:.3f}/{:.3f} h", f.mean_distance,
                     f.max_distance, f.mean_planarity, f.worst_planarity);
}

namespace detail {

nlohmann::ordered_json fidelity_json(const Fidelity& f, bool per_face) {
  nlohmann::ordered_json j = {{"max_distance_h", f.max_distance},
                              {"mean_distance_h", f.mean_distance},
                              {"worst_planarity_h", f.worst_planarity},
                              {"mean_planarity_h", f.mean_planarity},
                              {"max_boundary_distance_h", f.max_boundary_distance},
                              {"mean_edge_length", f.mean_edge_length}};
  if (per_face) j["face_distance_h"] = f.face_distance;
  return j;
}

Fidelity fidelity_from_json(const nlohmann::json& j, std::string_view where) {
  auto number = [&](const char* key) {
    if (!j.is_object() || !j.contains(key) || !j[key].is_number() || !(j[key].get<double>() >= 0))
      throw std::invalid_argument(
          fmt::format("{}.{} is missing or not a non-negative number", where, key));
    return j[key].get<double>();
  };
  Fidelity f;
  f.max_distance = number("max_distance_h");
  f.mean_distance = number("mean_distance_h");
  f.worst_planarity = number("worst_planarity_h");
  f.mean_planarity = number("mean_planarity_h");
  f.max_boundary_distance = number("max_boundary_distance_h");
  f.mean_edge_length = number("mean_edge_length");
  if (j.contains("face_distance_h")) {
    if (!j["face_distance_h"].is_array())
      throw std::invalid_argument(fmt::format("{}.face_distance_h is not a list", where));
    for (const auto& v : j["face_distance_h"]) {
      if (!v.is_number() || !(v.get<double>() >= 0))
        throw std::invalid_argument(
            fmt::format("{}.face_distance_h holds something else than distances", where));
      f.face_distance.push_back(v.get<double>());
    }
  }
  return f;
}

}  // namespace detail

}  // namespace voussoir
