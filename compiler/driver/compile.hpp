#pragma once
// The `ipomdpc compile` recipe, one call per stage:
//   ir::Model -> solve -> policy::Extract -> policy::Minimize -> policy::Evaluate -> emit.
// Separate from cmd_compile.cpp (which loads the model and writes the file) so tests and other
// commands can run the same pipeline on a model in memory.

#include <optional>
#include <string>

#include "diag/diagnostic.hpp"
#include "emit/artifact.hpp"
#include "ir/model.hpp"
#include "policy/policy_graph.hpp"
#include "solve/solver.hpp"

namespace ipomdpc::driver {

struct CompileOptions {
  emit::Format format = emit::Format::kCpp;
  std::string solver;          ///< empty: solve::DefaultSolverFor(model)
  std::string name_space;      ///< --namespace
  std::string safe_action;     ///< --safe-action NAME; empty: the model's first action
  emit::RuntimeKind runtime = emit::RuntimeKind::kGraph;
  emit::Layout layout = emit::Layout::kAuto;
  emit::BeliefScalar belief_scalar = emit::BeliefScalar::kFloat;
  solve::SolverOptions solver_options;  ///< solver name is filled in from `solver`
  std::optional<double> merge_tolerance;  ///< --merge-tolerance V (policy::CertifyOptions)
};

struct CompileResult {
  std::string text;           ///< the emitted file
  policy::PolicyGraph graph;  ///< the minimized graph the text encodes
  std::optional<double> certified_value;
  std::optional<double> value_lost;  ///< exact value lost by --merge-tolerance (certified before - after)
  std::string solver;
  int safe_action = 0;        ///< index of the resolved --safe-action
  std::string notes;          ///< extraction/evaluation remarks for stderr (may be empty)
};

/// Canonical "key=value" lines of every option that changes the output; hashed into the header.
std::string CanonicalOptions(const CompileOptions& opts, const std::string& solver);

diag::Expected<CompileResult> Compile(const ir::Model& m, const CompileOptions& opts);

/// Seconds of --time-limit kept from the solver for extraction, minimization, exact evaluation
/// and emission (a tenth, at least 0.3 s or a quarter of a shorter limit, at most 1 s); those
/// stages stop at the limit itself.
double PostSolveReserve(double time_limit);

/// What the stages after a point-based solver will take for this many vectors on m (seconds):
/// SolverOptions::finish_seconds. `writes_vectors`: the vectors are also written out (solve -o).
double FinishSecondsEstimate(const ir::Model& m, int64_t vectors, bool writes_vectors);

}  // namespace ipomdpc::driver
