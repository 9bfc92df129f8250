// Constraint families for the local/global solver: distances, planarity, closeness to target
// points, Laplacian smoothness and hinge (dihedral) angles. Each projection is the nearest
// point of its constraint set, except the hinge angle's (see there).
#pragma once

#include <functional>
#include <vector>

#include "voussoir/geometry/dmath.h"
#include "voussoir/solver/local_global.h"

namespace voussoir::solver {

/// |x_j - x_i| = target for each pair (i, j). One row per constraint: x_j - x_i; projected to
/// the vector of the target length in the same direction (nearest point; a zero vector is sent
/// along +x). Used for edge lengths (E_edge) and fan-diagonal lengths (E_polygon).
class DistanceConstraints : public ConstraintGroup {
 public:
  /// The points x_i and x_j of one constraint.
  struct Pair {
    /// Their indices.
    ///@{
    int i, j;
    ///@}
  };
  /// The constraints `name` on `pairs`, pair k at distance targets[k].
  DistanceConstraints(std::string name, std::vector<Pair> pairs, std::vector<double> targets);
  std::string name() const override { return name_; }
  int size() const override { return static_cast<int>(pairs_.size()); }
  int append_rows(int first_row, std::vector<Eigen::Triplet<double>>& triplets) const override;
  const std::vector<int>& row_offsets() const override { return offsets_; }
  void project(const Points& ax, Points& projection) const override;
  /// Replaces the target lengths (same count); the solver's factorisation stays valid.
  void set_targets(std::vector<double> targets);

 private:
  std::string name_;
  std::vector<Pair> pairs_;
  std::vector<double> targets_;
  std::vector<int> offsets_;
};

/// The points of each loop lie on one plane. Rows: the loop's points minus their mean; projected
/// onto the least-squares plane through the origin (the nearest planar configuration). E_planar.
class PlanarityConstraints : public ConstraintGroup {
 public:
  /// One constraint per loop of point indices.
  explicit PlanarityConstraints(std::vector<std::vector<int>> loops);
  std::string name() const override { return "planarity"; }
  int size() const override { return static_cast<int>(loops_.size()); }
  int append_rows(int first_row, std::vector<Eigen::Triplet<double>>& triplets) const override;
  const std::vector<int>& row_offsets() const override { return offsets_; }
  void project(const Points& ax, Points& projection) const override;

 private:
  std::vector<std::vector<int>> loops_;
  std::vector<int> offsets_;
};

/// Congruent polygons: each loop is pulled to a rigid copy of its group's template (E_polygon
/// in its shape form). Rows: the loop's points minus their mean, as for planarity; projection:
/// the template (centred, one row per corner in the loop's order) turned by the rotation that
/// best aligns it to the rows (Kabsch, never a reflection), i.e. the nearest rigid copy. A
/// planar template keeps the faces planar in the same solve. Templates are set between solves.
class PolygonShapeConstraints : public ConstraintGroup {
 public:
  /// loops[c] (at least 3 points) follows templates[group_of_loop[c]] corner by corner.
  PolygonShapeConstraints(std::vector<std::vector<int>> loops, std::vector<int> group_of_loop,
                          std::vector<Points> templates);
  std::string name() const override { return "polygon-shape"; }
  int size() const override { return static_cast<int>(loops_.size()); }
  int append_rows(int first_row, std::vector<Eigen::Triplet<double>>& triplets) const override;
  const std::vector<int>& row_offsets() const override { return offsets_; }
  void project(const Points& ax, Points& projection) const override;
  /// Replaces the templates (same count and corner counts); the factorisation stays valid.
  void set_templates(std::vector<Points> templates);

 private:
  std::vector<std::vector<int>> loops_;
  std::vector<int> group_of_loop_;
  std::vector<Points> templates_;
  std::vector<int> offsets_;
};

/// The unit normal of the least-squares plane through the origin of centred points (the
/// direction of smallest variance): the planarity projection's normal.
Eigen::RowVector3d best_fit_normal(const Eigen::Ref<const Points>& centred);

/// The rotation R (no reflection) minimising |from R^T - to|^2 for centred corresponding rows
/// (Kabsch): from R^T is `from` turned onto `to`.
Eigen::Matrix3d best_rotation(const Points& from, const Points& to);

/// Point i is pulled to the closest point of a target set, given by a function from the
/// constraint's index c (so that the function may keep state per point, e.g. the surface near
/// it; calls for distinct c may run concurrently) and the point to its closest point. Each
/// constraint may use its own target set (an index into `closest`). One row per constraint:
/// x_i. E_surf.
class ClosenessConstraints : public ConstraintGroup {
 public:
  /// The closest point of a target set to p, for constraint c.
  using ClosestPoint = std::function<Eigen::RowVector3d(int c, const Eigen::RowVector3d& p)>;
  /// points[c] is pulled toward closest[target_set[c]] (the functions must be thread-safe).
  ClosenessConstraints(std::vector<int> points, std::vector<int> target_set,
                       std::vector<ClosestPoint> closest);
  std::string name() const override { return "surface"; }
  int size() const override { return static_cast<int>(points_.size()); }
  int append_rows(int first_row, std::vector<Eigen::Triplet<double>>& triplets) const override;
  const std::vector<int>& row_offsets() const override { return offsets_; }
  void project(const Points& ax, Points& projection) const override;
  /// Makes every constraint a bound instead (radius > 0): a point within `radius` of its target
  /// set is where it may be (its own projection); a point beyond is projected onto the sphere
  /// of that radius about its closest point, the nearest point of the set's offset by `radius`.
  /// 0 (the default) pulls every point onto its target set.
  void set_radius(double radius);
  /// Takes a point's closest point from `other` (a group over the same points and target
  /// sets) where other's last projection had the point at exactly the same place, instead
  /// of querying again: two groups that pull the same points (the surface and the distance
  /// bound) then query once per local step. Throws std::invalid_argument for another group.
  void reuse_queries_of(std::shared_ptr<const ClosenessConstraints> other);

 private:
  double radius_ = 0;
  std::vector<int> points_, target_set_;
  std::vector<ClosestPoint> closest_;
  std::vector<int> offsets_;
  mutable Points queried_, closest_points_;  // the last projection's points and answers
  std::shared_ptr<const ClosenessConstraints> reused_;
};

/// Point i is pulled to a fixed position (rows x_i, projections the positions): what keeps a
/// mesh near where it was while other constraints move it as little as they need.
class PositionConstraints : public ConstraintGroup {
 public:
  /// points[c] is pulled to row c of `positions` (as many rows as points).
  PositionConstraints(std::vector<int> points, Points positions);
  std::string name() const override { return "position"; }
  int size() const override { return static_cast<int>(points_.size()); }
  int append_rows(int first_row, std::vector<Eigen::Triplet<double>>& triplets) const override;
  const std::vector<int>& row_offsets() const override { return offsets_; }
  void project(const Points& ax, Points& projection) const override;
  /// Replaces the positions (same count); the factorisation stays valid.
  void set_positions(Points positions);

 private:
  std::vector<int> points_;
  Points positions_;
  std::vector<int> offsets_;
};

/// Uniform Laplacian smoothness: for each point i with neighbours N(i), the row
/// L_i = x_i - mean_{j in N(i)} x_j is penalised except for its component in a per-point
/// subspace of allowed directions: the projection is M_i L_i with M_i an orthogonal projector
/// (the nearest point of that subspace). M_i = 0 (no allowed directions) is the classic
/// fairing term; M_i = n n^T keeps the normal part of the Laplacian (the curvature) and
/// smooths only tangentially. E_smth.
class LaplacianConstraints : public ConstraintGroup {
 public:
  /// `allowed[c]` is the projector M of constraint c; an empty vector means M = 0 for all.
  LaplacianConstraints(std::vector<int> points, std::vector<std::vector<int>> neighbours,
                       std::vector<Eigen::Matrix3d> allowed = {});
  std::string name() const override { return "smoothness"; }
  int size() const override { return static_cast<int>(points_.size()); }
  int append_rows(int first_row, std::vector<Eigen::Triplet<double>>& triplets) const override;
  const std::vector<int>& row_offsets() const override { return offsets_; }
  void project(const Points& ax, Points& projection) const override;

 private:
  std::vector<int> points_;
  std::vector<std::vector<int>> neighbours_;
  std::vector<Eigen::Matrix3d> allowed_;
  std::vector<int> offsets_;
};

/// Dihedral angle of a hinge. A hinge has four points, each the mean of a set of input points:
/// the edge ends e0, e1 and one point on each wing, a (face i) and b (face j). Its angle
/// alpha in [0, 360) is the rotation about the axis t = e1 - e0 that takes the wing direction
/// u_a (a's offset from the axis, perpendicular to it) to u_b, measured clockwise about t
/// (alpha = 180 for a flat hinge; this is the base mesh's dihedral convention when face i
/// traverses the edge from e0 to e1 counter-clockwise about its normal). Rows: e0, e1, a, b.
/// Projection: the four points with the target angle nearest to the input, found from the
/// feasible start "turn both wings about the fixed axis" by repeated linearisation of the angle
/// (analytic gradient), then made exact by a last small turn of the wings; never farther than
/// the start. Not guaranteed to be the global nearest point for very large changes, so the
/// solver keeps the previous projection where that is nearer. E_dihed.
class HingeAngleConstraints : public ConstraintGroup {
 public:
  /// The points of one hinge.
  struct Hinge {
    /// The edge ends (point indices).
    ///@{
    int e0, e1;
    ///@}
    std::vector<int> wing_a;  ///< points averaged into a (e.g. face i's vertices)
    std::vector<int> wing_b;  ///< points averaged into b
  };
  /// target_deg[c] in (0, 360).
  HingeAngleConstraints(std::vector<Hinge> hinges, std::vector<double> target_deg);
  std::string name() const override { return "dihedral"; }
  int size() const override { return static_cast<int>(hinges_.size()); }
  int append_rows(int first_row, std::vector<Eigen::Triplet<double>>& triplets) const override;
  const std::vector<int>& row_offsets() const override { return offsets_; }
  void project(const Points& ax, Points& projection) const override;
  /// Replaces the target angles (same count); the solver's factorisation stays valid.
  void set_targets(std::vector<double> target_deg);

 private:
  std::vector<Hinge> hinges_;
  std::vector<dmath::SinCos> targets_;  ///< target angles as directions
  std::vector<int> offsets_;
};

/// Convex polygon corners: the corner p between p_prev and p_next turns (about the fixed
/// normal n of its face) by at least `min_turn_deg`, i.e. its interior angle is at most
/// 180 - min_turn_deg. Rows: the corner's edge vectors u = p - p_prev and v = p_next - p.
/// Projection: the rows themselves where the corner is convex enough; otherwise, keeping the
/// chord u + v and p's position along it and off the face's plane, p's offset from the chord
/// (in the plane, perpendicular to it) is raised to the smallest value with that turn. Meant to be
/// added only at corners that are about to turn reflex (everywhere else it would only damp the
/// motion).
class ConvexCornerConstraints : public ConstraintGroup {
 public:
  /// One corner p between prev and next.
  struct Corner {
    /// The point indices of p_prev, p and p_next.
    ///@{
    int prev, p, next;
    ///@}
    Eigen::RowVector3d normal;  ///< unit normal of the face (counter-clockwise side)
  };
  /// The constraints on `corners`, each turning by at least min_turn_deg.
  ConvexCornerConstraints(std::vector<Corner> corners, double min_turn_deg);
  std::string name() const override { return "convexity"; }
  int size() const override { return static_cast<int>(corners_.size()); }
  int append_rows(int first_row, std::vector<Eigen::Triplet<double>>& triplets) const override;
  const std::vector<int>& row_offsets() const override { return offsets_; }
  void project(const Points& ax, Points& projection) const override;

 private:
  std::vector<Corner> corners_;
  double tan_min_turn_;
  std::vector<int> offsets_;
};

/// The hinge angle (degrees, [0, 360)) of the four points e0, e1, a, b, as defined above.
double hinge_angle_deg(const Eigen::RowVector3d& e0, const Eigen::RowVector3d& e1,
                       const Eigen::RowVector3d& a, const Eigen::RowVector3d& b);

}  // namespace voussoir::solver
