#pragma once
// Branch and bound over deterministic finite-state controllers (`--solver bnb`): the best
// deterministic controller of at most N nodes at the start belief, with a proof, or (stopped by
// the time limit or Ctrl-C) the best one found with a certified upper bound on all of them.
//
// The search (docs/policy.md, "Branch and bound"):
//  - Variables, assigned one at a time in a fixed order: node 0's action, its successor for each
//    observation, node 1's action, its successors, ... A successor is one of the nodes numbered
//    so far or the next new node (while fewer than N are numbered). Nodes are so numbered in the
//    order of their first reference in a breadth-first walk from the start node 0: every
//    controller whose nodes are all reachable from its start is generated exactly once, under its
//    one canonical labeling (the relabelings of a controller are not generated again), and a
//    controller with an unreachable node is worth the same as its reachable part, which is
//    generated. The start node is therefore free: it is node 0 of the canonical labeling. The
//    successor of an observation the node's action can never produce (O[a](., z) = 0) is fixed
//    to node 0: it changes no value.
//  - The bound of a partial controller: its belief tree from (b0, node 0) followed through the
//    assigned actions and successors, cut where a node's action or a successor is unassigned (or
//    the tree's weight or size is small), each cut closed with an upper bound U on the POMDP's
//    optimal value function V* (the sawtooth over the fast informed bound, tightened by
//    upper-bound backups at the beliefs reachable from b0). For every completion, the value of a
//    node n at a belief b satisfies b . V_n <= V*(b) <= U(b) (a node of a controller is a
//    policy), and, when n's action a and the successors of the observations reached are
//    assigned, b . V_n = R(b, a) + gamma sum_z P(z | b, a) tau(b, a, z) . V_next(n, z) exactly; so
//    the minimum of the two, applied recursively, bounds every completion of the partial
//    controller from above (an admissible bound).
//  - Children are bounded, tried best bound first, and cut when their bound does not exceed the
//    incumbent (the best complete controller so far) by more than a relative 1e-9.
//  - Every complete controller is evaluated exactly (dense LU over |S| x nodes unknowns).
// Stopped early, the certified bound is the largest bound among the subtrees not yet searched
// (and the incumbent): no deterministic controller of at most N nodes is worth more.

#include <cstdint>

#include "core/policy_graph.hpp"
#include "diag/diagnostic.hpp"
#include "ir/model.hpp"
#include "solve/solver.hpp"

namespace ipomdpc::solve::controller {

struct BnbResult {
  core::PolicyGraph graph;  ///< the best controller found (start node 0), values = exact V
  double value = 0;         ///< its exact value at b0
  /// No deterministic controller of at most max_nodes nodes is worth more at b0 than this;
  /// equal to `value` when the search finished (optimal).
  double upper = 0;
  bool optimal = false;  ///< the search finished: `graph` is optimal among them (within 1e-9 relative)
  /// U(b0): the search's upper bound on the POMDP's optimal value at b0 (every policy, any size).
  double policy_upper = 0;
  int64_t bounded = 0;    ///< partial controllers bounded
  int64_t evaluated = 0;  ///< complete controllers evaluated exactly
  double seconds = 0;
};

/// The maximal number of states x states x actions x observations of the dense transition-
/// observation matrices the search keeps (a model beyond it is refused: the search is for small
/// models and budgets).
inline constexpr int64_t kBnbMaxDenseEntries = 20'000'000;

/// Searches deterministic controllers of at most opts.controller.max_nodes nodes (default
/// opts.controller.bnb_max_nodes). `incumbent` (optional, any number of nodes up to the budget)
/// seeds the incumbent with its exact value; it does not change the result of a finished search,
/// only its time. Errors: discount 1, a finite horizon, a model too large for the dense
/// matrices.
diag::Expected<BnbResult> RunBnb(const ir::Model& m, const SolverOptions& opts, const StopControl& stop,
                                 const core::PolicyGraph* incumbent = nullptr);

}  // namespace ipomdpc::solve::controller
