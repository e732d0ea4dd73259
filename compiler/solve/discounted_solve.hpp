#pragma once
// The solvers' names for core's discounted linear solver (core/discounted_solve.hpp), used by
// the point solvers' bounds.

#include "core/discounted_solve.hpp"

namespace ipomdpc::solve {
using core::ApplyFn;
using core::DiscountedSolution;
using core::DiscountedSolveOptions;
using core::RowMass;
using core::RowSparse;
using core::SolveDiscounted;
}  // namespace ipomdpc::solve
