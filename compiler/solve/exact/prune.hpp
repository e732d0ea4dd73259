#pragma once
// Pruning a set of alpha vectors to its parsimonious subset: pointwise dominance first, then
// Lark's LP filter (White 1991; Cassandra, Littman & Zhang 1997, section 4), seeded with beliefs
// where the winner is known (simplex corners, witnesses from the previous epoch).
//
// Vectors are the columns of an |S| x n matrix. A vector c is kept when some belief b has
//   c.b > max_{w kept} w.b + tolerance,
// decided by the LP back end (exactly with --lp exact). The kept vectors come back in their
// original (ascending column) order, each with a witness belief, so the result does not depend
// on the order in which the filter discovered them.
//
// Two states (unless the LP is exact): each vector is a line over b(s1) in [0, 1] and the kept
// set is the upper envelope, found without LPs (a cross-sum's by merging its parts'
// envelopes), then thinned by the same tolerance rule (see PruneTwoStates in prune.cpp).
//
// A large prune (at least kSplitPrune candidates) is split in two halves, each pruned on its
// own (in parallel when a second worker is available), and then the union of the two kept sets
// is pruned once more; the split never depends on the number of threads, so neither does the
// result.

#include <Eigen/Core>
#include <functional>
#include <memory>
#include <vector>

#include "solve/exact/dominance_lp.hpp"
#include "solve/solver.hpp"

namespace ipomdpc::core {
class WorkerPool;
}  // namespace ipomdpc::core
namespace ipomdpc::solve {
using core::WorkerPool;
}  // namespace ipomdpc::solve

namespace ipomdpc::solve::exact {

/// The index of the best column at b; among columns within a relative 1e-12 of the best, the
/// lexicographically largest (which is the unique best at a belief near b, so it belongs to the
/// parsimonious set), then the lowest index. -1 when there are no columns.
int LexBestAt(const Eigen::Ref<const Eigen::MatrixXd>& vectors, const Eigen::VectorXd& b);

/// LexBestAt at the corner belief e_s: the best column in row s, then the same tie-breaking.
/// O(n) where LexBestAt is O(n |S|).
int LexBestAtCorner(const Eigen::Ref<const Eigen::MatrixXd>& vectors, int s);

/// True when u >= c - tolerance in every state (u pointwise dominates c within the tolerance).
bool PointwiseDominates(const double* u, const double* c, int n, double tolerance);

/// The candidates of a prune, read one at a time so a large cross-sum need not be stored.
class Candidates {
 public:
  virtual ~Candidates() = default;
  virtual int size() const = 0;
  virtual int dim() const = 0;
  /// Writes candidate i (dim() values) to out.
  virtual void Get(int i, double* out) const = 0;
  /// The best candidate at b, with LexBestAt's tie-breaking.
  virtual int BestAt(const Eigen::VectorXd& b) const = 0;
  /// BestAt(e_s), the corner of state s.
  virtual int BestAtCorner(int s) const = 0;
  /// The same, when every candidate below `first` is known not to be best at b (a hint: the
  /// answer is BestAt's either way).
  virtual int BestAtFrom(const Eigen::VectorXd& b, int first) const {
    (void)first;
    return BestAt(b);
  }
  /// Splits into candidates [0, offset) and [offset, size()) when the representation allows.
  virtual bool Split(std::unique_ptr<Candidates>* lo, std::unique_ptr<Candidates>* hi,
                     int* offset) const = 0;
};

/// Candidates stored as the columns of a matrix.
class MatrixCandidates final : public Candidates {
 public:
  explicit MatrixCandidates(const Eigen::Ref<const Eigen::MatrixXd>& m) : m_(m) {}
  int size() const override { return static_cast<int>(m_.cols()); }
  int dim() const override { return static_cast<int>(m_.rows()); }
  void Get(int i, double* out) const override;
  int BestAt(const Eigen::VectorXd& b) const override { return LexBestAt(m_, b); }
  int BestAtCorner(int s) const override { return LexBestAtCorner(m_, s); }
  int BestAtFrom(const Eigen::VectorXd& b, int first) const override {
    return first + LexBestAt(m_.rightCols(m_.cols() - first), b);
  }
  bool Split(std::unique_ptr<Candidates>* lo, std::unique_ptr<Candidates>* hi,
             int* offset) const override;

 private:
  Eigen::Ref<const Eigen::MatrixXd> m_;
};

/// The cross-sum {a_i + b_j}: candidate i * |B| + j. The lexicographic order is compatible with
/// addition, so the best sum at a belief is the sum of the best of each part.
class CrossSumCandidates final : public Candidates {
 public:
  CrossSumCandidates(const Eigen::Ref<const Eigen::MatrixXd>& a,
                     const Eigen::Ref<const Eigen::MatrixXd>& b)
      : a_(a), b_(b) {}
  int size() const override { return static_cast<int>(a_.cols() * b_.cols()); }
  int dim() const override { return static_cast<int>(a_.rows()); }
  void Get(int i, double* out) const override;
  int BestAt(const Eigen::VectorXd& b) const override;
  int BestAtCorner(int s) const override {
    return LexBestAtCorner(a_, s) * static_cast<int>(b_.cols()) + LexBestAtCorner(b_, s);
  }
  /// Splits a's columns (candidates are a-major), or b's when a has one column.
  bool Split(std::unique_ptr<Candidates>* lo, std::unique_ptr<Candidates>* hi,
             int* offset) const override;
  const Eigen::Ref<const Eigen::MatrixXd>& a() const { return a_; }
  const Eigen::Ref<const Eigen::MatrixXd>& b() const { return b_; }

 private:
  Eigen::Ref<const Eigen::MatrixXd> a_;
  Eigen::Ref<const Eigen::MatrixXd> b_;
};

struct PruneResult {
  std::vector<int> kept;                   ///< ascending column indices
  std::vector<Eigen::VectorXd> witnesses;  ///< one per kept vector
  bool stopped = false;                    ///< StopControl fired; the result is incomplete
};


/// Prunes of at least this many candidates are split in two halves (see above).
inline constexpr int kSplitPrune = 2048;

struct PruneContext {
  double tolerance = 1e-9;
  DominanceLp* lp = nullptr;
  /// Optional: a pool of at least two workers and an LP for the second one, to prune the two
  /// halves of a split prune at once. Without them the halves run one after the other.
  WorkerPool* pool = nullptr;
  DominanceLp* lp2 = nullptr;
  bool split = true;  ///< false: never split (the final prune of a split)
  const StopControl* stop = nullptr;
  long long lps = 0;  ///< LPs solved (accumulates)
};

/// Pointwise dominance, then Lark's filter, over `candidates`. `seeds` are beliefs tried before
/// any LP (the corners are always tried).
PruneResult Prune(const Candidates& candidates, const std::vector<Eigen::VectorXd>& seeds,
                  PruneContext& ctx);
inline PruneResult Prune(const Eigen::MatrixXd& vectors, const std::vector<Eigen::VectorXd>& seeds,
                         PruneContext& ctx) {
  return Prune(MatrixCandidates(vectors), seeds, ctx);
}

}  // namespace ipomdpc::solve::exact
