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

std::string DefaultSolverName() { return "sarsop"; }

std::string DefaultSolverFor(const ir::Model& m, std::optional<int> horizon) {
  // SARSOP always has a certified policy (its lower bound's graph) and a gap, and bounds its
  // work by the gap, not by the horizon: it ends on tiny models where the exact solvers' vector
  // sets explode (a 6-state model: 45,439 vectors at epoch 13). The point-based solvers need a
  // discount below 1 and solve to convergence; an undiscounted model, or a finite horizon (the
  // model's or --horizon), gets incremental pruning, which backs up exactly that many steps.
  if (!(m.discount < 1.0) || horizon || m.horizon) return "incprune";
#ifdef IPOMDPC_HAVE_EXACT
  // Every observation names the state (an MDP): solved exactly on the states, in a graph of at
  // most |A| nodes optimal from every belief.
  if (!exact::NotFullyObservable(m)) return "mdp";
#endif
  return DefaultSolverName();
}

SolverFamily FamilyOf(const std::string& solver) {
  if (solver == "enum" || solver == "witness" || solver == "incprune" || solver == "mdp") return SolverFamily::kExact;
  if (solver == "pbvi" || solver == "perseus" || solver == "hsvi2" || solver == "sarsop") return SolverFamily::kPoint;
  return SolverFamily::kController;
}

}  // namespace ipomdpc::solve
