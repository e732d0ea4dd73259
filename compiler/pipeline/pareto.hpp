#pragma once
// Certified value against node budget: for each budget N (ascending), the pipeline's solve and
// certify stages with bounded policy iteration of N nodes, then branch and bound over the
// deterministic controllers of at most N nodes (solve/controller/bnb.hpp; seeded with the best
// graph so far, on kParetoBnbShare of the time BPI left), then (optionally) the controller NLP warm-started from
// the best graph so far (BPI's or the search's); the best certified (deterministic, minimized)
// graph is the budget's point. A budget's point is never below a smaller budget's (a smaller
// graph fits a larger budget), nor below a graph found at a larger budget that fits it, nor below the deterministic optimum of its size when the search
// finished (it is then that optimum: `optimal`). Once the search does not finish within its
// limit at a budget, the larger budgets skip it (their spaces are larger) and their bound is the
// search's upper bound on V*(b0) (the backed-up sawtooth), which holds for every policy; without
// a search (use_bnb false), the fast informed bound at b0.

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
  std::string solver;               ///< "bpi", "bnb" or "nlp": which produced it (a smaller budget's when none beat it)
  double seconds = 0;               ///< time spent on this budget
  double bpi_stochastic_value = 0;  ///< BPI's stochastic controller value (for reference)
  /// `value` is proven the best value of a deterministic controller of at most max_nodes nodes:
  /// the branch and bound finished at this budget, or the value meets (within a relative 1e-9)
  /// an upper bound on every policy.
  bool optimal = false;
  /// No deterministic controller of at most max_nodes nodes is worth more than this at b0 (=
  /// value when optimal): the search's certified bound, or, without one, an upper bound on
  /// V*(b0): the search's sawtooth from a smaller budget, else the fast informed bound (which
  /// also replaces either of the others where it is lower).
  double bound = 0;
  std::string bound_source;  ///< "bnb", "sawtooth" or "fib"
  /// No time limit cut this budget's BPI or NLP (the search's own limit is not a cut: it is
  /// said by `optimal` and `bound`).
  bool complete = true;
  core::PolicyGraph graph;  ///< the minimized graph, with its exact values
};

struct ParetoOptions {
  bool use_nlp = true;
  bool use_bnb = true;
  int nlp_restarts = solve::kParetoNlpRestarts;
  /// Seconds for a budget's BPI, search and NLP together. A limit that cuts BPI or the NLP makes
  /// the point incomplete; one that cuts the search makes it not `optimal` (with its bound).
  std::optional<double> time_limit_per_point;
  std::optional<double> bnb_time_limit;  ///< at most this many seconds for a budget's search
};

/// The share of a budget's limit left after BPI that the search may use when the NLP follows.
inline constexpr double kParetoBnbShare = 0.75;

/// `base` holds every other solver setting (seed, progress, the controller schedules).
diag::Expected<std::vector<ParetoPoint>> ParetoFront(const ir::Model& m, std::vector<int> budgets,
                                                     const solve::SolverOptions& base, const ParetoOptions& popts);

}  // namespace ipomdpc::pipeline
