#pragma once
// Iterative solution of the discounted linear systems of policy evaluation,
//   x = r + gamma P x,   P (sub)stochastic, gamma < 1,
// certified by the residual: ||x* - x||_inf <= ||r + gamma P x - x||_inf / (1 - gamma m), where
// m >= 1 bounds the row sums of P (1 up to the model's validation tolerance).
//
// BiCGSTAB on I - gamma P in chunks of `chunk` iterations, each chunk certified by its residual,
// with value iteration (a contraction, always converging) taking over when the Krylov method
// stalls or breaks down. The first chunk always runs, so a cut solve has a bound; after it the
// stop is polled between chunks. Cost per chunk: O(chunk nnz(P)), like one pass over P.
// Deterministic: the same bytes on every run (single-threaded Eigen kernels).

#include <Eigen/Core>
#include <Eigen/SparseCore>
#include <cstdint>

#include "solve/stop.hpp"

namespace ipomdpc::solve {

using RowSparse = Eigen::SparseMatrix<double, Eigen::RowMajor, int>;

struct DiscountedSolveOptions {
  double tolerance = 1e-10;  ///< max-norm error bound to reach (raised to the rounding floor)
  int64_t max_iterations = 10000000;  ///< Krylov iterations + value-iteration sweeps
  int chunk = 20;
  const StopControl* stop = nullptr;
};

struct DiscountedSolution {
  Eigen::VectorXd x;
  double bound = 0;        ///< certified max-norm error of x
  bool converged = false;  ///< bound <= tolerance (or at the rounding floor)
  bool stopped = false;    ///< cut by the stop or max_iterations
  int64_t iterations = 0;
};

/// Max-norm residual bound of x (see above): ||r + gamma P x - x|| / (1 - gamma m).
double ResidualBound(const RowSparse& P, const Eigen::VectorXd& r, double gamma, const Eigen::VectorXd& x);

/// Solves x = r + gamma P x from `guess` (r when empty).
DiscountedSolution SolveDiscounted(const RowSparse& P, const Eigen::VectorXd& r, double gamma,
                                   const Eigen::VectorXd& guess, const DiscountedSolveOptions& opts);

}  // namespace ipomdpc::solve
