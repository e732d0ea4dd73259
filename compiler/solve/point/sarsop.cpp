#include "solve/point/sarsop.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "solve/point/belief_tree.hpp"
#include "solve/point/point_common.hpp"

namespace ipomdpc::solve::point {

namespace {
class SarsopSearch {
 public:
  explicit SarsopSearch(SearchState& st) : st_(st), g_(st.pm().discount()) {}

  /// One trial aiming at a root gap of eps.
  void Sample(double eps) {
    double L = st_.Lower(st_.root());
    SamplePoints(st_.root(), L, L + eps, eps, 0);
  }

  /// Removes alpha vectors that are best at no optimally reachable belief of the tree; returns
  /// the number of beliefs visited.
  int64_t PruneVectors() {
    AlphaSet& lower = st_.lower();
    std::vector<char> keep(lower.size(), 0);
    std::vector<char> seen(st_.num_nodes(), 0);
    std::vector<int> stack{st_.root()};
    seen[st_.root()] = 1;
    int64_t visited = 0;
    while (!stack.empty()) {
      // A pass over a large tree can take seconds (pentagon: 240,000 beliefs x 1,356 vectors,
      // 5 s); cut by the clock it keeps every vector, which is always sound.
      if (++visited % 64 == 0 && st_.OutOfTime()) return visited;
      int n = stack.back();
      stack.pop_back();
      st_.Lower(n);
      int pos = lower.PositionOf(st_.node(n).lcache.best_id);
      if (pos >= 0) keep[pos] = 1;
      TreeNode& nd = st_.node(n);
      if (!nd.expanded) continue;
      double lo = st_.Lower(n);
      for (size_t a = 0; a < nd.edges.size(); ++a) {
        if (nd.q_upper[a] < lo) continue;  // suboptimal action: its subtree is not reachable
        for (const Edge& e : nd.edges[a])
          if (!seen[e.child]) {
            seen[e.child] = 1;
            stack.push_back(e.child);
          }
      }
    }
    lower.Retain(keep);
    return visited;
  }

 private:
  void SamplePoints(int n, double L, double U, double eps_t, int t) {
    if (st_.OutOfTime() || t > kMaxDepth) return;
    double lo = st_.Lower(n), up = st_.Upper(n);
    // The lower bound stands in for SARSOP's learned value prediction.
    if (lo <= L && up <= std::max(U, lo + eps_t)) {
      // The last node of the sampled path is backed up too (SARSOP backs up every node of the
      // path, the new one included); otherwise a trial can end where the previous one did and
      // change nothing.
      if (t > 0) st_.Backup(n);
      return;
    }
    if (up - lo <= 1e-12 * (1 + std::abs(up))) return;
    const int best_a = st_.GreedyUpperAction(n);
    // Lower Q values from the last backup here (stale values are still lower bounds).
    double best_ql = -std::numeric_limits<double>::infinity();
    for (int a = 0; a < st_.pm().num_actions(); ++a) best_ql = std::max(best_ql, st_.node(n).q_lower[a]);
    double Lp = std::max(L, best_ql);
    double Up = std::max(U, std::max(best_ql, lo) + eps_t);
    const auto& edges = st_.node(n).edges[best_a];
    int k_best = -1;
    double best_score = 0;
    for (size_t k = 0; k < edges.size(); ++k) {
      // HSVI's weighted excess uncertainty (SARSOP's paper weighs the plain gap; with merged
      // beliefs that keeps trials circling through recurrent beliefs, e.g. hallway's reset).
      double score = edges[k].p * (st_.Upper(edges[k].child) - st_.Lower(edges[k].child) -
                                   eps_t / g_);
      if (score > best_score) {
        best_score = score;
        k_best = static_cast<int>(k);
      }
    }
    if (k_best >= 0) {
      double rest_l = st_.node(n).reward[best_a], rest_u = rest_l;
      for (size_t k = 0; k < edges.size(); ++k) {
        if (static_cast<int>(k) == k_best) continue;
        rest_l += g_ * edges[k].p * st_.Lower(edges[k].child);
        rest_u += g_ * edges[k].p * st_.Upper(edges[k].child);
      }
      double pz = edges[k_best].p;
      double Lt = (Lp - rest_l) / (g_ * pz);
      double Ut = (Up - rest_u) / (g_ * pz);
      SamplePoints(edges[k_best].child, Lt, Ut, eps_t / g_, t + 1);
    }
    // Out of time, the path's backups are left undone (a deep trial's unwinding took 5 s past
    // the solver's limit on Hallway2 at load 9); the bounds stay valid.
    if (!st_.OutOfTime()) st_.Backup(n, best_a);
  }

  static constexpr int kMaxDepth = 2000;
  SearchState& st_;
  double g_;
};
}  // namespace

diag::Expected<SolveResult> Sarsop::operator()(const ir::Model& m, const StopControl& stop) {
  if (auto err = CheckPointModel(m)) return *err;
  SearchState st(m, opts_, stop);
  SarsopSearch search(st);
  size_t pruned_at = st.lower().size();
  int64_t prune_visits = 0;
  return st.RunTrials("sarsop", opts_.point, [&](double eps) {
    search.Sample(eps);
    // Prune when the set has grown by 10%, but let pruning (a pass over the optimally reachable
    // tree) cost at most about as many belief visits as the backups did. Counted in work, not
    // seconds, so that results do not depend on the machine's speed.
    if (st.lower().size() > pruned_at + pruned_at / 10 + 16 && prune_visits <= st.backups) {
      prune_visits += search.PruneVectors();
      pruned_at = st.lower().size();
    } else if (st.memory_full() && st.lower().size() != pruned_at) {
      // Out of memory for vectors (--max-memory): prune now, whatever it costs, so that the
      // room freed takes the vectors of the next backups.
      prune_visits += search.PruneVectors();
      pruned_at = st.lower().size();
      st.ClearMemoryFull();
    }
  });
}

}  // namespace ipomdpc::solve::point
