#pragma once
// Fixed-size controller optimization as a nonlinear program (Amato, Bernstein & Zilberstein,
// "Optimizing fixed-size stochastic controllers for POMDPs and decentralized POMDPs", JAAMAS 2010):
//   max_{V, psi, w}  sum_s b0(s) V(0, s)
//   s.t. V(q,s) = sum_a psi(q,a) R(s,a)
//                 + gamma sum_a sum_s' T(s,a,s') sum_z O(s',a,z) sum_q' w(q,a,z,q') V(q',s')
//        sum_a psi(q,a) = 1,  sum_q' w(q,a,z,q') = psi(q,a),  psi, w in [0, 1]
// with w(q,a,z,q') = P(a, q' | q, z). Solved with Ipopt (TNLP interface, exact sparse Jacobian
// and Hessian; Ipopt's headers only in nlp_problem.cpp) from several random starts (seeds from
// the root seed; restart 0 may start near a given controller); each local optimum is rounded to a
// deterministic controller of the same size, improved monotonically and evaluated exactly; the best certified
// one is returned.
//
// Starts. Near a uniformly random deterministic controller Ipopt mostly ends in a poor local
// optimum (tiger.95: "always listen", -20, from every seed tried; bench/policy/README.md). The
// restarts therefore alternate (after the warm start, when given): belief-grounded starts, where
// each node stands for one of N distinct beliefs sampled by random walks from b0, acts as QMDP
// would there and moves, per observation, to the node of the nearest belief; and purely random
// ones. A belief-grounded start is itself polished and competes, so the result is never worse.

#include <optional>
#include <string>
#include <vector>

#include "core/evaluate.hpp"
#include "diag/diagnostic.hpp"
#include "ir/model.hpp"
#include "solve/solver.hpp"

namespace ipomdpc::solve::controller {

/// One restart: how it started and what it reached (exact values at b0).
struct NlpRestart {
  std::string kind;  ///< "warm" (the given controller), "belief" (belief-grounded) or "random"
  std::optional<double> start_value;  ///< belief-grounded start, polished (it competes too)
  double stochastic_value = 0;        ///< the NLP's local optimum
  double deterministic_value = 0;     ///< its rounding, polished
};

struct NlpResult {
  core::StochasticController stochastic;  ///< best local optimum (by exact value at b0)
  double stochastic_value = 0;
  core::PolicyGraph deterministic;  ///< values = exact V
  double deterministic_value = 0;
  int restarts = 0;
  bool from_warm_start = false;  ///< no NLP optimum beat the (polished) warm start
  std::vector<NlpRestart> log;   ///< every restart that returned a solution, in order
};

/// opts.controller.max_nodes nodes (default opts.controller.nlp_max_nodes); opts.seed the root
/// seed; opts.controller.nlp.restarts starts unless time runs out; restart 0 near `warm_start`
/// when given (e.g. bounded policy iteration's result, at most max_nodes nodes).
///
/// In steps, per restart: the start (the warm start with its start node first, a belief-grounded
/// or a random controller), its exact evaluation and Ipopt from there (nlp_problem.hpp: the
/// variable layout and Ipopt's configuration), the optimum back to a controller, rounded and
/// polished; then the warm start itself competes.
diag::Expected<NlpResult> RunNlp(const ir::Model& m, const SolverOptions& opts, const StopControl& stop,
                                 const core::PolicyGraph* warm_start = nullptr);

}  // namespace ipomdpc::solve::controller
