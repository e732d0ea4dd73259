#pragma once
// The solver and policy-stage flags `compile` and `solve` share, registered in one place with
// one help text each: --solver, --horizon, --epsilon, --precision, --time-limit, --seed,
// --threads, --lp, --prune-tolerance, --max-nodes, --restarts, --merge-tolerance, --progress,
// -q/--quiet and the debugging flag --nlp-derivative-test.

#include <CLI/CLI.hpp>
#include <optional>

#include "solve/options.hpp"

namespace ipomdpc::driver {

struct SolverFlags {
  solve::SolverOptions options;  ///< defaults from solve/options.hpp; set flags written into it
  int horizon = -1;              ///< -1: not given (and likewise below)
  double time_limit = -1;
  int max_nodes = -1;
  int restarts = -1;
  double merge_tolerance = -1;
  bool progress = false, quiet = false;

  /// The solver options the flags give (progress lines when stderr is a terminal, unless -q).
  solve::SolverOptions Options() const;
  std::optional<double> MergeTolerance() const;
};

void AddSolverFlags(CLI::App* cmd, SolverFlags& flags);

}  // namespace ipomdpc::driver
