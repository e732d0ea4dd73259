#pragma once
// Policy-graph minimization: merge behaviourally equivalent nodes (same action, equivalent
// successors) by partition refinement in the style of Hopcroft's DFA minimization, O(n log n).

#include <optional>

#include "core/policy_graph.hpp"
#include "core/stop.hpp"

namespace ipomdpc::policy {

struct MinimizeOptions {
  /// Also merge nodes whose value vectors differ by at most this (max norm); the value lost must
  /// then be computed by exact evaluation.
  std::optional<double> merge_tolerance;
  /// The merge (greedy: each node against the clusters so far, O(nodes x clusters x states)) polls
  /// this and, stopped, is given up: the exact minimization of the unmerged graph is returned
  /// and *merge_cut set. (A Perseus graph of a model at discount 0.99999 kept `compile
  /// --time-limit 3` merging for minutes.)
  const core::StopControl* stop = nullptr;
  bool* merge_cut = nullptr;
};

/// Returns the minimal equivalent graph (unreachable nodes removed, start node first, nodes in
/// breadth-first order from the start so the output is canonical).
/// Requires every successor in range (PolicyGraph's invariant). With merge_tolerance the merged
/// node keeps its representative's value vector: re-evaluate (core::Evaluate, ValueLost).
core::PolicyGraph Minimize(const core::PolicyGraph& g, const MinimizeOptions& opts = {});

/// Only the nodes reachable from the start, renumbered in breadth-first order (start = 0).
core::PolicyGraph RemoveUnreachable(const core::PolicyGraph& g);

}  // namespace ipomdpc::policy
