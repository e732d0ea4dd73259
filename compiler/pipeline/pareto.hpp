#pragma once
// Certified value against node budget: for each budget N (ascending), the pipeline's solve and
// certify stages with bounded policy iteration of N nodes, then (optionally) with the controller
// NLP warm-started from BPI's graph; the better certified (deterministic, minimized) graph is the
// budget's point. A budget's point is never below a smaller budget's (a smaller graph fits a
// larger budget).

#include <optional>
#include <string>
#include <vector>

#include "core/policy_graph.hpp"
#include "diag/diagnostic.hpp"
#include "ir/model.hpp"
#include "solve/options.hpp"

namespace ipomdpc::pipeline {

struct ParetoPoint {
  int max_nodes = 0;                ///< the budget
  int nodes = 0;                    ///< nodes of the minimized graph (<= max_nodes)
  double value = 0;                 ///< its exact value at the start belief
  std::string solver;               ///< "bpi" or "nlp": which produced it
  double seconds = 0;               ///< time spent on this budget
  double bpi_stochastic_value = 0;  ///< BPI's stochastic controller value (for reference)
  core::PolicyGraph graph;          ///< the minimized graph, with its exact values
};

struct ParetoOptions {
  bool use_nlp = true;
  int nlp_restarts = solve::kParetoNlpRestarts;
  std::optional<double> time_limit_per_point;  ///< seconds, for a budget's BPI and NLP together
};

/// `base` holds every other solver setting (seed, progress, the controller schedules).
diag::Expected<std::vector<ParetoPoint>> ParetoFront(const ir::Model& m, std::vector<int> budgets,
                                                     const solve::SolverOptions& base, const ParetoOptions& popts);

}  // namespace ipomdpc::pipeline
