#pragma once
// The factored form of a model's T and O: a two-slice dynamic Bayesian network, kept beside the
// flat matrices by front ends that know it (.ipomdp lowering; a .POMDP file has none).
//
//   T[a](s, s') = prod_c P(s'_c | pa_c(s), a)     c over the state components
//   O[a](s', z) = prod_o P(z_o  | pa_o(s'), a)    o over the observation components
//
// States and observations are tuples indexed in mixed radix with the first component most
// significant (as ir::Structure lists them). pa_c are current-state components (pa_o: components
// of the state entered). The flat matrices stay the authority: ModelHash, the writers and every
// flat kernel ignore the DBN, and a DBN expands to exactly the flat T and O (ExpandTransition,
// ExpandObservation: the same products in the same order, so the same doubles).
//
// search_and_safety (1,920 states, 3 actions): 6 transition CPTs with 1 to 3 parents (and the
// action for 3 of them) hold 510 outcomes, 7.1 KiB, where the flat T holds 1.17 million
// nonzeros, 13.4 MiB.

#include <cstdint>
#include <string>
#include <vector>

#include "ir/model.hpp"

namespace ipomdpc::ir {

/// A conditional probability table P(x | parents, a) of one component, sparse in x.
struct Cpt {
  std::vector<int32_t> parents;  ///< the components it depends on, ascending
  bool reads_action = true;      ///< false: one table serves every action
  /// Row r = a parent configuration (mixed radix over `parents`, the first most significant)
  /// holds the outcomes [offset[r], offset[r + 1]): values ascending, probabilities > 0.
  struct Table {
    std::vector<int32_t> offset;
    std::vector<int32_t> value;
    std::vector<double> prob;
    int rows() const { return static_cast<int>(offset.size()) - 1; }
    bool operator==(const Table& o) const { return offset == o.offset && value == o.value && prob == o.prob; }
  };
  std::vector<Table> tables;  ///< one per action, or one when !reads_action

  const Table& table(int a) const { return tables[reads_action ? a : 0]; }
  /// Mean outcomes per row of the table of action a.
  double MeanSupport(int a) const;
  int64_t MemoryBytes() const;
};

struct Dbn {
  std::vector<int32_t> state_sizes;        ///< domain size per state component
  std::vector<int32_t> observation_sizes;  ///< domain size per observation component
  /// Names per component, for `info`: every component, a constant (one-value) factor included,
  /// which ir::Structure leaves out (so its indices are not the DBN's). Empty: "s<i>", "z<i>".
  std::vector<std::string> state_names, observation_names;
  std::vector<Cpt> transition;             ///< per state component: P(s'_c | pa_c(s), a)
  std::vector<Cpt> observation;            ///< per observation component: P(z_o | pa_o(s'), a)
  int num_actions = 0;
  /// Components whose rules read more than they depend on, or whose static parents lowering
  /// refuted, for `info` ("victim: reads explored, depends on it", ...). Empty when none.
  std::vector<std::string> notes;

  int num_state_components() const { return static_cast<int>(state_sizes.size()); }
  int num_observation_components() const { return static_cast<int>(observation_sizes.size()); }
  int64_t num_states() const;
  int64_t num_observations() const;
  int64_t MemoryBytes() const;
};

/// Mixed-radix strides of the components (first most significant).
std::vector<int64_t> Strides(const std::vector<int32_t>& sizes);

/// The row of `cpt` at the point whose component values are `digits` (one per component).
int ParentRow(const Cpt& cpt, const std::vector<int32_t>& sizes, const int* digits);

/// T[a] rebuilt from the DBN (rows in order, each the product in component order).
SparseMatrix ExpandTransition(const Dbn& dbn, int a);
/// O[a] rebuilt from the DBN.
SparseMatrix ExpandObservation(const Dbn& dbn, int a);

/// Whether `dbn` describes `m` (sizes agree with its states, actions and observations).
bool DbnFits(const Dbn& dbn, const Model& m);

}  // namespace ipomdpc::ir
