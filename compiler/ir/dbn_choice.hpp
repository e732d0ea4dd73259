#pragma once
// Which kernels to run factored on a model with a DBN (ir/dbn.hpp), from operation counts
// calibrated by bench/structured/factored_kernels (docs/point-solvers.md, "Factored models"),
// and the lines `ipomdpc info` prints about it.
//
// T_a w: the elimination (ir/dbn_product.hpp) when kProductOpCost x its multiply-adds are
// fewer than nnz(T_a), summed over the actions. Belief updates: per call (DbnBeliefUpdater::
// PreferFactored), as the cost of both depends on the belief's support.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "ir/dbn.hpp"
#include "ir/dbn_belief.hpp"
#include "ir/dbn_product.hpp"

namespace ipomdpc::ir {

/// Time of one multiply-add of the elimination over one of the flat T_a w (search_and_safety:
/// 1.2 to 1.3 at 1,920 and 19,200 states; rounded up).
inline constexpr double kProductOpCost = 1.5;

struct KernelChoice {
  int64_t flat_ops = 0;      ///< summed over the actions
  int64_t factored_ops = 0;  ///< summed over the actions (0: no plan)
  bool factored = false;
};

/// T_a w by elimination against the flat product.
KernelChoice ChooseTransitionProduct(const Model& m, const DbnTransitionProduct& product);

/// The factored structure of a model and which kernels run factored, for `ipomdpc info`.
struct FactoredSummary {
  struct Component {
    std::string name;                  ///< "explored'" (transition) or "joystick" (observation)
    std::vector<std::string> parents;  ///< "explored" (current values) or "command'" (entered)
    bool reads_action = false;
  };
  std::vector<Component> transition, observation;
  int64_t transition_cpt_bytes = 0, observation_cpt_bytes = 0, flat_t_bytes = 0, flat_o_bytes = 0;
  bool product_ok = false;
  std::vector<std::string> product_order;  ///< the next-state components in elimination order
  KernelChoice product;
  bool belief_ok = false;
  int64_t successors_factored_from = 0;  ///< least support where Successors runs factored; INT64_MAX: never
  std::vector<std::string> notes;        ///< Dbn::notes

  /// "factored transition: 6 components, CPTs 7.1 KiB (flat T 13.4 MiB); human' <- human; ...",
  /// "T w by elimination (...): 61,824 ops vs 1,167,360 flat over the actions -> factored", ...
  std::vector<std::string> Lines() const;
};

/// Empty without a DBN that fits m.
std::optional<FactoredSummary> SummarizeFactored(const Model& m);

}  // namespace ipomdpc::ir
