// Reading a base mesh as every command and the Python module read one.
#pragma once

#include <filesystem>

#include "voussoir/io/obj.h"

namespace voussoir {

/// The base mesh in `path`: an OBJ file of manifold edges that analyze_base_mesh accepts,
/// without overlapping faces (check_faces_do_not_overlap). Throws InputError naming the file
/// and the line of the face concerned.
ObjData read_base_mesh(const std::filesystem::path& path);

}  // namespace voussoir
