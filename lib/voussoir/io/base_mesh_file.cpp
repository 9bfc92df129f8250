#include "voussoir/io/base_mesh_file.h"

#include <stdexcept>

#include "voussoir/io/input_error.h"
#include "voussoir/mesh/base_mesh.h"

namespace voussoir {

ObjData read_base_mesh(const std::filesystem::path& path) {
  ObjReadOptions read;
  read.require_manifold = true;
  ObjData data = read_obj(path, read);
  try {
    check_faces_do_not_overlap(analyze_base_mesh(data.mesh));
  } catch (const BaseMeshError& e) {
    const int face = e.face();
    const bool known = face >= 0 && face < static_cast<int>(data.face_lines.size());
    throw InputError(path.string(), known ? data.face_lines[face] : 0, e.what());
  } catch (const std::invalid_argument& e) {
    throw InputError(path.string(), 0, e.what());
  }
  return data;
}

}  // namespace voussoir
