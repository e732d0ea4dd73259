#pragma once
// The sawtooth (point-set) upper bound (Hauskrecht 2000; as in HSVI2 and SARSOP), tightened by
// a set of upper-bounding vectors (the fast informed bound):
//   U(b) = min( max_a fib_a . b,
//               c . b + min_i (v_i - c . b_i) * min_{s in supp b_i} b(s) / b_i(s) )
// with corner values c (the bound at the vertices e_s) and interior points (b_i, v_i).
// Both terms are upper bounds, so their minimum is one.

#include <Eigen/Core>
#include <cstdint>
#include <functional>
#include <vector>

#include "solve/point/belief.hpp"

namespace ipomdpc::solve::point {

class SawtoothUpperBound {
 public:
  /// `corners`: upper bounds at the vertices; `vectors`: upper-bounding vectors (may be empty).
  SawtoothUpperBound(Eigen::VectorXd corners, std::vector<Eigen::VectorXd> vectors);

  double Value(const SparseBelief& b) const;
  /// What a caller remembers about U at one belief: the points are only ever added (a removed
  /// point's bound stays true) so only newer points need scanning. A corner's change (it only
  /// goes down) raises the excess of the points whose support holds that state and leaves the
  /// others': while the point giving best_term is still stored and none of the corners changed
  /// since is in its support, best_term is still the minimum over the scanned points (every
  /// other term only went up, in floating point too), so only newer points are scanned; otherwise
  /// every point is.
  struct Cache {
    double best_term = 0;           ///< min over scanned points of excess * ratio
    int64_t best_point = -1;        ///< id of the point giving best_term (-1: none, best_term 0)
    int64_t scanned_upto = -1;      ///< points with id <= this were scanned
    uint64_t corner_version = UINT64_MAX;
    double vectors_value = 0;       ///< max_a fib_a . b (computed once)
    bool has_vectors_value = false;
  };
  /// `worker` < workers(): concurrent calls with different workers (and caches) are safe.
  double Value(const SparseBelief& b, Cache* cache, int worker = 0) const;
  /// Scratch for this many concurrent readers.
  void SetWorkers(int n);
  /// Records U(b) <= v (a new point, or a corner value when b is a vertex). Returns true when
  /// the bound at b went down.
  bool Update(const SparseBelief& b, double v, Cache* cache = nullptr);
  /// The upper-bound backup at b: max_a R(b,a) + gamma sum_z P(z|b,a) U(tau(b,a,z)), with the
  /// Q values per action. `succ[a]`: successors of b under a.
  double Backup(const PointModel& pm, const SparseBelief& b,
                const std::vector<std::vector<Successor>>& succ, std::vector<double>* q) const;
  /// Increases whenever the bound changes (lets callers cache values).
  uint64_t version() const { return version_; }
  /// Removes interior points that the other points (and the vectors) already imply. Update
  /// calls it when the set has doubled; `interrupt` (SetInterrupt) cuts it short.
  void Prune();
  /// Polled while pruning: true stops the pass (the points not yet tested are kept).
  void SetInterrupt(std::function<bool()> interrupt) { interrupt_ = std::move(interrupt); }
  size_t size() const { return points_.size(); }
  const Eigen::VectorXd& corners() const { return corners_; }

 private:
  struct Point {  ///< an interior point; its excess v - c . b (< 0) is in its probe
    SparseBelief b;
    double v;
    int64_t id;
  };
  /// A point's entry as MinTerm reads it: b_i(s) and s.
  struct Entry {
    double v;
    int32_t s;
  };
  /// What MinTerm reads of every point first, in arrays of their own, read in sequence (the
  /// points' own entries are scattered in memory): the support signature, the point's excess,
  /// and its kPrefix largest entries, largest b_i(s) first. The ratio is a minimum, the same in
  /// any order, but the entry that rules a point out is most often one where b_i(s) is large
  /// (hallway: 5.4 entries read of 44 in state order); only a point the prefix leaves in is
  /// read whole, from its own belief. The whole entries again would have cost RockSample[11,11]
  /// 0.8 GB.
  static constexpr size_t kPrefix = 4;
  struct Probe {
    uint64_t support_bits;  ///< bit s % 64 set for every s in supp(b)
    double excess;          ///< v - c . b (< 0; 0 once Prune drops the point)
    uint64_t begin;         ///< its prefix in entries_
    uint32_t size;          ///< the prefix's length
    int32_t first;          ///< the state of its first entry (the largest b_i(s))
    bool whole;             ///< the point has entries beyond the prefix
  };
  static uint64_t SupportBits(const SparseBelief& b);
  /// Appends the probe and prefix of p, whose excess is given.
  void AddProbe(const Point& p, double excess);
  /// Keeps the points (and probes) with keep[i] set, in order.
  void Compact(const std::vector<char>& keep);
  /// min(best, min over points from position `from` of excess * ratio at b), b already
  /// scattered into `dense` (support signature `bits`). `*arg` becomes the id of the point
  /// giving a new minimum (unchanged when none does).
  double MinTerm(size_t from, double best, const double* dense, uint64_t bits, int64_t* arg = nullptr) const;
  /// Whether point i's term at the belief in `dense` is below *best (then *best becomes it).
  bool Lowers(size_t i, const double* dense, double* best) const;
  /// Whether the corners changed since the cache's corner version leave its best_term the
  /// minimum over the points it scanned.
  bool BestSurvivesCorners(const Cache& cache) const;
  double SawtoothOnly(const SparseBelief& b) const;
  void RecomputeExcess();

  Eigen::VectorXd corners_;
  std::vector<Eigen::VectorXd> vectors_;
  std::vector<Point> points_;
  std::vector<Probe> probes_;  ///< one per point, in the same order
  std::vector<Entry> entries_;
  std::vector<Entry> add_scratch_;
  mutable std::vector<std::vector<double>> dense_;  ///< per worker, |S|, zero between calls
  size_t pruned_size_ = 0;
  uint64_t version_ = 0;
  uint64_t corner_version_ = 0;
  std::vector<int32_t> corner_changes_;  ///< the state whose corner changed, per corner version
  int64_t next_id_ = 0;
  std::function<bool()> interrupt_;
};

}  // namespace ipomdpc::solve::point
