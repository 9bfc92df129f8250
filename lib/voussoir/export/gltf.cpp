#include "voussoir/export/gltf.h"

#define TINYGLTF_IMPLEMENTATION
#define TINYGLTF_NO_STB_IMAGE
#define TINYGLTF_NO_STB_IMAGE_WRITE
#define TINYGLTF_NO_EXTERNAL_IMAGE
#include <fmt/format.h>

#include <tiny_gltf.h>
#include <functional>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>

#include "voussoir/geometry/dmath.h"
#include "voussoir/io/atomic_file.h"
#include "voussoir/mesh/polygon.h"

namespace voussoir {

namespace {

// Paul Tol, "muted" qualitative scheme (https://personal.sron.nl/~pault/), without its grey.
constexpr std::array<Rgb, 9> kMuted = {{{0xCC, 0x66, 0x77},
                                        {0x33, 0x22, 0x88},
                                        {0xDD, 0xCC, 0x77},
                                        {0x11, 0x77, 0x33},
                                        {0x88, 0xCC, 0xEE},
                                        {0x88, 0x22, 0x55},
                                        {0x44, 0xAA, 0x99},
                                        {0x99, 0x99, 0x33},
                                        {0xAA, 0x44, 0x99}}};
// viridis at 0, 1/7, ..., 1 (matplotlib's table), then Tol's "vibrant" red for failures.
constexpr std::array<Rgb, 8> kViridis = {{{0x44, 0x01, 0x54},
                                          {0x46, 0x33, 0x7E},
                                          {0x36, 0x5C, 0x8D},
                                          {0x27, 0x7F, 0x8E},
                                          {0x1F, 0xA1, 0x87},
                                          {0x4A, 0xC1, 0x6D},
                                          {0x9F, 0xDA, 0x3A},
                                          {0xFD, 0xE7, 0x25}}};
constexpr Rgb kFail = {0xCC, 0x33, 0x11};

/// A channel of an sRGB colour as the linear value glTF's baseColorFactor takes.
double linear(unsigned char c) {
  const double s = c / 255.0;
  return s <= 0.04045 ? s / 12.92 : dmath::pow((s + 0.055) / 1.055, 2.4);
}

int add_material(tinygltf::Model& m, const std::string& name, Rgb colour) {
  tinygltf::Material mat;
  mat.name = name;
  mat.pbrMetallicRoughness.baseColorFactor = {linear(colour[0]), linear(colour[1]),
                                              linear(colour[2]), 1.0};
  mat.pbrMetallicRoughness.metallicFactor = 0.0;
  mat.pbrMetallicRoughness.roughnessFactor = 0.8;
  m.materials.push_back(mat);
  return static_cast<int>(m.materials.size()) - 1;
}

/// Appends bytes to buffer 0 (4-byte aligned) and a view of them; returns the view.
int add_view(tinygltf::Model& m, const void* data, std::size_t bytes, int target) {
  std::vector<unsigned char>& buf = m.buffers[0].data;
  while (buf.size() % 4) buf.push_back(0);
  tinygltf::BufferView v;
  v.buffer = 0;
  v.byteOffset = buf.size();
  v.byteLength = bytes;
  v.target = target;
  const auto* p = static_cast<const unsigned char*>(data);
  buf.insert(buf.end(), p, p + bytes);
  m.bufferViews.push_back(v);
  return static_cast<int>(m.bufferViews.size()) - 1;
}

int add_accessor(tinygltf::Model& m, int view, int component, std::size_t count, int type,
                 std::vector<double> lo = {}, std::vector<double> hi = {}) {
  tinygltf::Accessor a;
  a.bufferView = view;
  a.componentType = component;
  a.count = count;
  a.type = type;
  a.minValues = std::move(lo);
  a.maxValues = std::move(hi);
  m.accessors.push_back(a);
  return static_cast<int>(m.accessors.size()) - 1;
}

/// A template's flat-shaded triangles: every face fanned from its first corner, with its own
/// corners and normal. Returns the primitive's attributes and indices (no material yet).
tinygltf::Primitive template_primitive(tinygltf::Model& m, const PolyMesh& mesh) {
  std::vector<float> pos, nrm;
  std::vector<std::uint32_t> idx;
  std::vector<double> lo(3, 1e300), hi(3, -1e300);
  for (const auto& face : mesh.faces) {
    const std::vector<Vec3> loop = face_points(mesh, face);
    const Vec3 n = normalized(newell_normal(loop));
    const auto first = static_cast<std::uint32_t>(pos.size() / 3);
    for (const Vec3& p : loop) {
      const float c[3] = {static_cast<float>(p.x), static_cast<float>(p.y),
                          static_cast<float>(p.z)};
      for (int k = 0; k < 3; ++k) {
        pos.push_back(c[k]);
        lo[k] = std::min(lo[k], double(c[k])), hi[k] = std::max(hi[k], double(c[k]));
      }
      nrm.insert(nrm.end(), {float(n.x), float(n.y), float(n.z)});
    }
    for (std::uint32_t k = 1; k + 1 < loop.size(); ++k)
      idx.insert(idx.end(), {first, first + k, first + k + 1});
  }
  const std::size_t nv = pos.size() / 3;
  tinygltf::Primitive p;
  p.mode = TINYGLTF_MODE_TRIANGLES;
  p.attributes["POSITION"] =
      add_accessor(m, add_view(m, pos.data(), pos.size() * 4, TINYGLTF_TARGET_ARRAY_BUFFER),
                   TINYGLTF_COMPONENT_TYPE_FLOAT, nv, TINYGLTF_TYPE_VEC3, lo, hi);
  p.attributes["NORMAL"] =
      add_accessor(m, add_view(m, nrm.data(), nrm.size() * 4, TINYGLTF_TARGET_ARRAY_BUFFER),
                   TINYGLTF_COMPONENT_TYPE_FLOAT, nv, TINYGLTF_TYPE_VEC3);
  p.indices =
      add_accessor(m, add_view(m, idx.data(), idx.size() * 4, TINYGLTF_TARGET_ELEMENT_ARRAY_BUFFER),
                   TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT, idx.size(), TINYGLTF_TYPE_SCALAR);
  return p;
}

int add_mesh(tinygltf::Model& m, const std::string& name, tinygltf::Primitive p, int material) {
  tinygltf::Mesh mesh;
  mesh.name = name;
  p.material = material;
  mesh.primitives.push_back(std::move(p));
  m.meshes.push_back(mesh);
  return static_cast<int>(m.meshes.size()) - 1;
}

/// The step of error_colour a ratio falls in: 0..7, or 8 from 1.
int error_step(double ratio) {
  return ratio >= 1 ? 8 : std::clamp(static_cast<int>(ratio * 8), 0, 7);
}

tinygltf::Value extras(const PlacedElement& e, double worst) {
  tinygltf::Value::Array t;
  for (double x : e.transform) t.emplace_back(x);
  tinygltf::Value::Object o;
  o["element"] = tinygltf::Value(e.element);
  o["template"] = tinygltf::Value(e.template_id);
  o["transform"] = tinygltf::Value(t);
  o["worst_ratio"] = tinygltf::Value(worst);
  return tinygltf::Value(o);
}

/// Appends one node per element with the given mesh of each (mesh_of(element)).
std::vector<int> add_nodes(tinygltf::Model& m, const ShellFiles& s,
                           const std::function<int(const PlacedElement&)>& mesh_of) {
  std::vector<int> nodes;
  for (const PlacedElement& e : s.elements) {
    tinygltf::Node n;
    n.name = fmt::format("element {}", e.element);
    n.mesh = mesh_of(e);
    for (int c = 0; c < 4; ++c)  // glTF matrices are column-major
      for (int r = 0; r < 4; ++r) n.matrix.push_back(e.transform[4 * r + c]);
    n.extras = extras(e, s.worst_ratio[e.element]);
    m.nodes.push_back(n);
    nodes.push_back(static_cast<int>(m.nodes.size()) - 1);
  }
  return nodes;
}

tinygltf::Model shell_model(const ShellFiles& s) {
  tinygltf::Model m;
  m.asset.version = "2.0";
  m.asset.generator = "voussoir";
  m.buffers.emplace_back();
  std::vector<tinygltf::Primitive> prims;
  std::vector<int> by_template;
  for (const TemplateShape& t : s.templates) {
    prims.push_back(template_primitive(m, t.mesh));
    const int mat = add_material(m, fmt::format("template {}", t.id), template_colour(t.id));
    by_template.push_back(add_mesh(m, fmt::format("template {}", t.id), prims.back(), mat));
  }
  std::map<int, int> step_material;             // step -> material, made when first used
  std::map<std::pair<int, int>, int> by_error;  // (template, step) -> mesh
  const auto error_mesh = [&](const PlacedElement& e) {
    const int step = error_step(s.worst_ratio[e.element]);
    auto [mat, new_step] = step_material.try_emplace(step, -1);
    if (new_step)
      mat->second =
          add_material(m, fmt::format("error step {}", step), step == 8 ? kFail : kViridis[step]);
    auto [it, fresh] = by_error.try_emplace({e.template_id, step}, -1);
    if (fresh)
      it->second = add_mesh(m, fmt::format("template {} error step {}", e.template_id, step),
                            prims[e.template_id], mat->second);
    return it->second;
  };
  tinygltf::Scene classes, errors;
  classes.name = "by template";
  classes.nodes =
      add_nodes(m, s, [&](const PlacedElement& e) { return by_template[e.template_id]; });
  errors.name = "by worst contact error";
  errors.nodes = add_nodes(m, s, error_mesh);
  m.scenes = {classes, errors};
  m.defaultScene = 0;
  return m;
}

}  // namespace

Rgb template_colour(int id) { return kMuted[static_cast<std::size_t>(id) % kMuted.size()]; }

int template_palette_size() { return static_cast<int>(kMuted.size()); }

Rgb error_colour(double ratio) {
  const int step = error_step(ratio);
  return step == 8 ? kFail : kViridis[step];
}

Rgb sequential_colour(int k, int n) {
  return kViridis[n <= 1 ? 0 : std::clamp(k, 0, n - 1) * 7 / (n - 1)];
}

std::string hex(Rgb c) { return fmt::format("#{:02x}{:02x}{:02x}", c[0], c[1], c[2]); }

void write_gltf(const ShellFiles& shell, const std::filesystem::path& glb) {
  tinygltf::Model model = shell_model(shell);
  std::ostringstream out;
  tinygltf::TinyGLTF writer;
  if (!writer.WriteGltfSceneToStream(&model, out, false, true))
    throw std::runtime_error("tinygltf could not write " + glb.string());
  write_file_atomically(glb, out.str());
}

}  // namespace voussoir
