#pragma once
// Pieces shared by the controller solvers (bpi, nlp): one-step lookahead over a controller's node
// values, rounding a stochastic controller to a deterministic one, a monotone deterministic
// improvement pass, and the hand-over to the policy stage as a closed value function.

#include <Eigen/Core>
#include <vector>

#include "ir/model.hpp"
#include "policy/evaluate.hpp"
#include "policy/policy_graph.hpp"
#include "solve/stop.hpp"
#include "solve/value_function.hpp"

namespace ipomdpc::solve::controller {

/// Evaluation options for work under `stop`: every evaluation polls it, and one cut by it returns
/// its first pass's values with an error bound (Evaluation::error_bound > 0) instead of failing.
inline policy::EvaluateOptions EvaluateUnder(const StopControl& stop) {
  policy::EvaluateOptions eo;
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
policy::PolicyGraph Determinize(const policy::StochasticController& c);

/// Index of the node best at b0 (ties: lowest).
int BestNodeAt(const Eigen::MatrixXd& V, const Eigen::VectorXd& b);

/// Deterministic local search: each node reached from b0 is replaced by the best one-step backup
/// at the belief where it is first reached, kept only when the graph's exact value at b0 rises.
/// The start node is the node best at b0. Never lowers the value; stops on `stop`.
policy::PolicyGraph Polish(const ir::Model& m, policy::PolicyGraph g, const StopControl& stop,
                           int max_rounds = 30);

/// Deterministic growth up to `max_nodes`: repeatedly adds the best one-step backup (over the
/// current nodes) at the belief, among those reached from b0 (breadth-first, at most 128), where
/// it gains most over the graph's value, then polishes; a new node is kept only when the exact
/// value at b0 rises. Never lowers the value.
policy::PolicyGraph Grow(const ir::Model& m, policy::PolicyGraph g, int max_nodes, const StopControl& stop);

/// A deterministic graph with its exact values as a closed value function (node i = vector i).
ValueFunction ToValueFunction(const policy::PolicyGraph& g, const Eigen::MatrixXd& V);

}  // namespace ipomdpc::solve::controller
