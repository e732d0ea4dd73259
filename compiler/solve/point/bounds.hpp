#pragma once
// Initial bounds on the optimal value function of a POMDP.
//   Upper: MDP value iteration (V_MDP . b), QMDP (max_a Q_MDP(., a) . b), and the fast informed
//          bound FIB (Hauskrecht 2000): alpha_a = R_a + gamma sum_z max_a' T_a O_a,z alpha_a'.
//   Lower: the best blind policy (always the same action; Hauskrecht 1997).
// MDP and blind iterations start from a constant that is itself a bound (R_max / (1 - gamma)
// above, R_min / (1 - gamma) below), the FIB from QMDP, and the operators are monotone, so every
// iterate is a valid bound, converged or not (MDP >= QMDP >= FIB at every iterate); iteration
// stops at `tolerance` (sup-norm change), `max_iterations` or the stop.

#include <Eigen/Core>
#include <vector>

#include "ir/model.hpp"
#include "solve/point/belief.hpp"
#include "solve/solver.hpp"

namespace ipomdpc::solve::point {

struct BoundOptions {
  double tolerance = 1e-9;
  int max_iterations = 100000;
};

/// One vector per action (|A| vectors, |S| each), plus how the iteration ended.
struct ActionVectors {
  std::vector<Eigen::VectorXd> vectors;
  int iterations = 0;
  double residual = 0;  ///< last sup-norm change
  /// max_a vectors[a] . b
  double ValueAt(const SparseBelief& b) const;
  double ValueAt(const Eigen::VectorXd& b) const;
};

/// The MDP's optimal state values V_MDP (upper bound V_MDP . b).
Eigen::VectorXd MdpValues(const PointModel& pm, const BoundOptions& opts = {},
                          const StopControl* stop = nullptr);
/// QMDP: Q_MDP(., a) = R_a + gamma T_a V_MDP.
ActionVectors QmdpVectors(const PointModel& pm, const Eigen::VectorXd& v_mdp);
/// The fast informed bound, iterated from `start` (upper-bounding vectors, one per action) or,
/// without it, from QMDP; every iterate is an upper bound no higher than its start. Cost per
/// sweep O(sum_a nnz(T_a) x (nonzeros per row of O_a) x |A|), independent of |Z|.
ActionVectors FibVectors(const PointModel& pm, const BoundOptions& opts = {},
                         const StopControl* stop = nullptr, const ActionVectors* start = nullptr);
/// The value of always taking action a, per action (a lower bound: max_a alpha_a . b).
ActionVectors BlindPolicyVectors(const PointModel& pm, const BoundOptions& opts = {},
                                 const StopControl* stop = nullptr);

/// The initial bounds at the start belief, for `ipomdpc bounds` and the solvers' reports.
struct InitialBounds {
  double mdp = 0, qmdp = 0, fib = 0;  ///< upper bounds: MDP >= QMDP >= FIB >= V*(b0)
  double blind = 0;                   ///< lower bound: the best blind policy
  int blind_action = 0;               ///< its action
  int fib_iterations = 0, blind_iterations = 0;
  double fib_residual = 0, blind_residual = 0;
};
InitialBounds ComputeInitialBounds(const ir::Model& m, const StopControl* stop = nullptr, int threads = 1,
                                   ir::KernelMode kernels = ir::KernelMode::kAuto);

}  // namespace ipomdpc::solve::point
