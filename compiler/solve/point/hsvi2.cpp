#include "solve/point/hsvi2.hpp"

#include "solve/point/belief_tree.hpp"
#include "solve/point/point_common.hpp"

namespace ipomdpc::solve::point {

namespace {
class Hsvi2Search {
 public:
  Hsvi2Search(SearchState& st) : st_(st), g_(st.pm().discount()) {}

  void Explore(int n, int t, double eps_t) {
    if (st_.OutOfTime() || t > kMaxDepth) return;
    if (st_.Upper(n) - st_.Lower(n) <= eps_t) return;
    const int best_a = st_.GreedyUpperAction(n);
    double next_eps = eps_t / g_;
    int best_child = -1;
    double best_score = 0;
    for (const Edge& e : st_.node(n).edges[best_a]) {
      double score = e.p * (st_.Upper(e.child) - st_.Lower(e.child) - next_eps);
      if (score > best_score) {
        best_score = score;
        best_child = e.child;
      }
    }
    if (best_child >= 0) Explore(best_child, t + 1, next_eps);
    // Out of time, the path's backups are left undone (a deep trial's unwinding took 5 s past
    // the solver's limit on Hallway2 at load 9); the bounds stay valid.
    if (!st_.OutOfTime()) st_.Backup(n, best_a);
  }

  static constexpr int kMaxDepth = 2000;

 private:
  SearchState& st_;
  double g_;
};
}  // namespace

diag::Expected<SolveResult> Hsvi2::operator()(const ir::Model& m, const StopControl& stop) {
  if (auto err = CheckPointModel(m)) return *err;
  SearchState st(m, opts_, stop);
  Hsvi2Search search(st);
  return st.RunTrials("hsvi2", opts_.point, [&](double eps) { search.Explore(st.root(), 0, eps); });
}

}  // namespace ipomdpc::solve::point
