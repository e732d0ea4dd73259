#pragma once
// out = T_a w for a dense w over the states, by variable elimination over a DBN (ir/dbn.hpp):
//
//   (T_a w)(s) = sum_{s'_1} P(s'_1 | pa_1(s), a) ... sum_{s'_k} P(s'_k | pa_k(s), a) w(s')
//
// The next-state components are summed out one at a time, in the order that minimises the
// multiply-adds (dynamic programming over subsets): eliminating component j turns a table over
// the remaining next values and the current values read so far into one without s'_j and with
// pa_j(s), each entry a sum over the |supp P(s'_j | pa_j, a)| outcomes. Current states that
// agree on the parents read so far share every partial sum. Components that keep their value
// (latent models, factors without a transition) cost nothing. The result is exact up to
// rounding (the same sum, reassociated).
//
// Cost: sum over the steps of (stage size x mean CPT support) instead of nnz(T_a);
// search_and_safety: about 38,000 multiply-adds against 390,000 per action.

#include <cstdint>
#include <functional>
#include <memory>
#include <vector>

#include "ir/dbn.hpp"

namespace ipomdpc::ir {

/// Runs fn(begin, end) over ranges that together cover [0, n), perhaps in parallel; `work` is
/// the loop's operation count. Every entry is computed by the same code whatever the split.
using RangeRunner = std::function<void(int64_t n, int64_t work, const std::function<void(int64_t, int64_t)>& fn)>;

class DbnTransitionProduct {
 public:
  explicit DbnTransitionProduct(const Dbn& dbn);
  /// The partial product out(s) = sum over the next values x of the components in `eliminate`
  /// of prod_c P(x_c | pa_c(s), a) w(x, s_given), where w is a table over those next values and
  /// the current values of the components in `given`, laid out as a dbn_plan stage (N_c, C_c per
  /// component in order, the first most significant; InputSize() entries). With every component
  /// eliminated and none given, that is T_a w.
  DbnTransitionProduct(const Dbn& dbn, const std::vector<char>& eliminate, const std::vector<char>& given);

  /// False when no elimination order keeps the stages within dbn_plan::MaxStage (the caller
  /// then multiplies by the flat T).
  bool ok() const { return ok_; }

  /// out[s] = sum_s' T_a(s, s') w[s'] (|S| entries each; w: InputSize() entries for a partial
  /// product). Not thread-safe (scratch buffers); `run` may split every step's loop over workers.
  void Multiply(int a, const double* w, double* out, const RangeRunner& run = {}) const;
  int64_t InputSize() const { return in_size_; }

  /// Multiply-adds of one Multiply(a, ...).
  int64_t Ops(int a) const;
  /// Bytes of the plan's index maps and scratch.
  int64_t MemoryBytes() const;
  /// The order in which the next-state components are summed out.
  const std::vector<int>& order() const { return order_; }
  /// The largest stage table, in entries.
  int64_t MaxStageSize() const;

 private:
  struct Step {
    int comp = 0;
    bool copy = false;         ///< identity CPT at the same digit position: the table carries over
    int64_t size = 0;          ///< entries of the table it writes
    std::vector<int32_t> base;  ///< per output entry: input index with s'_comp = 0
    std::vector<int32_t> row;   ///< per output entry: the CPT row
    std::vector<std::vector<int32_t>> offset;  ///< per CPT table: value * stride of s'_comp in the input
  };
  const Dbn& dbn_;
  bool ok_ = false;
  int64_t S_ = 0, in_size_ = 0;
  std::vector<int> order_;
  std::vector<Step> steps_;
  std::vector<int32_t> broadcast_;  ///< per state: index into the last table (empty: identity)
  mutable std::vector<double> buf_[2];
};

}  // namespace ipomdpc::ir
