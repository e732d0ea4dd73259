#pragma once
// Exact value iteration over sets of alpha vectors: V_0 = {0}, V_{n+1} = backup(V_n), where the
// backup (enumeration, incremental pruning or witness) returns the parsimonious set.
//
// Stopping rule (pomdp-solve's "weak" rule, its default, so epochs and values are comparable):
//   weak(V_{n+1}, V_n) = max_{x in V_{n+1}} min_{y in V_n} max_s |x(s) - y(s)|
//   stop when weak <= epsilon * (1 - gamma) / (2 gamma).
// Every x is then within that of some y everywhere, so V_{n+1} <= V_n + weak; with the
// symmetric bound (reported as bellman_residual) the greedy policy of V_{n+1} is epsilon-optimal
// (Puterman 6.3.1). --horizon N runs exactly N backups instead. See docs/solvers.md.

#include <Eigen/Core>
#include <functional>
#include <string>
#include <vector>

#include "diag/diagnostic.hpp"
#include "ir/model.hpp"
#include "solve/exact/backup.hpp"
#include "solve/solver.hpp"

namespace ipomdpc::solve::exact {

/// `--lp auto` uses the dense back end up to this many states, CLP above.
inline constexpr int kDenseLpMaxStates = 64;

/// One DP backup: next = prune(H prev). Returns false when stopped (next is then garbage) or
/// when it failed (ctx.error set).
using BackupFn = std::function<bool(const VectorSet& prev, BackupContext& ctx, VectorSet* next)>;

/// max_{x in cur} min_{y in prev} ||x - y||_inf (pomdp-solve's weakBound).
double WeakBound(const Eigen::MatrixXd& cur, const Eigen::MatrixXd& prev);

/// Whether a vector set whose sizes after each epoch are `sizes` is exploding: past a few
/// thousand vectors and 4x larger than two epochs before (the loop says so once, while it runs).
bool VectorSetExploding(const std::vector<int>& sizes);

/// The value-iteration loop shared by the exact solvers.
diag::Expected<SolveResult> RunValueIteration(const ir::Model& m, const SolverOptions& opts,
                                              const StopControl& stop, const BackupFn& backup);

/// Converts a VectorSet to the hand-off type. When `close` is set, successors that index `prev`
/// are mapped to the nearest vector (sup norm, lowest index on ties) of `v` itself.
ValueFunction ToValueFunction(const VectorSet& v, const VectorSet* prev, bool close);

}  // namespace ipomdpc::solve::exact
