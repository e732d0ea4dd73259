#include "solve/point/pbvi.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "solve/point/belief_set.hpp"
#include "solve/point/point_common.hpp"

namespace ipomdpc::solve::point {

namespace {
// Samples an index of `succ` by probability.
int SampleSuccessor(const std::vector<Successor>& succ, Rng& rng) {
  double u = rng.Uniform(), acc = 0;
  for (size_t k = 0; k < succ.size(); ++k) {
    acc += succ[k].p;
    if (u < acc) return static_cast<int>(k);
  }
  return succ.empty() ? -1 : static_cast<int>(succ.size()) - 1;
}

double DistanceToSet(const SparseBelief& b, BeliefSetState& st) {
  double d = std::numeric_limits<double>::infinity();
  for (size_t i = 0; i < st.size() && d > 0; ++i) d = std::min(d, b.L1(st.belief(static_cast<int>(i))));
  return d;
}
}  // namespace

diag::Expected<SolveResult> Pbvi::operator()(const ir::Model& m, const StopControl& stop) {
  if (auto err = CheckPointModel(m)) return *err;
  BeliefSetState st(m, opts_, stop);
  Rng rng(opts_.seed);
  const int A = st.pm().num_actions();
  int sweeps = 0;
  bool converged = false;
  auto gap = [&] { return st.Upper(0) - st.Lower(0); };
  while (!st.OutOfTime()) {
    // Backup sweeps over the current set until the values settle.
    for (int sweep = 0; sweep < 200 && !st.OutOfTime(); ++sweep) {
      double change = 0;
      for (int i = 0; i < static_cast<int>(st.size()) && !st.OutOfTime(); ++i) {
        double old = st.Lower(i);
        BackupResult r = st.BackupLower(i);
        if (r.value > old + 1e-12 * (1 + std::abs(old))) {
          change = std::max(change, r.value - old);
          st.lower().Add(std::move(r.alpha));
        }
        st.BackupUpper(i);
        st.peak_vectors = std::max<int64_t>(st.peak_vectors, static_cast<int64_t>(st.lower().size()));
        st.ReportProgress("pbvi");
      }
      ++sweeps;
      if (gap() <= opts_.point.precision) break;
      if (change <= opts_.point.precision * (1 - st.pm().discount())) break;
    }
    if (gap() <= opts_.point.precision) {
      converged = true;
      break;
    }
    // Expansion.
    size_t n = st.size();
    bool grew = false;
    for (size_t i = 0; i < n && !st.OutOfTime(); ++i) {
      SparseBelief best;
      double best_d = 0;
      for (int a = 0; a < A; ++a) {
        const auto& succ = st.successors(static_cast<int>(i))[a];
        int k = SampleSuccessor(succ, rng);
        if (k < 0) continue;
        double d = DistanceToSet(succ[k].b, st);
        if (d > best_d + 1e-12) {
          best_d = d;
          best = succ[k].b;
        }
      }
      if (best_d > 0) {
        st.Add(std::move(best));
        grew = true;
      }
    }
    if (!grew && !st.OutOfTime()) {
      // The set is closed under sampling: one more sweep settles it.
      converged = false;
      if (sweeps > 100000) break;
    }
  }
  return st.Finish("pbvi", sweeps, converged);
}

}  // namespace ipomdpc::solve::point
