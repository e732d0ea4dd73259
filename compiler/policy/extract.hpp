#pragma once
// Policy-graph extraction from a solver's value function.

#include <cstdint>
#include <optional>
#include <string>
#include <utility>

#include "core/evaluate.hpp"
#include "core/policy_graph.hpp"
#include "core/value_function.hpp"
#include "diag/diagnostic.hpp"
#include "ir/model.hpp"

namespace ipomdpc::policy {

/// Extraction prunes unvisited nodes when at most this many (node, state) pairs are visited.
inline constexpr int64_t kMaxVisitedPairs = int64_t{1} << 24;

struct ExtractReport {
  bool closed = true;            ///< every node's vector equals its one-step backup through its
                                 ///< successors (within 1e-6 of the largest |value|): the graph is worth
                                 ///< exactly what the vectors say
  bool lost_value = false;       ///< the extracted graph's start value is below the value function's
  std::string message;           ///< human-readable account when not closed or lossy
  bool from_successors = false;  ///< used the solver's successor indices (closed value function)
  int unvisited_nodes = 0;       ///< nodes dropped as never visited from b0 (PruneUnvisited)
  /// When the solver's plans were kept: the exact value of the belief-method graph, which they
  /// beat (a point-based solver's graph is whichever of the two is worth more at b0).
  std::optional<double> belief_graph_value;
  double backup_residual = 0;    ///< max over nodes of |alpha - backup(alpha)| (max norm)
  /// A point-based solver's vectors (ValueFunction::rooted): never a fixed point of their
  /// graph, so `message` does not say "not closed" for them (a lost value it still says).
  bool rooted = false;
  double solver_value = 0;       ///< value function at the start belief
  double certified_value = 0;    ///< exact value of the extracted graph at the start belief
  bool evaluated = false;        ///< certified_value is set (evaluation can fail: discount 1)
  /// When the evaluation was cut by the time limit after at least one sweep: bounds on the
  /// extracted graph's value at the start belief (Evaluation::error_bound); evaluated stays false.
  std::optional<std::pair<double, double>> value_bounds;
};

/// From the exact solvers' backup choices (ValueFunction::closed: successors refer to the same
/// set, as pomdp-solve's .pg) or, otherwise, from any alpha-vector set: each vector's action, and
/// per observation the vector best at the updated belief, iterated from the start belief until
/// closed. Nodes unreachable from the start node are removed; node 0 is the start, the rest in
/// breadth-first order. The graph's `values` are its exact values (Evaluate) when evaluation
/// succeeds, else the alpha vectors. An observation that cannot occur leads to the start node.
/// `eval` is handed to that evaluation: a finite horizon (needed at discount 1) and the time budget.
/// A point-based solver's value function (closed and rooted: each vector with its plan) gives
/// both graphs when the belief-method one is worth less than the vectors at b0: the plans, with
/// the edges never taken from b0 sent to the start node and the nodes never visited dropped
/// (PruneUnvisited), are worth exactly the vectors there; the better of the two is returned.
/// Seconds the plans' graph of a point-based solver's `vectors` vectors takes to build and
/// certify on m (measured per element on search_and_safety, RockSample[7,8] and hallway:
/// docs/point-solvers.md, "Time limits"), as if four tenths of all (vector, state) pairs were
/// visited: the reserve a solver keeps for it. Under a time limit Extract tries the plans only
/// when this much is left, and follows their visited pairs only up to the number the time left
/// allows (the belief method's graph stands when they are more).
double PlansSeconds(const ir::Model& m, int64_t vectors);

diag::Expected<core::PolicyGraph> Extract(const ir::Model& m, const core::ValueFunction& vf,
                                          ExtractReport* report = nullptr, const core::EvaluateOptions& eval = {});

/// From a solver's own policy graph (the controller solvers': SolveResult::graph), which must
/// carry a value vector per node: as from the closed value function of those vectors and
/// successors (the start node is the node best at b0 by its vector), so both give the same graph.
diag::Expected<core::PolicyGraph> Extract(const ir::Model& m, const core::PolicyGraph& graph,
                                          ExtractReport* report = nullptr, const core::EvaluateOptions& eval = {});

}  // namespace ipomdpc::policy
