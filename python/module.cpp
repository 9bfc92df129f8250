// voussoir._core: the Python entry points (pybind11). Thin: each call converts its inputs to
// the library's plain data, calls one library function and returns dicts and numpy arrays.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <optional>
#include <string>
#include <vector>

#include "voussoir/build/build.h"
#include "voussoir/io/base_mesh_file.h"
#include "voussoir/io/blocks.h"
#include "voussoir/io/input_error.h"
#include "voussoir/io/obj.h"
#include "voussoir/merge/merge_clusters.h"
#include "voussoir/metrics/metrics.h"
#include "voussoir/pipeline/outputs.h"
#include "voussoir/pipeline/run.h"
#include "voussoir/shell/assembly.h"

namespace py = pybind11;
using namespace voussoir;

namespace {

/// One block from Python: a dict {"vertices", "faces"[, "name"]} or a (vertices, faces) pair;
/// vertices an (n, 3) array-like, faces a list of index lists.
void add_block(BlockFile& file, const py::handle& block, bool& named) {
  py::object vertices, faces;
  std::string name = "block " + std::to_string(file.blocks.size() + 1);
  if (py::isinstance<py::dict>(block)) {
    const py::dict d = py::reinterpret_borrow<py::dict>(block);
    if (!d.contains("vertices") || !d.contains("faces"))
      throw py::value_error(name + ": a block dict needs \"vertices\" and \"faces\"");
    vertices = d["vertices"];
    faces = d["faces"];
    if (d.contains("name")) name = py::str(d["name"]), named = true;
  } else {
    const py::sequence pair = py::reinterpret_borrow<py::sequence>(block);
    if (pair.size() != 2) throw py::value_error(name + ": expected (vertices, faces)");
    vertices = pair[0];
    faces = pair[1];
  }
  const auto v = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(vertices);
  if (!v || v.ndim() != 2 || v.shape(1) != 3)
    throw py::value_error(name + ": vertices must be an (n, 3) array");
  const auto r = v.unchecked<2>();
  std::vector<Vec3> points;
  for (py::ssize_t i = 0; i < r.shape(0); ++i) points.push_back({r(i, 0), r(i, 1), r(i, 2)});
  append_block(file, points, py::cast<std::vector<std::vector<long long>>>(faces), std::move(name));
}

/// A structure from a path (any block format) or a list of blocks.
Structure read_input(const py::object& structure, const std::optional<std::string>& base_mesh,
                     BlocksBy by, const ContactSearchOptions& search,
                     const StructureReadOptions& read) {
  if (py::isinstance<py::str>(structure) || py::hasattr(structure, "__fspath__")) {
    const std::filesystem::path path = py::cast<std::filesystem::path>(structure);
    if (base_mesh && by == BlocksBy::kGroup)
      throw py::value_error(
          "with base_mesh the elements are the connected components (they are matched to base "
          "faces); leave out blocks_by='group'");
    return base_mesh ? read_structure(path, *base_mesh, read)
                     : read_assembly(path, by, read, search);
  }
  if (base_mesh) throw py::value_error("base_mesh needs the structure as a file path");
  BlockFile file;
  bool named = false;
  for (const py::handle& block : structure) add_block(file, block, named);
  if (!named) file.names.clear();
  return make_assembly(file, "blocks", read, search);
}

py::dict errors_dict(const ErrorSummary& e) {
  py::dict d;
  for (const ErrorDefinition& k : kErrors) d[py::str(std::string(k.json_key))] = e.*k.value;
  d["eq3"] = e.eq3;
  return d;
}

/// The metrics as a dict; per-contact values as numpy arrays.
py::dict metrics_dict(const Metrics& m, const Structure& s) {
  const auto k = static_cast<py::ssize_t>(m.contacts.size());
  py::array_t<int> elements({k, py::ssize_t(2)}), faces({k, py::ssize_t(2)}), edge(k);
  py::array_t<double> position({k, py::ssize_t(3)}), c(k), g(k), o(k);
  auto el = elements.mutable_unchecked<2>();
  auto fa = faces.mutable_unchecked<2>();
  auto po = position.mutable_unchecked<2>();
  for (py::ssize_t i = 0; i < k; ++i) {
    const ContactMetrics& cm = m.contacts[i];
    el(i, 0) = cm.element[0], el(i, 1) = cm.element[1];
    fa(i, 0) = cm.face[0], fa(i, 1) = cm.face[1];
    po(i, 0) = cm.position.x, po(i, 1) = cm.position.y, po(i, 2) = cm.position.z;
    edge.mutable_at(i) = cm.base_edge;
    c.mutable_at(i) = cm.contact_deg, g.mutable_at(i) = cm.gap, o.mutable_at(i) = cm.overlap;
  }
  py::dict contacts;
  contacts["elements"] = elements, contacts["faces"] = faces, contacts["position"] = position;
  contacts["base_edge"] = edge, contacts["C_deg"] = c, contacts["G"] = g, contacts["O"] = o;
  py::dict d;
  d["definition"] = std::string(to_string(m.definition));
  d["element_count"] = m.element_count;
  d["contact_count"] = m.contact_count;
  d["mean_element_volume"] = m.mean_element_volume;
  d["solid_elements"] = m.solid_elements;
  d["nef_elements"] = m.nef_elements;
  d["supports"] = s.file_supports;  // marked by the file (COMPAS is_support), from 0
  d["summary"] = errors_dict(m.errors);
  d["contacts"] = contacts;
  d["element_names"] = s.element_names;
  return d;
}

py::dict evaluate_py(const py::object& structure, std::optional<std::string> base_mesh,
                     const std::string& definition, const std::string& blocks_by,
                     double contact_angle, double contact_distance, double contact_overlap,
                     const std::string& elements, double max_concavity) {
  const auto def = parse_metric_definition(definition);
  if (!def) throw py::value_error("definition must be 'rigorous' or 'upstream'");
  StructureReadOptions read;
  const auto reading = parse_element_reading(elements);
  if (!reading) throw py::value_error("elements must be 'auto', 'convex' or 'nef'");
  read.elements = *reading;
  if (!(max_concavity >= 0)) throw py::value_error("max_concavity must be non-negative");
  read.max_concavity = max_concavity;
  if (blocks_by != "component" && blocks_by != "group")
    throw py::value_error("blocks_by must be 'component' or 'group'");
  const ContactSearchOptions search{contact_angle, contact_distance, contact_overlap};
  const Structure s =
      read_input(structure, base_mesh,
                 blocks_by == "group" ? BlocksBy::kGroup : BlocksBy::kComponent, search, read);
  MetricOptions options;
  options.definition = *def;
  py::gil_scoped_release release;
  const Metrics m = evaluate(s, options);
  py::gil_scoped_acquire acquire;
  return metrics_dict(m, s);
}

py::dict build_summary(const BuildResult& r) {
  py::dict d;
  d["N"] = static_cast<int>(r.base.mesh.faces.size());
  d["K_E"] = r.options.edge_clusters, d["K_D"] = r.options.dihedral_clusters;
  d["K_F"] = r.polygons.count, d["K_S"] = r.classes.size();
  d["errors"] = errors_dict(r.metrics.errors);
  d["summary_line"] = build_summary_line(r);
  return d;
}

py::dict build_py(const std::string& base_mesh, double thickness, int ke, int kd,
                  std::optional<std::string> out, bool merge, int target_templates,
                  bool join_shapes, const std::string& gltf) {
  BuildOptions b;
  b.thickness = thickness, b.edge_clusters = ke, b.dihedral_clusters = kd;
  const PolyMesh mesh = read_base_mesh(base_mesh).mesh;
  py::gil_scoped_release release;
  BuildResult r = build_shell(mesh, b);
  std::optional<MergeResult> merged;
  MergeOptions mo;
  mo.target_templates = target_templates;
  mo.join_by_shape = join_shapes;
  if (merge || target_templates > 0) merged = merge_clusters(r, mo);
  if (out) write_build_directory(r, merged ? &*merged : nullptr, mo, *out, {gltf, false});
  py::gil_scoped_acquire acquire;
  return build_summary(r);
}

py::dict run_py(double thickness, std::optional<std::string> surface,
                std::optional<std::string> tiling, std::optional<std::string> base_mesh,
                double scale, int ke, int kd, std::optional<std::string> out,
                const std::string& gltf, bool report) {
  RunOptions o;
  // The equilibrium analysis needs CLP built in with its libm calls renamed (deterministic),
  // which only programs can link (lib/voussoir/CMakeLists.txt); use `voussoir analyze`.
  o.analyze = false;
  o.thickness = thickness;
  if (surface) o.surface = read_obj(*surface).mesh;
  if (base_mesh) {
    o.base_mesh = read_base_mesh(*base_mesh).mesh;
  } else if (tiling) {
    o.tiling = NamedTiling{*tiling};
  } else {
    throw py::value_error("give a base_mesh, or a surface and a tiling name");
  }
  o.placement.scale = scale;
  o.edge_clusters = ke, o.dihedral_clusters = kd;
  py::gil_scoped_release release;
  const RunResult r = run_pipeline(o);
  if (out) write_run_directory(o, r, *out, {gltf, report});
  py::gil_scoped_acquire acquire;
  py::dict d = build_summary(r.build);
  d["summary_line"] = run_summary_line(r);
  return d;
}

}  // namespace

PYBIND11_MODULE(_core, m) {
  m.doc() = "voussoir: masonry shell structures with discrete equivalence classes";
  py::register_exception<InputError>(m, "InputError", PyExc_ValueError);
  m.def("evaluate", &evaluate_py, py::arg("structure"), py::arg("base_mesh") = py::none(),
        py::arg("definition") = "rigorous", py::arg("blocks_by") = "component",
        py::arg("contact_angle") = ContactSearchOptions{}.max_angle_deg,
        py::arg("contact_distance") = ContactSearchOptions{}.max_distance,
        py::arg("contact_overlap") = ContactSearchOptions{}.min_overlap,
        py::arg("elements") = "auto",
        py::arg("max_concavity") = StructureReadOptions{}.max_concavity,
        "Exact contact, gap and overlap errors of a structure: a file path (OBJ, OFF, PLY, STL, "
        "JSON) or a list of blocks (dicts with vertices, faces and an optional name, or "
        "(vertices, faces) pairs). elements: 'auto' (convex hulls, and the solids their faces "
        "bound for elements not convex within max_concavity), 'convex' or 'nef'.");
  m.def("build", &build_py, py::arg("base_mesh"), py::arg("thickness"), py::arg("ke") = 1,
        py::arg("kd") = 1, py::arg("out") = py::none(), py::arg("merge") = false,
        py::arg("target_templates") = 0, py::arg("join_shapes") = true, py::arg("gltf") = "",
        "`voussoir build` (and --merge): a base mesh OBJ to templates; writes the outputs to "
        "`out` when given (in one step, as the command does), and M' as glTF to `gltf`.");
  m.def("run", &run_py, py::arg("thickness"), py::arg("surface") = py::none(),
        py::arg("tiling") = py::none(), py::arg("base_mesh") = py::none(), py::arg("scale") = 1.0,
        py::arg("ke") = 0, py::arg("kd") = 0, py::arg("out") = py::none(), py::arg("gltf") = "",
        py::arg("report") = true,
        "`voussoir run`: the whole pipeline from a surface and an Archimedean tiling name, or "
        "from a base mesh; ke = kd = 0 lets the outer loop choose them. Writes the outputs to "
        "`out` when given (in one step, with report.html unless report is False, as the "
        "command does), and M' as glTF to `gltf`.");
}
