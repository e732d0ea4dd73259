#pragma once
// The policy stage in one call, as the pipeline (pipeline/pipeline.hpp) runs it for `ipomdpc
// solve`, `compile` and `pareto`:
//   value function (or a solver's graph) -> Extract -> Minimize (optionally merging within a
//   tolerance) -> Evaluate.
// The graph handed on is the minimized one, its values its exact values; its certified value is
// the exact value at the start belief. With a merge tolerance the exact minimized graph is
// evaluated too, so the value lost by merging is the difference of two exact evaluations.

#include <optional>
#include <string>
#include <utility>

#include "core/evaluate.hpp"
#include "core/policy_graph.hpp"
#include "core/value_function.hpp"
#include "diag/diagnostic.hpp"
#include "ir/model.hpp"
#include "policy/extract.hpp"

namespace ipomdpc::policy {

struct CertifyOptions {
  /// Merge nodes with the same action whose value vectors differ by at most this (max norm);
  /// see MinimizeOptions. Unset: exact minimization only.
  std::optional<double> merge_tolerance;
  /// Horizon and time budget of every evaluation (EvaluateOptions).
  core::EvaluateOptions eval;
};

struct Certified {
  core::PolicyGraph graph;        ///< minimized (and merged); values = exact values when evaluated
  ExtractReport extract;    ///< extraction's report (closed, lost value, ...)
  int extracted_nodes = 0;  ///< reachable nodes of the extracted graph
  int minimized_nodes = 0;  ///< nodes after exact (Hopcroft) minimization, before merging
  /// Exact value of `graph` at the start belief (maximization sense, as ir::Model's rewards);
  /// unset when evaluation failed (the reason is in `notes`).
  std::optional<double> certified_value;
  /// When the exact evaluation was cut by the time limit (or Ctrl-C) after at least one
  /// value-iteration sweep: bounds [lower, upper] on the graph's value at the start belief
  /// (maximization sense; Evaluation::error_bound), with certified_value unset.
  std::optional<std::pair<double, double>> value_bounds;
  /// With a merge tolerance: the exact minimized graph's value, and that minus certified_value
  /// (positive when merging lost value; may be negative: a merged graph can be better).
  std::optional<double> value_before_merge;
  std::optional<double> value_lost;
  std::string notes;  ///< remarks for stderr, one "ipomdpc: note/warning: ..." line each
};

/// Errors only when extraction fails (empty or malformed value function); evaluation failures
/// leave certified_value unset and say why in `notes`.
diag::Expected<Certified> Certify(const ir::Model& m, const core::ValueFunction& vf,
                                  const CertifyOptions& opts = {});

/// A solver's result: its own graph when it has one (the controller solvers), else its value
/// function.
diag::Expected<Certified> Certify(const ir::Model& m, const core::SolveResult& solved,
                                  const CertifyOptions& opts = {});

}  // namespace ipomdpc::policy
