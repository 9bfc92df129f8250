#include "voussoir/analysis/detail/linear_program.h"

#include <ClpSimplex.hpp>
#include <CoinMessageHandler.hpp>

namespace voussoir::detail {

int LinearProgram::add_row(double lower, double upper) {
  row_lower.push_back(lower);
  row_upper.push_back(upper);
  return static_cast<int>(row_lower.size()) - 1;
}

int LinearProgram::add_column(double lower, double upper, double c,
                              const std::vector<std::pair<int, double>>& entries) {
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
    out.objective = model.objectiveValue();
  } else if (model.isProvenPrimalInfeasible()) {
    out.status = LpStatus::kInfeasible;
  } else if (model.isProvenDualInfeasible()) {
    out.status = LpStatus::kUnbounded;
  }
  return out;
}

}  // namespace

LpSolution solve(const LinearProgram& lp) {
  ClpSimplex m;
  m.setLogLevel(0);
  m.messageHandler()->setLogLevel(0);
  m.loadProblem(lp.columns(), static_cast<int>(lp.row_lower.size()), lp.start.data(), lp.row.data(),
                lp.value.data(), lp.column_lower.data(), lp.column_upper.data(), lp.cost.data(),
                lp.row_lower.data(), lp.row_upper.data());
  // CLP's scaling and perturbation call glibc's pow, whose last bits depend on the CPU; the
  // callers scale their rows instead.
  m.scaling(0);
  m.setPerturbation(100);
  m.dual();
  return solution_of(m);
}

}  // namespace voussoir::detail
