#pragma once
// Pieces shared by the controller solvers (bpi, nlp): one-step lookahead over a controller's node
// values, rounding a stochastic controller to a deterministic one, a monotone deterministic
// improvement pass, and the hand-over to the policy stage as a closed value function.

#include <Eigen/Core>
#include <vector>

#include "core/evaluate.hpp"
#include "core/policy_graph.hpp"
#include "ir/model.hpp"
#include "solve/solver.hpp"

namespace ipomdpc::solve::controller {

/// Evaluation options for work under `stop`: every evaluation polls it, and one cut by it returns
/// its first pass's values with an error bound (Evaluation::error_bound > 0) instead of failing.
inline core::EvaluateOptions EvaluateUnder(const StopControl& stop) {
  core::EvaluateOptions eo;
  eo.stop = &stop;
  eo.bound_when_cut = true;
  return eo;
}

/// G[a * Z + z](s, n') = sum_s' T[a](s, s') O[a](s', z) V(n', s'), for V = nodes x states.
std::vector<Eigen::MatrixXd> SuccessorValues(const ir::Model& m, const Eigen::MatrixXd& V);

/// The best deterministic one-step backup at belief b through the nodes of V.
struct Backup {
  double value = 0;
  int action = 0;
  std::vector<int> next;  ///< per observation
};
Backup BackupAt(const ir::Model& m, const std::vector<Eigen::MatrixXd>& G, const Eigen::VectorXd& b);

/// Most likely action per node and most likely successor for it per observation.
core::PolicyGraph Determinize(const core::StochasticController& c);

/// Index of the node best at b0 (ties: lowest).
int BestNodeAt(const Eigen::MatrixXd& V, const Eigen::VectorXd& b);

/// g's node values := the rows of V (nodes x states), e.g. its exact evaluation.
void SetValues(core::PolicyGraph& g, const Eigen::MatrixXd& V);

/// Deterministic local search: each node reached from b0 is replaced by the best one-step backup
/// at the belief where it is first reached, kept only when the graph's exact value at b0 rises,
/// for at most schedule.rounds passes. The start node is the node best at b0. Never lowers the
/// value; stops on `stop`.
core::PolicyGraph Polish(const ir::Model& m, core::PolicyGraph g, const StopControl& stop,
                         const PolishSchedule& schedule);

/// Deterministic growth up to `max_nodes`: repeatedly adds the best one-step backup (over the
/// current nodes) at the belief, among those reached from b0 (breadth-first, at most
/// schedule.grow_beliefs), where it gains most over the graph's value, then polishes; a new node
/// (one of the schedule.grow_candidates best) is kept only when the exact value at b0 rises.
/// Never lowers the value.
core::PolicyGraph Grow(const ir::Model& m, core::PolicyGraph g, int max_nodes, const StopControl& stop,
                       const PolishSchedule& schedule);

/// A deterministic graph with its exact values as a closed value function (node i = vector i).
ValueFunction ToValueFunction(const core::PolicyGraph& g, const Eigen::MatrixXd& V);

}  // namespace ipomdpc::solve::controller
