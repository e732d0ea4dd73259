#include "solve/exact/witness.hpp"

#include <limits>
#include <set>

namespace ipomdpc::solve::exact {

namespace {

struct Entry {
  Eigen::VectorXd value;
  std::vector<int> choice;  // index into G_z per observation
  Eigen::VectorXd witness;
};

bool ActionSet(BackupContext& ctx, DominanceLp& lp, int a, const VectorSet& v, VectorSet* out) {
  const Projection& m = *ctx.model;
  const int Z = m.Z, S = m.S;
  std::vector<ProjectedSet> g(Z);
  for (int z = 0; z < Z; ++z)
    if (!ProjectPruned(ctx, lp, a, z, v, a * (Z + 1) + z, &g[z])) return false;

  std::vector<Entry> q;
  std::set<std::vector<int>> present;
  lp.Reset(S);
  auto add_entry = [&](Entry e) {
    present.insert(e.choice);
    lp.AddCompetitor(e.value.data());
    q.push_back(std::move(e));
  };
  auto add_best_at = [&](const Eigen::VectorXd& b, int corner) {
    Entry e;
    if (corner >= 0) {
      BestBackupAtCorner(m, a, g, corner, &e.value, &e.choice);
    } else {
      BestBackupAt(m, a, g, b, &e.value, &e.choice);
    }
    if (present.count(e.choice)) return false;
    e.witness = b;
    add_entry(std::move(e));
    return true;
  };
  // Start from the corners and last epoch's witnesses (each gives a vector of Q_a for free);
  // with many states this is much of the work, so it polls the stop.
  auto stopped = [&](size_t k) { return k % 64 == 63 && ctx.stop && ctx.stop->ShouldStop(); };
  for (int s = 0; s < S; ++s) {
    if (stopped(s)) return false;
    add_best_at(Eigen::VectorXd::Unit(S, s), s);
  }
  const int seed_key = a * (Z + 1) + Z;
  for (size_t k = 0; k < ctx.seeds[seed_key].size(); ++k) {
    const auto& b = ctx.seeds[seed_key][k];
    if (stopped(k)) return false;
    if (b.size() == S) add_best_at(b, -1);
  }

  auto dominated = [&](const Eigen::VectorXd& c) {
    for (const auto& e : q)
      if (PointwiseDominates(e.value.data(), c.data(), S, ctx.tolerance)) return true;
    return false;
  };

  long long lps = 0;
  for (size_t i = 0; i < q.size(); ++i) {
    for (int z = 0; z < Z; ++z) {
      const int nz = static_cast<int>(g[z].values.cols());
      for (int k = 0; k < nz; ++k) {
        if (k == q[i].choice[z]) continue;
        std::vector<int> choice = q[i].choice;
        choice[z] = k;
        if (present.count(choice)) continue;
        Eigen::VectorXd nu = q[i].value - g[z].values.col(q[i].choice[z]) + g[z].values.col(k);
        while (!present.count(choice)) {
          if (ctx.stop && ctx.stop->ShouldStop()) {
            ctx.lps += lps;
            return false;
          }
          if (dominated(nu)) break;
          LpResult r = lp.Maximize(nu.data(), ctx.tolerance);
          ++lps;
          if (!r.beats) break;
          if (!lp.exact()) {
            double best = -std::numeric_limits<double>::infinity();
            for (const auto& e : q) best = std::max(best, e.value.dot(r.belief));
            if (nu.dot(r.belief) - best <= ctx.tolerance) break;
          }
          if (!add_best_at(r.belief, -1)) {
            // The best backup at the witness is already in Q_a (only by rounding): take the
            // neighbour itself.
            Entry e;
            e.value = nu;
            e.choice = choice;
            e.witness = r.belief;
            add_entry(std::move(e));
          }
        }
      }
    }
  }
  ctx.lps += lps;

  const int n = static_cast<int>(q.size());
  out->values.resize(S, n);
  out->action.assign(n, a);
  out->successor.resize(static_cast<size_t>(n) * Z);
  out->witness.resize(n);
  std::vector<Eigen::VectorXd> seeds;
  for (int i = 0; i < n; ++i) {
    out->values.col(i) = q[i].value;
    for (int z = 0; z < Z; ++z)
      out->successor[static_cast<size_t>(i) * Z + z] = g[z].source[q[i].choice[z]];
    out->witness[i] = q[i].witness;
    seeds.push_back(q[i].witness);
  }
  ctx.seeds[seed_key] = std::move(seeds);
  return true;
}

}  // namespace

bool WitnessBackup(const VectorSet& prev, BackupContext& ctx, VectorSet* next) {
  const Projection& m = *ctx.model;
  if (ctx.seeds.size() != static_cast<size_t>(m.A) * (m.Z + 1)) ctx.seeds.assign(static_cast<size_t>(m.A) * (m.Z + 1), {});
  std::vector<VectorSet> q(m.A);
  std::vector<char> ok(m.A, 1);
  ParallelFor(m.A, ctx.threads,
              [&](int a, int worker) { ok[a] = ActionSet(ctx, *ctx.lp_pool[worker], a, prev, &q[a]); });
  for (char o : ok)
    if (!o) return false;
  return PruneUnion(ctx, q, prev.witness, next);
}

}  // namespace ipomdpc::solve::exact
