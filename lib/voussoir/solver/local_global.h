// A local/global projective solver in the style of ShapeOp / Shape-Up (Bouaziz et al. 2012,
// "Shape-Up: Shaping Discrete Geometry with Projections"; 2014, "Projective Dynamics").
//
// The unknowns are the n positions X (n x 3). Each constraint c takes a few rows A_c X (a fixed
// linear map of its vertices: edge vectors, centred polygon corners, ...) and a projection
// P_c(A_c X) onto the set of configurations it allows (an edge of a given length, a planar
// polygon, ...). The energy is
//     E(X, P) = sum_c  lambda_group(c) * w_c * || A_c X - P_c ||^2 .
// The local step computes every P_c from the current X; the global step minimises E over X for
// fixed P, i.e. solves the normal equations (A^T W A) X = A^T W P with a sparse Cholesky (LDL^T)
// factorisation computed once and reused until the constraints or the weights change.
//
// Written by hand on Eigen: ShapeOp is not packaged by Debian, and the solver is small.
#pragma once

#include <Eigen/Core>
#include <Eigen/SparseCore>
#include <functional>
#include <memory>
#include <string>
#include <vector>

/// The local/global projective solver and its constraint families.
namespace voussoir::solver {

/// Row-major n x 3 matrix of points, one point per row.
using Points = Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>;

/// A family of constraints of one kind (all edge-length constraints, all planarity
/// constraints, ...) sharing one weight lambda. Constraint c owns the consecutive rows
/// row_offsets()[c] .. row_offsets()[c+1]-1 of the family's block of A.
class ConstraintGroup {
 public:
  virtual ~ConstraintGroup() = default;

  /// Name used in reports ("edge", "planarity", ...).
  virtual std::string name() const = 0;

  /// Number of constraints in the family.
  virtual int size() const = 0;

  /// Appends the family's rows of A (unweighted) as triplets (row, vertex, coefficient), its
  /// first row being `first_row`. Returns the number of rows appended.
  virtual int append_rows(int first_row, std::vector<Eigen::Triplet<double>>& triplets) const = 0;

  /// Row offsets of the constraints within the family's block: size() + 1 entries, first 0.
  virtual const std::vector<int>& row_offsets() const = 0;

  /// Per-constraint weights w_c (size() entries); empty means all 1. A group may change them
  /// between solves; the solver then refactorises.
  const std::vector<double>& weights() const { return weights_; }

  /// Sets the per-constraint weights (size() positive finite values, or empty for all 1).
  void set_weights(std::vector<double> weights);

  /// The local step: for every constraint, the point of its constraint set nearest to its rows
  /// `ax` of A X (or, where no closed form exists, a point of the set that the solver keeps only
  /// if it is not farther than the previous one). `ax` and `projection` are this family's block.
  /// May run constraints in parallel; must be deterministic.
  virtual void project(const Points& ax, Points& projection) const = 0;

 private:
  std::vector<double> weights_;
};

/// Stopping rule and limits of one solve.
struct SolveOptions {
  /// Stop when (E_previous - E) <= relative_tolerance * E_previous.
  double relative_tolerance = 1e-6;
  /// Stop after this many iterations (local + global step).
  int max_iterations = 500;
  /// Anderson acceleration over this many previous iterates (Peng et al. 2018); 0 turns it
  /// off. An accelerated iterate is kept only if the energy does not increase, so the energy
  /// stays non-increasing either way.
  int anderson_history = 5;
  /// Checked after every iteration, when set: true ends the solve there (not converged).
  std::function<bool()> stop;
};

/// What a solve did.
struct SolveReport {
  /// Energy E(X_k, P_k) after the local step of each iteration k (the first entry is the energy
  /// of the starting positions); non-increasing.
  std::vector<double> energy;
  /// The final energy of each group (same order as the groups), weighted by lambda.
  std::vector<double> group_energy;
  int iterations = 0;         ///< local/global iterations performed
  bool converged = false;     ///< the relative-decrease rule stopped it (not the iteration cap)
  int factorizations = 0;     ///< sparse Cholesky factorisations performed by this solve
  int accelerated_steps = 0;  ///< iterations that kept the Anderson-accelerated iterate
  int rejected_accelerations = 0;  ///< accelerated iterates rejected (energy would increase)
};

/// Called after each iteration with (iteration, energy); may be empty.
using IterationCallback = std::function<void(int, double)>;

/// The solver: a set of constraint groups with their weights, over n points.
///
/// Usage: add groups, then solve() repeatedly; after changing a group's targets (not its rows
/// or weights) solve() again reuses the factorisation; after set_lambda(), adding a group or a
/// change of a group's weights it refactorises.
class LocalGlobalSolver {
 public:
  /// A solver over `point_count` points (must be positive).
  explicit LocalGlobalSolver(int point_count);
  ~LocalGlobalSolver();
  /// Movable, not copyable.
  ///@{
  LocalGlobalSolver(LocalGlobalSolver&&) noexcept;
  LocalGlobalSolver& operator=(LocalGlobalSolver&&) noexcept;
  ///@}

  /// Adds a constraint family with weight lambda (>= 0); returns its index. The solver shares
  /// ownership so that the caller may keep updating targets the family reads in project().
  int add_group(std::shared_ptr<const ConstraintGroup> group, double lambda);

  /// Replaces group g by another (e.g. with more constraints); refactorises on the next solve.
  void replace_group(int g, std::shared_ptr<const ConstraintGroup> group);

  /// Changes the weight of group g (refactorises on the next solve).
  void set_lambda(int g, double lambda);

  /// Runs local/global iterations from `x` (n x 3, updated in place) until the relative energy
  /// decrease falls below options.relative_tolerance or options.max_iterations is reached.
  /// Throws std::invalid_argument if x has the wrong size and std::runtime_error if the
  /// system is singular (some point is not determined by the constraints).
  SolveReport solve(Points& x, const SolveOptions& options = {},
                    const IterationCallback& callback = {});

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace voussoir::solver
