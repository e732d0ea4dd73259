#pragma once
// The solver interface. Every solver is a function object: settings go in the constructor
// (SolverOptions, solve/options.hpp), and operator()(const ir::Model&, const StopControl&)
// returns a SolveResult. Solvers see only the IR. The registry in solver.cpp maps --solver names
// to constructors.

#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "core/progress.hpp"
#include "core/stop.hpp"
#include "core/value_function.hpp"
#include "diag/diagnostic.hpp"
#include "ir/model.hpp"
#include "solve/options.hpp"

namespace ipomdpc::solve {

// What a solver takes and returns, and the facilities every solver uses, are core's types
// (core/ is the layer below solve/ and policy/); solve/ names them unqualified.
using core::AlphaVector;
using core::Progress;
using core::SolveResult;
using core::SolveStats;
using core::StopControl;
using core::ValueFunction;

class Solver {
 public:
  virtual ~Solver() = default;
  /// Solves `m`; stops cleanly (best complete result so far) when `stop` says so.
  virtual diag::Expected<SolveResult> operator()(const ir::Model& m, const StopControl& stop) = 0;
};

using SolverFactory = std::function<std::unique_ptr<Solver>(const SolverOptions&)>;
/// (name, factory) pairs in the order `--help` lists them. Each family appends its solvers in
/// `void Register<Family>Solvers(SolverRegistry&)`, declared in solve/<family>/<family>_solvers.hpp.
using SolverRegistry = std::vector<std::pair<std::string, SolverFactory>>;

/// Names accepted by --solver, in the order `--help` lists them.
std::vector<std::string> SolverNames();

/// The solver named in `opts.solver`, or an error naming the known solvers.
diag::Expected<std::unique_ptr<Solver>> MakeSolver(const SolverOptions& opts);

/// The solver without --solver: incprune for an undiscounted model or a finite horizon
/// (`horizon`: --horizon; or the model's), which the point solvers ignore; mdp for a fully
/// observable model (every observation names the state); otherwise sarsop, which always returns
/// a certified policy within a time budget.
std::string DefaultSolverFor(const ir::Model& m, std::optional<int> horizon = std::nullopt);
/// "sarsop", for --help.
std::string DefaultSolverName();

/// The family of a registered solver's name.
enum class SolverFamily { kExact, kPoint, kController };
SolverFamily FamilyOf(const std::string& solver);

}  // namespace ipomdpc::solve
