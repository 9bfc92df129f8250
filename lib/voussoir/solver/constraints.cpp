#include "voussoir/solver/constraints.h"

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include <fmt/format.h>
#include <tbb/parallel_for.h>

#include "voussoir/geometry/detail/kabsch.h"
#include "voussoir/geometry/dmath.h"

namespace voussoir::solver {

namespace {

constexpr double kDeg = std::numbers::pi / 180;

std::vector<int> uniform_offsets(int count, int rows_each) {
  std::vector<int> offsets(count + 1);
  for (int c = 0; c <= count; ++c) offsets[c] = c * rows_each;
  return offsets;
}

void check_targets(const std::string& what, std::size_t expected,
                   const std::vector<double>& targets) {
  if (targets.size() != expected)
    throw std::invalid_argument(
        fmt::format("{}: {} targets for {} constraints", what, targets.size(), expected));
  for (double t : targets)
    if (!std::isfinite(t))
      throw std::invalid_argument(fmt::format("{}: a target is not finite", what));
}

// Runs body(c) for c in [0, count), in parallel when there is enough work.
template <class Body>
void for_each_constraint(int count, const Body& body) {
  if (count < 128) {
    for (int c = 0; c < count; ++c) body(c);
    return;
  }
  tbb::parallel_for(tbb::blocked_range<int>(0, count, 64), [&](const tbb::blocked_range<int>& r) {
    for (int c = r.begin(); c != r.end(); ++c) body(c);
  });
}

// Row offsets of loops of at least 3 points, one row per point.
std::vector<int> loop_offsets(const std::vector<std::vector<int>>& loops, const char* what) {
  std::vector<int> offsets(1, 0);
  for (const auto& loop : loops) {
    if (loop.size() < 3)
      throw std::invalid_argument(fmt::format("{}: a loop with fewer than 3 points", what));
    offsets.push_back(offsets.back() + static_cast<int>(loop.size()));
  }
  return offsets;
}

// Adds the row "mean of `points`" (coefficient `scale` each) to `row`.
void add_mean(int row, const std::vector<int>& points, double scale,
              std::vector<Eigen::Triplet<double>>& t) {
  for (int p : points) t.emplace_back(row, p, scale / static_cast<double>(points.size()));
}

// The rows "each point of each loop minus the loop's mean", from `first_row` on.
int append_centred_rows(const std::vector<std::vector<int>>& loops, const std::vector<int>& offsets,
                        int first_row, std::vector<Eigen::Triplet<double>>& t) {
  for (std::size_t c = 0; c < loops.size(); ++c) {
    const auto& loop = loops[c];
    for (std::size_t k = 0; k < loop.size(); ++k) {
      const int row = first_row + offsets[c] + static_cast<int>(k);
      t.emplace_back(row, loop[k], 1.0);
      add_mean(row, loop, -1.0, t);
    }
  }
  return offsets.back();
}

}  // namespace

// ---- distances ----------------------------------------------------------------------------

DistanceConstraints::DistanceConstraints(std::string name, std::vector<Pair> pairs,
                                         std::vector<double> targets)
    : name_(std::move(name)),
      pairs_(std::move(pairs)),
      offsets_(uniform_offsets(static_cast<int>(pairs_.size()), 1)) {
  set_targets(std::move(targets));
}

void DistanceConstraints::set_targets(std::vector<double> targets) {
  check_targets(name_, pairs_.size(), targets);
  for (double t : targets)
    if (t < 0) throw std::invalid_argument(fmt::format("{}: a negative target length", name_));
  targets_ = std::move(targets);
}

int DistanceConstraints::append_rows(int first_row, std::vector<Eigen::Triplet<double>>& t) const {
  for (int c = 0; c < size(); ++c) {
    t.emplace_back(first_row + c, pairs_[c].i, -1.0);
    t.emplace_back(first_row + c, pairs_[c].j, 1.0);
  }
  return size();
}

void DistanceConstraints::project(const Points& ax, Points& p) const {
  for (int c = 0; c < size(); ++c) {
    const double len = ax.row(c).norm();
    if (len > 0)
      p.row(c) = ax.row(c) * (targets_[c] / len);
    else
      p.row(c) = Eigen::RowVector3d(targets_[c], 0, 0);
  }
}

// ---- planarity ----------------------------------------------------------------------------

PlanarityConstraints::PlanarityConstraints(std::vector<std::vector<int>> loops)
    : loops_(std::move(loops)), offsets_(loop_offsets(loops_, "planarity")) {}

int PlanarityConstraints::append_rows(int first_row, std::vector<Eigen::Triplet<double>>& t) const {
  return append_centred_rows(loops_, offsets_, first_row, t);
}

Eigen::RowVector3d best_fit_normal(const Eigen::Ref<const Points>& centred) {
  const Eigen::Matrix3d cov = centred.transpose() * centred;
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(cov);
  return eig.eigenvectors().col(0).transpose();  // smallest variance
}

void PlanarityConstraints::project(const Points& ax, Points& p) const {
  for_each_constraint(size(), [&](int c) {
    const int r0 = offsets_[c], len = offsets_[c + 1] - offsets_[c];
    const auto rows = ax.middleRows(r0, len);  // centred points
    const Eigen::RowVector3d n = best_fit_normal(rows);
    p.middleRows(r0, len) = rows - (rows * n.transpose()) * n;
  });
}

// ---- polygon shape ------------------------------------------------------------------------

PolygonShapeConstraints::PolygonShapeConstraints(std::vector<std::vector<int>> loops,
                                                 std::vector<int> group_of_loop,
                                                 std::vector<Points> templates)
    : loops_(std::move(loops)),
      group_of_loop_(std::move(group_of_loop)),
      offsets_(loop_offsets(loops_, "polygon shape")) {
  if (group_of_loop_.size() != loops_.size())
    throw std::invalid_argument("polygon shape: one group per loop is required");
  set_templates(std::move(templates));
}

void PolygonShapeConstraints::set_templates(std::vector<Points> templates) {
  for (std::size_t c = 0; c < loops_.size(); ++c) {
    const int g = group_of_loop_[c];
    if (g < 0 || g >= static_cast<int>(templates.size()) ||
        templates[g].rows() != static_cast<int>(loops_[c].size()) || !templates[g].allFinite())
      throw std::invalid_argument(
          fmt::format("polygon shape: loop {} has no finite template of its size", c));
  }
  templates_ = std::move(templates);
}

int PolygonShapeConstraints::append_rows(int first_row,
                                         std::vector<Eigen::Triplet<double>>& t) const {
  return append_centred_rows(loops_, offsets_, first_row, t);
}

Eigen::Matrix3d best_rotation(const Points& from, const Points& to) {
  return detail::rotation_from_covariance(from.transpose() * to);
}

void PolygonShapeConstraints::project(const Points& ax, Points& p) const {
  for_each_constraint(size(), [&](int c) {
    const int r0 = offsets_[c], len = offsets_[c + 1] - offsets_[c];
    const Points rows = ax.middleRows(r0, len);
    const Points& tpl = templates_[group_of_loop_[c]];
    p.middleRows(r0, len) = tpl * best_rotation(tpl, rows).transpose();
  });
}

// ---- closeness ----------------------------------------------------------------------------

ClosenessConstraints::ClosenessConstraints(std::vector<int> points, std::vector<int> target_set,
                                           std::vector<ClosestPoint> closest)
    : points_(std::move(points)),
      target_set_(std::move(target_set)),
      closest_(std::move(closest)),
      offsets_(uniform_offsets(static_cast<int>(points_.size()), 1)) {
  if (target_set_.size() != points_.size())
    throw std::invalid_argument("closeness: one target set per point is required");
  for (int s : target_set_)
    if (s < 0 || s >= static_cast<int>(closest_.size()) || !closest_[s])
      throw std::invalid_argument("closeness: a target set index is out of range");
}

int ClosenessConstraints::append_rows(int first_row, std::vector<Eigen::Triplet<double>>& t) const {
  for (int c = 0; c < size(); ++c) t.emplace_back(first_row + c, points_[c], 1.0);
  return size();
}

void ClosenessConstraints::project(const Points& ax, Points& p) const {
  queried_ = ax;
  closest_points_.resize(ax.rows(), 3);
  const ClosenessConstraints* other =
      reused_ && reused_->queried_.rows() == ax.rows() ? reused_.get() : nullptr;
  for_each_constraint(size(), [&](int c) {
    const bool same = other && other->queried_.row(c) == ax.row(c);
    const Eigen::RowVector3d q = same ? Eigen::RowVector3d(other->closest_points_.row(c))
                                      : closest_[target_set_[c]](c, ax.row(c));
    closest_points_.row(c) = q;
    const double d = (ax.row(c) - q).norm();
    if (radius_ == 0)
      p.row(c) = q;
    else if (d <= radius_)
      p.row(c) = ax.row(c);
    else
      p.row(c) = q + (ax.row(c) - q) * (radius_ / d);
  });
}

void ClosenessConstraints::reuse_queries_of(std::shared_ptr<const ClosenessConstraints> other) {
  if (!other || other->points_ != points_ || other->target_set_ != target_set_)
    throw std::invalid_argument("closeness: queries can only be shared by the same points");
  reused_ = std::move(other);
}

void ClosenessConstraints::set_radius(double radius) {
  if (!(radius >= 0) || !std::isfinite(radius))
    throw std::invalid_argument("closeness: the radius must be finite and non-negative");
  radius_ = radius;
}

// ---- fixed positions ----------------------------------------------------------------------

PositionConstraints::PositionConstraints(std::vector<int> points, Points positions)
    : points_(std::move(points)),
      positions_(std::move(positions)),
      offsets_(uniform_offsets(static_cast<int>(points_.size()), 1)) {
  if (positions_.rows() != static_cast<int>(points_.size()))
    throw std::invalid_argument("position: one position per point is required");
}

int PositionConstraints::append_rows(int first_row, std::vector<Eigen::Triplet<double>>& t) const {
  for (int c = 0; c < size(); ++c) t.emplace_back(first_row + c, points_[c], 1.0);
  return size();
}

void PositionConstraints::project(const Points&, Points& p) const { p = positions_; }

void PositionConstraints::set_positions(Points positions) {
  if (positions.rows() != positions_.rows())
    throw std::invalid_argument("position: the number of positions changed");
  positions_ = std::move(positions);
}

// ---- Laplacian ----------------------------------------------------------------------------

LaplacianConstraints::LaplacianConstraints(std::vector<int> points,
                                           std::vector<std::vector<int>> neighbours,
                                           std::vector<Eigen::Matrix3d> allowed)
    : points_(std::move(points)),
      neighbours_(std::move(neighbours)),
      allowed_(std::move(allowed)),
      offsets_(uniform_offsets(static_cast<int>(points_.size()), 1)) {
  if (!allowed_.empty() && allowed_.size() != points_.size())
    throw std::invalid_argument("smoothness: one projector per point is required");
  for (const Eigen::Matrix3d& m : allowed_)
    if (!m.allFinite() || (m * m - m).norm() > 1e-9 || (m - m.transpose()).norm() > 1e-12)
      throw std::invalid_argument(
          "smoothness: an allowed-direction matrix is not an orthogonal projector");
  if (neighbours_.size() != points_.size())
    throw std::invalid_argument("smoothness: one neighbour list per point is required");
  for (const auto& n : neighbours_)
    if (n.empty()) throw std::invalid_argument("smoothness: a point without neighbours");
}

int LaplacianConstraints::append_rows(int first_row, std::vector<Eigen::Triplet<double>>& t) const {
  for (int c = 0; c < size(); ++c) {
    t.emplace_back(first_row + c, points_[c], 1.0);
    add_mean(first_row + c, neighbours_[c], -1.0, t);
  }
  return size();
}

void LaplacianConstraints::project(const Points& ax, Points& p) const {
  if (allowed_.empty()) {
    p.setZero(ax.rows(), 3);
    return;
  }
  for (int c = 0; c < size(); ++c) p.row(c) = ax.row(c) * allowed_[c];  // M symmetric
}

// ---- hinge angles -------------------------------------------------------------------------
//
// Angles are carried as directions (cosine, sine), so that projecting a hinge needs no
// elementary function: only its targets' directions, computed once in set_targets().

namespace {

// The hinge angle alpha as a direction, from the unit axis t and the wings' offsets from it:
// alpha = -phi, phi the angle from u_a to u_b counter-clockwise about t (0 for a zero offset,
// as atan2(0, 0)).
dmath::SinCos hinge_direction(const Eigen::RowVector3d& t, const Eigen::RowVector3d& ua,
                              const Eigen::RowVector3d& ub) {
  const double x = ua.dot(ub), y = -t.dot(ua.cross(ub)), r = dmath::hypot(x, y);
  return r > 0 ? dmath::SinCos{y / r, x / r} : dmath::SinCos{0, 1};
}

// The direction of a - b from the directions of a and b.
dmath::SinCos difference(const dmath::SinCos& a, const dmath::SinCos& b) {
  return {a.sin * b.cos - a.cos * b.sin, a.cos * b.cos + a.sin * b.sin};
}

}  // namespace

double hinge_angle_deg(const Eigen::RowVector3d& e0, const Eigen::RowVector3d& e1,
                       const Eigen::RowVector3d& a, const Eigen::RowVector3d& b) {
  const Eigen::RowVector3d t = (e1 - e0).normalized();
  const Eigen::RowVector3d da = a - e0, db = b - e0;
  const dmath::SinCos alpha = hinge_direction(t, da - da.dot(t) * t, db - db.dot(t) * t);
  double deg = dmath::atan2(alpha.sin, alpha.cos) / kDeg;
  if (deg < 0) deg += 360;
  if (deg >= 360) deg -= 360;
  return deg;
}

HingeAngleConstraints::HingeAngleConstraints(std::vector<Hinge> hinges,
                                             std::vector<double> target_deg)
    : hinges_(std::move(hinges)), offsets_(uniform_offsets(static_cast<int>(hinges_.size()), 4)) {
  for (const Hinge& h : hinges_)
    if (h.e0 == h.e1 || h.wing_a.empty() || h.wing_b.empty())
      throw std::invalid_argument(
          "dihedral: a hinge needs two distinct edge ends and two non-empty wings");
  set_targets(std::move(target_deg));
}

void HingeAngleConstraints::set_targets(std::vector<double> target_deg) {
  check_targets("dihedral", hinges_.size(), target_deg);
  for (double t : target_deg)
    if (!(t > 0 && t < 360))
      throw std::invalid_argument("dihedral: a target angle outside (0, 360) degrees");
  targets_.resize(target_deg.size());
  for (std::size_t c = 0; c < target_deg.size(); ++c)
    targets_[c] = dmath::sincos_deg(target_deg[c]);
}

int HingeAngleConstraints::append_rows(int first_row,
                                       std::vector<Eigen::Triplet<double>>& t) const {
  for (int c = 0; c < size(); ++c) {
    const int row = first_row + 4 * c;
    t.emplace_back(row, hinges_[c].e0, 1.0);
    t.emplace_back(row + 1, hinges_[c].e1, 1.0);
    add_mean(row + 2, hinges_[c].wing_a, 1.0, t);
    add_mean(row + 3, hinges_[c].wing_b, 1.0, t);
  }
  return 4 * size();
}

namespace {

// Hinge angle (as a direction) and its gradient with respect to the four points, as a 4 x 3
// block. With t the unit axis, u the wing offsets from the axis, r their lengths and s their
// fractional positions along the edge:
//   d alpha / d a = (t x u_a) / r_a^2,   d alpha / d b = -(t x u_b) / r_b^2,
//   d alpha / d e0 = -(1 - s_a) d/da - (1 - s_b) d/db,   d alpha / d e1 = -s_a d/da - s_b d/db
// (the gradient is invariant under translations and rotations of the whole hinge).
// Returns false for a degenerate hinge.
bool hinge_gradient(const Eigen::Matrix<double, 4, 3>& q, dmath::SinCos& alpha,
                    Eigen::Matrix<double, 4, 3>& grad) {
  const Eigen::RowVector3d e0 = q.row(0), e1 = q.row(1), a = q.row(2), b = q.row(3);
  const Eigen::RowVector3d axis = e1 - e0;
  const double len2 = axis.squaredNorm();
  if (!(len2 > 0)) return false;
  const Eigen::RowVector3d t = axis / std::sqrt(len2);
  const Eigen::RowVector3d da = a - e0, db = b - e0;
  const double sa = da.dot(axis) / len2, sb = db.dot(axis) / len2;
  const Eigen::RowVector3d ua = da - sa * axis, ub = db - sb * axis;
  const double ra2 = ua.squaredNorm(), rb2 = ub.squaredNorm();
  if (!(ra2 > 0) || !(rb2 > 0)) return false;
  const Eigen::RowVector3d ga = t.cross(ua) / ra2, gb = -t.cross(ub) / rb2;
  grad.row(2) = ga;
  grad.row(3) = gb;
  grad.row(0) = -(1 - sa) * ga - (1 - sb) * gb;
  grad.row(1) = -sa * ga - sb * gb;
  alpha = hinge_direction(t, ua, ub);
  return true;
}

// v turned about the unit axis t by the angle whose cosine and sine are c and s (Rodrigues).
Eigen::RowVector3d turned(const Eigen::RowVector3d& v, const Eigen::RowVector3d& t, double c,
                          double s) {
  return c * v + s * t.cross(v) + ((1 - c) * t.dot(v)) * t;
}

// Turns the wings of hinge x about its axis so that its angle becomes exactly `target`,
// splitting the turn delta = phi_a + phi_b so that the squared displacement
// 2 r_a^2 (1 - cos phi_a) + 2 r_b^2 (1 - cos phi_b) is least:
// phi_a = atan2(r_b^2 sin delta, r_a^2 + r_b^2 cos delta) (zero derivative; r_b^2 : r_a^2 for
// small delta). The cosines and sines of delta, phi_a and phi_b follow algebraically.
void turn_wings_to(Eigen::Matrix<double, 4, 3>& x, const dmath::SinCos& target) {
  const Eigen::RowVector3d e0 = x.row(0), t = (x.row(1) - x.row(0)).normalized();
  const Eigen::RowVector3d da = x.row(2) - e0, db = x.row(3) - e0;
  const Eigen::RowVector3d ua = da - da.dot(t) * t, ub = db - db.dot(t) * t;
  const double ra2 = ua.squaredNorm(), rb2 = ub.squaredNorm();
  const dmath::SinCos delta = difference(target, hinge_direction(t, ua, ub));
  // alpha grows when a turns counter-clockwise about t and b clockwise.
  const double ya = rb2 * delta.sin, xa = ra2 + rb2 * delta.cos, ra = dmath::hypot(xa, ya);
  const double ca = ra > 0 ? xa / ra : 1, sa = ra > 0 ? ya / ra : 0;  // phi_a = atan2(0, 0) = 0
  // phi_b = -(delta - phi_a).
  const double cb = delta.cos * ca + delta.sin * sa, sb = delta.cos * sa - delta.sin * ca;
  x.row(2) = e0 + turned(da, t, ca, sa);
  x.row(3) = e0 + turned(db, t, cb, sb);
}

// Whether hinge_gradient() succeeds at q (the same arithmetic, without the gradient).
bool hinge_is_regular(const Eigen::Matrix<double, 4, 3>& q) {
  const Eigen::RowVector3d e0 = q.row(0), axis = q.row(1) - e0;
  const double len2 = axis.squaredNorm();
  if (!(len2 > 0)) return false;
  const Eigen::RowVector3d da = q.row(2) - e0, db = q.row(3) - e0;
  const double sa = da.dot(axis) / len2, sb = db.dot(axis) / len2;
  return (da - sa * axis).squaredNorm() > 0 && (db - sb * axis).squaredNorm() > 0;
}

}  // namespace

void HingeAngleConstraints::project(const Points& ax, Points& p) const {
  for_each_constraint(size(), [&](int c) {
    const Eigen::Matrix<double, 4, 3> q = ax.middleRows(4 * c, 4);
    Eigen::Matrix<double, 4, 3> grad;
    dmath::SinCos alpha;
    if (!hinge_is_regular(q)) {  // degenerate hinge: nothing sensible to do
      p.middleRows(4 * c, 4) = q;
      return;
    }
    // A feasible start: the wings turned about the fixed axis.
    Eigen::Matrix<double, 4, 3> start = q;
    turn_wings_to(start, targets_[c]);
    // Toward the nearest feasible point by repeated linearisation: each step projects q onto
    // the tangent plane of {alpha = target} at the current estimate (converges linearly, fast
    // for the small changes the solver asks for). Then an exact final turn of the wings. The
    // residual g = alpha - target is taken as 2 tan(g / 2) = 2 sin g / (1 + cos g): g to third
    // order, zero only at g = 0, and free of elementary functions.
    Eigen::Matrix<double, 4, 3> x = start;
    for (int step = 0; step < 16; ++step) {
      if (!hinge_gradient(x, alpha, grad)) break;
      const dmath::SinCos g = difference(alpha, targets_[c]);
      if (!(1 + g.cos > 0)) break;  // half a turn from the target: no useful linearisation
      const double residual = 2 * g.sin / (1 + g.cos);
      const double lambda =
          (residual + (grad.array() * (q - x).array()).sum()) / grad.squaredNorm();
      const Eigen::Matrix<double, 4, 3> next = q - lambda * grad;
      const double moved = (next - x).norm();
      x = next;
      if (moved <= 1e-12 * (q.norm() + 1)) break;
    }
    if (hinge_gradient(x, alpha, grad)) turn_wings_to(x, targets_[c]);
    const bool ok = x.allFinite() && (x - q).squaredNorm() <= (start - q).squaredNorm();
    p.middleRows(4 * c, 4) = ok ? x : start;
  });
}

// ---- convex corners ------------------------------------------------------------------------

ConvexCornerConstraints::ConvexCornerConstraints(std::vector<Corner> corners, double min_turn_deg)
    : corners_(std::move(corners)),
      tan_min_turn_(dmath::tan(min_turn_deg * kDeg)),
      offsets_(uniform_offsets(static_cast<int>(corners_.size()), 2)) {
  if (!(min_turn_deg > 0 && min_turn_deg < 90))
    throw std::invalid_argument("convexity: the turn must be in (0, 90) degrees");
  for (const Corner& c : corners_)
    if (std::abs(c.normal.norm() - 1) > 1e-9)
      throw std::invalid_argument("convexity: normals must be unit vectors");
}

int ConvexCornerConstraints::append_rows(int first_row,
                                         std::vector<Eigen::Triplet<double>>& t) const {
  for (int c = 0; c < size(); ++c) {
    const int row = first_row + 2 * c;
    t.emplace_back(row, corners_[c].p, 1.0);
    t.emplace_back(row, corners_[c].prev, -1.0);
    t.emplace_back(row + 1, corners_[c].next, 1.0);
    t.emplace_back(row + 1, corners_[c].p, -1.0);
  }
  return 2 * size();
}

void ConvexCornerConstraints::project(const Points& ax, Points& p) const {
  for (int c = 0; c < size(); ++c) {
    const Eigen::RowVector3d u = ax.row(2 * c), v = ax.row(2 * c + 1), n = corners_[c].normal;
    p.row(2 * c) = u;
    p.row(2 * c + 1) = v;
    Eigen::RowVector3d chord = u + v;
    chord -= chord.dot(n) * n;  // in the face's plane
    const double len = chord.norm();
    if (!(len > 0)) continue;
    const Eigen::RowVector3d along = chord / len, side = along.cross(n);  // convex: offset > 0
    const double a = std::clamp(u.dot(along), 0.05 * len, 0.95 * len), b = len - a, h = u.dot(side),
                 z = u.dot(n);
    // The turn atan(h / a) + atan(h / b) grows with the offset h >= 0 and has
    // tan(turn) = h len / (a b - h^2), so it equals min_turn at the positive root h* of
    // tan(min_turn) h^2 + len h - tan(min_turn) a b = 0 (h* < len, where the turn exceeds 90°).
    const double k = tan_min_turn_ * a * b;
    const double offset = 2 * k / (len + std::sqrt(len * len + 4 * tan_min_turn_ * k));
    if (h >= offset) continue;
    const Eigen::RowVector3d chord_full = u + v;
    const Eigen::RowVector3d u_new = a * along + offset * side + z * n;
    p.row(2 * c) = u_new;
    p.row(2 * c + 1) = chord_full - u_new;
  }
}

}  // namespace voussoir::solver
