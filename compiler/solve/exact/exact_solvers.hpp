#pragma once
// The exact solver family: --solver enum | witness | incprune (value iteration over alpha-vector
// sets with LP pruning; see docs/solvers.md), and mdp for fully observable models (mdp.hpp).

#include "solve/solver.hpp"

namespace ipomdpc::solve {

/// Appends ("incprune", ...), ("witness", ...), ("enum", ...), ("mdp", ...) to the registry.
void RegisterExactSolvers(SolverRegistry& registry);

}  // namespace ipomdpc::solve
