#pragma once
// The (node, state) pairs a policy graph visits with positive probability when started at the
// model's start belief, and the successor edges it takes. A graph's value at b0 depends on
// these only: on a nearly observable model (search_and_safety: a belief lives on a handful of
// its 1,920 states) they are a small part of nodes x states, so the graph's exact value at b0 is
// a much smaller linear system, and nodes that are never visited can go.
//
// Breadth-first from (start, s) for s in supp(b0): (n, s) -> (next(n, z), s') whenever
// T[a_n](s, s') O[a_n](s', z) > 0. Cost O(visited pairs x nnz(T row) x nnz(O row)).

#include <cstdint>
#include <utility>
#include <vector>

#include "ir/model.hpp"
#include "core/policy_graph.hpp"

namespace ipomdpc::core {

struct Visits {
  int num_states = 0;
  /// node * num_states + s -> index into `pairs`, -1 when never visited.
  std::vector<int32_t> index;
  std::vector<std::pair<int32_t, int32_t>> pairs;  ///< (node, state), breadth-first order
  /// node * num_observations + z: the edge is taken with positive probability.
  std::vector<char> edge_taken;
  bool NodeVisited(int n) const;
};

/// The visits of g from b0. `max_pairs` (0: no limit): stops and returns an empty index when
/// more pairs are visited than this (the caller then treats every pair as visited).
Visits VisitedPairs(const ir::Model& m, const PolicyGraph& g, int64_t max_pairs = 0);

/// g with every edge that is never taken sent to the start node and the nodes left unreachable
/// dropped, renumbered breadth-first from the start (node 0) as RemoveUnreachable does: the same
/// value at b0 and at every visited pair, fewer nodes (a point-based solver's plans name vectors
/// for observations that cannot occur where the plan is followed). `pruned` (optional) gets the
/// visits of the result (the same pairs, renumbered).
PolicyGraph PruneUnvisited(const ir::Model& m, const PolicyGraph& g, const Visits& visits,
                           Visits* pruned = nullptr);

}  // namespace ipomdpc::core
