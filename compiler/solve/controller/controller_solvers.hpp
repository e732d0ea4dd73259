#pragma once
// Controller solvers: `--solver bpi` (bounded policy iteration, --max-nodes N, default
// ControllerOptions::bpi_max_nodes) and `--solver nlp` (fixed-size controller optimization with
// Ipopt, default ControllerOptions::nlp_max_nodes nodes; its first restart starts near BPI's
// controller of that size, the others near belief-grounded and random ones), and `--solver bnb`
// (branch and bound: the optimal deterministic controller of at most --max-nodes nodes, default
// ControllerOptions::bnb_max_nodes, or under a time limit the best found and a certified bound;
// bnb.hpp; its first incumbent is the warm start given, else BPI's graph of the same budget). Their result is the
// deterministic controller they found (SolveResult::graph, with its exact values), also as a
// closed value function (successors index the same set); stats.lower is its value at the start
// belief.

#include "solve/solver.hpp"

namespace ipomdpc::solve {

void RegisterControllerSolvers(SolverRegistry& registry);

}  // namespace ipomdpc::solve
