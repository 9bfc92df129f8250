#include "voussoir/solver/local_global.h"

#include <tbb/parallel_for.h>
#include <Eigen/Cholesky>
#include <Eigen/SparseCholesky>
#include <cmath>
#include <stdexcept>

#include <fmt/format.h>

namespace voussoir::solver {

struct LocalGlobalSolver::Impl {
  int n = 0;
  struct Group {
    std::shared_ptr<const ConstraintGroup> group;
    double lambda = 1;
    int first_row = 0, rows = 0;
  };
  std::vector<Group> groups;
  // Assembled system, valid while !dirty.
  bool dirty = true;
  Eigen::SparseMatrix<double, Eigen::RowMajor> a;          // all rows, unweighted
  Eigen::SparseMatrix<double, Eigen::RowMajor> at_w_rows;  // A^T W, row by row
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> cholesky;
  int total_rows = 0;
  Eigen::VectorXd row_weights;  // lambda * w_c of every row, as factorised

  // Row weights lambda * w_c from the groups' current weights.
  Eigen::VectorXd current_row_weights() const {
    Eigen::VectorXd w(total_rows);
    for (const Group& g : groups) {
      const auto& offsets = g.group->row_offsets();
      const auto& weights = g.group->weights();
      for (int c = 0; c < g.group->size(); ++c)
        for (int r = offsets[c]; r < offsets[c + 1]; ++r)
          w[g.first_row + r] = g.lambda * (weights.empty() ? 1.0 : weights[c]);
    }
    return w;
  }

  void assemble() {
    std::vector<Eigen::Triplet<double>> triplets;
    int row = 0;
    for (Group& g : groups) {
      g.first_row = row;
      g.rows = g.group->append_rows(row, triplets);
      if (static_cast<int>(g.group->row_offsets().size()) != g.group->size() + 1 ||
          g.group->row_offsets().back() != g.rows)
        throw std::logic_error(fmt::format(
            "constraint group '{}': row offsets do not match its rows", g.group->name()));
      row += g.rows;
    }
    total_rows = row;
    for (const auto& t : triplets)
      if (t.col() < 0 || t.col() >= n || t.row() < 0 || t.row() >= row)
        throw std::logic_error("constraint refers to a point out of range");
    a.resize(row, n);
    a.setFromTriplets(triplets.begin(), triplets.end());
    row_weights = current_row_weights();
    const Eigen::VectorXd& w = row_weights;
    const Eigen::SparseMatrix<double> at_w =
        Eigen::SparseMatrix<double>(a.transpose()) * w.asDiagonal();
    at_w_rows = at_w;
    const Eigen::SparseMatrix<double> m = at_w * a;
    cholesky.compute(m);
    if (cholesky.info() != Eigen::Success)
      throw std::runtime_error(
          "local/global solver: the system is singular (a point is not constrained)");
    // An LDL^T of a semi-definite matrix can succeed with a zero pivot: check D.
    const auto d = cholesky.vectorD();
    if (d.size() > 0 && d.minCoeff() <= 1e-14 * d.maxCoeff())
      throw std::runtime_error(
          "local/global solver: the system is singular (a point is not constrained)");
    dirty = false;
  }

  // Local step into p; with `previous`, keeps each constraint's previous projection where the
  // new one is farther from A X (so that the energy cannot increase).
  double local_step(const Points& ax, Points& p, const Points* previous,
                    std::vector<double>& per_group) const {
    double total = 0;
    per_group.assign(groups.size(), 0);
    for (std::size_t gi = 0; gi < groups.size(); ++gi) {
      const Group& g = groups[gi];
      const Points ax_block = ax.middleRows(g.first_row, g.rows);
      Points p_block(g.rows, 3);
      g.group->project(ax_block, p_block);
      const auto& offsets = g.group->row_offsets();
      const auto& weights = g.group->weights();
      double group_total = 0;
      for (int c = 0; c < g.group->size(); ++c) {
        const int r0 = offsets[c], len = offsets[c + 1] - offsets[c];
        double e = (ax_block.middleRows(r0, len) - p_block.middleRows(r0, len)).squaredNorm();
        if (previous) {
          const auto old = previous->middleRows(g.first_row + r0, len);
          const double e_old = (ax_block.middleRows(r0, len) - old).squaredNorm();
          if (e_old < e) {
            p_block.middleRows(r0, len) = old;
            e = e_old;
          }
        }
        group_total += (weights.empty() ? 1.0 : weights[c]) * e;
      }
      group_total *= g.lambda;
      p.middleRows(g.first_row, g.rows) = p_block;
      per_group[gi] = group_total;
      total += group_total;
    }
    return total;
  }
};

void ConstraintGroup::set_weights(std::vector<double> weights) {
  if (!weights.empty() && static_cast<int>(weights.size()) != size())
    throw std::invalid_argument(fmt::format("constraint group '{}': {} weights for {} constraints",
                                            name(), weights.size(), size()));
  for (double w : weights)
    if (!(w > 0) || !std::isfinite(w))
      throw std::invalid_argument(
          fmt::format("constraint group '{}': weights must be positive and finite", name()));
  weights_ = std::move(weights);
}

LocalGlobalSolver::LocalGlobalSolver(int point_count) : impl_(std::make_unique<Impl>()) {
  if (point_count <= 0) throw std::invalid_argument("local/global solver: no points");
  impl_->n = point_count;
}
LocalGlobalSolver::~LocalGlobalSolver() = default;
LocalGlobalSolver::LocalGlobalSolver(LocalGlobalSolver&&) noexcept = default;
LocalGlobalSolver& LocalGlobalSolver::operator=(LocalGlobalSolver&&) noexcept = default;

int LocalGlobalSolver::add_group(std::shared_ptr<const ConstraintGroup> group, double lambda) {
  if (!group) throw std::invalid_argument("local/global solver: null constraint group");
  if (!(lambda >= 0)) throw std::invalid_argument("local/global solver: negative weight");
  impl_->groups.push_back({std::move(group), lambda});
  impl_->dirty = true;
  return static_cast<int>(impl_->groups.size()) - 1;
}

void LocalGlobalSolver::replace_group(int g, std::shared_ptr<const ConstraintGroup> group) {
  if (!group) throw std::invalid_argument("local/global solver: null constraint group");
  impl_->groups.at(g).group = std::move(group);
  impl_->dirty = true;
}

void LocalGlobalSolver::set_lambda(int g, double lambda) {
  if (!(lambda >= 0)) throw std::invalid_argument("local/global solver: negative weight");
  if (impl_->groups.at(g).lambda != lambda) impl_->dirty = true;
  impl_->groups.at(g).lambda = lambda;
}

namespace {

// m x, row by row in parallel. Each row sums its entries in their stored order from zero, as
// Eigen's own (serial) product does for a row-major matrix: the same bits on any thread count.
Points times(const Eigen::SparseMatrix<double, Eigen::RowMajor>& m, const Points& x) {
  Points y(m.rows(), 3);
  tbb::parallel_for(tbb::blocked_range<Eigen::Index>(0, m.rows(), 512),
                    [&](const tbb::blocked_range<Eigen::Index>& range) {
                      for (Eigen::Index r = range.begin(); r != range.end(); ++r) {
                        Eigen::RowVector3d sum = Eigen::RowVector3d::Zero();
                        for (Eigen::SparseMatrix<double, Eigen::RowMajor>::InnerIterator it(m, r);
                             it; ++it)
                          sum += it.value() * x.row(it.index());
                        y.row(r) = sum;
                      }
                    });
  return y;
}

// The three coordinates' solves of the global step, side by side (each column's arithmetic is
// its own, as in one solve of all three).
Points solve_columns(const Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>>& cholesky,
                     const Points& rhs) {
  Points g(rhs.rows(), 3);
  tbb::parallel_for(0, 3, [&](int c) {
    const Eigen::VectorXd column = rhs.col(c);
    g.col(c) = cholesky.solve(column);
  });
  return g;
}

// Anderson acceleration (type II) of the fixed-point map x -> G(x) = global(local(x)), as
// Peng et al. 2018 ("Anderson Acceleration for Geometry Optimization and Physics
// Simulation") apply it to local/global solvers: from the last m pairs (G(x_i), residual
// f_i = G(x_i) - x_i), the combination that minimises the linearised residual.
class Anderson {
 public:
  explicit Anderson(int m) : m_(m) {}
  void clear() { g_.clear(), f_.clear(); }
  // Records G(x_k) = g and f = g - x_k; returns the accelerated iterate (or g itself while
  // there is no history).
  Eigen::VectorXd next(const Eigen::VectorXd& g, const Eigen::VectorXd& f) {
    g_.push_back(g);
    f_.push_back(f);
    if (static_cast<int>(g_.size()) > m_ + 1) g_.erase(g_.begin()), f_.erase(f_.begin());
    const int k = static_cast<int>(g_.size()) - 1;
    if (k == 0) return g;
    Eigen::MatrixXd df(f.size(), k), dg(g.size(), k);
    for (int i = 0; i < k; ++i) df.col(i) = f_[i + 1] - f_[i], dg.col(i) = g_[i + 1] - g_[i];
    // Least squares min |f - dF theta| by the normal equations, lightly regularised. Each
    // entry is one dot product, not a matrix product: Eigen blocks those by the CPU's cache
    // sizes, read at run time, so their sums (and the whole solve) would differ between
    // processors.
    Eigen::MatrixXd m(k, k);
    Eigen::VectorXd rhs(k);
    for (int i = 0; i < k; ++i) {
      for (int j = 0; j <= i; ++j) m(i, j) = m(j, i) = df.col(i).dot(df.col(j));
      rhs[i] = df.col(i).dot(f);
    }
    m.diagonal().array() += 1e-10 * (m.diagonal().maxCoeff() + 1e-300);
    const Eigen::VectorXd theta = m.ldlt().solve(rhs);
    if (!theta.allFinite()) return g;
    Eigen::VectorXd accelerated = g;
    for (int i = 0; i < k; ++i) accelerated -= theta[i] * dg.col(i);
    return accelerated;
  }

 private:
  int m_;
  std::vector<Eigen::VectorXd> g_, f_;
};

Eigen::Map<const Eigen::VectorXd> flat(const Points& x) { return {x.data(), x.size()}; }

}  // namespace

SolveReport LocalGlobalSolver::solve(Points& x, const SolveOptions& options,
                                     const IterationCallback& callback) {
  Impl& s = *impl_;
  if (x.rows() != s.n) throw std::invalid_argument("local/global solver: wrong number of points");
  SolveReport report;
  if (!s.dirty && s.current_row_weights() != s.row_weights)
    s.dirty = true;  // a group changed its weights
  if (s.dirty) {
    s.assemble();
    ++report.factorizations;
  }
  Points ax = times(s.a, x);
  Points p(s.total_rows, 3), previous, trial_p(s.total_rows, 3), trial_x(s.n, 3);
  std::vector<double> trial_groups;
  double energy = s.local_step(ax, p, nullptr, report.group_energy);
  report.energy.push_back(energy);
  Anderson anderson(options.anderson_history);
  for (int it = 0; it < options.max_iterations; ++it) {
    // Global step: (A^T W A) X = A^T W P, three right-hand sides.
    const Points g = solve_columns(s.cholesky, times(s.at_w_rows, p));
    previous = p;
    double next = 0;
    bool accepted = false;
    if (options.anderson_history > 0) {
      const Eigen::VectorXd accelerated = anderson.next(flat(g), flat(g) - flat(x));
      if ((accelerated - flat(g)).squaredNorm() > 0) {
        trial_x = Eigen::Map<const Points>(accelerated.data(), s.n, 3);
        ax = times(s.a, trial_x);
        const double e = s.local_step(ax, trial_p, &previous, trial_groups);
        if (std::isfinite(e) && e <= energy) {  // keep the energy non-increasing
          x = trial_x;
          p = trial_p;
          report.group_energy = trial_groups;
          next = e;
          accepted = true;
          ++report.accelerated_steps;
        } else {
          anderson.clear();
          ++report.rejected_accelerations;
        }
      }
    }
    if (!accepted) {
      // The plain step: E(G(x), P_guarded) <= E(G(x), P_k) <= E(x, P_k) in exact arithmetic.
      // Near convergence rounding can break the tie the wrong way; then the step is not taken
      // (the energy stays, and the relative-decrease rule stops the solve).
      const Points kept = x;
      const std::vector<double> kept_groups = report.group_energy;
      x = g;
      ax = times(s.a, x);
      next = s.local_step(ax, p, &previous, report.group_energy);
      if (!(next <= energy)) {
        x = kept;
        p = previous;
        ax = times(s.a, x);
        report.group_energy = kept_groups;
        next = energy;
      }
    }
    ++report.iterations;
    report.energy.push_back(next);
    if (callback) callback(report.iterations, next);
    const bool small = energy - next <= options.relative_tolerance * energy;
    energy = next;
    if (small) {
      report.converged = true;
      break;
    }
    if (options.stop && options.stop()) break;
  }
  return report;
}

}  // namespace voussoir::solver
