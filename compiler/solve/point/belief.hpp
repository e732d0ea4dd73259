#pragma once
// Shared kernels of the point-based solvers: the belief update tau(b, a, z) for every observation
// at once (ir/belief.hpp), the point backup of one alpha vector, and the parallel loops of the
// bound sweeps. Alpha vectors are dense: they are the result of T_a times a dense vector and are
// dense in general.
//
// Nothing here costs O(|Z|) per call: a belief's successors are found from the rows of T_a and
// O_a that its support reaches (search_and_safety has 1,920 observations of which a successor
// belief reaches about 3), and a backup names only the observations that are possible at its
// belief (every other observation takes one fallback vector).

#include <Eigen/Core>
#include <cstdint>
#include <functional>
#include <memory>
#include <vector>

#include "ir/belief.hpp"
#include "ir/dbn_choice.hpp"
#include "ir/model.hpp"
#include "solve/solver.hpp"
#include "solve/worker_pool.hpp"

namespace ipomdpc::solve::point {

using ir::SparseBelief;
using ir::Successor;

/// Successors below this probability are dropped (rounding noise would grow the belief tree).
inline constexpr double kMinObservationProbability = 1e-14;

/// The vector a backup takes for observation z (the others take the fallback).
struct ObservationChoice {
  int z = 0;
  const Eigen::VectorXd* alpha = nullptr;
};

/// The model as the point-based solvers use it. Not thread-safe (scratch buffers); its own
/// parallel loops (ForRows) use per-worker scratch.
///
/// On a large model with a DBN (ir/dbn_choice.hpp) T_a w runs by elimination over the CPTs and
/// each belief update takes the flat or the factored kernel, whichever is estimated faster at
/// its belief; both agree with the flat kernels to rounding, and the choice depends on the model
/// and the belief only (never on a clock or the thread count).
class PointModel {
 public:
  /// `threads`: workers for the dense kernels (T_a w, the bound sweeps) of large models; the
  /// results are the same bytes for every thread count (each row is computed by the same code).
  /// `kernels`: how the kernels of a model with factors are chosen (ir/dbn_choice.hpp).
  explicit PointModel(const ir::Model& m, int threads = 1, ir::KernelMode kernels = ir::KernelMode::kAuto);
  ~PointModel();
  const ir::Model& model() const { return m_; }
  int num_states() const { return S_; }
  int num_actions() const { return A_; }
  int num_observations() const { return Z_; }
  double discount() const { return gamma_; }
  const Eigen::VectorXd& RewardVector(int a) const { return r_[a]; }
  double Reward(const SparseBelief& b, int a) const { return b.Dot(r_[a]); }
  double MinReward() const { return r_min_; }
  double MaxReward() const { return r_max_; }

  /// tau(b, a, z) for every z with P(z | b, a) > 0, in increasing z. Probabilities sum to 1.
  /// Cost: the nonzeros of the rows of T_a at supp(b) and of O_a at the states they reach.
  void Successors(const SparseBelief& b, int a, std::vector<Successor>* out) const;

  /// R_a + gamma * T_a * sum_z O_a(., z) .* alpha_z, where alpha_z is the vector `chosen` names
  /// for z, or `fallback` for every z it does not name. Cost O(nnz O_a + nnz T_a + |chosen|).
  Eigen::VectorXd BackupVector(int a, const Eigen::VectorXd& fallback,
                               const std::vector<ObservationChoice>& chosen) const;

  /// out = T_a * v, rows split over the workers when T_a is large (by elimination when
  /// factored_product()).
  void MultiplyT(int a, const Eigen::VectorXd& v, Eigen::VectorXd* out) const;
  /// Whether MultiplyT runs by elimination over the model's DBN.
  bool factored_product() const { return product_ != nullptr; }
  /// out(s) = (T_pi(s) v)(s) for a policy pi (one action per state): with factored_product(),
  /// one elimination per action the policy takes; else the rows of the flat T.
  void MultiplyPolicy(const std::vector<int>& pi, const Eigen::VectorXd& v, Eigen::VectorXd* out) const;
  /// Largest row sum of T_a, at least 1 (the mass the iterative solves certify with).
  double TransitionMass(int a) const { return t_mass_[a]; }
  /// The belief update (flat, or flat and factored chosen per belief).
  const ir::ChosenBeliefUpdater& updater() const { return updater_; }
  /// The factored FIB backup when ir::MakeFibBackup picks it (made on first use), else null.
  const ir::DbnFibBackup* fib() const;
  /// Runs fn over [0, n) as ForRows does (for the factored kernels' loops).
  ir::RangeRunner Runner() const;
  /// Fills the kernel fields of `st` (which kernels ran, belief updates per kernel).
  void ReportKernels(SolveStats* st) const;

  /// Runs fn(begin, end, worker) over consecutive ranges of [0, n) that together cover it, on
  /// the workers when `work` (an estimate of the loop's operations) makes that worth a wake-up.
  /// fn must write only rows in its range (and worker-private scratch `worker` < workers()).
  void ForRows(int n, int64_t work, const std::function<void(int, int, int)>& fn) const;
  /// Runs fn(task, worker) for every task in [0, n), on the workers when `work` (operations in
  /// all) makes that worth it. Tasks must write only their own results.
  void RunTasks(int n, int64_t work, const std::function<void(int, int)>& fn) const;
  int workers() const { return pool_ ? pool_->size() : 1; }
  /// The workers (null with one thread).
  WorkerPool* pool() const { return pool_.get(); }

  const ir::SparseMatrix& T(int a) const { return m_.T[a]; }
  const ir::SparseMatrix& O(int a) const { return m_.O[a]; }

 private:
  const ir::Model& m_;
  int S_, A_, Z_;
  double gamma_;
  std::vector<Eigen::VectorXd> r_;
  double r_min_ = 0, r_max_ = 0;
  std::unique_ptr<WorkerPool> pool_;
  ir::ChosenBeliefUpdater updater_;
  std::unique_ptr<ir::DbnTransitionProduct> product_;  ///< null: T_a w flat
  std::vector<double> t_mass_;
  mutable std::vector<Eigen::VectorXd> policy_scratch_;
  mutable std::unique_ptr<ir::DbnFibBackup> fib_;
  mutable bool fib_chosen_ = false;
  ir::KernelMode kernels_;
  mutable std::vector<int32_t> slot_;  ///< per z: index into a backup's `chosen`, or -1
  mutable Eigen::VectorXd w_;
};

}  // namespace ipomdpc::solve::point
