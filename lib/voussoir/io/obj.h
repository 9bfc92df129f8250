// Wavefront OBJ reading and writing with polygon faces kept as polygons.
#pragma once

#include <filesystem>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "voussoir/mesh/poly_mesh.h"

namespace voussoir {

/// The largest magnitude of a coordinate that the readers accept. The exact kernel's filters
/// evaluate polynomials of degree up to 9 in the coordinates in double precision (the side of
/// a vertex where three planes through input points meet, against a fourth such plane), and
/// (2 * 1e30)^9 ~ 5e272 leaves room for their sums below the largest double, 1.8e308.
inline constexpr double kMaxCoordinate = 1e30;

/// What a reader requires of the mesh beyond well-formed OBJ.
struct ObjReadOptions {
  /// Every undirected edge must belong to at most two faces (base meshes).
  bool require_manifold = false;
  /// At least one face must be present.
  bool require_faces = true;
};

/// A parsed OBJ file: the mesh and, for error messages, the 1-based source line of each
/// vertex and face.
struct ObjData {
  /// The mesh.
  PolyMesh mesh;
  /// The source line of each vertex and face.
  ///@{
  std::vector<int> vertex_lines;
  std::vector<int> face_lines;
  ///@}
  /// The `o` and `g` groups: (index of the group's first face, name), ascending; a group
  /// runs to the next one. Faces before the first group belong to none.
  std::vector<std::pair<int, std::string>> groups;
};

/// Reads an OBJ file. Accepts `v x y z [w | r g b]`, `f` with `v`, `v/vt`, `v//vn`, `v/vt/vn`
/// and negative (relative) indices; records `o` and `g` groups; ignores comments, blank
/// lines, `vt`, `vn`, `s`, `usemtl`, `mtllib`, `l` and other keywords. Throws InputError
/// naming the file, the line and the problem for: a missing or unreadable file, binary data
/// (a control character), no vertices, a non-numeric, missing, NaN or infinite coordinate, one
/// above kMaxCoordinate in magnitude, a face index that is 0
/// or out of range, a face with fewer than 3 vertices, a vertex repeated within a face, no
/// faces (if required) and a non-manifold edge (if required).
ObjData read_obj(const std::filesystem::path& path, const ObjReadOptions& options = {});

/// Parses OBJ text; `name` stands for the file name in error messages.
ObjData parse_obj(std::string_view text, const std::string& name,
                  const ObjReadOptions& options = {});

/// How to write an OBJ file.
struct ObjWriteOptions {
  /// Comment lines written at the top (without the leading "# ").
  std::vector<std::string> comments;
  /// Optional `o NAME` lines: (index of the first face of the object, name), ascending.
  std::vector<std::pair<int, std::string>> objects;
};

/// Formats a mesh as OBJ text. Coordinates use the shortest decimal form that reads back to
/// the same double, so write → read is lossless.
std::string format_obj(const PolyMesh& mesh, const ObjWriteOptions& options = {});

/// Writes a mesh as an OBJ file, atomically (see write_file_atomically).
void write_obj(const std::filesystem::path& path, const PolyMesh& mesh,
               const ObjWriteOptions& options = {});

}  // namespace voussoir
