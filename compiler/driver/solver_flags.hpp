#pragma once
// The solver and policy-stage flags `compile` and `solve` share, registered in one place with
// one help text each: --solver, --horizon, --epsilon, --precision, --time-limit, --seed,
// --threads, --lp, --prune-tolerance, --max-nodes, --restarts, --merge-tolerance, --progress,
// -q/--quiet and the debugging flag --nlp-derivative-test.

#include <CLI/CLI.hpp>
#include <optional>

#include "ir/model.hpp"
#include "pipeline/pipeline.hpp"
#include "solve/options.hpp"

namespace ipomdpc::driver {

/// A --time-limit flag's value as a limit: not given (< 0) the default
/// solve::kDefaultTimeLimitSeconds, 0 none, else the seconds given.
std::optional<double> TimeLimitFromFlag(double given);

struct SolverFlags {
  solve::SolverOptions options;  ///< defaults from solve/options.hpp; set flags written into it
  int horizon = -1;              ///< -1: not given (and likewise below)
  double time_limit = -1;        ///< not given: solve::kDefaultTimeLimitSeconds; 0: no limit
  int max_nodes = -1;
  int restarts = -1;
  double merge_tolerance = -1;
  bool progress = false, quiet = false;
  bool write_partial = false;  ///< --write-partial: write the outputs of a run cut short

  /// The solver options the flags give (progress lines when stderr is a terminal, unless -q).
  solve::SolverOptions Options() const;
  /// --merge-tolerance V (unset for 0: the graph kept whole, and when not given).
  std::optional<double> MergeTolerance() const;
  /// Point-based graphs are merged within the solver's gap (pipeline::Options::merge_within_gap):
  /// unless --merge-tolerance was given.
  bool MergeWithinGap() const { return merge_tolerance < 0; }
  /// "ipomdpc: note: ..." saying the defaults this run takes (solver, time budget), or empty
  /// when both were given or under -q.
  std::string DefaultsNote(const std::string& solver) const;
};

void AddSolverFlags(CLI::App* cmd, SolverFlags& flags);

/// A run that is not complete (pipeline::Result::complete): says on stderr what cut it, what its
/// policy is worth and whether the outputs are written (`what`: "the header", "the files");
/// returns kExitPartial or kExitInterrupted. A complete run: kExitOk, nothing printed.
int ReportCut(const SolverFlags& flags, const pipeline::Result& r, const ir::Model& m, const std::string& what);

}  // namespace ipomdpc::driver
