#pragma once
// Writers for a solved value function: pomdp-solve's .alpha and .pg formats (so existing tools
// read them) and a JSON form. They return text; the driver writes the files.
//
//   .alpha  per vector: the action index on one line, the |S| values on the next, a blank line
//           (values in the model's sense: costs for a `values: cost` model, as pomdp-solve).
//   .pg     per vector (node): "id action  next_0 next_1 ... next_{|Z|-1}", the successor node per
//           observation, '-' where the observation is impossible after the action (what
//           pomdp-solve 5.x prints for such entries).

#include <nlohmann/json.hpp>
#include <string>

#include "ir/model.hpp"
#include "core/value_function.hpp"

namespace ipomdpc::emit {

std::string WriteAlpha(const core::ValueFunction& vf, const ir::Model& m);
std::string WritePolicyGraph(const core::ValueFunction& vf);

/// Number of nodes reachable from the best node at the start belief along successors (the
/// whole graph is `vf.vectors.size()`). 0 when the value function is empty.
int ReachableFromStart(const core::ValueFunction& vf, const ir::Model& m);

/// The solve summary (`ipomdpc solve --json`): solver, value_at_start, alpha_vectors,
/// policy_graph_nodes, policy_graph_reachable, iterations, converged, bellman_residual,
/// seconds, and the settings. `include_timing` false drops `seconds` so the text is
/// deterministic.
nlohmann::ordered_json SolveSummaryJson(const core::SolveResult& r, const ir::Model& m,
                                        bool include_timing);

/// The whole value function: the summary (without timing) plus every vector with its action,
/// values and successors. Deterministic.
std::string WriteValueFunctionJson(const core::SolveResult& r, const ir::Model& m);

}  // namespace ipomdpc::emit
