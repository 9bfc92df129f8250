#include "voussoir/analysis/detail/linear_program.h"

#include <ClpSimplex.hpp>
#include <CoinMessageHandler.hpp>

#include <ClpSolve.hpp>
#include <algorithm>
#include <string>

namespace voussoir::detail {

int LinearProgram::add_row(double lower, double upper) {
  row_lower.push_back(lower);
  row_upper.push_back(upper);
  return static_cast<int>(row_lower.size()) - 1;
}

int LinearProgram::add_column(double lower, double upper, double c,
                              const std::vector<std::pair<int, double>>& entries, bool defer) {
  if (defer && deferred.empty()) deferred.assign(cost.size(), 0);
  if (!deferred.empty()) deferred.push_back(defer ? 1 : 0);
  for (const auto& [r, v] : entries)
    if (v != 0) row.push_back(r), value.push_back(v);
  start.push_back(static_cast<int>(row.size()));
  column_lower.push_back(lower);
  column_upper.push_back(upper);
  cost.push_back(c);
  return columns() - 1;
}

namespace {

LpSolution solution_of(const ClpSimplex& model) {
  LpSolution out;
  if (model.isProvenOptimal()) {
    out.status = LpStatus::kOptimal;
    const double* x = model.getColSolution();
    out.x.assign(x, x + model.getNumCols());
  } else if (model.isProvenPrimalInfeasible()) {
    out.status = LpStatus::kInfeasible;
  } else if (model.isProvenDualInfeasible()) {
    out.status = LpStatus::kUnbounded;
  }
  return out;
}

/// The program's columns `columns` (in that order), in CLP's compressed form.
struct ColumnBlock {
  std::vector<int> start{0}, row;
  std::vector<double> value, lower, upper, cost;
  ColumnBlock(const LinearProgram& lp, const std::vector<int>& columns) {
    for (int c : columns) {
      for (int k = lp.start[c]; k < lp.start[c + 1]; ++k)
        row.push_back(lp.row[k]), value.push_back(lp.value[k]);
      start.push_back(static_cast<int>(row.size()));
      lower.push_back(lp.column_lower[c]);
      upper.push_back(lp.column_upper[c]);
      cost.push_back(lp.cost[c]);
    }
  }
};

/// Loads the program's rows and its columns `columns` into m.
void load(ClpSimplex& m, const LinearProgram& lp, const std::vector<int>& columns) {
  m.setLogLevel(0);
  m.messageHandler()->setLogLevel(0);
  const ColumnBlock b(lp, columns);
  m.loadProblem(static_cast<int>(columns.size()), static_cast<int>(lp.row_lower.size()),
                b.start.data(), b.row.data(), b.value.data(), b.lower.data(), b.upper.data(),
                b.cost.data(), lp.row_lower.data(), lp.row_upper.data());
  // The callers scale their rows; CLP's own scaling and perturbation stay off (they were
  // slower here, and before CLP's libm calls were renamed they called glibc's pow).
  m.scaling(0);
  m.setPerturbation(100);
}

/// Appends the program's columns `columns` to m (the basis kept: they start at their lower
/// bounds).
void add_columns(ClpSimplex& m, const LinearProgram& lp, const std::vector<int>& columns) {
  const ColumnBlock b(lp, columns);
  m.addColumns(static_cast<int>(columns.size()), b.lower.data(), b.upper.data(), b.cost.data(),
               b.start.data(), b.row.data(), b.value.data());
}

/// The deferred columns not yet in, whose reduced cost under the duals of m is below
/// -tolerance: the most negative first (ties by index), at most `limit`.
std::vector<int> priced_out(const ClpSimplex& m, const LinearProgram& lp,
                            const std::vector<char>& in, std::size_t limit) {
  const double* y = m.getRowPrice();
  std::vector<std::pair<double, int>> found;
  for (int c = 0; c < lp.columns(); ++c) {
    if (in[c]) continue;
    double d = lp.cost[c];
    for (int k = lp.start[c]; k < lp.start[c + 1]; ++k) d -= y[lp.row[k]] * lp.value[k];
    if (d < -1e-7) found.emplace_back(d, c);
  }
  std::sort(found.begin(), found.end());
  if (found.size() > limit) found.resize(limit);
  std::vector<int> out;
  for (const auto& [d, c] : found) out.push_back(c);
  std::sort(out.begin(), out.end());
  return out;
}

/// The dual simplex on every column, from the slack basis: the slow, sure way.
LpSolution solve_whole(const LinearProgram& lp) {
  std::vector<int> all(lp.columns());
  for (int c = 0; c < lp.columns(); ++c) all[c] = c;
  ClpSimplex m;
  load(m, lp, all);
  m.dual();
  return solution_of(m);
}

}  // namespace

LpSolution solve(const LinearProgram& lp) {
  std::vector<int> columns;  // the program's columns in the model, in model order
  std::vector<char> in(lp.columns(), 0);
  for (int c = 0; c < lp.columns(); ++c)
    if (lp.deferred.empty() || !lp.deferred[c] || !lp.basic_solution)
      columns.push_back(c), in[c] = 1;
  ClpSimplex m;
  load(m, lp, columns);
  // Presolve, then the barrier with a crossover to a basis: several times faster here than
  // the simplex methods on these programs of many columns.
  ClpSolve how;
  how.setPresolveType(ClpSolve::presolveOn);
  how.setSolveType(lp.basic_solution ? ClpSolve::useBarrier : ClpSolve::useBarrierNoCross);
  how.setSpecialOption(2, 1);  // no SIGINT handler: several programs are solved at once
  m.initialSolve(how);
  const std::size_t limit = std::max<std::size_t>(100, lp.row_lower.size());
  while (m.isProvenOptimal()) {
    const std::vector<int> more = priced_out(m, lp, in, limit);
    if (more.empty()) break;
    for (int c : more) in[c] = 1, columns.push_back(c);
    add_columns(m, lp, more);
    m.primal();
  }
  // Numerical trouble in the barrier or a re-solve (CLP stops without a proof either way).
  if (!m.isProvenOptimal() && !m.isProvenPrimalInfeasible()) return solve_whole(lp);
  LpSolution out = solution_of(m);
  if (out.status != LpStatus::kOptimal) return out;
  std::vector<double> x(lp.columns(), 0.0);
  for (std::size_t k = 0; k < columns.size(); ++k) x[columns[k]] = out.x[k];
  out.x = std::move(x);
  return out;
}

}  // namespace voussoir::detail
