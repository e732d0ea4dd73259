#pragma once
// A small LP interface for the controller solvers (COIN-OR CLP behind it, in lp.cpp only):
//   maximize obj . x  subject to  row_lo <= A x <= row_hi,  col_lo <= x <= col_hi.

#include <limits>
#include <vector>

#include "solve/solver.hpp"

namespace ipomdpc::solve::controller {

inline constexpr double kInf = std::numeric_limits<double>::infinity();

struct Lp {
  int rows = 0, cols = 0;
  std::vector<double> obj, col_lo, col_hi, row_lo, row_hi;
  /// Column-major sparse A: column j holds index/value[start[j] .. start[j+1]).
  std::vector<int> start{0}, index;
  std::vector<double> value;
  /// Appends column j's entries (call in column order), then close with EndColumn.
  void Add(int row, double v) {
    index.push_back(row);
    value.push_back(v);
  }
  void EndColumn() { start.push_back(static_cast<int>(index.size())); }
};

struct LpSolution {
  bool optimal = false;
  double objective = 0;
  std::vector<double> x;
  std::vector<double> row_dual;  ///< shadow prices of the rows (maximization sense)
};

/// With `stop`, the simplex polls it every iteration and gives up (optimal = false) once it says
/// stop: one LP of bounded policy iteration on search_and_safety (1920 states and observations)
/// runs for tens of seconds.
LpSolution SolveLp(const Lp& lp, const StopControl* stop = nullptr);

}  // namespace ipomdpc::solve::controller
