#pragma once
// The Bayes update of ir/belief.hpp computed from a DBN (ir/dbn.hpp) instead of the flat T and O:
//
//   b'(s') ∝ prod_o P(z_o | pa_o(s'), a) sum_s b(s) prod_c P(s'_c | pa_c(s), a).
//
// The prediction adds the next-state components one at a time (forward elimination) over a
// sparse list of partial states: an entry holds the next values chosen so far and the current
// values the remaining components still read; the current values nobody reads any more are
// summed out as soon as possible, so states of b that agree on what is still read merge. The
// order minimises the entries touched for a belief spread over the states (dynamic programming
// over subsets). Update(b, a, z) also applies each observation factor as soon as its parents are
// chosen, so an exactly observed component prunes the entries before they fan out further.
// Successors multiplies the predicted belief by the rows of the flat O[a] (the same doubles as
// the factors' product, and small next to T). Results agree with ir::BeliefUpdater up to
// rounding (the same sums, reassociated) and have the same supports, order and normalisation.
//
// Cost: for a belief on n states, about sum_t min(stage_t, n x the product of the supports so
// far) x support_t, where the flat update costs n x (nonzeros per row of T_a). The flat one wins
// on beliefs on a handful of states; PreferFactored says which for a given n.

#include <cstdint>
#include <vector>

#include "ir/belief.hpp"
#include "ir/dbn.hpp"

namespace ipomdpc::ir {

class DbnBeliefUpdater {
 public:
  /// `m` is the flat model the DBN describes (for the flat cost estimate), with m.dbn set.
  explicit DbnBeliefUpdater(const Model& m);

  /// False when no order keeps the stages within dbn_plan::MaxStage.
  bool ok() const { return ok_; }

  /// As BeliefUpdater::Successors.
  void Successors(const SparseBelief& b, int a, std::vector<Successor>* out, double min_probability = 0) const;
  /// As BeliefUpdater::Update.
  double Update(const SparseBelief& b, int a, int z, SparseBelief* out) const;
  /// The predicted belief sum_s b(s) T_a(s, .), sorted, zeros dropped.
  void Predict(const SparseBelief& b, int a, SparseBelief* out) const;

  /// Estimated operations of the factored prediction for a belief whose states project to n
  /// distinct entries of the first stage, and of the flat one for a belief on n states.
  double FactoredOps(int a, int64_t n) const;
  double FlatOps(int a, int64_t n) const;
  /// Whether Successors(b, a) is estimated faster factored than flat (ir::BeliefUpdater), from
  /// b's support: its T_a nonzeros against the factored estimate at its distinct projections,
  /// weighted by kFactoredOpCost. Costs O(nnz b). Update(b, a, z) is faster factored at every
  /// support measured (2.5x at one state, 12x at |S|): PreferFactoredUpdate.
  bool PreferFactored(const SparseBelief& b, int a) const;
  bool PreferFactoredUpdate() const { return ok_; }
  /// The same for a belief on n states that merge nowhere (random states).
  bool PreferFactored(int a, int64_t n) const;
  /// The least support from which PreferFactored(a, .) holds (INT64_MAX: never).
  int64_t FactoredFrom(int a) const;

  /// Time of one factored operation (an outcome added to an entry) over one flat one (a nonzero
  /// of T_a added into the prediction). With the stages turning dense once a quarter full:
  /// 0.9-1.0 at 1 to 16 states, 0.3-0.8 from 64 to 3,000, 1.2 at every state
  /// (search_and_safety_grown, 7,680 states; it was 1.5 to 3 from 60 states on with sparse
  /// stages only); rounded up.
  static constexpr double kFactoredOpCost = 1.0;

  const std::vector<int>& order() const { return order_; }
  int64_t MemoryBytes() const;

 private:
  struct ObsApply {
    int obs = 0;                ///< observation component
    std::vector<int32_t> row;   ///< per entry index of the stage: the CPT row
  };
  struct Step {
    int comp = 0;
    int64_t in_size = 0, out_size = 0;
    std::vector<int32_t> base;  ///< per input index: output index with s'_comp = 0
    std::vector<int32_t> row;   ///< per input index: the CPT row
    std::vector<std::vector<int32_t>> offset;  ///< per CPT table: value * stride of s'_comp in the output
    std::vector<ObsApply> obs;  ///< observation factors whose parents are all chosen after it
  };

  // The prediction (with the observation factors of z applied when z >= 0) into the sorted
  // touched_ entries of acc_ (state index -> weight).
  void Forward(const SparseBelief& b, int a, int z) const;
  double ObservationFactor(int o, int a, int row, int value) const;
  // Forward's result into `out` (positive entries), the scratch cleared; returns their sum.
  double TakeForward(SparseBelief* out) const;

  const Model& m_;
  const Dbn& dbn_;
  bool ok_ = false;
  int64_t S_ = 0;
  std::vector<int> order_;
  std::vector<int32_t> project_;  ///< per state: index in the first stage
  std::vector<ObsApply> obs_first_;  ///< observation factors without parents
  std::vector<Step> steps_;
  std::vector<int64_t> obs_stride_;
  std::vector<double> flat_row_nnz_;  ///< per action: nnz(T_a) / |S|
  int64_t max_stage_ = 0;
  mutable std::vector<double> acc_[2];
  mutable std::vector<char> mark_[2];
  mutable std::vector<int32_t> touched_[2];
  mutable int final_ = 0;  ///< which of acc_/touched_ holds Forward's result
  ObservationSplit split_;
};

}  // namespace ipomdpc::ir
