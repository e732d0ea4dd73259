#pragma once
// The state shared by the belief-set solvers (PBVI, Perseus): a finite set of beliefs (the
// start belief first) with cached successors, the lower bound (alpha vectors) and a sawtooth
// upper bound backed up at the same beliefs, so these solvers report both bounds too.

#include <cstdint>
#include <functional>
#include <string>
#include <unordered_map>
#include <vector>

#include "solve/point/alpha_set.hpp"
#include "solve/point/belief.hpp"
#include "solve/point/point_common.hpp"
#include "solve/point/sawtooth.hpp"
#include "solve/solver.hpp"

namespace ipomdpc::solve::point {

class BeliefSetState {
 public:
  BeliefSetState(const ir::Model& m, const SolverOptions& opts, const StopControl& stop);

  const PointModel& pm() const { return pm_; }
  AlphaSet& lower() { return lower_; }
  SawtoothUpperBound& upper() { return upper_; }
  size_t size() const { return beliefs_.size(); }
  const SparseBelief& belief(int i) const { return beliefs_[i]; }
  const std::vector<std::vector<Successor>>& successors(int i) const { return succ_[i]; }

  /// Adds b unless it is already in the set; returns its index.
  int Add(SparseBelief b);
  bool Contains(const SparseBelief& b) const;
  double Lower(int i) { return lower_.Value(beliefs_[i], &cache_[i]); }
  double Upper(int i) { return upper_.Value(beliefs_[i], &ucache_[i]); }
  /// The lower-bound backup at belief i (not inserted).
  BackupResult BackupLower(int i);
  /// Backs up the upper bound at belief i.
  void BackupUpper(int i);

  void ReportProgress(const std::string& solver, bool force = false);
  SolveResult Finish(const std::string& solver, int iterations, bool converged);
  const StopControl& stop() const { return stop_; }
  /// Stop now: the limit or Ctrl-C, or too little time left for the stages after the solver to
  /// handle the vectors found so far (PointOptions::finish_seconds).
  bool OutOfTime() { return finish_.OutOfTime(stop_, lower_.size()); }
  int64_t peak_vectors = 0;

 private:
  PointModel pm_;
  const StopControl& stop_;
  AlphaSet lower_;
  SawtoothUpperBound upper_;
  std::vector<SparseBelief> beliefs_;
  std::vector<std::vector<std::vector<Successor>>> succ_;
  std::vector<BestCache> cache_;
  std::vector<SawtoothUpperBound::Cache> ucache_;
  std::unordered_map<uint64_t, std::vector<int>> index_;  // lookup only, never iterated
  Progress progress_;
  double last_report_ = -1;
  std::function<void(double, double, double)> observer_;
  FinishReserve finish_;
};

}  // namespace ipomdpc::solve::point
