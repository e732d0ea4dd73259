#pragma once
// Exact evaluation of a policy graph (finite-state controller): solves
//   (I - gamma T_pi) V = R_pi   over (node, state) pairs
// with a sparse LU (SuiteSparse UMFPACK) up to a size; larger systems, and under a deadline
// (EvaluateOptions::stop) those too large for the LU's cost to be bounded, iteratively without
// forming the matrix (solve/discounted_solve.hpp: BiCGSTAB in chunks, each certified by its
// residual, ||V* - V|| <= ||r|| / (1 - gamma), value iteration when it stalls), the product
// applied node by node: one pass over O_a and one over T_a per node, O(N (nnz T + nnz O)).
// Value iteration alone when asked (EvaluateOptions::iterative).
//   V(n, s) = R(s, a_n) + gamma * sum_s' T[a_n](s, s') * sum_z O[a_n](s', z) * V(next(n, z), s')

#include <Eigen/Core>
#include <optional>
#include <vector>

#include "diag/diagnostic.hpp"
#include "ir/model.hpp"
#include "core/policy_graph.hpp"
#include "core/visits.hpp"
#include "core/stop.hpp"

namespace ipomdpc::core {

struct Evaluation {
  Eigen::MatrixXd V;          ///< nodes x states
  double value_at_start = 0;  ///< V(start node) . b0
  double residual = 0;        ///< max |(I - gamma T_pi) V - R_pi| of the solution found
  /// 0 when the evaluation finished (LU, or value iteration to the tolerance). A value iteration
  /// cut short (EvaluateOptions::bound_when_cut) returns its last iterate with the bound
  /// gamma / (1 - gamma) * ||V_k - V_{k-1}||_inf on the max-norm error of every V(n, s), so
  /// value_at_start +- error_bound brackets the graph's exact value.
  double error_bound = 0;
  /// 0: every (node, state) pair was evaluated. Otherwise a large graph was evaluated at the
  /// pairs it visits from b0 only (policy/visits.hpp), this many: its value at b0 and at those
  /// pairs is exact, the other entries of V are the graph's own values (0 without them).
  int64_t visited_pairs = 0;
  /// Iterative evaluations started from the graph's own values: the residual of those values
  /// (how far they are from being the graph's fixed point; -1 when not known).
  double guess_residual = -1;
};

struct EvaluateOptions {
  bool iterative = false;    ///< value iteration instead of the sparse LU
  double tolerance = 1e-10;  ///< iterative only: max-norm error bound on V
  /// Finite horizon (model's or user's): evaluate the graph for this many steps instead.
  std::optional<int> horizon;
  /// Time budget (--time-limit, Ctrl-C): when given and it has a deadline or was interrupted,
  /// systems over kDirectMaxDim unknowns are solved iteratively (same tolerance) instead of by
  /// the LU, whose cost cannot be bounded (dense fill-in: seconds at 5000 unknowns), and the
  /// iteration (every finite-horizon step, every iteration of the iterative solve) polls it; past it, Evaluate fails with an error saying so, or with bound_when_cut returns
  /// its iterate and bound. Small systems always use the LU (milliseconds).
  const StopControl* stop = nullptr;
  /// Workers for the iterative solve of large systems (the result does not depend on it).
  int threads = 1;
  /// The graph's visits from b0 when the caller has them (VisitedPairs of exactly this graph).
  const Visits* visits = nullptr;
  /// Iterative only: at most this many value-iteration sweeps.
  int64_t max_iterations = 10000000;
  /// When the iteration is cut (stop, or max_iterations) after at least one sweep, return its
  /// iterate with Evaluation::error_bound instead of failing. (The iterative solve of a large
  /// system always has a bound: that of its start, from one product, O(nnz) work.)
  bool bound_when_cut = false;
};

/// Unknowns (nodes x states) up to which the LU is used even under a deadline.
inline constexpr int64_t kDirectMaxDim = 1000;
/// Unknowns up to which the LU is used without a deadline; larger systems are solved
/// iteratively (BiCGSTAB, then value iteration), certified by the residual to the tolerance.
inline constexpr int64_t kDirectMaxDimUnbudgeted = 20000;

/// Exact value of a deterministic graph. Errors: malformed graph (sizes, successor out of range,
/// action out of range), discount 1 without a horizon, a singular system, or opts.stop said stop.
diag::Expected<Evaluation> Evaluate(const ir::Model& m, const PolicyGraph& g,
                                    const EvaluateOptions& opts = {});

/// A stochastic controller (bounded policy iteration's output, the NLP's variables):
///   psi(n, a)        = P(action a | node n)
///   eta(n, a, z, n') = P(next node n' | node n, action a, observation z)
struct StochasticController {
  int num_nodes = 0, num_actions = 0, num_observations = 0;
  int start = 0;
  std::vector<double> psi;  ///< n * A + a
  std::vector<double> eta;  ///< ((n * A + a) * Z + z) * N + n'
  double& Psi(int n, int a) { return psi[static_cast<size_t>(n) * num_actions + a]; }
  double Psi(int n, int a) const { return psi[static_cast<size_t>(n) * num_actions + a]; }
  size_t EtaIndex(int n, int a, int z, int n2) const {
    return ((static_cast<size_t>(n) * num_actions + a) * num_observations + z) * num_nodes + n2;
  }
  double& Eta(int n, int a, int z, int n2) { return eta[EtaIndex(n, a, z, n2)]; }
  double Eta(int n, int a, int z, int n2) const { return eta[EtaIndex(n, a, z, n2)]; }
};

/// Exact value of a stochastic controller (same linear system, with expectations over psi, eta).
diag::Expected<Evaluation> Evaluate(const ir::Model& m, const StochasticController& c,
                                    const EvaluateOptions& opts = {});

/// Exact value lost by replacing graph `before` with graph `after` at the start belief
/// (before's value minus after's; negative when `after` is better).
diag::Expected<double> ValueLost(const ir::Model& m, const PolicyGraph& before, const PolicyGraph& after,
                                 const EvaluateOptions& opts = {});

}  // namespace ipomdpc::core
