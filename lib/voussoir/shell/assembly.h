// Block assemblies without a base mesh: contacts found from the geometry (faces of two
// elements that touch), so that any assembly can be evaluated, not only ours.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "voussoir/io/blocks.h"
#include "voussoir/shell/structure.h"

namespace voussoir {

/// When two element faces are a contact. Lengths are relative to the smaller of the two
/// elements' diameters (their bounding-box diagonals), areas to the smaller face.
struct ContactSearchOptions {
  /// The outward normals are within this many degrees of opposite.
  double max_angle_deg = 20;
  /// Every vertex of each face lies within this distance of the other face's plane.
  double max_distance = 0.1;
  /// Projected on their common plane, the two faces share at least this fraction of the
  /// smaller face's area.
  double min_overlap = 0.2;
};

/// The area two facing faces share. Both loops are projected onto the plane between them
/// (normal along normal_a - normal_b, at the mean height of the two vertex centroids) and
/// intersected there (Boost.Geometry).
struct SharedArea {
  /// The plane's unit normal, pointing out of face a (into b's element).
  Vec3 normal;
  /// The shared polygons on that plane (one for convex faces), open loops.
  std::vector<std::vector<Vec3>> pieces;
  double area = 0;    ///< their total area (0: the faces do not overlap)
  Vec3 centroid;      ///< the centroid of the shared area
  double area_a = 0;  ///< the area of face a projected onto the plane
  double area_b = 0;  ///< the same for face b
};

/// The area shared by face loops a and b with unit outward normals normal_a and normal_b
/// (nearly opposite). Throws what Boost.Geometry throws for loops it cannot intersect.
SharedArea shared_area(const std::vector<Vec3>& a, Vec3 normal_a, const std::vector<Vec3>& b,
                       Vec3 normal_b);

/// Every pair of faces of different elements that face each other as the options say, as
/// contacts sorted by (element i < element j, face of i, face of j); a pair of elements may
/// touch through several interfaces. Contact::base_edge is -1 and both Contact::ends are the
/// centroid of the shared area. Candidates come from a Boost R-tree over the faces' bounding
/// boxes. Throws std::invalid_argument for options out of range.
std::vector<Contact> find_contacts(const std::vector<Element>& elements,
                                   const ContactSearchOptions& options = {});

/// A structure from a mesh of elements alone (mesh_elements, then find_contacts): no base
/// mesh, base_edge_count 0, so only the rigorous metrics apply. `name` and `face_lines` as
/// for mesh_elements.
Structure make_assembly(const PolyMesh& structure_mesh, const std::string& name,
                        const std::vector<int>& face_lines = {},
                        const StructureReadOptions& read_options = {},
                        const ContactSearchOptions& search_options = {});

/// The same from a block file (io/blocks.h): its blocks (or connected components) and their
/// names.
Structure make_assembly(const BlockFile& file, const std::string& name,
                        const StructureReadOptions& read_options = {},
                        const ContactSearchOptions& search_options = {});

/// Reads a block file (OBJ, OFF, PLY, STL or JSON; read_blocks) and calls make_assembly.
Structure read_assembly(const std::filesystem::path& path, BlocksBy by = BlocksBy::kComponent,
                        const StructureReadOptions& read_options = {},
                        const ContactSearchOptions& search_options = {});

}  // namespace voussoir
