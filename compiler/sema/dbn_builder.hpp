#pragma once
// The DBN of a .ipomdp model (ir/dbn.hpp), recorded while lowering evaluates it.
//
// Parents come from the resolved program: the components (and whether the robot's action) each
// transition, human policy and noisy observation block reads in any condition, outcome or
// probability (lets are inlined by Resolve, so the compiled trees say everything). Lowering then
// hands every per-component distribution it computes to the recorder, which keeps one row per
// parent configuration and checks that every state with that configuration gives the same row
// (so the distribution does not vary with a non-parent). A refuted component falls back to all
// components as parents, and the lowerer records it again. At the end, parents the table does
// not vary with are dropped (a rule may read a factor its distribution ignores) and an action-
// independent table is kept once.

#include <memory>
#include <utility>
#include <vector>

#include "ir/dbn.hpp"
#include "sema/program.hpp"

namespace ipomdpc::sema {

/// What one block reads: components (ascending) and the robot's action.
struct ReadSet {
  std::vector<int32_t> comps;
  bool action = false;
};

/// Static reads of each state component's transition (the human policies for the human's
/// action, the identity for models and factors without a transition) and of each observation
/// component (components of the state entered).
struct DbnReads {
  std::vector<ReadSet> transition;
  std::vector<ReadSet> observation;
};

DbnReads AnalyzeReads(const Program& p);

/// A distribution over one component's values: sorted (value, probability > 0).
using Dist = std::vector<std::pair<int, double>>;

class DbnRecorder {
 public:
  DbnRecorder(const Program& p, DbnReads reads, int num_actions);

  /// The distribution of state component c (observation component o) at the state with
  /// component values idx under action a. A record that contradicts an earlier one at the same
  /// parent configuration refutes the parents: the component falls back to all components.
  void RecordTransition(int a, int c, const int* idx, const Dist& d) { Record(trans_[c], a, idx, d); }
  void RecordObservation(int a, int o, const int* idx, const Dist& d) { Record(obs_[o], a, idx, d); }

  /// Components refuted so far; the lowerer records each again at every (s, a) before Finish.
  std::vector<int> RefutedTransitions() const;
  std::vector<int> RefutedObservations() const;

  /// The DBN (null when some configuration was never recorded, which lowering rules out).
  std::shared_ptr<const ir::Dbn> Finish();

 private:
  struct Slot {
    ReadSet reads;
    bool refuted = false;
    std::vector<int64_t> stride;  ///< per parent, into the configuration
    // Per table (action, or 0): per configuration the first entry in `value`/`prob`, -1 unseen.
    std::vector<std::vector<int32_t>> first, count;
    std::vector<std::vector<int32_t>> value;
    std::vector<std::vector<double>> prob;
    std::string name;
  };
  void Reset(Slot& s, ReadSet reads);
  void Record(Slot& s, int a, const int* idx, const Dist& d);
  ir::Cpt Pack(Slot& s, std::vector<std::string>* notes) const;

  const Program& p_;
  int A_;
  std::vector<int32_t> sizes_;
  std::vector<Slot> trans_, obs_;
};

}  // namespace ipomdpc::sema
