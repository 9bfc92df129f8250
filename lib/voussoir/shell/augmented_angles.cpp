#include "voussoir/shell/augmented_angles.h"

#include <algorithm>
#include <array>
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
    throw std::invalid_argument(
        "initial_angles: the dihedral clusters do not match the interior edges");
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
      a.label[e] = {AngleLabel{AngleLabel::Kind::kClusterBisector, k, {}},
                    AngleLabel{AngleLabel::Kind::kClusterBisector, k, {}}};
    } else {
      a.theta_deg[e] = {alpha / 2, alpha - alpha / 2};
      a.label[e] = {AngleLabel{AngleLabel::Kind::kUnclustered, e, {}},
                    AngleLabel{AngleLabel::Kind::kUnclustered, e, {}}};
      ++a.unclustered_edges;
    }
  }
  return a;
}

int edge_side(const BaseMesh& mesh, int f, int k) {
  const MeshEdge& edge = mesh.topology.edges[mesh.topology.face_edges[f][k]];
  return edge.face[0] == f && edge.side[0] == k ? 0 : 1;
}

AngleLabel side_label(const BaseMesh& mesh, const AugmentedAngles& angles, int f, int k) {
  return angles.label[mesh.topology.face_edges[f][k]][edge_side(mesh, f, k)];
}

double nominal_angle_deg(const BaseMesh& mesh, const AugmentedAngles& angles,
                         const AngleLabel& label) {
  switch (label.kind) {
    case AngleLabel::Kind::kBoundary:
      return 90;
    case AngleLabel::Kind::kClusterBisector:
      return angles.cluster_centroid_deg.at(label.index) / 2;
    case AngleLabel::Kind::kClusterCombination: {
      double v = 0;
      for (const auto& [k, c] : label.terms) v += c * angles.cluster_centroid_deg.at(k);
      return v / 2;
    }
    case AngleLabel::Kind::kUnclustered:
      return mesh.dihedral_deg.at(label.index) / 2;
  }
  return 90;
}

namespace {

using Terms = std::vector<std::pair<int, int>>;

/// The doubled coefficients of a cluster value, or nullopt.
std::optional<Terms> terms_of(const AngleLabel& label) {
  if (label.kind == AngleLabel::Kind::kClusterBisector) return Terms{{label.index, 1}};
  if (label.kind == AngleLabel::Kind::kClusterCombination) return label.terms;
  return std::nullopt;
}

/// a + sign · b, sorted, zeros dropped.
Terms add_terms(const Terms& a, const Terms& b, int sign) {
  Terms out;
  std::size_t i = 0, j = 0;
  while (i < a.size() || j < b.size()) {
    if (j == b.size() || (i < a.size() && a[i].first < b[j].first)) {
      out.push_back(a[i++]);
    } else if (i == a.size() || b[j].first < a[i].first) {
      out.emplace_back(b[j].first, sign * b[j].second);
      ++j;
    } else {
      const int c = a[i].second + sign * b[j].second;
      if (c != 0) out.emplace_back(a[i].first, c);
      ++i, ++j;
    }
  }
  return out;
}

std::optional<AngleLabel> label_of_terms(Terms terms) {
  if (terms.empty()) return std::nullopt;
  if (terms.size() == 1 && terms[0].second == 1)
    return AngleLabel{AngleLabel::Kind::kClusterBisector, terms[0].first, {}};
  return AngleLabel{AngleLabel::Kind::kClusterCombination, -1, std::move(terms)};
}

}  // namespace

std::optional<AngleLabel> complement_label(int i, const AngleLabel& label) {
  const auto t = terms_of(label);
  if (!t || i < 0) return std::nullopt;
  return label_of_terms(add_terms(Terms{{i, 2}}, *t, -1));
}

std::optional<AngleLabel> shifted_label(const AngleLabel& label, const AngleLabel& from,
                                        const AngleLabel& to, int sign) {
  const auto a = terms_of(label), f = terms_of(from), t = terms_of(to);
  if (!a || !f || !t) return std::nullopt;
  return label_of_terms(add_terms(*a, add_terms(*t, *f, -1), sign));
}

namespace {

std::size_t term_count(const AngleLabel& l) {
  return l.kind == AngleLabel::Kind::kClusterCombination ? l.terms.size() : 1;
}

/// What set_side_label would write: both sides' θ and labels, or why it cannot.
LabelChange side_label_pair(const BaseMesh& mesh, const AugmentedAngles& a, int e, int side,
                            const AngleLabel& label, bool allow_boundary,
                            std::array<double, 2>& theta, std::array<AngleLabel, 2>& labels) {
  using Kind = AngleLabel::Kind;
  const MeshEdge& edge = mesh.topology.edges.at(e);
  if (edge.is_boundary()) {
    if (side != 0) throw std::invalid_argument("set_side_label: a boundary edge has only side 0");
    theta = a.theta_deg[e];
    labels = a.label[e];
    if (label == a.label[e][0]) return LabelChange::kDone;
    if (!allow_boundary) return LabelChange::kBoundaryFixed;
    theta[0] = nominal_angle_deg(mesh, a, label);
    labels[0] = label;
    return LabelChange::kDone;
  }
  const double alpha = mesh.dihedral_deg[e];
  if (label.kind == Kind::kUnclustered) {
    if (label.index != e) return LabelChange::kNotRepresentable;
    theta = {alpha / 2, alpha - alpha / 2};
    labels = {label, label};
  } else {
    const std::optional<AngleLabel> other = complement_label(a.edge_cluster[e], label);
    if (!other) return LabelChange::kNotRepresentable;
    labels[side] = label;
    labels[1 - side] = *other;
    const int exact = term_count(labels[1]) < term_count(labels[0]) ? 1 : 0;
    theta[exact] = nominal_angle_deg(mesh, a, labels[exact]);
    theta[1 - exact] = alpha - theta[exact];
  }
  if (!(std::fabs(theta[0] - alpha / 2) < a.beta_deg) ||
      !(std::fabs(theta[1] - alpha / 2) < a.beta_deg))
    return LabelChange::kViolatesEq2;
  return LabelChange::kDone;
}

}  // namespace

LabelChange check_side_label(const BaseMesh& mesh, const AugmentedAngles& angles, int e, int side,
                             const AngleLabel& label, bool allow_boundary) {
  std::array<double, 2> theta{};
  std::array<AngleLabel, 2> labels;
  return side_label_pair(mesh, angles, e, side, label, allow_boundary, theta, labels);
}

LabelChange set_side_label(const BaseMesh& mesh, AugmentedAngles& a, int e, int side,
                           const AngleLabel& label, bool allow_boundary) {
  std::array<double, 2> theta{};
  std::array<AngleLabel, 2> labels;
  const LabelChange r = side_label_pair(mesh, a, e, side, label, allow_boundary, theta, labels);
  if (r != LabelChange::kDone) return r;
  using Kind = AngleLabel::Kind;
  a.unclustered_edges +=
      (labels[0].kind == Kind::kUnclustered) - (a.label[e][0].kind == Kind::kUnclustered);
  a.theta_deg[e] = theta;
  a.label[e] = labels;
  return LabelChange::kDone;
}

}  // namespace voussoir
