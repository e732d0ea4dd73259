#pragma once
// Iterative solution of the discounted linear systems of policy evaluation,
//   x = r + gamma P x,   P (sub)stochastic, gamma < 1,
// certified by the residual: ||x* - x||_inf <= ||r + gamma P x - x||_inf / (1 - gamma m), where
// m >= 1 bounds the row sums of P (1 up to the model's validation tolerance).
//
// BiCGSTAB on I - gamma P in chunks of `chunk` iterations, each chunk certified by its true
// residual, with value iteration (a contraction, always converging) taking over when the Krylov
// method stalls or breaks down. The stop is polled before every iteration: a cut solve returns
// the best certified iterate so far (at worst the start, whose residual bounds its error).
// Cost per chunk: O(chunk) products with P.
//
// P is either a sparse matrix or an operator (x -> P x, e.g. a policy graph's transition applied
// node by node without ever forming the matrix). Reductions are summed sequentially in index
// order and the product writes each row independently, so the result is the same bytes for any
// number of threads.

#include <Eigen/Core>
#include <Eigen/SparseCore>
#include <cstdint>
#include <functional>

#include "core/stop.hpp"

namespace ipomdpc::core {

using RowSparse = Eigen::SparseMatrix<double, Eigen::RowMajor, int>;

class WorkerPool;

struct DiscountedSolveOptions {
  double tolerance = 1e-10;  ///< max-norm error bound to reach (raised to the rounding floor)
  int64_t max_iterations = 10000000;  ///< Krylov iterations + value-iteration sweeps
  int chunk = 20;
  const StopControl* stop = nullptr;
  /// Splits the sparse matrix product over these workers (null: one thread).
  WorkerPool* pool = nullptr;
};

struct DiscountedSolution {
  Eigen::VectorXd x;
  double bound = 0;        ///< certified max-norm error of x
  double residual = 0;     ///< max |r + gamma P x - x| of x
  double guess_residual = 0;  ///< the same of the starting point
  bool converged = false;  ///< bound <= tolerance (or at the rounding floor)
  bool stopped = false;    ///< cut by the stop or max_iterations
  int64_t iterations = 0;
};

/// out = P x (out has x's size and must not alias x).
using ApplyFn = std::function<void(const Eigen::VectorXd& x, Eigen::VectorXd* out)>;

/// Solves x = r + gamma P x from `guess` (r when empty); `mass` >= 1 bounds P's row sums.
DiscountedSolution SolveDiscounted(const ApplyFn& P, double mass, const Eigen::VectorXd& r, double gamma,
                                   const Eigen::VectorXd& guess, const DiscountedSolveOptions& opts);

/// The same with a sparse P (its mass is read off its rows).
DiscountedSolution SolveDiscounted(const RowSparse& P, const Eigen::VectorXd& r, double gamma,
                                   const Eigen::VectorXd& guess, const DiscountedSolveOptions& opts);

/// Largest row sum of P, at least 1.
double RowMass(const RowSparse& P);

}  // namespace ipomdpc::core
