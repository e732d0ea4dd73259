#pragma once
// Policy-graph minimization: merge behaviourally equivalent nodes (same action, equivalent
// successors) by partition refinement in the style of Hopcroft's DFA minimization, O(n log n).

#include <optional>

#include "core/policy_graph.hpp"

namespace ipomdpc::policy {

struct MinimizeOptions {
  /// Also merge nodes whose value vectors differ by at most this (max norm); the value lost must
  /// then be computed by exact evaluation.
  std::optional<double> merge_tolerance;
};

/// Returns the minimal equivalent graph (unreachable nodes removed, start node first, nodes in
/// breadth-first order from the start so the output is canonical).
/// Requires every successor in range (PolicyGraph's invariant). With merge_tolerance the merged
/// node keeps its representative's value vector: re-evaluate (core::Evaluate, ValueLost).
core::PolicyGraph Minimize(const core::PolicyGraph& g, const MinimizeOptions& opts = {});

/// Only the nodes reachable from the start, renumbered in breadth-first order (start = 0).
core::PolicyGraph RemoveUnreachable(const core::PolicyGraph& g);

}  // namespace ipomdpc::policy
