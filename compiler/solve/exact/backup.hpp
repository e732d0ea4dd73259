#pragma once
// Pieces of the exact dynamic-programming backup that enumeration, incremental pruning and
// witness share:
//
//   G_{a,z} = { g_{a,z,k} = P_{a,z} alpha_k : alpha_k in V },  P_{a,z}(s,s') = gamma T_a(s,s') O_a(s',z)
//   Q_a     = R_a + (+)_z G_{a,z}        (cross-sum over observations)
//   V'      = prune( union_a Q_a )
//
// Every vector remembers its action and, per observation, the index k in V its backup used
// (-1 when the observation is impossible after the action), so V' is a policy graph in table form.

#include <Eigen/Core>
#include <atomic>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "ir/model.hpp"
#include "solve/exact/dominance_lp.hpp"
#include "solve/exact/prune.hpp"
#include "solve/solver.hpp"
#include "solve/worker_pool.hpp"

namespace ipomdpc::solve::exact {

/// A set of alpha vectors with their policy-graph data.
struct VectorSet {
  Eigen::MatrixXd values;                ///< |S| x n, one vector per column
  std::vector<int> action;               ///< n
  std::vector<int> successor;            ///< n * |Z|: successor[i * Z + z]
  std::vector<Eigen::VectorXd> witness;  ///< n beliefs where each vector is best (may be empty)
  int size() const { return static_cast<int>(values.cols()); }
};

/// The model in the dense form the backup needs.
class Projection {
 public:
  static constexpr double kDenseBytes = 256.0 * 1024 * 1024;
  /// Dense P while |A| |Z| |S|^2 doubles fit in `dense_bytes`, else sparse (same products).
  explicit Projection(const ir::Model& m, double dense_bytes = kDenseBytes);
  int S = 0, A = 0, Z = 0;
  double discount = 1.0;
  Eigen::MatrixXd R;  ///< |S| x |A|
  /// P_{a,z} * v (|S| x n). P is stored dense while all |A| x |Z| of them fit in kDenseBytes,
  /// else sparse: dense, a 1920-state, 1920-observation model (search_and_safety) needs 170 GB.
  Eigen::MatrixXd Project(int a, int z, const Eigen::MatrixXd& v) const {
    const size_t i = static_cast<size_t>(a) * Z + z;
    if (!p_.empty()) return p_[i] * v;
    return sparse_p_[i] * v;
  }
  /// False when z has probability 0 after a from every state.
  bool possible(int a, int z) const { return possible_[a * Z + z]; }

 private:
  std::vector<Eigen::MatrixXd> p_;                   ///< dense P_{a,z}, or empty
  std::vector<ir::SparseMatrix> sparse_p_;           ///< sparse P_{a,z} when p_ is empty
  std::vector<char> possible_;
};

/// A pruned projection G_{a,z}: its vectors and, per vector, its source index in V.
struct ProjectedSet {
  Eigen::MatrixXd values;
  std::vector<int> source;
  std::vector<Eigen::VectorXd> witness;
};

/// State shared by one epoch's backup.
struct BackupContext {
  const Projection* model = nullptr;
  double tolerance = 1e-9;
  std::string lp_backend = "clp";
  int threads = 1;
  const StopControl* stop = nullptr;
  std::atomic<long long> lps{0};
  /// Seed beliefs carried from the previous epoch, one slot per key (the algorithm chooses
  /// keys; each parallel task writes only its own slots).
  std::vector<std::vector<Eigen::VectorXd>> seeds;
  /// One LP per worker thread.
  std::vector<std::unique_ptr<DominanceLp>> lp_pool;
  /// Workers for the halves of split prunes (see prune.hpp); may be null.
  std::unique_ptr<WorkerPool> workers;
  /// Largest candidate set an algorithm may build at once (enumeration).
  long long max_candidates = 20'000'000;
  std::string error;  ///< set when the backup fails for a reason other than stopping

  /// A PruneContext on `lp`; with `parallel`, split prunes use the workers (only from code that
  /// is not itself running on a worker).
  PruneContext Prune(DominanceLp* lp, bool parallel) const;
};

/// G_{a,z} of V, pruned (pointwise + Lark). An impossible observation gives the single zero
/// vector with source -1. Seeds come from and go back to ctx.seeds[seed_key]. False if stopped.
/// `parallel` as in BackupContext::Prune.
bool ProjectPruned(BackupContext& ctx, DominanceLp& lp, int a, int z, const VectorSet& v,
                   int seed_key, ProjectedSet* out, bool parallel = false);

/// V' = prune(union of q[a]), in action order; seeds are the previous set's witnesses.
/// False if stopped.
bool PruneUnion(BackupContext& ctx, const std::vector<VectorSet>& q,
                const std::vector<Eigen::VectorXd>& seeds, VectorSet* out);

/// Runs fn(task, worker) for task in [0, n) on up to `threads` threads (worker < threads).
/// Tasks must write only their own results; the outcome never depends on the thread count.
void ParallelFor(int n, int threads, const std::function<void(int task, int worker)>& fn);

/// The vector R_a + sum_z G_{a,z}[choice_z] and its successors, for the choice at belief b
/// (each part lexicographically best at b).
void BestBackupAt(const Projection& model, int a, const std::vector<ProjectedSet>& g,
                  const Eigen::VectorXd& b, Eigen::VectorXd* value, std::vector<int>* choice);
/// The same at the corner belief of state s (O(sum_z |G_z|) instead of O(sum_z |G_z| |S|)).
void BestBackupAtCorner(const Projection& model, int a, const std::vector<ProjectedSet>& g, int s,
                        Eigen::VectorXd* value, std::vector<int>* choice);

}  // namespace ipomdpc::solve::exact
