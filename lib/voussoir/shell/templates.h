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

namespace voussoir {

/// Element clusters: same polygon cluster and the same ordered augmented-angle labels under
/// the polygon correspondence.
struct ElementClasses {
  /// Class of each element (base face), numbered in order of first appearance.
  std::vector<int> cls;
  /// For each element: its vertex shift[e] corresponds to vertex 0 of its class's reference.
  std::vector<int> shift;
  /// Reference element (the first member) and number of members of each class.
  std::vector<int> reference;
  std::vector<int> count;
  int size() const { return static_cast<int>(reference.size()); }
};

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
  /// The canonical frame in which template files are written: `to_canonical` maps the
  /// reference frame to one with the corner centroid at the origin, the top cap normal along
  /// +z and the first base side along +x.
  RigidTransform to_canonical;
};

/// Templates and where each element's template goes.
struct Replacement {
  std::vector<Template> templates;
  /// For each element: the rigid motion placing its template (reference frame) onto the
  /// element, the best alignment of the template's corners to the element's (Eq. 4).
  std::vector<RigidTransform> placement;
  /// M' as a mesh: each element the placed template's faces, one connected component per
  /// element, in base-face order.
  PolyMesh structure;
};

/// Builds one template per class — members aligned rigidly to the reference (no reflection,
/// vertex correspondence from the class's shift), corners averaged, every face refit by its
/// least-squares plane and the planes intersected again — and places a template on every
/// element.
Replacement replace_by_templates(const std::vector<ElementPlanes>& planes,
                                 const ElementClasses& classes);

}  // namespace voussoir
