#pragma once
// The compiler as a straight list of stages, one call each, every result checked, a dump hook
// after each (STYLE.md §2, after re2c's ast_to_dfa):
//
//   LoadModel (load.hpp): file -> parse -> [ast] -> sema / validation -> [ir]   ir::Model
//   Run:                  ir::Model -> solve                                    core::SolveResult
//                         -> certify (extract, minimize, evaluate) -> [policy]  policy::Certified
//                         -> emit                                               std::string
//
// `compile --policy FILE` replaces the solve stage by the file's policy (Options::policy): no
// solver runs, and certify takes the file's vectors or graph.
//
// `ipomdpc compile` runs every stage; `ipomdpc solve` stops after certify (and writes the
// solver's own files); `ipomdpc pareto` runs solve and certify once per node budget
// (pareto.hpp). Stages never talk through globals: one type crosses each boundary.

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "core/stop.hpp"
#include "core/value_function.hpp"
#include "diag/diagnostic.hpp"
#include "emit/artifact.hpp"
#include "ir/model.hpp"
#include "policy/certify.hpp"
#include "policy/graph_json.hpp"
#include "solve/options.hpp"

namespace ipomdpc::pipeline {

/// The stages with a canonical text (--dump=ast|ir|policy): parse/ipomdp/ast_dump.hpp,
/// ir/dump.hpp, policy/dump.hpp.
enum class Stage { kAst, kIr, kPolicy };
const char* StageName(Stage s);  ///< "ast", "ir", "policy"

/// The dump hook: after each stage in `stages` its canonical text goes to `write`, and the run
/// ends after the last stage listed (so `--dump=ir` needs no solver).
struct Dumps {
  std::vector<Stage> stages;
  std::function<void(Stage, const std::string&)> write;
  bool Wants(Stage s) const;
  /// The run ends after `s`: no later stage is wanted.
  bool EndsAfter(Stage s) const;
  /// Writes the stage's text when wanted (rendering it only then); true when the run ends here.
  bool After(Stage s, const std::function<std::string()>& render) const;
};

/// What emitting adds (compile's options).
struct EmitSettings {
  emit::Format format = emit::Format::kCpp;
  std::string name_space;   ///< --namespace; empty: from the model name
  std::string safe_action;  ///< --safe-action NAME; empty: the model's first action
  emit::RuntimeKind runtime = emit::RuntimeKind::kGraph;
  emit::Layout layout = emit::Layout::kAuto;
  emit::BeliefScalar belief_scalar = emit::BeliefScalar::kFloat;
  emit::BeliefVectors belief_vectors = emit::BeliefVectors::kGraph;
};

struct Options {
  solve::SolverOptions solver;            ///< solver.solver empty: solve::DefaultSolverFor(model)
  std::optional<double> merge_tolerance;  ///< --merge-tolerance V (policy::CertifyOptions)
  /// Without merge_tolerance: a point-based solver's graph is merged within its own gap at the
  /// start belief (MergeToleranceWithinGap: a tolerance whose loss is at most the gap, at most
  /// its precision). The value lost is computed exactly and
  /// reported; the input hash gets "merge-tolerance=gap". solve and compile set it unless
  /// --merge-tolerance is given.
  bool merge_within_gap = false;
  std::optional<EmitSettings> emit;       ///< unset: the run ends after certify
  /// The caller's time budget for the solve stage (pareto: one per node budget, shared by its
  /// BPI and NLP runs) instead of solver.time_limit; certification then runs to its end, so a
  /// value is always exact. Unset: solver.time_limit bounds the whole run (PostSolveReserve).
  const core::StopControl* budget = nullptr;
  /// When the command started (the driver's, before loading the model): solver.time_limit then
  /// counts from it, so that the whole command keeps it. Unset: from the call of Run.
  std::optional<core::StopControl::Clock::time_point> started;
  /// --max-memory in bytes: the point-based solvers keep the process within it
  /// (PointOptions::max_memory, when that is not set). 0: 80% of RAM (sema::DefaultMaxMemory).
  uint64_t max_memory = 0;
  /// The caller writes the solver's own files after the run (solve -o): the point solvers'
  /// finish_seconds counts writing their vectors.
  bool writes_solver_files = false;
  /// compile --policy FILE (policy::ReadPolicyFile): this policy instead of a solver's; no
  /// solver runs. Vectors (.policy, .alpha, JSON vectors) are certified as a solver's would be;
  /// when the graph extracted from them is worth less at b0 than they are (vectors come without
  /// plans), point backups at the beliefs their policy reaches give it plans
  /// (solve/point/improve.hpp) and the better graph is kept. A graph with node values (an
  /// ipomdpc JSON graph, minimized when it was saved) is kept node for node and evaluated
  /// exactly, its recorded certified value kept when this evaluation agrees to 1e-9, so every
  /// format drawn from it shows the same graph; a graph without them (a .pg) is minimized
  /// first. The stamped solver is the file's.
  const policy::PolicyJson* policy = nullptr;
  /// Also emit the certified graph as JSON (Result::policy_json): compile --save-policy.
  bool save_policy = false;
  Dumps dumps;
};

/// Why a run is not complete.
enum class Cut { kNone, kTimeLimit, kInterrupt };

struct Result {
  std::string solver;                          ///< the solver that ran
  /// The run ended on its own: the solver stopped by its own rule (converged, its horizon, its
  /// gap) and the graph's value is exact. Otherwise `cut` says what stopped it; the policy is
  /// still the best certified one found (certified->certified_value, or value_bounds).
  bool complete = false;
  Cut cut = Cut::kNone;
  /// The merge tolerance used (merge_tolerance, or the one within the solver's gap).
  std::optional<double> merge_tolerance;
  core::SolveResult solved;                    ///< the solve stage's output
  std::optional<policy::Certified> certified;  ///< unset only without emit, for an empty value function
  std::optional<int> certified_horizon;        ///< the horizon certification evaluated over
  int safe_action = 0;                         ///< index of the resolved --safe-action (emit)
  std::string text;                            ///< the emitted file (emit)
  std::string policy_json;                     ///< with save_policy: the graph as --format json (emit)
  /// Remarks for stderr, one "ipomdpc: note/warning: ..." line each: the solver stopping early
  /// (emit), then certification's notes.
  std::string notes;
  bool ended_after_dump = false;  ///< the dump hook ended the run before its last stage
};

/// Solve, certify and (with options.emit) emit. Errors: unknown solver or --safe-action, the
/// solver's, extraction's, the emitter's.
diag::Expected<Result> Run(const ir::Model& m, const Options& options);

/// --safe-action NAME as an action index (0 when NAME is empty); a usage error naming the
/// closest action otherwise.
diag::Expected<int> ResolveSafeAction(const ir::Model& m, const std::string& name);

/// Canonical "key=value" lines of every option that changes the emitted output; hashed into the
/// header with the model (the input hash). Needs options.emit.
std::string CanonicalOptions(const Options& options, const std::string& solver);

/// The tolerance of Options::merge_within_gap for a point-based solver's result: its final gap
/// at the start belief (upper - lower, at most `precision`, its target) times
/// (1 - discount) / discount, so that the value lost by merging stays within the gap; unset
/// without both bounds.
std::optional<double> MergeToleranceWithinGap(const core::SolveStats& stats, double precision, double discount);

/// Seconds of --time-limit kept from the solver for extraction, minimization, exact evaluation
/// and emission (a tenth, at least 0.3 s or a quarter of a shorter limit, at most 1 s); those
/// stages stop at the limit itself.
double PostSolveReserve(double time_limit);

/// What the stages after a point-based solver will take for this many vectors on m (seconds):
/// the default of PointOptions::finish_seconds in Run. `writes_vectors`: the vectors are also
/// written out (solve -o).
double FinishSecondsEstimate(const ir::Model& m, int64_t vectors, bool writes_vectors);

}  // namespace ipomdpc::pipeline
