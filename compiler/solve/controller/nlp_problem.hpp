#pragma once
// The fixed-size controller NLP (nlp_controller.hpp) as an Ipopt problem: the variable layout,
// the sparsity structure of the constraints' Jacobian and the Lagrangian's Hessian (built once
// per model and size), and one Ipopt run (in a child process, child_process.hpp). Ipopt's
// headers are confined to nlp_problem.cpp.
//
// Variables, in this order: V(q, s) (N |S|), psi(q, a) (N |A|), w(q, a, z, q') = psi(q, a)
// eta(q, a, z, q') (N |A| |Z| N). Constraints: the N |S| Bellman rows, the N rows sum_a psi = 1
// and the N |A| |Z| rows sum_q' w = psi.

#include <Eigen/Core>
#include <cstddef>
#include <memory>
#include <vector>

#include "core/evaluate.hpp"
#include "diag/diagnostic.hpp"
#include "ir/model.hpp"
#include "solve/solver.hpp"

namespace ipomdpc::solve::controller {

/// Where each variable sits in the NLP's vector x, and the conversions from and to a controller.
struct VariableLayout {
  int S = 0, A = 0, Z = 0, N = 0;
  VariableLayout(const ir::Model& m, int nodes)
      : S(m.num_states()), A(m.num_actions()), Z(m.num_observations()), N(nodes) {}
  size_t size() const { return size_t(N) * S + size_t(N) * A + size_t(N) * A * Z * N; }
  size_t V(int q, int s) const { return size_t(q) * S + s; }
  size_t Psi(int q, int a) const { return size_t(N) * S + size_t(q) * A + a; }
  /// w(q, a, z, q') at the controller's eta index c.EtaIndex(q, a, z, q').
  size_t W(size_t eta_index) const { return size_t(N) * S + size_t(N) * A + eta_index; }
  /// The point for controller `c` (N nodes) with node values `V` (N x |S|): w = psi eta.
  std::vector<double> Pack(const core::StochasticController& c, const Eigen::MatrixXd& V) const;
  /// The controller at x: psi and eta = w / psi, negative entries clipped to 0 and each
  /// distribution renormalized (no mass: uniform psi, eta a self-loop); start node 0. `shape`
  /// gives the sizes.
  core::StochasticController Unpack(const std::vector<double>& x, core::StochasticController shape) const;
};

/// The sparse products T_a diag(O_a(., z)) and the derivatives' sparsity (seconds and 0.5 GB for
/// 1,920 states and observations: built once, on the first restart that runs).
class NlpStructure;
std::shared_ptr<const NlpStructure> AnalyzeNlp(const ir::Model& m, int nodes);

/// An Ipopt run's final iterate (empty: no solution, or cut off at the deadline) and objective
/// (the start node's value at b0).
struct NlpOutcome {
  std::vector<double> x;
  double objective = 0;
};

/// One Ipopt run from x0 (feasible: V the start controller's exact values) with `settings`,
/// stopping at `stop` (Ipopt's intermediate callback; and the child process is killed 200 ms
/// after it, an iteration being uninterruptible).
diag::Expected<NlpOutcome> SolveNlp(const ir::Model& m, const NlpStructure& structure, std::vector<double> x0,
                                    const NlpSettings& settings, const StopControl& stop);

}  // namespace ipomdpc::solve::controller
