// Block assemblies from common file formats: OBJ (by connected component or by `o`/`g`
// group), OFF, PLY and STL (CGAL's readers), and a JSON list of blocks.
#pragma once

#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "voussoir/mesh/poly_mesh.h"

namespace voussoir {

/// How an OBJ file is split into blocks.
enum class BlocksBy {
  kComponent,  ///< one block per connected component (faces sharing vertex indices)
  kGroup,      ///< one block per `o` / `g` group
};

/// The faces of a file and the blocks they make.
struct BlockFile {
  /// The faces, over the file's vertices.
  PolyMesh mesh;
  std::vector<int> face_lines;  ///< 1-based source line of each face (0 where unknown)
  /// The faces of each block; empty: one block per connected component.
  std::vector<std::vector<int>> blocks;
  /// The name of each block (OBJ groups, JSON "name"); empty when the file names none.
  std::vector<std::string> names;
  /// The blocks the file marks as supports (COMPAS assemblies' "is_support"), ascending.
  std::vector<int> supports;
};

/// Appends one block: its own vertices, faces of 0-based indices into them, and its name.
/// Throws std::invalid_argument naming the block (`block N`, counted from 1) for a
/// coordinate that is not finite, an index out of range, a face of fewer than 3 vertices or
/// no faces. For readers of block lists (JSON files, the Python module).
void append_block(BlockFile& file, const std::vector<Vec3>& vertices,
                  const std::vector<std::vector<long long>>& faces, std::string name);

/// Reads a block file, the format from its extension (.obj, .off, .ply, .stl, .json; case
/// ignored). A JSON file is a COMPAS assembly (io/compas.h) or {"blocks": [{"name": optional
/// string, "vertices": [[x, y, z], ...], "faces": [[i, j, k, ...], ...]}, ...]} with 0-based
/// indices into the block's own vertices. Throws InputError naming the file (and the line, or the
/// JSON block) for an unknown extension, a file the format's reader rejects, non-finite
/// coordinates, indices out of range, faces of fewer than 3 vertices, no faces, and `by` kGroup on
/// a file without groups or with faces outside every group.
BlockFile read_blocks(const std::filesystem::path& path, BlocksBy by = BlocksBy::kComponent);

/// Parses the text of a JSON block file as read_blocks() reads a .json file; `name` stands
/// for the file name in error messages.
BlockFile parse_json_blocks(std::string_view text, const std::string& name);

}  // namespace voussoir
