#include "solve/exact/backup.hpp"

#include <Eigen/SparseCore>
#include <thread>

namespace ipomdpc::solve::exact {

Projection::Projection(const ir::Model& m, double dense_bytes)
    : S(m.num_states()), A(m.num_actions()), Z(m.num_observations()), discount(m.discount) {
  R = m.R;
  possible_.assign(static_cast<size_t>(A) * Z, 0);
  if (static_cast<double>(A) * Z * S * S * sizeof(double) > dense_bytes) {
    // P_{a,z}(s, s') = gamma T_a(s, s') O_a(s', z), built row by row from the sparse T and O.
    sparse_p_.resize(static_cast<size_t>(A) * Z);
    for (int a = 0; a < A; ++a) {
      std::vector<std::vector<Eigen::Triplet<double, int32_t>>> trips(static_cast<size_t>(Z));
      for (int s = 0; s < S; ++s)
        for (ir::SparseMatrix::InnerIterator t(m.T[a], s); t; ++t)
          for (ir::SparseMatrix::InnerIterator o(m.O[a], t.col()); o; ++o)
            if (t.value() * o.value() != 0.0)
              trips[o.col()].emplace_back(s, t.col(), discount * t.value() * o.value());
      for (int z = 0; z < Z; ++z) {
        // The triplets come row by row, columns ascending, no duplicates: filled in one pass
        // (setFromTriplets sorts through a transposed copy, which for |A| |Z| = 3,840 mostly
        // empty matrices of search_and_safety was most of the solver's start-up).
        const auto& tz = trips[z];
        ir::SparseMatrix p(S, S);
        p.reserve(static_cast<Eigen::Index>(tz.size()));
        size_t k = 0;
        for (int s = 0; s < S; ++s) {
          p.startVec(s);
          for (; k < tz.size() && tz[k].row() == s; ++k) p.insertBack(s, tz[k].col()) = tz[k].value();
        }
        p.finalize();
        possible_[a * Z + z] = p.nonZeros() > 0;
        sparse_p_[a * Z + z] = std::move(p);
      }
    }
    return;
  }
  p_.resize(static_cast<size_t>(A) * Z);
  for (int a = 0; a < A; ++a) {
    Eigen::MatrixXd t = Eigen::MatrixXd(m.T[a]);  // S x S
    Eigen::MatrixXd o = Eigen::MatrixXd(m.O[a]);  // S x Z
    for (int z = 0; z < Z; ++z) {
      Eigen::MatrixXd p = discount * t * o.col(z).asDiagonal();
      possible_[a * Z + z] = (p.array() != 0.0).any();
      p_[a * Z + z] = std::move(p);
    }
  }
}

PruneContext BackupContext::Prune(DominanceLp* lp, bool parallel) const {
  PruneContext pc;
  pc.tolerance = tolerance;
  pc.lp = lp;
  pc.stop = stop;
  if (parallel && workers && workers->size() >= 2 && lp_pool.size() >= 2) {
    pc.pool = workers.get();
    pc.lp2 = lp_pool[1].get();
  }
  return pc;
}

bool ProjectPruned(BackupContext& ctx, DominanceLp& lp, int a, int z, const VectorSet& v,
                   int seed_key, ProjectedSet* out, bool parallel) {
  // Polled per projection: a model with many observations (search_and_safety: 2 x 1,920 of them)
  // spends its first backup in thousands of small projections and prunes.
  if (ctx.stop && ctx.stop->ShouldStop()) return false;
  const Projection& m = *ctx.model;
  if (!m.possible(a, z)) {
    out->values = Eigen::MatrixXd::Zero(m.S, 1);
    out->source = {-1};
    out->witness = {Eigen::VectorXd()};
    return true;
  }
  Eigen::MatrixXd g = m.Project(a, z, v.values);
  PruneContext pc = ctx.Prune(&lp, parallel);
  PruneResult r = Prune(g, ctx.seeds[seed_key], pc);
  ctx.lps += pc.lps;
  if (r.stopped) return false;
  out->values.resize(m.S, static_cast<int>(r.kept.size()));
  out->source = r.kept;
  for (size_t k = 0; k < r.kept.size(); ++k) out->values.col(k) = g.col(r.kept[k]);
  out->witness = r.witnesses;
  ctx.seeds[seed_key] = r.witnesses;
  return true;
}

bool PruneUnion(BackupContext& ctx, const std::vector<VectorSet>& q,
                const std::vector<Eigen::VectorXd>& seeds, VectorSet* out) {
  const Projection& m = *ctx.model;
  int n = 0;
  for (const auto& s : q) n += s.size();
  Eigen::MatrixXd all(m.S, n);
  std::vector<int> action(n), successor(static_cast<size_t>(n) * m.Z);
  int off = 0;
  for (const auto& s : q) {
    if (s.size() == 0) continue;
    all.middleCols(off, s.size()) = s.values;
    std::copy(s.action.begin(), s.action.end(), action.begin() + off);
    std::copy(s.successor.begin(), s.successor.end(), successor.begin() + static_cast<size_t>(off) * m.Z);
    off += s.size();
  }
  PruneContext pc = ctx.Prune(ctx.lp_pool[0].get(), true);
  PruneResult r = Prune(all, seeds, pc);
  ctx.lps += pc.lps;
  if (r.stopped) return false;
  const int k = static_cast<int>(r.kept.size());
  out->values.resize(m.S, k);
  out->action.resize(k);
  out->successor.resize(static_cast<size_t>(k) * m.Z);
  out->witness = r.witnesses;
  for (int i = 0; i < k; ++i) {
    int j = r.kept[i];
    out->values.col(i) = all.col(j);
    out->action[i] = action[j];
    for (int z = 0; z < m.Z; ++z) out->successor[static_cast<size_t>(i) * m.Z + z] = successor[static_cast<size_t>(j) * m.Z + z];
  }
  return true;
}

void ParallelFor(int n, int threads, const std::function<void(int, int)>& fn) {
  if (threads <= 1 || n <= 1) {
    for (int i = 0; i < n; ++i) fn(i, 0);
    return;
  }
  std::atomic<int> next{0};
  auto work = [&](int worker) {
    for (int i = next++; i < n; i = next++) fn(i, worker);
  };
  int k = std::min(threads, n);
  std::vector<std::thread> pool;
  for (int w = 1; w < k; ++w) pool.emplace_back(work, w);
  work(0);
  for (auto& t : pool) t.join();
}

void BestBackupAt(const Projection& model, int a, const std::vector<ProjectedSet>& g,
                  const Eigen::VectorXd& b, Eigen::VectorXd* value, std::vector<int>* choice) {
  *value = model.R.col(a);
  choice->assign(model.Z, 0);
  for (int z = 0; z < model.Z; ++z) {
    int k = LexBestAt(g[z].values, b);
    (*choice)[z] = k;
    *value += g[z].values.col(k);
  }
}

void BestBackupAtCorner(const Projection& model, int a, const std::vector<ProjectedSet>& g, int s,
                        Eigen::VectorXd* value, std::vector<int>* choice) {
  *value = model.R.col(a);
  choice->assign(model.Z, 0);
  for (int z = 0; z < model.Z; ++z) {
    int k = LexBestAtCorner(g[z].values, s);
    (*choice)[z] = k;
    *value += g[z].values.col(k);
  }
}

}  // namespace ipomdpc::solve::exact
