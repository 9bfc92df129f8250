#include "voussoir/shell/augmented_angles.h"

#include <cmath>
#include <limits>
#include <stdexcept>

namespace voussoir {

std::vector<int> interior_edges(const BaseMesh& mesh) {
  std::vector<int> out;
  for (int e = 0; e < static_cast<int>(mesh.topology.edges.size()); ++e)
    if (!mesh.topology.edges[e].is_boundary()) out.push_back(e);
  return out;
}

std::vector<double> interior_dihedral_angles(const BaseMesh& mesh) {
  std::vector<double> out;
  for (int e : interior_edges(mesh)) out.push_back(mesh.dihedral_deg[e]);
  return out;
}

AugmentedAngles initial_angles(const BaseMesh& mesh, const Partition1D& dihedral, double beta_deg) {
  const std::vector<int> interior = interior_edges(mesh);
  if (dihedral.label.size() != interior.size())
    throw std::invalid_argument("initial_angles: the dihedral clusters do not match the interior edges");
  if (!(beta_deg > 0)) throw std::invalid_argument("initial_angles: beta must be positive");
  AugmentedAngles a;
  a.beta_deg = beta_deg;
  a.cluster_centroid_deg = dihedral.centroid;
  const std::size_t ne = mesh.topology.edges.size();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  a.theta_deg.assign(ne, {90.0, nan});
  a.label.assign(ne, {AngleLabel{}, AngleLabel{}});
  a.edge_cluster.assign(ne, -1);
  for (std::size_t i = 0; i < interior.size(); ++i) {
    const int e = interior[i];
    const int k = dihedral.label[i];
    const double alpha = mesh.dihedral_deg[e];
    const double bisector = dihedral.centroid[k] / 2;
    a.edge_cluster[e] = k;
    if (std::fabs(bisector - alpha / 2) < beta_deg) {
      a.theta_deg[e] = {bisector, alpha - bisector};
      a.label[e] = {AngleLabel{AngleLabel::Kind::kClusterBisector, k},
                    AngleLabel{AngleLabel::Kind::kClusterBisector, k}};
    } else {
      a.theta_deg[e] = {alpha / 2, alpha - alpha / 2};
      a.label[e] = {AngleLabel{AngleLabel::Kind::kUnclustered, e},
                    AngleLabel{AngleLabel::Kind::kUnclustered, e}};
      ++a.unclustered_edges;
    }
  }
  return a;
}

}  // namespace voussoir
