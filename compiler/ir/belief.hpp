#pragma once
// Beliefs over a model's states and the one Bayes update every stage uses (point-based solvers,
// policy extraction, simulation, the controller solvers):
//   b'(s') = O[a](s', z) sum_s b(s) T[a](s, s') / P(z | b, a).
//
// Beliefs are sparse (sorted state indices + probabilities): a belief reachable from b0 of a
// nearly observable model lives on a handful of states (search_and_safety: 1,920 states, a few
// per belief), and RockSample[7,8]'s have at most 256 of 12,545. The update costs the nonzeros of
// the rows of T[a] at supp(b) and of O[a] at the states they reach: never O(|S|) or O(|Z|).

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "ir/model.hpp"

namespace ipomdpc::ir {

struct SparseBelief {
  std::vector<int32_t> idx;  ///< sorted state indices
  std::vector<double> val;   ///< probabilities, same length

  size_t nnz() const { return idx.size(); }
  /// sum_s b(s) v(s), summed in index order.
  double Dot(const Eigen::VectorXd& v) const {
    double s = 0;
    for (size_t k = 0; k < idx.size(); ++k) s += val[k] * v[idx[k]];
    return s;
  }
  Eigen::VectorXd Dense(int n) const;
  /// The positive entries of b.
  static SparseBelief FromDense(const Eigen::VectorXd& b);
  /// A hash of the exact contents (for merging identical beliefs).
  uint64_t Hash() const;
  bool operator==(const SparseBelief& o) const { return idx == o.idx && val == o.val; }
  /// L1 distance.
  double L1(const SparseBelief& o) const;
};

/// One successor of a belief under an action: observation, its probability, the next belief.
struct Successor {
  int z = 0;
  double p = 0;
  SparseBelief b;
};

/// The second half of an update: a predicted belief split by observation, tau(b, a, z) for every
/// z its states can emit (O[a] rows). Scratch of |Z| entries; not thread-safe.
class ObservationSplit {
 public:
  explicit ObservationSplit(const Model& m);
  /// The successors of the prediction weight[s'] at the sorted `states`, as
  /// BeliefUpdater::Successors returns them. Sets weight[s'] and mark[s'] to 0 for every s' in
  /// `states` (the caller's scratch is clean again).
  void Run(const std::vector<int32_t>& states, double* weight, char* mark, int a, std::vector<Successor>* out,
           double min_probability) const;

 private:
  const Model& m_;
  mutable std::vector<std::vector<std::pair<int32_t, double>>> bucket_;  ///< per z, touched only
  mutable std::vector<char> zmark_;
  mutable std::vector<int32_t> ztouched_;
};

/// The update with its scratch buffers (|S| + |Z| entries, touched entries only are reset).
/// Not thread-safe: one per thread.
class BeliefUpdater {
 public:
  explicit BeliefUpdater(const Model& m);

  /// tau(b, a, z) for every z with P(z | b, a) > min_probability, in increasing z. The
  /// probabilities are renormalised to sum to 1 over the successors kept.
  void Successors(const SparseBelief& b, int a, std::vector<Successor>* out, double min_probability = 0) const;

  /// tau(b, a, z) for one z into `out`; returns P(z | b, a) (0: `out` unchanged).
  double Update(const SparseBelief& b, int a, int z, SparseBelief* out) const;

  /// The predicted belief sum_s b(s) T[a](s, .), sorted, zeros dropped.
  void Predict(const SparseBelief& b, int a, SparseBelief* out) const;

 private:
  /// The predicted distribution sum_s b(s) T[a](s, .) into scratch_ at the sorted touched_.
  void Predict(const SparseBelief& b, int a) const;

  const Model& m_;
  mutable std::vector<double> scratch_;
  mutable std::vector<char> mark_;
  mutable std::vector<int32_t> touched_;
  ObservationSplit split_;
};

}  // namespace ipomdpc::ir
