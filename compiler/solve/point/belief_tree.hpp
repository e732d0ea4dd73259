#pragma once
// The state shared by the heuristic-search solvers (HSVI2, SARSOP): the belief tree rooted at
// the start belief (identical beliefs merged into one node, successors cached), the lower bound
// (alpha vectors) and the upper bound (sawtooth over FIB), and the backup of both at a node.

#include <cstdint>
#include <functional>
#include <deque>
#include <string>
#include <unordered_map>
#include <vector>

#include "solve/point/alpha_set.hpp"
#include "solve/point/belief.hpp"
#include "solve/point/point_common.hpp"
#include "solve/point/sawtooth.hpp"
#include "solve/solver.hpp"

namespace ipomdpc::solve::point {

/// Resident bytes of this process now (/proc/self/statm, cheap enough for once per trial; 0 when
/// unknown): the solvers' memory limit and bench/point's cap read it.
double ResidentBytes();

struct Edge {
  int z;
  double p;
  int child;
};

struct TreeNode {
  SparseBelief b;
  bool expanded = false;
  std::vector<double> reward;             ///< R(b, a)
  std::vector<std::vector<Edge>> edges;   ///< per action
  std::vector<double> q_upper, q_lower;   ///< per action, as of the last backup here
  BestCache lcache;                       ///< best lower-bound vector at b
  SawtoothUpperBound::Cache ucache;       ///< incremental U(b)
  int depth = 0;                          ///< depth at which it was first reached
};

class SearchState {
 public:
  /// Computes the initial bounds (blind-policy lower, FIB upper) and the root.
  SearchState(const ir::Model& m, const SolverOptions& opts, const StopControl& stop);

  const PointModel& pm() const { return pm_; }
  TreeNode& node(int i) { return nodes_[i]; }
  int root() const { return 0; }
  size_t num_nodes() const { return nodes_.size(); }
  AlphaSet& lower() { return lower_; }
  SawtoothUpperBound& upper() { return upper_; }

  void Expand(int n);
  /// Brings the bounds cached at n's children up to date (the new vectors and points since their
  /// last look), the children split over the workers: what a trial step and a backup at n read
  /// next. With `upper_action` >= 0 only that action's children get their upper bound refreshed
  /// (every child its lower one). Each child is refreshed by one worker with its own scratch, so
  /// the values do not depend on the thread count.
  void Refresh(int n, int upper_action = -1);
  double Lower(int n) { return lower_.Value(nodes_[n].b, &nodes_[n].lcache); }
  double Upper(int n);
  /// Backs up both bounds at n (expanding it); refreshes q_lower / q_upper. With `descended`
  /// >= 0 (the action a trial went down), the upper Q of the other actions is taken from
  /// q_upper as computed before the descent: their children have not been backed up since, and
  /// an older upper Q is still an upper bound (the bound only decreases).
  void Backup(int n, int descended = -1);
  /// Q_upper(n, a) from the children's current upper bounds.
  double UpperQ(int n, int a) { return Q(n, a, &SearchState::Upper); }
  /// A trial's step at n: expands n, refreshes its children, records every action's upper Q in
  /// q_upper and returns the action best by it (ties: the lowest).
  int GreedyUpperAction(int n);
  double LowerQ(int n, int a) { return Q(n, a, &SearchState::Lower); }

  /// Prints a progress line when due (or forced).
  void ReportProgress(const std::string& solver, bool force = false);
  /// Assembles the result (lower-bound vectors, bounds at the root, stop reason).
  SolveResult Finish(const std::string& solver, int iterations, bool converged);
  /// The search solvers' outer loop: `trial(eps)`, each aimed at TrialEpsilon of the current
  /// gap at the root, then a progress line, until the gap is at most o.precision (converged)
  /// or OutOfTime; returns Finish.
  SolveResult RunTrials(const std::string& solver, const PointOptions& o,
                        const std::function<void(double eps)>& trial);

  const StopControl& stop() const { return stop_; }
  /// Stop now: the limit or Ctrl-C, or too little time left for the stages after the solver to
  /// handle the vectors found so far (PointOptions::finish_seconds).
  bool OutOfTime() { return finish_.OutOfTime(stop_, lower_.size(), TreeTeardownSeconds(nodes_.size())); }
  double precision() const { return precision_; }
  /// Under PointOptions::max_memory: a backup's vector was refused for lack of memory since the
  /// last ClearMemoryFull (SARSOP then prunes).
  bool memory_full() const { return memory_full_; }
  void ClearMemoryFull() { memory_full_ = false; }
  int64_t backups = 0;
  int64_t peak_vectors = 0;

 private:
  /// r(n, a) + gamma sum_z p(z) bound(child z), expanding n.
  double Q(int n, int a, double (SearchState::*bound)(int));
  /// Reads the resident memory; false when it is past 97% of max_memory_ (the run ends).
  bool MeasureMemory();
  /// Whether one more vector fits in max_memory_ (with the copies after the solver).
  bool VectorFits() const;
  int NodeFor(SparseBelief b, int depth);

  PointModel pm_;
  const StopControl& stop_;
  double precision_;
  AlphaSet lower_;
  SawtoothUpperBound upper_;
  std::deque<TreeNode> nodes_;
  std::unordered_map<uint64_t, std::vector<int>> index_;  // lookup only, never iterated
  std::vector<Successor> succ_scratch_;
  std::vector<int> children_;
  Progress progress_;
  double last_report_ = -1;
  std::function<void(double, double, double)> observer_;
  FinishReserve finish_;
  uint64_t max_memory_ = 0;
  double other_bytes_ = 0;  ///< resident bytes besides the vector set, as of the last measurement
  bool memory_full_ = false;
  bool memory_stopped_ = false;
  int64_t refused_ = 0;
  int measure_countdown_ = 0;
};

/// Fills `lower` with the blind-policy vectors and returns the sawtooth over FIB.
SawtoothUpperBound InitSearchBounds(const PointModel& pm, const ir::Model& m, const StopControl& stop,
                                    AlphaSet* lower);

}  // namespace ipomdpc::solve::point
