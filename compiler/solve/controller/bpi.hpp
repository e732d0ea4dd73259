#pragma once
// Bounded policy iteration (Poupart & Boutilier, NIPS 2003): a stochastic finite-state
// controller improved node by node with an LP (the node's action and successor distributions
// that raise its value vector uniformly by the most), grown by escape nodes (one-step lookahead
// backups at the LP's tangent beliefs and at beliefs reachable from b0) up to a node budget.
// The result handed on is deterministic: the stochastic controller rounded (most likely action
// and successors), improved by a monotone deterministic pass, grown with deterministic backup
// nodes up to the budget where that raises the value at b0 (Grow), and evaluated exactly.
//
// RunBpi, in steps: the initial controller (the best one-action self-loop at b0); then, until the
// schedule (SolverOptions::controller.bpi) ends it, evaluate and improve every node by its LP;
// when no node improves (or the value at b0 stalls), escape: add the best deterministic backups
// at the LPs' tangent beliefs and at beliefs reached from b0; finally the deterministic finish.
// Each iteration costs an exact evaluation (|S| N unknowns) and N LPs of |S| + 1 + |A||Z| rows and
// 1 + |A| + |A||Z|N columns.

#include "core/evaluate.hpp"
#include "diag/diagnostic.hpp"
#include "ir/model.hpp"
#include "solve/solver.hpp"

namespace ipomdpc::solve::controller {

struct BpiResult {
  core::StochasticController stochastic;
  double stochastic_value = 0;      ///< exact value of the stochastic controller at b0
  core::PolicyGraph deterministic;  ///< at most max_nodes nodes, values = exact V
  double deterministic_value = 0;   ///< exact value at b0
  int iterations = 0;
};

/// opts.controller.max_nodes nodes at most (default opts.controller.bpi_max_nodes), on the
/// schedule opts.controller.bpi; the finish follows opts.controller.polish.
diag::Expected<BpiResult> RunBpi(const ir::Model& m, const SolverOptions& opts, const StopControl& stop);

}  // namespace ipomdpc::solve::controller
