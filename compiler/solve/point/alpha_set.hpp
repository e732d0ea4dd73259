#pragma once
// The lower bound of the point-based solvers: a set of alpha vectors, each with its action and
// the belief it was backed up at (its witness). Point backups, pointwise-dominance pruning, and
// incremental best-vector search (vectors carry increasing ids; a caller may remember which
// vectors it has already compared at a belief and scan only the newer ones).

#include <Eigen/Core>
#include <algorithm>
#include <cstdint>
#include <memory>
#include <utility>
#include <vector>

#include "solve/point/belief.hpp"
#include "solve/solver.hpp"

namespace ipomdpc::solve::point {

/// Models up to this many states get dense witnesses in AlphaSet::Export.
inline constexpr int kDenseWitnessStates = 4096;

/// The successor id meaning "this vector itself" (the blind vectors' self-loops).
inline constexpr int64_t kSelf = -2;

struct Alpha {
  Eigen::VectorXd v;
  int action = 0;
  SparseBelief witness;
  int64_t id = 0;  ///< increasing in insertion order; never reused
  /// The conditional plan v is the value of (a lower bound on): its action, then per observation
  /// the vector its backup took (ids), `fallback` for every observation not listed.
  std::vector<std::pair<int32_t, int64_t>> next;
  int64_t fallback = kSelf;
  double sum = 0;  ///< sum of v (set by AlphaSet::Add: a cheap test that rules dominance out)
};

/// What a caller remembers about the best vector at one belief (for incremental search).
struct BestCache {
  int64_t best_id = -1;      ///< id of the best vector seen
  double best_value = 0;     ///< its value at the belief
  int64_t scanned_upto = -1; ///< every vector with id <= this has been compared
};

/// A successor as the backups see it: observation, probability, belief, and optionally the
/// caller's best-vector cache of that belief.
struct SuccessorRef {
  int z = 0;
  double p = 0;
  const SparseBelief* b = nullptr;
  BestCache* cache = nullptr;
};
/// Refs to successors held in a vector (no caches).
std::vector<std::vector<SuccessorRef>> MakeRefs(const std::vector<std::vector<Successor>>& succ);

/// A point backup: the best action's new vector at b and its value there.
struct BackupResult {
  Alpha alpha;
  double value = 0;
  std::vector<double> q;  ///< lower-bound Q(b, a) per action
};

class AlphaSet {
 public:
  AlphaSet() = default;
  /// Adds v unless a stored vector dominates it pointwise; removes stored vectors it dominates.
  /// Returns false when v was dominated (not added).
  bool Add(Alpha a);
  size_t size() const { return alphas_.size(); }
  const std::vector<Alpha>& alphas() const { return alphas_; }

  /// max_alpha alpha . b, and the position of that vector (ties: lowest position).
  double Value(const SparseBelief& b, int* pos = nullptr) const;
  /// Like Value, reusing and updating `cache` (scans only vectors newer than the cache).
  /// `worker` < workers(): concurrent calls with different workers (and caches) are safe.
  double Value(const SparseBelief& b, BestCache* cache, int worker = 0) const;
  /// Scratch for this many concurrent readers.
  void SetWorkers(int n) { scratch_.resize(std::max<size_t>(1, static_cast<size_t>(n))); }
  /// Screens with the portable kernel even where a vector unit's (AVX2) is available. The
  /// results are the same bits either way; tests check both.
  static void UsePortableScreening(bool on);

  /// Point backup at b. `succ[a]` lists the successors of b under a (with their best-vector
  /// caches when the caller keeps them).
  BackupResult Backup(const PointModel& pm, const SparseBelief& b,
                      const std::vector<std::vector<SuccessorRef>>& succ,
                      BestCache* self = nullptr) const;

  /// Keeps only the vectors at positions with keep[pos] set (order preserved).
  void Retain(const std::vector<char>& keep);

  /// Exports as a closed value function: the vectors, then every removed vector that their
  /// plans still reach, each with its successor per observation. Followed from any vector the
  /// plans form a policy graph whose value is at least that vector (each vector is the backup
  /// of the vectors its plan names, and the blind vectors are their self-loops' exact values).
  /// The vectors are moved, not copied, and the set is left empty: the solvers export once, at
  /// the end (RockSample[11,11]'s 2 MB vectors took 16 s to copy, past the time limit, and
  /// doubled the peak memory).
  ValueFunction Export(int num_states, int num_observations) &&;

  /// Bytes of the stored and archived vectors and the transposed copy (approximate: the
  /// vectors' values, witnesses and plans).
  double Bytes() const;
  /// Bytes Bytes() would grow by if one more vector were added (the transposed copy's growth
  /// included when it must be rebuilt larger).
  double BytesOfAdd() const;
  /// Vectors an Export would write at most (stored and archived).
  size_t stored_and_archived() const { return alphas_.size() + archive_.size(); }
  /// Drops archived vectors no stored vector's plan reaches.
  void Collect() { CollectArchive(); }

  /// Position of the vector with this id, or -1 when it was removed.
  int PositionOf(int64_t id) const;

 private:
  /// The lowest position p >= from whose vector's value at b is the largest of [from, size()),
  /// when that value is above *best (then *best becomes it); otherwise -1. Uses scratch_[worker].
  int TailBest(const SparseBelief& b, size_t from, double* best, int worker) const;
  /// Writes vector j's column of the copy (adding a block when j is beyond the last).
  void WriteColumn(size_t j);
  /// Keeps the vectors with keep[i] set, in order, with their columns of the copy; the others
  /// go to the archive.
  void RemoveUnkept(const std::vector<char>& keep);

  /// Moves a removed vector to the archive (plans may still name it).
  void Archive(Alpha a);
  /// Drops archived vectors that no plan of a stored vector reaches any more.
  void CollectArchive();

  std::vector<Alpha> alphas_;  ///< sorted by id
  std::vector<Alpha> archive_;  ///< removed vectors, sorted by id
  size_t archive_collected_ = 0;  ///< archive size after the last collection
  int64_t next_id_ = 0;
  /// The vectors again, transposed and rounded to float, in blocks of kBlock vectors: block q
  /// holds alpha_j(s) for j = q kBlock .. q kBlock + kBlock - 1 at s kBlock + j mod kBlock, so
  /// that screening many vectors at a sparse belief reads a few contiguous runs per state instead
  /// of one gather per vector (TailBest sums the few that can be best exactly, from the
  /// vectors), and the copy grows by a block instead of being rebuilt.
  static constexpr size_t kBlock = 64;
  std::vector<std::unique_ptr<float[]>> blocks_;
  std::vector<char> keep_;  ///< Add's scratch: which vectors stay
  std::vector<uint32_t> moves_;  ///< RemoveUnkept's scratch: the kept columns that move
  std::vector<const float*> move_src_;  ///< and where they are
  int num_states_ = 0;
  double max_abs_ = 0;  ///< the largest |entry| of any vector added (TailBest's error bound)
  struct Scratch {
    std::vector<double> out;  ///< screened values of the tail
    std::vector<float> w;     ///< the belief's weights as floats
    std::vector<uint32_t> cand;  ///< positions to sum exactly
  };
  mutable std::vector<Scratch> scratch_ = std::vector<Scratch>(1);  ///< per worker
};

}  // namespace ipomdpc::solve::point
