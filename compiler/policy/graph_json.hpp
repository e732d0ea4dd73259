#pragma once
// The policy-graph JSON file: written by `ipomdpc compile --format json` (emit/graph_emitters.cpp
// adds the keys a generated header stamps to PolicyGraphJson's object) and read back by
// `ipomdpc simulate --policy FILE.json`.
//
// Schema "ipomdpc-policy-graph", version 1 (keys in this order; arrays in node order):
//   {
//     "format": "ipomdpc-policy-graph",
//     "version": 1,
//     "generator": "ipomdpc <version>",        (optional)
//     "model": "<model name>",
//     "model_hash": "<ir::ModelHash, 64 hex>",
//     "discount": 0.95,
//     "states": ["tiger-left", ...], "actions": ["listen", ...], "observations": [...],
//     "start": 0,                              index of the start node
//     "nodes": [
//       {"action": 0, "next": [1, 2], "value": [19.37, 19.37]},   next: per observation
//       ...                                                       value: optional, per state
//     ]
//   }
// Readers accept "action" as an index or an action name, and ignore keys they do not know.
// Doubles are written in shortest round-trip form, so reading gives back the same numbers.
//
// Alpha-vector policies use schema "ipomdpc-alpha-vectors", version 1:
//   {"format": "ipomdpc-alpha-vectors", "version": 1, "model": ..., "model_hash": ...,
//    "vectors": [{"action": 0, "values": [...]}, ...]}
// and `ipomdpc solve -o PREFIX` writes PREFIX.json with schema "ipomdpc-solve", version 1: the
// solver's summary (emit::SolveSummaryJson) and its "vectors" with "values" in the model's sense
// (costs for "values": "cost"), read as an alpha-vector set.

#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "core/policy_graph.hpp"
#include "core/value_function.hpp"
#include "diag/diagnostic.hpp"
#include "ir/model.hpp"

namespace ipomdpc::policy {

/// The schema's object, keys in the order above ("generator" only when not empty).
nlohmann::ordered_json PolicyGraphJson(const ir::Model& m, const core::PolicyGraph& g,
                                       const std::string& generator = "");

/// JSON text (2-space indent, trailing newline), deterministic for the same inputs.
std::string WritePolicyGraphJson(const ir::Model& m, const core::PolicyGraph& g, const std::string& generator = "");
std::string WriteAlphaVectorsJson(const ir::Model& m, const core::ValueFunction& vf,
                                  const std::string& generator = "");

/// A policy file's content: a graph or an alpha-vector set.
struct PolicyJson {
  bool is_graph = true;
  core::PolicyGraph graph;
  core::ValueFunction vectors;
  /// What made it: a graph JSON's "solver" (else the kind of file, e.g. "pomdpsol").
  std::string solver;
  /// A graph JSON's "certified_value", when it records one.
  std::optional<double> certified_value;
  /// A graph JSON's "run_complete" (true when absent) and "run_cut_by": the run that saved the
  /// policy was cut short, which the outputs drawn from it record too.
  bool run_complete = true;
  std::string run_cut_by;
};

/// Parses either schema and checks it against `m` (sizes; names and "model_hash" when present).
/// Errors point into the file (file:line:col) where they can.
diag::Expected<PolicyJson> ReadPolicyJson(const std::shared_ptr<const diag::SourceFile>& file,
                                          const ir::Model& m);

}  // namespace ipomdpc::policy
