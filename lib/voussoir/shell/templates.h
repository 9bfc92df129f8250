// Element clusters, templates and template replacement (§4 (3) and "Modeling template shell
// elements"): from the seamless structure M to the structure M' with discrete equivalence
// classes.
#pragma once

#include <array>
#include <vector>

#include "voussoir/cluster/polygon_clusters.h"
#include "voussoir/geometry/convex_polytope.h"
#include "voussoir/geometry/rigid.h"
#include "voussoir/mesh/base_mesh.h"
#include "voussoir/shell/augmented_angles.h"
#include "voussoir/shell/seamless.h"
#include "voussoir/shell/structure.h"

namespace voussoir {

/// Element clusters: same polygon cluster and the same ordered augmented-angle labels under
/// the polygon correspondence.
struct ElementClasses {
  /// Class of each element (base face), numbered in order of first appearance.
  std::vector<int> cls;
  /// For each element: its vertex shift[e] corresponds to vertex 0 of its class's reference.
  std::vector<int> shift;
  /// Reference element (the first member) and number of members of each class.
  ///@{
  std::vector<int> reference;
  std::vector<int> count;
  ///@}
  /// The number of classes.
  int size() const { return static_cast<int>(reference.size()); }
};

/// What decides an element's class: its polygon cluster and its side labels read from the
/// vertex that corresponds to the polygon cluster reference's vertex 0, under the equivalent
/// shift (PolygonClusters::equivalent_shifts) that gives the smallest sequence.
struct ElementKey {
  int polygon_cluster = -1;        ///< the polygon cluster
  std::vector<AngleLabel> labels;  ///< the side labels, from the corresponding vertex 0
  /// Keys compare by polygon cluster, then labels.
  friend auto operator<=>(const ElementKey&, const ElementKey&) = default;
};

/// The key of face f's element, and the chosen shift (f's vertex that corresponds to the
/// polygon cluster reference's vertex 0).
std::pair<ElementKey, int> element_key(const BaseMesh& mesh, const PolygonClusters& polygons,
                                       const AugmentedAngles& angles, int f);

/// Clusters the elements. A symmetric polygon may correspond to its cluster's reference under
/// several shifts (PolygonClusters::equivalent_shifts); the one giving the smallest label
/// sequence is used, so that the same element shape gets the same key whatever its rotation.
ElementClasses cluster_elements(const BaseMesh& mesh, const PolygonClusters& polygons,
                                const AugmentedAngles& angles);

/// A template element.
struct Template {
  /// The exact polytope (in the frame of its class's reference element): the intersection of
  /// the least-squares planes of the averaged aligned members' faces.
  ConvexPolytope body;
  /// Its 2L corners in reference order (tops then bottoms), where its refit planes meet.
  std::vector<Vec3> corners;
  /// The faces of `body` in the refit planes of its caps and sides (side k of the reference
  /// polygon), -1 for a plane that bounds no face.
  FaceRoles faces;
  /// The canonical frame in which template files are written: `to_canonical` maps the
  /// reference frame to one with the corner centroid at the origin, the top cap normal along
  /// +z and the first base side along +x.
  RigidTransform to_canonical;
};

/// Templates and where each element's template goes.
struct Replacement {
  std::vector<Template> templates;  ///< the templates, one per element class
  /// For each element: the rigid motion placing its template (reference frame) onto the
  /// element, the best alignment of the template's corners to the element's (Eq. 4).
  std::vector<RigidTransform> placement;
  /// M' as a mesh: each element the placed template's faces, one connected component per
  /// element, in base-face order.
  PolyMesh structure;
};

/// An element's 2L corners (element_corners order) reordered so that index k corresponds to
/// its class reference's corner k, for an element whose vertex `shift` corresponds to the
/// reference's vertex 0.
std::vector<Vec3> corresponding_corners(const std::vector<Vec3>& corners, int shift);

/// The template of one class: every member's corresponding corners (`corners[m]` for m in
/// `members`, ascending; the first is the reference) aligned rigidly to the reference's,
/// averaged, each face refit by its least-squares plane and the planes intersected again.
Template class_template(const std::vector<std::vector<Vec3>>& corners,
                        const std::vector<int>& members);

/// A template placed by `placement`: one connected component, the template's faces with its
/// vertices moved (rounded to doubles), as written to structure files.
PolyMesh placed_template(const Template& t, const RigidTransform& placement);

/// The element of base face f in M' (named `name` in messages): template t placed by
/// `placement` and read as a structure file's element is (element_with_roles), its caps and
/// sides those of the template's planes — f's side (shift + k) mod L is the template's side k,
/// for f's vertex `shift` that corresponds to the reference's vertex 0. Tied to f by
/// construction, so never matched by proximity. Throws InputError when a plane of the template
/// bounds no face.
Element placed_element(const Template& t, const RigidTransform& placement, int shift, int f,
                       const std::string& name = "M'");

/// M' as a structure: every element placed_element() of its class's template, elements and
/// contacts indexed like the base mesh's faces and edges.
Structure replaced_structure(const BaseMesh& base, const Replacement& replacement,
                             const ElementClasses& classes);

/// Builds one template per class — members aligned rigidly to the reference (no reflection,
/// vertex correspondence from the class's shift), corners averaged, every face refit by its
/// least-squares plane and the planes intersected again — and places a template on every
/// element.
Replacement replace_by_templates(const std::vector<ElementPlanes>& planes,
                                 const ElementClasses& classes);

}  // namespace voussoir
