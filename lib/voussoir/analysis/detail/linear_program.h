// A linear program in column form and its solution by CLP (COIN-OR), kept behind this small
// interface so that CLP's headers stay in one .cpp file (linear_program.cpp).
#pragma once

#include <utility>
#include <vector>

namespace voussoir::detail {

/// minimise cost·x subject to row_lower <= A x <= row_upper, column_lower <= x <= column_upper.
struct LinearProgram {
  std::vector<double> row_lower, row_upper;
  /// Columns of A in compressed form: column c holds entries start[c] .. start[c + 1] - 1.
  std::vector<int> start{0}, row;
  std::vector<double> value;
  std::vector<double> column_lower, column_upper, cost;
  /// Optional, per column: 1 = left out at first and added only when its reduced cost says it
  /// would improve the solution (column generation; for programs with many columns of which
  /// few are ever used). The rest must make the program feasible.
  std::vector<char> deferred;
  /// false: an interior solution is enough (only the objective's value is wanted): the barrier
  /// without its crossover to a basis, and no deferred columns.
  bool basic_solution = true;

  /// Adds a row with these bounds; returns its index.
  int add_row(double lower, double upper);
  /// Adds a column (entries as (row, value), zeros skipped); returns its index.
  int add_column(double lower, double upper, double cost,
                 const std::vector<std::pair<int, double>>& entries, bool deferred = false);
  int columns() const { return static_cast<int>(cost.size()); }
};

enum class LpStatus { kOptimal, kInfeasible, kUnbounded, kFailed };

struct LpSolution {
  LpStatus status = LpStatus::kFailed;
  std::vector<double> x;  ///< the columns' values (when optimal)
};

/// Solves the program with CLP: presolve and the barrier with a crossover on the columns not
/// deferred, then, while a deferred column has a negative reduced cost, adds the most negative
/// ones and re-solves with the primal simplex from the last basis. Deterministic: no time
/// limit, CLP's scaling and perturbation off, and CLP's calls of libm's transcendental
/// functions renamed to dmath's (cmake/deterministic_clp.cmake).
LpSolution solve(const LinearProgram& lp);

}  // namespace voussoir::detail
