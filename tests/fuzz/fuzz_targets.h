// The fuzz targets' bodies, shared by the libFuzzer programs (tests/fuzz/*_fuzz.cpp) and the
// replay of their corpora and regressions in the default suite (regressions_test.cpp). Each
// takes an input and returns false when it is too large to be worth running; it throws what
// the library throws (InputError, std::invalid_argument: expected for bad input) and aborts
// where a check of its own fails.
#pragma once

#include <cstdlib>
#include <stdexcept>
#include <string_view>

#include "voussoir/io/blocks.h"
#include "voussoir/io/input_error.h"
#include "voussoir/io/obj.h"
#include "voussoir/metrics/metrics.h"
#include "voussoir/remesh/tilings.h"
#include "voussoir/shell/assembly.h"
#include "voussoir/shell/structure.h"

namespace voussoir::fuzz {

/// Whether two meshes have the same faces and bit-for-bit equal coordinates (0 == -0).
inline bool same_mesh(const PolyMesh& a, const PolyMesh& b) {
  if (a.faces != b.faces || a.vertices.size() != b.vertices.size()) return false;
  for (std::size_t v = 0; v < a.vertices.size(); ++v)
    if (!(a.vertices[v].x == b.vertices[v].x && a.vertices[v].y == b.vertices[v].y &&
          a.vertices[v].z == b.vertices[v].z))
      return false;
  return true;
}

/// The OBJ reader, as for structures and as for base meshes (manifold, faces required); what
/// it reads must come back unchanged through format_obj and parse_obj.
inline bool obj(std::string_view text) {
  if (text.size() > 16384) return false;
  for (const bool base_mesh : {false, true}) {
    ObjReadOptions options;
    options.require_manifold = base_mesh;
    options.require_faces = base_mesh;
    try {
      const ObjData read = parse_obj(text, "fuzz.obj", options);
      if (!same_mesh(read.mesh, parse_obj(format_obj(read.mesh), "again.obj", options).mesh))
        std::abort();
    } catch (const InputError&) {
      if (base_mesh) throw;  // the first options' error does not keep the second from running
    }
  }
  return true;
}

/// The tiling reader.
inline bool tiling(std::string_view text) {
  if (text.size() > 8192) return false;
  parse_tiling(text, "fuzz.obj");
  return true;
}

/// The JSON block-file reader.
inline bool blocks_json(std::string_view text) {
  if (text.size() > 16384) return false;
  parse_json_blocks(text, "fuzz.json");
  return true;
}

/// A structure read and evaluated. The input is the OBJ text of a structure, optionally
/// followed by a line `#base` and the OBJ text of its base mesh. With a base mesh:
/// make_structure, then evaluate under both definitions; without: make_assembly (contacts
/// from the geometry) and the rigorous evaluation. `#convex` or `#nef` anywhere chooses how
/// elements are read (default auto). Small inputs only, so that each run is fast.
inline bool structure(std::string_view text) {
  if (text.size() > 4096) return false;
  StructureReadOptions read;
  if (text.find("#nef") != text.npos) read.elements = ElementReading::kNef;
  if (text.find("#convex") != text.npos) read.elements = ElementReading::kConvex;
  const std::size_t split = text.find("#base");
  const ObjData elements = parse_obj(text.substr(0, split), "structure.obj");
  if (elements.mesh.faces.size() > 48) return false;
  if (split == text.npos) {
    evaluate(make_assembly(elements.mesh, "structure.obj", elements.face_lines, read));
    return true;
  }
  ObjReadOptions base_options;
  base_options.require_manifold = true;
  const ObjData base = parse_obj(text.substr(split + 5), "base.obj", base_options);
  if (base.mesh.faces.size() > 8) return false;
  const Structure s = make_structure(elements.mesh, base.mesh, "structure.obj", "base.obj",
                                     elements.face_lines, read);
  for (const auto definition : {MetricDefinition::kRigorous, MetricDefinition::kUpstream}) {
    MetricOptions options;
    options.definition = definition;
    evaluate(s, options);
  }
  return true;
}

/// Runs a target on libFuzzer's input: 0 (also when the library rejects it as documented), or
/// -1 (not worth keeping) when it is too large. Other exceptions escape: libFuzzer reports
/// them.
template <class Target>
int run(Target target, const unsigned char* data, std::size_t size) {
  try {
    return target(std::string_view(reinterpret_cast<const char*>(data), size)) ? 0 : -1;
  } catch (const InputError&) {
  } catch (const std::invalid_argument&) {
  }
  return 0;
}

}  // namespace voussoir::fuzz
