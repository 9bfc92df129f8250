// COMPAS assemblies: compas_assembly's Assembly (blocks as meshes on the nodes of a graph,
// `is_support` on the nodes, interfaces on its edges), as COMPAS 1.17's json_dump writes it for
// compas_assembly 0.6-0.7, read and written; COMPAS 2's layout ("data" for "value", long
// attribute names) and compas_assembly's older {"assembly", "blocks"} layout are read too.
#pragma once

#include <array>
#include <string>
#include <string_view>
#include <vector>

#include "voussoir/io/blocks.h"

namespace voussoir {

/// Whether parsed JSON text looks like a COMPAS assembly (a "dtype" naming an Assembly, a
/// "graph", or the older {"assembly", "blocks"}).
bool is_compas_assembly_text(std::string_view text);

/// The blocks of a COMPAS assembly in node order (numeric keys by value, others after them
/// as text), their names (the mesh's "name" attribute, else "node KEY") and the blocks whose
/// node has "is_support": true (BlockFile::supports). `name` stands for the file in errors.
/// Throws InputError naming the node for a block that is not a mesh, a vertex without
/// numeric x, y, z, a face index that is not one of the block's vertices, and what
/// append_block refuses.
BlockFile parse_compas_assembly(std::string_view text, const std::string& name);

/// One interface between two blocks of an assembly to write.
struct CompasInterface {
  /// The two blocks.
  std::array<int, 2> blocks{-1, -1};
  std::vector<Vec3> points;  ///< the interface polygon
  /// Its area.
  double area = 0;
  /// Its frame: z = x × y is the normal, out of blocks[0].
  ///@{
  Vec3 origin, xaxis, yaxis;
  ///@}
};

/// A COMPAS Assembly JSON document (compas_assembly 0.7 on COMPAS 1.17: {"dtype":
/// "compas_assembly.datastructures/Assembly", "value": {"attributes", "graph"}}) of the
/// blocks of `file` (one node per block, key its index, "is_support" from file.supports), and
/// the interfaces as lists of compas_assembly Interface data on the graph's edges.
std::string format_compas_assembly(const BlockFile& file,
                                   const std::vector<CompasInterface>& interfaces,
                                   const std::string& assembly_name);

}  // namespace voussoir
