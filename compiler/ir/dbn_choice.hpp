#pragma once
// Which kernels to run factored on a model with a DBN (ir/dbn.hpp), from operation counts
// calibrated by bench/structured/factored_kernels (docs/point-solvers.md, "Factored models"),
// and the lines `ipomdpc info` prints about it. The choice is made from the model alone (never
// from a clock), so a run is the same bytes on every machine and for every thread count.
//
// Models whose flat T holds fewer than kMinFactoredNonzeros nonzeros keep every kernel flat:
// there a T_a w costs microseconds either way, and the flat kernels' results (the shipped
// goldens) stay exactly what they were. Above it:
// - T_a w (the point backups, the MDP, QMDP and blind bounds): the elimination
//   (ir/dbn_product.hpp) when kProductOpCost x its multiply-adds are fewer than nnz(T_a),
//   summed over the actions;
// - the FIB backup (ir/dbn_fib.hpp) when kFibOpCost x its operations are fewer than the flat
//   rows' (FibRows);
// - belief updates: per call (DbnBeliefUpdater::PreferFactored), as the cost of both depends
//   on the belief's support (ChosenBeliefUpdater).

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <memory>

#include "ir/belief.hpp"
#include "ir/dbn.hpp"
#include "ir/dbn_belief.hpp"
#include "ir/dbn_fib.hpp"
#include "ir/dbn_product.hpp"

namespace ipomdpc::ir {

/// Time of one multiply-add of the elimination over one of the flat T_a w (search_and_safety:
/// 1.2 to 1.3 at 1,920 and 19,200 states; rounded up).
inline constexpr double kProductOpCost = 1.5;
/// Time of one operation of the factored FIB backup over one of the flat rows (search_and_safety:
/// 0.6 at 1,920 states; rounded up).
inline constexpr double kFibOpCost = 1.0;
/// Nonzeros of the flat T (over the actions) from which factored kernels are considered.
inline constexpr int64_t kMinFactoredNonzeros = int64_t{1} << 17;

/// How kernels are chosen (--kernels): kAuto as above; kFlat every kernel flat; kFactored every
/// kernel that has a plan factored, every belief update included whatever its support (for
/// measuring one against the other: bench/structured/flat_vs_factored.sh).
enum class KernelMode { kAuto, kFlat, kFactored };
/// "auto", "flat", "factored" (nullopt for anything else), and back.
std::optional<KernelMode> ParseKernelMode(const std::string& name);
const char* KernelModeName(KernelMode mode);

/// Whether m has a DBN that fits it and a T large enough for factored kernels to be considered
/// (any size under kFactored, none under kFlat).
bool ConsiderFactored(const Model& m, KernelMode mode = KernelMode::kAuto);

struct KernelChoice {
  int64_t flat_ops = 0;      ///< summed over the actions
  int64_t factored_ops = 0;  ///< summed over the actions (0: no plan)
  bool factored = false;
};

/// T_a w by elimination against the flat product.
KernelChoice ChooseTransitionProduct(const Model& m, const DbnTransitionProduct& product,
                                     KernelMode mode = KernelMode::kAuto);
/// The FIB backup over the DBN against the flat rows.
KernelChoice ChooseFib(const Model& m, const DbnFibBackup& fib, KernelMode mode = KernelMode::kAuto);

/// The elimination product when ChooseTransitionProduct picks it, else null (flat).
std::unique_ptr<DbnTransitionProduct> MakeTransitionProduct(const Model& m, KernelMode mode = KernelMode::kAuto);
/// The factored FIB backup when ChooseFib picks it, else null (flat).
std::unique_ptr<DbnFibBackup> MakeFibBackup(const Model& m, KernelMode mode = KernelMode::kAuto);

/// The belief update of a model: ir::BeliefUpdater, and beside it DbnBeliefUpdater when
/// ConsiderFactored(m, mode); each call runs the one DbnBeliefUpdater::PreferFactored estimates
/// faster at its belief (under kFactored: always the factored one; Update: the factored one). The results agree to rounding (1e-12) and depend on
/// the belief only. Not thread-safe: one per thread.
class ChosenBeliefUpdater {
 public:
  explicit ChosenBeliefUpdater(const Model& m, KernelMode mode = KernelMode::kAuto);
  /// As BeliefUpdater::Successors.
  void Successors(const SparseBelief& b, int a, std::vector<Successor>* out, double min_probability = 0) const;
  /// As BeliefUpdater::Update.
  double Update(const SparseBelief& b, int a, int z, SparseBelief* out) const;
  bool has_factored() const { return factored_ != nullptr; }
  /// Successors calls run flat and factored so far.
  int64_t flat_calls() const { return flat_calls_; }
  int64_t factored_calls() const { return factored_calls_; }

 private:
  BeliefUpdater flat_;
  std::unique_ptr<DbnBeliefUpdater> factored_;
  bool always_factored_ = false;  ///< KernelMode::kFactored
  mutable int64_t flat_calls_ = 0, factored_calls_ = 0;
};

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
  bool fib_ok = false;
  KernelChoice fib;
  KernelMode mode = KernelMode::kAuto;
  bool large = false;  ///< ConsiderFactored: T has at least kMinFactoredNonzeros nonzeros (or forced)
  int64_t flat_t_nonzeros = 0;
  bool belief_ok = false;
  int64_t successors_factored_from = 0;  ///< least support where Successors runs factored; INT64_MAX: never
  std::vector<std::string> notes;        ///< Dbn::notes

  /// "factored transition: 6 components, CPTs 7.1 KiB (flat T 13.4 MiB); human' <- human; ...",
  /// "T w by elimination (...): 61,824 ops vs 1,167,360 flat over the actions -> factored", ...
  std::vector<std::string> Lines() const;
};

/// Empty without a DBN that fits m.
std::optional<FactoredSummary> SummarizeFactored(const Model& m, KernelMode mode = KernelMode::kAuto);

}  // namespace ipomdpc::ir
