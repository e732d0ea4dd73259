#include "solve/point/perseus.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "solve/point/belief_set.hpp"
#include "solve/point/point_common.hpp"

namespace ipomdpc::solve::point {

namespace {
constexpr int kInitialBeliefs = 500;
constexpr int kWalkLength = 50;

// Adds up to `count` beliefs by random walks from b0.
void Gather(BeliefSetState& st, Rng& rng, int count) {
  const int A = st.pm().num_actions();
  int added = 0, attempts = 0;
  int cur = 0, steps = 0;
  while (added < count && attempts < 20 * count && !st.OutOfTime()) {
    ++attempts;
    if (steps >= kWalkLength) {
      cur = 0;
      steps = 0;
    }
    int a = rng.Below(A);
    const auto& succ = st.successors(cur)[a];
    if (succ.empty()) {
      cur = 0;
      steps = 0;
      continue;
    }
    double u = rng.Uniform(), acc = 0;
    size_t k = 0;
    for (; k + 1 < succ.size(); ++k) {
      acc += succ[k].p;
      if (u < acc) break;
    }
    size_t before = st.size();
    SparseBelief next = succ[k].b;  // copy: Add may reallocate the successor lists
    cur = st.Add(std::move(next));
    if (st.size() > before) ++added;
    ++steps;
  }
}
}  // namespace

diag::Expected<SolveResult> Perseus::operator()(const ir::Model& m, const StopControl& stop) {
  if (auto err = CheckPointModel(m)) return *err;
  BeliefSetState st(m, opts_, stop);
  Rng rng(opts_.seed);
  Gather(st, rng, kInitialBeliefs);
  int stages = 0;
  bool converged = false;
  auto gap = [&] { return st.Upper(0) - st.Lower(0); };
  while (!st.OutOfTime()) {
    if (gap() <= opts_.point.precision) {
      converged = true;
      break;
    }
    const int n = static_cast<int>(st.size());
    std::vector<double> old(n);
    for (int i = 0; i < n; ++i) old[i] = st.Lower(i);
    // Beliefs not yet improved this stage.
    std::vector<int> unimproved(n);
    for (int i = 0; i < n; ++i) unimproved[i] = i;
    double improvement = 0;
    const double settled = opts_.point.precision * (1 - st.pm().discount());
    while (!unimproved.empty() && !st.OutOfTime()) {
      int pick = rng.Below(static_cast<int>(unimproved.size()));
      int i = unimproved[pick];
      BackupResult r = st.BackupLower(i);
      if (r.value > st.Lower(i) + 1e-12 * (1 + std::abs(old[i]))) {
        improvement = std::max(improvement, r.value - old[i]);
        st.lower().Add(std::move(r.alpha));
      }
      st.peak_vectors = std::max<int64_t>(st.peak_vectors, static_cast<int64_t>(st.lower().size()));
      // Keep in `unimproved` the beliefs that a vector added this stage has not yet improved by more
      // than `settled`. Vectors here only accumulate, so every belief is always at or above its
      // old value; with a near-zero margin, a backup that lifts all values uniformly by a rounding
      // amount (the blind start vectors are converged only to ~1e-8) ended the stage after one
      // backup: RockSample_4_4 stayed at the blind bound 8.57 for tens of stages.
      std::vector<int> rest;
      rest.reserve(unimproved.size());
      for (int j : unimproved)
        if (j != i && st.Lower(j) <= old[j] + settled) rest.push_back(j);
      unimproved.swap(rest);
      st.ReportProgress("perseus");
    }
    ++stages;
    // The upper bound: one sweep over the whole set, latest added (deepest) first.
    double up_before = st.Upper(0);
    for (int i = n - 1; i >= 0 && !st.OutOfTime(); --i) st.BackupUpper(i);
    double up_change = up_before - st.Upper(0);
    // Both bounds have settled on this set: grow it.
    if (improvement <= settled && up_change <= settled) Gather(st, rng, static_cast<int>(st.size()));
  }
  return st.Finish("perseus", stages, converged);
}

}  // namespace ipomdpc::solve::point
