#pragma once
// One backup of the fast informed bound (Hauskrecht 2000) over a DBN (ir/dbn.hpp):
//
//   alpha'_a(s) = R(s, a) + gamma sum_z max_a' sum_s' T_a(s, s') O_a(s', z) alpha_a'(s').
//
// Where an observation component copies a state component exactly (observe x), z fixes that
// component's next value, so its factor P(s'_c = z_c | pa_c(s), a) is the same for every a'
// and leaves the max. Splitting the components into those pinned that way (P) and the rest (U):
//
//   g_a'(z, y)   = sum_{s'_U} prod_{u in U} P(s'_u | y, a) prod_{noisy o} P(z_o | s', a) alpha_a'(z_P, s'_U)
//   H(z_P, y)    = sum_{z_noisy} max_a' g_a'(z, y)
//   alpha'_a(s)  = R(s, a) + gamma sum_{z_P} prod_{c in P} P(z_c | pa_c(s), a) H(z_P, y(s))
//
// with y(s) the current values U's components read. The max is taken once per (z, y), not per
// (s, z), and the last sum is a partial T_a product by elimination (DbnTransitionProduct). Exact
// up to rounding. search_and_safety (P = everything but the drive command, y = the command):
// 330,000 operations a backup of every action against 10.5 million for the flat rows
// (FibRows), 2.4 ms against 170 ms.

#include <Eigen/Core>
#include <cstdint>
#include <memory>
#include <vector>

#include "ir/dbn.hpp"
#include "ir/dbn_product.hpp"

namespace ipomdpc::ir {

class DbnFibBackup {
 public:
  explicit DbnFibBackup(const Model& m);
  ~DbnFibBackup();

  /// False when the groups (y, z_P) or their terms would outgrow dbn_plan::MaxStage or the flat
  /// rows' size (then the flat FIB is the one to run).
  bool ok() const { return ok_; }

  /// next[a] = the FIB backup of `alpha` (A vectors over the states) for every action. With
  /// `decisions`, the maximising a' of every (a, z, y) is written there (the FIB's policy, for
  /// Apply). Not thread-safe (scratch); `run` may split the loops over workers.
  void Backup(const std::vector<Eigen::VectorXd>& alpha, std::vector<Eigen::VectorXd>* next,
              std::vector<std::vector<int32_t>>* decisions = nullptr, const RangeRunner& run = {}) const;
  /// next[a] = R_a + gamma M_pi alpha for fixed decisions (the evaluation step of a policy
  /// iteration on the FIB's MDP): the backup with each max replaced by the decided a'.
  void Apply(const std::vector<std::vector<int32_t>>& decisions, const std::vector<Eigen::VectorXd>& alpha,
             std::vector<Eigen::VectorXd>* next, const RangeRunner& run = {}) const;
  /// next[a] = M_pi alpha: Apply without R and gamma, the transition of the FIB's MDP over the
  /// pairs (s, a) under the decisions (row sums: those of T_a O_a).
  void Transition(const std::vector<std::vector<int32_t>>& decisions, const std::vector<Eigen::VectorXd>& alpha,
                  std::vector<Eigen::VectorXd>* next, const RangeRunner& run = {}) const;

  /// Operations of one Backup, and of the flat one (sum_a sum_s sum_{s' in T_a(s, .)}
  /// |O_a(s', .)| x |A|, the multiply-adds of FibRows).
  int64_t Ops() const;
  int64_t FlatOps() const { return flat_ops_; }
  int64_t MemoryBytes() const;
  /// The components z pins (exactly observed).
  const std::vector<char>& pinned() const { return pinned_; }

 private:
  struct Terms;  // per action: the groups (y, z_P) and their terms (s', noisy z slot, probability)
  void Run(const std::vector<std::vector<int32_t>>* fixed, const std::vector<Eigen::VectorXd>& alpha,
           std::vector<Eigen::VectorXd>* next, std::vector<std::vector<int32_t>>* decisions,
           const RangeRunner& run, bool affine = true) const;

  const Model& m_;
  bool ok_ = false;
  std::vector<char> pinned_;
  std::vector<std::unique_ptr<Terms>> terms_;
  std::unique_ptr<DbnTransitionProduct> product_;  ///< sums out the pinned components
  int64_t flat_ops_ = 0;
  mutable std::vector<double> alpha_t_;  ///< alpha transposed: |S| x |A|
  mutable std::vector<double> h_, out_;
};

}  // namespace ipomdpc::ir
