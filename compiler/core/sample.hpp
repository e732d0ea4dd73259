#pragma once
// Drawing from a probability row given one uniform number u in [0, 1): the first entry at which
// the running sum of the positive entries exceeds u, or the last positive entry when rounding
// leaves u above the total. The Monte Carlo simulator and the replay-trace emitter both sample
// this way, each from its own generator.

#include <Eigen/Core>

#include "ir/model.hpp"

namespace ipomdpc::core {

/// A column of row `row` of a row-major sparse matrix (T[a] or O[a]); -1 when the row has no
/// positive entry.
inline int SampleRow(const ir::SparseMatrix& M, int row, double u) {
  double cum = 0;
  int last = -1;
  for (ir::SparseMatrix::InnerIterator it(M, row); it; ++it) {
    if (it.value() <= 0) continue;
    cum += it.value();
    last = static_cast<int>(it.col());
    if (u < cum) return last;
  }
  return last;
}

/// An index of a dense distribution (a belief); -1 when no entry is positive.
inline int SampleVector(const Eigen::VectorXd& p, double u) {
  double cum = 0;
  int last = -1;
  for (Eigen::Index i = 0; i < p.size(); ++i) {
    if (p[i] <= 0) continue;
    cum += p[i];
    last = static_cast<int>(i);
    if (u < cum) return last;
  }
  return last;
}

}  // namespace ipomdpc::core
