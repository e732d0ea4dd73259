#pragma once
// The solver interface. Every solver is a function object: settings go in the constructor
// (SolverOptions), and operator()(const ir::Model&) returns a SolveResult. Solvers see only the
// IR. The registry in solver.cpp maps --solver names to constructors.

#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "diag/diagnostic.hpp"
#include "ir/model.hpp"
#include "solve/stop.hpp"
#include "solve/value_function.hpp"

namespace ipomdpc::solve {

struct SolverOptions {
  std::string solver;                 ///< "enum", "witness", "incprune", "pbvi", ...
  std::optional<int> horizon;         ///< finite horizon; otherwise run to convergence
  double epsilon = 1e-9;              ///< exact solvers: stopping rule threshold (see docs/solvers.md)
  std::optional<double> time_limit;   ///< seconds
  double precision = 1e-3;            ///< point-based: target gap at the start belief
  int threads = 0;                    ///< 0 = hardware concurrency; results never depend on it
  uint64_t seed = 1;                  ///< root seed for every random choice
  std::string lp = "auto";            ///< LP back end for pruning: "auto", "clp", "dense" or "exact" (CGAL)
  double prune_tolerance = 1e-9;      ///< LP/dominance tolerance
  std::optional<int> max_nodes;       ///< controller solvers
  bool progress = false;              ///< progress lines on stderr
  /// Point-based solvers: called after every trial / sweep with (seconds, lower, upper) at the
  /// start belief (for benchmarks: time to a gap, bounds over time). Optional.
  std::function<void(double, double, double)> observer;
  /// Seconds the stages after the solver (extraction, evaluation, output) will need for a value
  /// function of this many vectors, as the driver estimates them: a point-based solver with a
  /// deadline stops that much before it, so that the whole command keeps its time limit.
  /// Optional; does not change results without a deadline.
  std::function<double(int64_t vectors)> finish_seconds;
};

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

/// Default solver by model size (exact for small models, point-based for large).
std::string DefaultSolverFor(const ir::Model& m);

}  // namespace ipomdpc::solve
