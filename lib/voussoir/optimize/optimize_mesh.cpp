#include "voussoir/optimize/optimize_mesh.h"

#include <Eigen/Geometry>
#include <chrono>
#include <cmath>
#include <limits>
#include <memory>
#include <numbers>
#include <stdexcept>

#include <fmt/format.h>

#include "voussoir/geometry/dmath.h"
#include "voussoir/mesh/base_mesh.h"
#include "voussoir/mesh/polygon.h"
#include "voussoir/optimize/surface_projector.h"
#include "voussoir/solver/constraints.h"
#include "voussoir/solver/local_global.h"

namespace voussoir {

namespace {

using solver::Points;

Points to_points(const std::vector<Vec3>& v) {
  Points x(static_cast<int>(v.size()), 3);
  for (std::size_t i = 0; i < v.size(); ++i) x.row(static_cast<int>(i)) << v[i].x, v[i].y, v[i].z;
  return x;
}

std::vector<Vec3> to_vertices(const Points& x) {
  std::vector<Vec3> v(x.rows());
  for (int i = 0; i < x.rows(); ++i) v[i] = {x(i, 0), x(i, 1), x(i, 2)};
  return v;
}

Vec3 to_vec(const Eigen::RowVector3d& r) { return {r[0], r[1], r[2]}; }
Eigen::RowVector3d to_row(Vec3 v) { return {v.x, v.y, v.z}; }

/// The fixed parts of the problem: topology, boundary, neighbours, projectors.
struct Problem {
  BaseMesh base;  // the input, reoriented (faces as the solver and the clustering see them)
  std::vector<bool> on_boundary;
  std::vector<std::vector<int>> neighbours;  // smoothing neighbours (boundary: along the boundary)
  std::vector<int> interior_edges;
  std::unique_ptr<SurfaceProjector> surface, boundary;
  double length_scale = 1;  // bounding-box diagonal of the surface
};

Problem make_problem(const PolyMesh& base, const PolyMesh& surface) {
  Problem pb;
  pb.base = analyze_base_mesh(base);
  const int n = static_cast<int>(base.vertices.size());
  pb.on_boundary.assign(n, false);
  std::vector<std::vector<int>> all(n), along_boundary(n);
  for (int e = 0; e < static_cast<int>(pb.base.topology.edges.size()); ++e) {
    const MeshEdge& edge = pb.base.topology.edges[e];
    all[edge.v[0]].push_back(edge.v[1]);
    all[edge.v[1]].push_back(edge.v[0]);
    if (edge.is_boundary()) {
      pb.on_boundary[edge.v[0]] = pb.on_boundary[edge.v[1]] = true;
      along_boundary[edge.v[0]].push_back(edge.v[1]);
      along_boundary[edge.v[1]].push_back(edge.v[0]);
    } else {
      pb.interior_edges.push_back(e);
    }
  }
  pb.neighbours.resize(n);
  for (int v = 0; v < n; ++v) {
    if (all[v].empty())
      throw std::invalid_argument(fmt::format("vertex {} belongs to no face", v + 1));
    pb.neighbours[v] = pb.on_boundary[v] ? along_boundary[v] : all[v];
  }
  pb.surface = std::make_unique<SurfaceProjector>(surface);
  if (surface.vertices.empty()) throw std::out_of_range("the surface has no vertices");
  const auto [lo, hi] = bounding_box(surface.vertices);
  pb.length_scale = norm(hi - lo);
  if (!(pb.length_scale > 0)) throw std::invalid_argument("the surface has zero extent");
  bool any_boundary = false;
  for (bool b : pb.on_boundary) any_boundary = any_boundary || b;
  if (any_boundary) pb.boundary = std::make_unique<SurfaceProjector>(base);
  return pb;
}

// 1 / target^2: the residual of a length constraint measured as a strain.
std::vector<double> strain_weights(const std::vector<double>& targets, double fallback) {
  std::vector<double> w(targets.size());
  for (std::size_t i = 0; i < targets.size(); ++i) {
    const double length = targets[i] > 0 ? targets[i] : fallback;
    w[i] = 1 / (length * length);
  }
  return w;
}

// Weight that makes a hinge's residual its angle error in radians: turning the wings by phi_a,
// phi_b (phi_a + phi_b = delta, split optimally) moves them by r_a^2 r_b^2 / (r_a^2 + r_b^2)
// delta^2 to first order.
double hinge_weight(const PolyMesh& mesh, const solver::HingeAngleConstraints::Hinge& h) {
  auto mean = [&](const std::vector<int>& pts) {
    Vec3 c;
    for (int v : pts) c += mesh.vertices[v];
    return c / static_cast<double>(pts.size());
  };
  const Vec3 e0 = mesh.vertices[h.e0], t = normalized(mesh.vertices[h.e1] - e0);
  auto radius2 = [&](Vec3 q) {
    const Vec3 d = q - e0;
    const Vec3 u = d - dot(d, t) * t;
    return dot(u, u);
  };
  const double ra2 = radius2(mean(h.wing_a)), rb2 = radius2(mean(h.wing_b));
  return (ra2 + rb2) / (ra2 * rb2);
}

// Allowed directions of each vertex's Laplacian: its normal inside (curvature is kept, only
// the tangential irregularity is smoothed), the plane across the boundary on the boundary (the
// spacing along the boundary is smoothed).
std::vector<Eigen::Matrix3d> smoothing_projectors(const Problem& pb) {
  const PolyMesh& m = pb.base.mesh;
  const int n = static_cast<int>(m.vertices.size());
  std::vector<Vec3> normal(n);
  for (const auto& face : m.faces) {
    const Vec3 area = vector_area2(face_points(m, face));
    for (int v : face) normal[v] += area;
  }
  std::vector<Eigen::Matrix3d> out(n, Eigen::Matrix3d::Zero());
  for (int v = 0; v < n; ++v) {
    if (pb.on_boundary[v]) {
      if (pb.neighbours[v].size() != 2) continue;
      const Vec3 d = m.vertices[pb.neighbours[v][1]] - m.vertices[pb.neighbours[v][0]];
      if (!(norm(d) > 0)) continue;
      const Eigen::Vector3d tau(d.x / norm(d), d.y / norm(d), d.z / norm(d));
      out[v] = Eigen::Matrix3d::Identity() - tau * tau.transpose();
    } else if (norm(normal[v]) > 0) {
      const Vec3 u = normalized(normal[v]);
      const Eigen::Vector3d e(u.x, u.y, u.z);
      out[v] = e * e.transpose();
    }
  }
  return out;
}

// Turn of corner k of `face` at positions x, about the unit normal n (degrees; positive for a
// convex corner of a counter-clockwise face, negative for a reflex one).
double corner_turn(const Points& x, const std::vector<int>& face, std::size_t k, Vec3 n) {
  const std::size_t L = face.size();
  const Eigen::RowVector3d normal(n.x, n.y, n.z);
  const Eigen::RowVector3d u = x.row(face[k]) - x.row(face[(k + L - 1) % L]);
  const Eigen::RowVector3d v = x.row(face[(k + 1) % L]) - x.row(face[k]);
  return dmath::atan2(u.cross(v).dot(normal), u.dot(v)) * 180 / std::numbers::pi;
}

PolyMesh with_positions(const PolyMesh& faces_from, const Points& x) {
  PolyMesh m;
  m.vertices = to_vertices(x);
  m.faces = faces_from.faces;
  return m;
}

Partition1D cluster_edge_lengths(const BaseMesh& b, int k) { return kmeans1d(b.edge_length, k); }

std::vector<double> interior_dihedrals(const BaseMesh& b, const std::vector<int>& interior_edges) {
  std::vector<double> out;
  out.reserve(interior_edges.size());
  for (int e : interior_edges) out.push_back(b.dihedral_deg[e]);
  return out;
}

// Fan diagonals of every face in its cluster's correspondence. Diagonals of the same cluster
// and the same slot (the m-th diagonal from the corresponding vertex) form one group.
struct DiagonalTemplates {
  std::vector<solver::DistanceConstraints::Pair> pairs;
  std::vector<int> group_of_pair;
  int group_count = 0;
};

DiagonalTemplates diagonal_templates(const BaseMesh& b, const PolygonClusters& pc) {
  DiagonalTemplates d;
  std::vector<int> first_group(pc.count, -1);  // group of each cluster's slot 0
  for (int f = 0; f < static_cast<int>(b.mesh.faces.size()); ++f) {
    const auto& face = b.mesh.faces[f];
    const int L = static_cast<int>(face.size());
    const int k = pc.cluster[f], s = pc.shift[f];
    if (L <= 3) continue;
    if (first_group[k] < 0) first_group[k] = d.group_count, d.group_count += L - 3;
    for (int m = 0; m + 3 < L; ++m) {
      d.pairs.push_back({face[s], face[(s + m + 2) % L]});
      d.group_of_pair.push_back(first_group[k] + m);
    }
  }
  return d;
}

// Template targets: for every pair, the mean length of its group at positions x.
std::vector<double> diagonal_targets(const DiagonalTemplates& d, const Points& x) {
  std::vector<double> sum(d.group_count, 0), count(d.group_count, 0);
  for (std::size_t p = 0; p < d.pairs.size(); ++p) {
    sum[d.group_of_pair[p]] += (x.row(d.pairs[p].j) - x.row(d.pairs[p].i)).norm();
    count[d.group_of_pair[p]] += 1;
  }
  std::vector<double> targets(d.pairs.size());
  for (std::size_t p = 0; p < d.pairs.size(); ++p)
    targets[p] = sum[d.group_of_pair[p]] / count[d.group_of_pair[p]];
  return targets;
}

// The polygons of E2's groups in their groups' correspondence (loop k = the face's vertex
// shift + k), for the shape form of E_polygon.
struct ShapeGroups {
  std::vector<std::vector<int>> loops;
  std::vector<int> group_of_loop;
  int group_count = 0;
};

ShapeGroups shape_groups(const BaseMesh& b, const PolygonClusters& pc) {
  ShapeGroups g;
  g.group_count = pc.count;
  for (int f = 0; f < static_cast<int>(b.mesh.faces.size()); ++f) {
    const auto& face = b.mesh.faces[f];
    const int L = static_cast<int>(face.size());
    std::vector<int> loop(L);
    for (int k = 0; k < L; ++k) loop[k] = face[(pc.shift[f] + k) % L];
    g.loops.push_back(std::move(loop));
    g.group_of_loop.push_back(pc.cluster[f]);
  }
  return g;
}

// A loop's points at x, minus their mean.
Points centred_loop(const Points& x, const std::vector<int>& loop) {
  Points p(static_cast<int>(loop.size()), 3);
  for (std::size_t k = 0; k < loop.size(); ++k) p.row(static_cast<int>(k)) = x.row(loop[k]);
  p.rowwise() -= p.colwise().mean();
  return p;
}

// The points projected onto their least-squares plane through the origin (centred input).
Points flattened(const Points& p) {
  const Eigen::RowVector3d n = solver::best_fit_normal(p);
  return p - (p * n.transpose()) * n;
}

// Each group's template at x: the members aligned (rotation only, the centring takes the
// translation) onto the previous template, or onto the first member the first time,
// averaged, centred and flattened. One Procrustes step per call; called once per round.
std::vector<Points> shape_templates(const ShapeGroups& g, const Points& x,
                                    const std::vector<Points>& previous) {
  std::vector<Points> sum(g.group_count);
  std::vector<int> count(g.group_count, 0);
  for (std::size_t c = 0; c < g.loops.size(); ++c) {
    const int k = g.group_of_loop[c];
    const Points member = centred_loop(x, g.loops[c]);
    const Points& ref = previous.empty() ? (count[k] == 0 ? member : sum[k]) : previous[k];
    // member R^T ~ ref frame: R turns the member onto the reference.
    const Points aligned = member * solver::best_rotation(member, ref).transpose();
    if (count[k] == 0)
      sum[k] = aligned;
    else
      sum[k] += aligned;
    ++count[k];
  }
  for (int k = 0; k < g.group_count; ++k) {
    sum[k] /= static_cast<double>(count[k]);
    sum[k].rowwise() -= sum[k].colwise().mean();
    sum[k] = flattened(sum[k]);
  }
  return sum;
}

MeshQuality measure(const Problem& pb, const PolyMesh& mesh, int ke, int kd,
                    const PolygonClusterOptions& popt, Partition1D* edges_out = nullptr,
                    Partition1D* dihedrals_out = nullptr, PolygonClusters* polygons_out = nullptr) {
  MeshQuality q;
  const BaseMesh b = analyze_base_mesh(mesh);
  q.fidelity = measure_fidelity(mesh, *pb.surface, pb.boundary.get());
  q.mean_edge_length = b.mean_edge_length;
  q.worst_planarity = b.planarity[b.least_planar_face];
  const Partition1D edges = cluster_edge_lengths(b, ke);
  q.terms.edge = edges.energy;
  const std::vector<double> dihedrals = interior_dihedrals(b, pb.interior_edges);
  Partition1D dpart;
  if (!dihedrals.empty()) {
    dpart = kmeans1d(dihedrals, kd);
    q.terms.dihedral = dpart.energy;
  }
  for (const auto& face : b.mesh.faces) {
    const std::vector<Vec3> loop = face_points(b.mesh, face);
    const FittedPlane plane = best_fit_plane(loop);
    for (Vec3 p : loop) {
      const double off_plane = dot(p - plane.point, plane.normal);
      q.terms.planarity += off_plane * off_plane;
    }
  }
  for (int v = 0; v < static_cast<int>(mesh.vertices.size()); ++v) {
    const Vec3 p = mesh.vertices[v];
    const double to_surface = norm(p - pb.surface->closest_point(p));
    q.worst_surface_distance = std::max(q.worst_surface_distance, to_surface);
    // E_surf uses the solver's targets: the boundary polyline for boundary vertices.
    double to_target = to_surface;
    if (pb.on_boundary[v]) {
      to_target = norm(p - pb.boundary->closest_boundary_point(p));
      q.worst_boundary_distance = std::max(q.worst_boundary_distance, to_target);
    }
    q.terms.surface += to_target * to_target;
    Vec3 mean;
    for (int u : pb.neighbours[v]) mean += mesh.vertices[u];
    const Vec3 laplacian = p - mean / static_cast<double>(pb.neighbours[v].size());
    q.terms.smoothness += dot(laplacian, laplacian);
  }
  PolygonClusters pc = cluster_polygons(b, edges, popt);
  q.polygon_clusters = pc.count;
  PolygonClusterOptions by_ids;
  by_ids.tolerance = std::numeric_limits<double>::infinity();
  q.edge_id_groups = cluster_polygons(b, edges, by_ids).count;
  const DiagonalTemplates d = diagonal_templates(b, pc);
  const Points x = to_points(b.mesh.vertices);
  const std::vector<double> templates = diagonal_targets(d, x);
  for (std::size_t p = 0; p < d.pairs.size(); ++p) {
    const double len = (x.row(d.pairs[p].j) - x.row(d.pairs[p].i)).norm();
    q.terms.polygon += (len - templates[p]) * (len - templates[p]);
  }
  if (edges_out) *edges_out = edges;
  if (dihedrals_out) *dihedrals_out = dpart;
  if (polygons_out) *polygons_out = std::move(pc);
  return q;
}

// Largest change of a cluster centroid between two partitions with the same number of clusters
// (infinity if the numbers differ).
double centroid_shift(const Partition1D& a, const Partition1D& b) {
  if (a.centroid.size() != b.centroid.size()) return std::numeric_limits<double>::infinity();
  double shift = 0;
  for (std::size_t k = 0; k < a.centroid.size(); ++k)
    shift = std::max(shift, std::abs(a.centroid[k] - b.centroid[k]));
  return shift;
}

int label_changes(const std::vector<int>& a, const std::vector<int>& b) {
  int changes = 0;
  for (std::size_t i = 0; i < a.size(); ++i) changes += a[i] != b[i];
  return changes;
}

void check_options(const MeshOptimizationOptions& o) {
  if (o.edge_clusters < 1 || o.dihedral_clusters < 1)
    throw std::invalid_argument("K_E and K_D must be at least 1");
  const MeshEnergyWeights& w = o.weights;
  for (double v : {w.edge, w.dihedral, w.planarity, w.surface, w.smoothness, w.polygon})
    if (!(v >= 0) || !std::isfinite(v))
      throw std::invalid_argument("energy weights must be finite and non-negative");
  if (!(w.surface > 0))
    throw std::invalid_argument(
        "the surface weight (λ4) must be positive: it is what keeps every vertex determined");
  if (!(o.relative_tolerance >= 0) || !(o.round_relative_tolerance >= 0))
    throw std::invalid_argument("the relative tolerance must be non-negative");
  if (o.max_iterations < 1 || o.round_max_iterations < 1 || o.max_rounds < 1)
    throw std::invalid_argument("iteration and round limits must be at least 1");
  if (!(o.max_surface_distance > 0))
    throw std::invalid_argument("the surface distance bound must be positive (or infinite)");
  if (!(o.time_budget_seconds > 0))
    throw std::invalid_argument("the time budget must be positive (or infinite)");
  if (!(o.planarize_factor >= 1))
    throw std::invalid_argument("the planarize factor must be at least 1");
}

/// Whether `stage` is one of the re-clustering stages (E1, E2), rather than a planarizing one.
bool clustering_stage(const std::string& stage) { return stage == "E1" || stage == "E2"; }

/// The solves hold the vertices within these fractions of the distance bound: E1 and E2 within
/// the first, which leaves room for what planarizing moves them, the planarizing solves within
/// the second, so that the small excess a penalty leaves (and the change of the mean edge
/// length) stays inside the bound.
constexpr double kClusterBand = 0.8, kPlanarizeBand = 0.9;
/// The distance bound's weight on a vertex that has not gone beyond its radius: small, so that
/// the bound does not hold back vertices well inside it (its projection is the vertex itself,
/// which a weight would turn into an anchor). A vertex found beyond gets 1, then ten times
/// more after every solve that leaves it beyond, up to kMaxBandWeight.
constexpr double kIdleWeight = 1e-6, kMaxBandWeight = 1e3;
/// Planarizing solves at most (each raises the bound's weights where it is not kept, and adds
/// convexity constraints where a corner turns).
constexpr int kPlanarizeRounds = 6;
/// The planarizing solve's factor on the planarity weight at most, and the fraction of
/// max_planarity it aims at.
constexpr double kMaxPlanarizeFactor = 1e4, kPlanarityMargin = 0.8;
/// The weight holding the vertices where a fallback's planarizing starts, over the planarity
/// weight.
constexpr double kAnchorWeight = 1;
/// The convexity constraints' weight over the planarity weight, at least, and over the
/// planarizing factor's.
constexpr double kConvexityFactor = 1e4;
/// Iterations between two progress reports of a solve.
constexpr int kProgressEvery = 5;
/// How far (in mean edge lengths) a vertex moves before the triangles near it are gathered
/// again (TrackedClosestPoints; the answers do not depend on it, only the time).
constexpr double kTrackingSkin = 0.1;
/// Bisection steps of the fallback to a valid mesh (after the one from the input itself).
constexpr int kFallbackSteps = 5;

/// The constraint groups of §5.1's energy on one base mesh, and the solver that minimises it.
struct EnergyGroups {
  std::shared_ptr<solver::DistanceConstraints> edge;
  std::vector<solver::HingeAngleConstraints::Hinge> hinges;
  std::shared_ptr<solver::HingeAngleConstraints> dihedral;  ///< null without interior edges
  int planarity_index = -1;  ///< -1 without polygons beyond triangles
  std::shared_ptr<solver::ClosenessConstraints> closeness;
  /// The distance bound: every vertex within a radius of its target (null when it is off).
  std::shared_ptr<solver::ClosenessConstraints> band;
  int band_index = -1;
  /// Per vertex, the bound's weight: idle until it goes beyond the radius.
  std::vector<double> band_weights;
  /// The groups that make the mesh's parts alike (edge, dihedral, E2), with their weights:
  /// what a fallback to a mesh nearer the surface turns off.
  std::vector<std::pair<int, double>> clustering;
  /// Where a fallback's planarizing solves hold the vertices (added by the first).
  std::shared_ptr<solver::PositionConstraints> anchor;
};

/// One run of optimize_mesh(): the problem, the solver, the positions and the clusters, with
/// one member function per phase (groups, E1 / E2 rounds, convexity guard, planarize).
class MeshOptimizer {
 public:
  MeshOptimizer(const PolyMesh& base, const PolyMesh& surface,
                const MeshOptimizationOptions& options, Progress* progress)
      : options_(options),
        progress_(progress),
        pb_(make_problem(base, surface)),
        b0_(pb_.base),
        solver_(static_cast<int>(base.vertices.size())),
        x_(to_points(b0_.mesh.vertices)) {
    const double edge2 = b0_.mean_edge_length * b0_.mean_edge_length;
    planarity_weight_ = options.weights.planarity / edge2;
    band_weight_ = options.bound_weight / edge2;
  }

  MeshOptimizationResult run(const PolyMesh& base) {
    const auto t0 = std::chrono::steady_clock::now();
    start_ = t0;
    const int ke = options_.edge_clusters, kd = options_.dihedral_clusters;
    result_.before = measure(pb_, b0_.mesh, ke, kd, options_.polygons);
    add_groups();
    recluster();
    init_corner_minima();
    stage("E1", [] {});
    if (options_.polygon_stage && !out_of_time()) polygon_stage();
    if (options_.planarize_factor > 1) planarize();
    if (!valid() && !out_of_time()) fall_back();
    result_.surface_bound_met = beyond_bound_count() == 0;
    result_.planarity_met = worst_planarity() <= options_.max_planarity;
    result_.folded_corners = folded_corners();
    result_.mesh = with_positions(base, x_);
    result_.after = measure(pb_, with_positions(b0_.mesh, x_), ke, kd, options_.polygons,
                            &result_.edges, &result_.dihedrals, &result_.polygons);
    result_.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return std::move(result_);
  }

 private:
  /// The closest-point functions of the closeness group: the surface, and for boundary
  /// vertices the surface's boundary (the surface itself when it has none).
  /// Both groups (closeness and the bound) share one tracker per target set: each vertex
  /// keeps the triangles near it while it moves less than kTrackingSkin mean edge lengths.
  std::vector<solver::ClosenessConstraints::ClosestPoint> closest_points() {
    const int n = static_cast<int>(b0_.mesh.vertices.size());
    const double skin = kTrackingSkin * b0_.mean_edge_length;
    if (!surface_track_)
      surface_track_ = std::make_shared<TrackedClosestPoints>(*pb_.surface, false, n, skin);
    if (pb_.boundary && !boundary_track_)
      boundary_track_ = std::make_shared<TrackedClosestPoints>(*pb_.boundary, true, n, skin);
    std::vector<solver::ClosenessConstraints::ClosestPoint> closest(2);
    closest[0] = [track = surface_track_](int c, const Eigen::RowVector3d& p) {
      return to_row(track->closest_point(c, to_vec(p)));
    };
    if (boundary_track_)
      closest[1] = [track = boundary_track_](int c, const Eigen::RowVector3d& p) {
        return to_row(track->closest_point(c, to_vec(p)));
      };
    else
      closest[1] = closest[0];
    return closest;
  }

  /// The groups of the energy, each weighted so that it is dimensionless: edge and diagonal
  /// lengths as strains (residual / target length), dihedral angles in radians (hinge residual
  /// / wing radius), planarity in units of the mean edge length (a local property of each
  /// face), distances to the surface (and the boundary) and the smoothness term in units of
  /// the surface's bounding-box diagonal (global shape). Targets are set before each solve.
  void add_groups() {
    const auto& edges = b0_.topology.edges;
    const int n = static_cast<int>(b0_.mesh.vertices.size());
    std::vector<solver::DistanceConstraints::Pair> edge_pairs;
    for (const MeshEdge& e : edges) edge_pairs.push_back({e.v[0], e.v[1]});
    groups_.edge =
        std::make_shared<solver::DistanceConstraints>("edge", edge_pairs, b0_.edge_length);
    for (int e : pb_.interior_edges) {
      const MeshEdge& edge = edges[e];
      groups_.hinges.push_back(
          {edge.v[0], edge.v[1], b0_.mesh.faces[edge.face[0]], b0_.mesh.faces[edge.face[1]]});
    }
    if (!groups_.hinges.empty())
      groups_.dihedral = std::make_shared<solver::HingeAngleConstraints>(
          groups_.hinges, interior_dihedrals(b0_, pb_.interior_edges));
    std::vector<std::vector<int>> planar_loops;
    for (const auto& face : b0_.mesh.faces)
      if (face.size() > 3) planar_loops.push_back(face);
    std::vector<int> all_points(n), target_set(n);
    for (int v = 0; v < n; ++v) all_points[v] = v, target_set[v] = pb_.on_boundary[v] ? 1 : 0;

    const MeshEnergyWeights& w = options_.weights;
    const double scale2 = pb_.length_scale * pb_.length_scale;
    groups_.clustering.emplace_back(solver_.add_group(groups_.edge, w.edge), w.edge);
    if (groups_.dihedral) {
      std::vector<double> hinge_weights;
      for (const auto& h : groups_.hinges) hinge_weights.push_back(hinge_weight(b0_.mesh, h));
      groups_.dihedral->set_weights(std::move(hinge_weights));
      groups_.clustering.emplace_back(solver_.add_group(groups_.dihedral, w.dihedral), w.dihedral);
    }
    if (!planar_loops.empty())
      groups_.planarity_index = solver_.add_group(
          std::make_shared<solver::PlanarityConstraints>(planar_loops), planarity_weight_);
    groups_.closeness =
        std::make_shared<solver::ClosenessConstraints>(all_points, target_set, closest_points());
    solver_.add_group(groups_.closeness, w.surface / scale2);
    if (std::isfinite(options_.max_surface_distance)) {
      groups_.band =
          std::make_shared<solver::ClosenessConstraints>(all_points, target_set, closest_points());
      groups_.band_weights.assign(n, kIdleWeight);
      groups_.band->set_weights(groups_.band_weights);
      groups_.band->reuse_queries_of(groups_.closeness);
      groups_.band_index = solver_.add_group(groups_.band, band_weight_);
    }
    solver_.add_group(std::make_shared<solver::LaplacianConstraints>(
                          all_points, pb_.neighbours,
                          options_.tangential_smoothing ? smoothing_projectors(pb_)
                                                        : std::vector<Eigen::Matrix3d>{}),
                      w.smoothness / scale2);
  }

  /// Optimal 1-D clusters of the current edge lengths and dihedral angles.
  void recluster() {
    const BaseMesh b = analyze_base_mesh(with_positions(b0_.mesh, x_));
    edge_part_ = cluster_edge_lengths(b, options_.edge_clusters);
    if (groups_.dihedral)
      dihedral_part_ =
          kmeans1d(interior_dihedrals(b, pb_.interior_edges), options_.dihedral_clusters);
  }

  /// Edge and dihedral targets: the centroids of the current clusters.
  void set_cluster_targets() {
    const auto& edges = b0_.topology.edges;
    std::vector<double> lengths(edges.size());
    for (std::size_t e = 0; e < edges.size(); ++e)
      lengths[e] = edge_part_.centroid[edge_part_.label[e]];
    groups_.edge->set_weights(strain_weights(lengths, b0_.mean_edge_length));
    groups_.edge->set_targets(std::move(lengths));
    if (groups_.dihedral) {
      std::vector<double> angles(pb_.interior_edges.size());
      for (std::size_t i = 0; i < angles.size(); ++i)
        angles[i] = dihedral_part_.centroid[dihedral_part_.label[i]];
      groups_.dihedral->set_targets(std::move(angles));
    }
  }

  /// One solve to convergence (or the iteration limit), recorded.
  MeshSolveRecord solve(const std::string& stage, int round,
                        const std::function<void()>& before_solve) {
    before_solve();
    if (groups_.band) groups_.band->set_radius(band_radius(stage));
    MeshSolveRecord rec;
    rec.stage = stage;
    rec.round = round;
    const bool clustering = clustering_stage(stage);
    solver::SolveOptions solve_options{options_.relative_tolerance, options_.max_iterations};
    if (clustering) {
      solve_options.relative_tolerance = options_.round_relative_tolerance;
      solve_options.max_iterations = options_.round_max_iterations;
      solve_options.stop = [this] { return out_of_time(); };
    }
    const solver::SolveReport r = solver_.solve(x_, solve_options, [&](int it, double energy) {
      if (progress_ && it % kProgressEvery == 0)
        progress_->report({fmt::format("optimize-mesh {}", stage), it, solve_options.max_iterations,
                           fmt::format("round {}, energy {:.4g}, {}", round, energy,
                                       time_left(stage, round, it))});
    });
    rec.iterations = r.iterations;
    rec.converged = r.converged;
    rec.energy_start = r.energy.front();
    rec.energy_end = r.energy.back();
    result_.energy_trace.insert(result_.energy_trace.end(), r.energy.begin(), r.energy.end());
    result_.iterations += r.iterations;
    return rec;
  }

  /// "about 12 s left": what is left of the schedule at the pace so far, in a solve of
  /// `stage`, round `round`, iteration `it`. E1 and E2 rounds are counted up to max_rounds
  /// (stages often end earlier) at the mean iterations of their rounds so far; the planarizing
  /// solves (up to kPlanarizeRounds) at the mean of theirs, or half the cap before the first.
  std::string time_left(const std::string& stage, int round, int it) const {
    const std::chrono::duration<double> spent = std::chrono::steady_clock::now() - start_;
    const int done = result_.iterations + it;
    if (done == 0) return "estimating the time left";
    int rounds = 0, round_iterations = 0, solves = 0, solve_iterations = 0;
    for (const MeshSolveRecord& rec : result_.solves) {
      const bool clustering = clustering_stage(rec.stage);
      (clustering ? rounds : solves) += 1;
      (clustering ? round_iterations : solve_iterations) += rec.iterations;
    }
    const double per_round =
        rounds > 0 ? double(round_iterations) / rounds : options_.round_max_iterations;
    const double per_solve =
        solves > 0 ? double(solve_iterations) / solves : 0.5 * options_.max_iterations;
    const int max_rounds = options_.max_rounds;
    double left = 0;
    if (clustering_stage(stage)) {
      const int later =
          max_rounds - round + (stage == "E1" && options_.polygon_stage ? max_rounds : 0);
      left = later * per_round + std::max(0.0, per_round - it) + 2 * per_solve;
    } else {
      left = (kPlanarizeRounds - round) * per_solve + std::max(0.0, per_solve - it);
    }
    return fmt::format("about {:.0f} s left", left * spent.count() / done);
  }

  /// Distance of vertex v at x_ to its closeness target (surface, or boundary polyline).
  double target_distance(int v) const {
    const Vec3 p = to_vec(x_.row(v));
    const Vec3 q = pb_.on_boundary[v] && pb_.boundary ? pb_.boundary->closest_boundary_point(p)
                                                      : pb_.surface->closest_point(p);
    return norm(p - q);
  }

  /// max_surface_distance in model units at the current mean edge length.
  double surface_bound() const {
    const BaseMesh b = analyze_base_mesh(with_positions(b0_.mesh, x_));
    return options_.max_surface_distance * b.mean_edge_length;
  }

  /// The radius the solves of `stage` hold the vertices within, in model units.
  double band_radius(const std::string& stage) const {
    return (clustering_stage(stage) ? kClusterBand : kPlanarizeBand) * surface_bound();
  }

  /// The distance bound's active set, after a solve of `stage`: every vertex farther from its
  /// target than 1.02 times the radius gets a weight ten times higher (1 the first time, at
  /// most kMaxBandWeight), and keeps it. Returns how many did (0 when the bound is off).
  int raise_band(const std::string& stage) {
    if (!groups_.band) return 0;
    const double limit = 1.02 * band_radius(stage);
    int raised = 0;
    for (int v = 0; v < x_.rows(); ++v) {
      if (target_distance(v) <= limit) continue;
      double& w = groups_.band_weights[v];
      const double next = std::min(std::max(10 * w, 1.0), kMaxBandWeight);
      raised += next > w;
      w = next;
    }
    if (raised > 0) groups_.band->set_weights(groups_.band_weights);
    return raised;
  }

  /// Vertices now beyond max_surface_distance of their target (0 when the bound is off).
  int beyond_bound_count() const {
    if (!std::isfinite(options_.max_surface_distance)) return 0;
    const double bound = surface_bound();
    int beyond = 0;
    for (int v = 0; v < x_.rows(); ++v) beyond += target_distance(v) > bound;
    return beyond;
  }

  /// Whether the time budget has run out (recorded in the result once it has).
  bool out_of_time() {
    if (result_.stopped_by_time_budget) return true;
    if (!std::isfinite(options_.time_budget_seconds)) return false;
    const std::chrono::duration<double> spent = std::chrono::steady_clock::now() - start_;
    result_.stopped_by_time_budget = spent.count() >= options_.time_budget_seconds;
    return result_.stopped_by_time_budget;
  }

  /// Each corner's minimum turn: the options' minimum, or half the initial turn if smaller.
  void init_corner_minima() {
    const auto& faces = b0_.mesh.faces;
    corner_active_.resize(faces.size());
    corner_min_turn_.resize(faces.size());
    const Points x0 = to_points(b0_.mesh.vertices);
    for (std::size_t f = 0; f < faces.size(); ++f) {
      corner_active_[f].assign(faces[f].size(), false);
      for (std::size_t k = 0; k < faces[f].size(); ++k) {
        const double initial = corner_turn(x0, faces[f], k, b0_.normal[f]);
        corner_min_turn_[f].push_back(std::min(options_.min_corner_turn_deg, 0.5 * initial));
      }
    }
  }

  /// Convexity: corners that are about to turn reflex (turn below twice their minimum) get a
  /// constraint, from then on, that keeps their turn at or above the minimum. Returns the
  /// number of corners added.
  int guard_convexity() {
    int added = 0;
    for (std::size_t f = 0; f < b0_.mesh.faces.size(); ++f) {
      const auto& face = b0_.mesh.faces[f];
      const int L = static_cast<int>(face.size());
      for (int k = 0; k < L; ++k) {
        if (corner_active_[f][k] || !(corner_min_turn_[f][k] > 0)) continue;
        if (corner_turn(x_, face, k, b0_.normal[f]) >= 2 * corner_min_turn_[f][k]) continue;
        corner_active_[f][k] = true;
        const Vec3 n = b0_.normal[f];
        corners_.push_back(
            {face[(k + L - 1) % L], face[k], face[(k + 1) % L], Eigen::RowVector3d(n.x, n.y, n.z)});
        ++added;
      }
    }
    if (added == 0) return 0;
    // One minimum for the whole group: the smallest of the active corners' minima.
    double min_turn = options_.min_corner_turn_deg;
    for (std::size_t f = 0; f < corner_active_.size(); ++f)
      for (std::size_t k = 0; k < corner_active_[f].size(); ++k)
        if (corner_active_[f][k]) min_turn = std::min(min_turn, corner_min_turn_[f][k]);
    auto group = std::make_shared<solver::ConvexCornerConstraints>(corners_, min_turn);
    if (convexity_index_ < 0)
      convexity_index_ = solver_.add_group(group, convexity_weight());
    else
      solver_.replace_group(convexity_index_, group);
    result_.convexity_constraints = static_cast<int>(corners_.size());
    return added;
  }

  /// Rounds of solving with the current targets, then re-clustering, until the assignment,
  /// the convexity constraints and the targets are stable (or the round limit).
  void stage(const std::string& name, const std::function<void()>& extra_targets) {
    for (int round = 1; round <= options_.max_rounds && !out_of_time(); ++round) {
      MeshSolveRecord rec = solve(name, round, [&] {
        set_cluster_targets();
        extra_targets();
      });
      const Partition1D old_edges = edge_part_, old_dihedrals = dihedral_part_;
      recluster();
      rec.label_changes = label_changes(old_edges.label, edge_part_.label) +
                          label_changes(old_dihedrals.label, dihedral_part_.label);
      // How far the targets moved: edge centroids relative to the mean edge, dihedral ones in
      // degrees.
      rec.target_shift = std::max(centroid_shift(old_edges, edge_part_) / b0_.mean_edge_length,
                                  centroid_shift(old_dihedrals, dihedral_part_));
      rec.convexity_added = guard_convexity();
      rec.beyond_bound = raise_band(name);
      result_.solves.push_back(rec);
      if (progress_)
        progress_->report(
            {fmt::format("optimize-mesh {}", name), round, options_.max_rounds,
             fmt::format("round {} done: {} iterations, energy {:.4g}, {} cluster changes, {}",
                         round, rec.iterations, rec.energy_end, rec.label_changes,
                         time_left(name, round + 1, 0))},
            true);
      if (rec.label_changes == 0 && rec.convexity_added == 0 &&
          rec.target_shift <= options_.target_tolerance && rec.beyond_bound == 0)
        break;
    }
  }

  /// Stage E2: cluster the polygons, pull each polygon's fan diagonals to its cluster's mean
  /// (or each polygon onto its cluster's template, with e2_shape).
  void polygon_stage() {
    const BaseMesh b = analyze_base_mesh(with_positions(b0_.mesh, x_));
    PolygonClusterOptions coarse;
    coarse.tolerance = options_.e2_polygon_tolerance;
    const PolygonClusters pc = cluster_polygons(b, edge_part_, coarse);
    if (options_.e2_shape) return shape_stage(b, pc);
    const DiagonalTemplates d = diagonal_templates(b, pc);
    if (d.pairs.empty()) return;
    auto polygon_group =
        std::make_shared<solver::DistanceConstraints>("polygon", d.pairs, diagonal_targets(d, x_));
    groups_.clustering.emplace_back(solver_.add_group(polygon_group, options_.weights.polygon),
                                    options_.weights.polygon);
    stage("E2", [&] {
      std::vector<double> targets = diagonal_targets(d, x_);
      polygon_group->set_weights(strain_weights(targets, b0_.mean_edge_length));
      polygon_group->set_targets(std::move(targets));
    });
  }

  /// E2 in the shape form: every polygon pulled onto a rigid copy of its group's template,
  /// in units of the mean edge length; templates updated before each round.
  void shape_stage(const BaseMesh& b, const PolygonClusters& pc) {
    const ShapeGroups g = shape_groups(b, pc);
    std::vector<Points> templates = shape_templates(g, x_, {});
    auto shape =
        std::make_shared<solver::PolygonShapeConstraints>(g.loops, g.group_of_loop, templates);
    const double lambda = options_.weights.polygon / (b0_.mean_edge_length * b0_.mean_edge_length);
    groups_.clustering.emplace_back(solver_.add_group(shape, lambda), lambda);
    stage("E2", [&] {
      templates = shape_templates(g, x_, templates);
      shape->set_templates(templates);
    });
  }

  /// Planarize: the same energy, targets fixed, with the planarity weight raised only as far
  /// as the faces need: from planarize_factor, ten times more after every solve that leaves a
  /// face beyond kPlanarityMargin of max_planarity (or a vertex beyond the bound, or a corner
  /// that needed a convexity constraint). No solve when E2 left the mesh valid.
  void planarize(const std::string& stage = "planarize") {
    double factor = options_.planarize_factor;
    for (int round = 1; round <= kPlanarizeRounds && (round == 1 || !out_of_time()); ++round) {
      const bool planar = worst_planarity() <= kPlanarityMargin * options_.max_planarity;
      if (round == 1 && valid(kPlanarityMargin)) return;
      if (round > 1 && !planar && factor < kMaxPlanarizeFactor) factor *= 10;
      stiffen(factor);
      MeshSolveRecord rec = solve(stage, round, [] {});
      rec.convexity_added = guard_convexity();
      rec.beyond_bound = raise_band(stage);
      result_.solves.push_back(rec);
      if (rec.convexity_added == 0 && rec.beyond_bound == 0 && valid(kPlanarityMargin)) return;
    }
  }

  /// The convexity constraints' weight: kConvexityFactor times the planarity weight, and never
  /// below the planarity weight of the planarizing solves.
  double convexity_weight() const {
    return planarity_weight_ * std::max(kConvexityFactor, factor_);
  }

  /// Holds every vertex near x_ (where a fallback's planarizing starts), so that the solves
  /// move it as little as planarity, the bound and convexity need: without the terms that make
  /// parts alike, planarity and smoothness alone let the polygons slide in their planes and
  /// fold.
  void anchor_here() {
    if (!groups_.anchor) {
      std::vector<int> all(x_.rows());
      for (int v = 0; v < x_.rows(); ++v) all[v] = v;
      groups_.anchor = std::make_shared<solver::PositionConstraints>(all, x_);
      solver_.add_group(groups_.anchor, planarity_weight_ * kAnchorWeight);
    } else {
      groups_.anchor->set_positions(x_);
    }
  }

  /// Whether x_ keeps the distance bound and `margin` × max_planarity, with no corner folded
  /// (a corner whose minimum turn is positive has a positive turn).
  bool valid(double margin = 1) const {
    return beyond_bound_count() == 0 && worst_planarity() <= margin * options_.max_planarity &&
           folded_corners() == 0;
  }

  /// Corners with a positive minimum turn whose turn is not positive.
  int folded_corners() const {
    int folded = 0;
    for (std::size_t f = 0; f < b0_.mesh.faces.size(); ++f)
      for (std::size_t k = 0; k < b0_.mesh.faces[f].size(); ++k)
        folded += corner_min_turn_[f][k] > 0 &&
                  !(corner_turn(x_, b0_.mesh.faces[f], k, b0_.normal[f]) > 0);
    return folded;
  }

  /// When the schedule's mesh is not valid(): the valid mesh nearest to it along the way from
  /// the input. With the groups that make the mesh's parts alike turned off, the planarizing
  /// solves run from the input moved the fraction t of the way to the schedule's mesh, held
  /// there (anchor_here); bisection on t from 0 keeps the largest valid one
  /// (result_.kept_fraction). Without any valid one the schedule's mesh is returned, and the
  /// result says so.
  void fall_back() {
    const Points reached = x_, input = to_points(b0_.mesh.vertices);
    for (const auto& [index, lambda] : groups_.clustering) solver_.set_lambda(index, 0);
    double lo = -1, hi = 1;  // largest valid fraction found so far (-1: none); smallest invalid
    Points best = reached;
    for (int step = 0; step <= kFallbackSteps && !out_of_time(); ++step) {
      const double t = step == 0 ? 0 : 0.5 * (lo + hi);  // lo >= 0 after step 0
      x_ = input + t * (reached - input);
      anchor_here();
      planarize("fallback");
      if (valid()) {
        lo = t, best = x_;
      } else {
        hi = t;
        if (step == 0) break;  // not even the input can be made valid
      }
    }
    x_ = best;
    result_.fell_back = lo >= 0;
    result_.kept_fraction = result_.fell_back ? lo : 1;
  }

  /// The worst face's distance to its best-fit plane at x_, in mean edge lengths.
  double worst_planarity() const {
    const BaseMesh b = analyze_base_mesh(with_positions(b0_.mesh, x_));
    return b.planarity[b.least_planar_face] / b.mean_edge_length;
  }

  /// Planarity and the distance bound at `factor` times their weights (convexity above both).
  void stiffen(double factor) {
    factor_ = factor;
    if (groups_.planarity_index >= 0)
      solver_.set_lambda(groups_.planarity_index, planarity_weight_ * factor);
    if (groups_.band) solver_.set_lambda(groups_.band_index, band_weight_ * factor);
    if (convexity_index_ >= 0) solver_.set_lambda(convexity_index_, convexity_weight());
  }

  const MeshOptimizationOptions& options_;
  Progress* progress_;
  const Problem pb_;
  std::shared_ptr<TrackedClosestPoints> surface_track_, boundary_track_;
  const BaseMesh& b0_;
  solver::LocalGlobalSolver solver_;
  Points x_;
  double planarity_weight_ = 0;  ///< λ3 over the squared mean edge length
  double band_weight_ = 0;       ///< the distance bound's, over the squared mean edge length
  EnergyGroups groups_;
  Partition1D edge_part_, dihedral_part_;
  std::vector<solver::ConvexCornerConstraints::Corner> corners_;
  std::vector<std::vector<bool>> corner_active_;
  std::vector<std::vector<double>> corner_min_turn_;
  int convexity_index_ = -1;
  double factor_ = 1;  ///< the planarizing factor on planarity and the bound (1 in E1 and E2)
  std::chrono::steady_clock::time_point start_;
  MeshOptimizationResult result_;
};

}  // namespace

MeshQuality measure_mesh_quality(const PolyMesh& mesh, const PolyMesh& surface,
                                 const PolyMesh& reference, int edge_clusters,
                                 int dihedral_clusters, const PolygonClusterOptions& polygons) {
  const Problem pb = make_problem(reference, surface);
  if (mesh.vertices.size() != reference.vertices.size())
    throw std::invalid_argument("the mesh and its reference have different vertex counts");
  return measure(pb, mesh, edge_clusters, dihedral_clusters, polygons);
}

MeshOptimizationResult optimize_mesh(const PolyMesh& base, const PolyMesh& surface,
                                     const MeshOptimizationOptions& options, Progress* progress) {
  check_options(options);
  return MeshOptimizer(base, surface, options, progress).run(base);
}

}  // namespace voussoir
