#pragma once
// What every solver hands to the policy stage: a set of alpha vectors, each with its action and,
// where the solver knows them, the successor vector it chose per observation (a policy graph in
// table form, as AI-Toolbox's VEntry and pomdp-solve's .pg); the controller solvers hand over
// their policy graph itself besides.

#include <Eigen/Core>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "core/policy_graph.hpp"
#include "ir/belief.hpp"

namespace ipomdpc::core {

struct AlphaVector {
  Eigen::VectorXd values;  ///< |S|, in the reward sense
  int action = 0;
  /// Per observation: index of the vector this one's backup used for that observation, in the
  /// previous epoch's set (or in this set when `ValueFunction::closed`). -1 when the observation
  /// cannot occur after this action or the solver does not track successors.
  std::vector<int> successor;
  /// A belief at which this vector is best, when the solver knows one (point-based solvers).
  std::optional<Eigen::VectorXd> witness;
};

struct ValueFunction {
  std::vector<AlphaVector> vectors;
  /// True when every successor index refers to `vectors` itself, so the vectors form a closed
  /// policy graph (a converged exact solution, as pomdp-solve's .pg). When false, successors refer
  /// to the previous epoch and policy extraction must close the graph.
  bool closed = false;
  /// The successors of a closed set are meaningful only where the plans are followed from the
  /// start belief (a point-based backup names the vectors for the observations possible at its
  /// belief and one fallback for all others): extraction then drops the edges never taken from
  /// b0 and the nodes never visited. False for the exact solvers, whose graphs are optimal from
  /// every belief their nodes cover.
  bool rooted = false;
  /// Successors of the previous epoch (when not closed); lets a finite-horizon policy be
  /// unrolled. Empty when unknown.
  std::vector<AlphaVector> previous;

  /// max_alpha alpha . b
  double ValueAt(const Eigen::VectorXd& b) const;
  /// Index of the best vector at b (ties: lowest index), or -1 when empty.
  int BestAt(const Eigen::VectorXd& b) const;
  /// The same at a sparse belief (each product summed over supp(b) in index order).
  int BestAt(const ir::SparseBelief& b) const;
};

/// Statistics and bounds a solver reports alongside its value function.
struct SolveStats {
  std::string solver;
  int iterations = 0;
  bool converged = false;
  double bellman_residual = 0.0;  ///< max over beliefs of |V_n - V_{n-1}| (exact solvers)
  double seconds = 0.0;
  std::optional<double> lower, upper;  ///< bounds at the start belief (point-based solvers)
  bool interrupted = false;            ///< stopped by Ctrl-C
  bool timed_out = false;              ///< stopped by --time-limit
  std::string lp_backend;              ///< "clp", "exact", or empty
  double prune_tolerance = 0.0;
  int64_t peak_vectors = 0;
  /// Controller solvers (bpi, nlp): the exact value at b0 of the stochastic controller before
  /// rounding, and (nlp) whether no NLP optimum beat the warm start it was given.
  std::optional<double> stochastic_value;
  bool from_warm_start = false;
  /// bnb: no deterministic controller of at most the node budget is worth more at b0 than
  /// `controller_bound` (its graph's value when the search finished: `converged`, optimal among
  /// them); unset for the other solvers.
  std::optional<double> controller_bound;
  /// Point-based solvers: how T_a w and the FIB backup ran ("flat" or "factored", ir/dbn_choice.hpp;
  /// empty for the other solvers), and how many belief updates (every successor of a belief and
  /// action) ran on each kernel.
  std::string transition_kernel, fib_kernel;
  int64_t flat_belief_updates = 0, factored_belief_updates = 0;
  /// Point-based solvers under PointOptions::max_memory: backups whose vector was not added for
  /// lack of memory, and whether the run ended because the process reached the limit.
  int64_t memory_refused_vectors = 0;
  bool memory_stopped = false;
};

struct SolveResult {
  ValueFunction value_function;
  SolveStats stats;
  /// Controller solvers: the deterministic graph they found (start node, exact node values);
  /// `value_function` holds the same nodes as a closed set of vectors. The policy stage takes
  /// the graph as it is, without extracting one from the vectors.
  std::optional<PolicyGraph> graph;
};

}  // namespace ipomdpc::core
