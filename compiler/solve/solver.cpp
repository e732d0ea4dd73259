#include "solve/solver.hpp"


// Each solver family registers its constructors here (one line each).
#if __has_include("solve/exact/exact_solvers.hpp")
#include "solve/exact/exact_solvers.hpp"
#include "solve/exact/mdp.hpp"
#define IPOMDPC_HAVE_EXACT 1
#endif
#if __has_include("solve/point/point_solvers.hpp")
#include "solve/point/point_solvers.hpp"
#define IPOMDPC_HAVE_POINT 1
#endif
#if __has_include("solve/controller/controller_solvers.hpp")
#include "solve/controller/controller_solvers.hpp"
#define IPOMDPC_HAVE_CONTROLLER 1
#endif

namespace ipomdpc::solve {

namespace {
const SolverRegistry& Registry() {
  static const SolverRegistry registry = [] {
    SolverRegistry r;
#ifdef IPOMDPC_HAVE_EXACT
    RegisterExactSolvers(r);
#endif
#ifdef IPOMDPC_HAVE_POINT
    RegisterPointSolvers(r);
#endif
#ifdef IPOMDPC_HAVE_CONTROLLER
    RegisterControllerSolvers(r);
#endif
    return r;
  }();
  return registry;
}
}  // namespace

std::vector<std::string> SolverNames() {
  std::vector<std::string> names;
  for (const auto& [name, factory] : Registry()) names.push_back(name);
  return names;
}

diag::Expected<std::unique_ptr<Solver>> MakeSolver(const SolverOptions& opts) {
  for (const auto& [name, factory] : Registry())
    if (name == opts.solver) return factory(opts);
  std::string known;
  for (const auto& n : SolverNames()) known += (known.empty() ? "" : ", ") + n;
  std::string hint = diag::DidYouMean(opts.solver, SolverNames());
  return diag::Error("unknown solver '" + opts.solver + "'" + (hint.empty() ? "" : "; " + hint) +
                     " (known: " + known + ")");
}

std::string DefaultSolverFor(const ir::Model& m) {
  // Exact incremental pruning is practical for tens of states; beyond that, point-based, unless
  // every observation names the state (an MDP, solved exactly on the states).
  if (m.num_states() <= 64 && m.num_observations() <= 16) return "incprune";
#ifdef IPOMDPC_HAVE_EXACT
  if (!exact::NotFullyObservable(m)) return "mdp";
#endif
  return "sarsop";
}

}  // namespace ipomdpc::solve
