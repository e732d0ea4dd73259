#include "solve/exact/value_iteration.hpp"

#include <fmt/format.h>

#include <cmath>
#include <limits>
#include <thread>

#include "solve/solver.hpp"

namespace ipomdpc::solve::exact {

double WeakBound(const Eigen::MatrixXd& cur, const Eigen::MatrixXd& prev) {
  double worst = 0.0;
  for (int i = 0; i < cur.cols(); ++i) {
    double best = std::numeric_limits<double>::infinity();
    for (int j = 0; j < prev.cols() && best > worst; ++j)
      best = std::min(best, (cur.col(i) - prev.col(j)).cwiseAbs().maxCoeff());
    worst = std::max(worst, best);
  }
  return worst;
}

namespace {

int NearestColumn(const Eigen::MatrixXd& set, const Eigen::VectorXd& x) {
  int best = -1;
  double best_d = std::numeric_limits<double>::infinity();
  for (int j = 0; j < set.cols(); ++j) {
    double d = (set.col(j) - x).cwiseAbs().maxCoeff();
    if (d < best_d) {
      best_d = d;
      best = j;
    }
  }
  return best;
}

}  // namespace

ValueFunction ToValueFunction(const VectorSet& v, const VectorSet* prev, bool close) {
  ValueFunction vf;
  const int n = v.size();
  const int Z = n ? static_cast<int>(v.successor.size() / n) : 0;
  std::vector<int> map;
  if (close && prev) {
    map.resize(prev->size());
    for (int k = 0; k < prev->size(); ++k) map[k] = NearestColumn(v.values, prev->values.col(k));
  }
  for (int i = 0; i < n; ++i) {
    AlphaVector a;
    a.values = v.values.col(i);
    a.action = v.action[i];
    a.successor.resize(Z);
    for (int z = 0; z < Z; ++z) {
      int s = v.successor[static_cast<size_t>(i) * Z + z];
      a.successor[z] = (s >= 0 && !map.empty()) ? map[s] : s;
    }
    if (i < static_cast<int>(v.witness.size()) && v.witness[i].size() > 0) a.witness = v.witness[i];
    vf.vectors.push_back(std::move(a));
  }
  vf.closed = close && prev;
  if (!vf.closed && prev) {
    for (int k = 0; k < prev->size(); ++k) {
      AlphaVector a;
      a.values = prev->values.col(k);
      a.action = prev->action[k];
      vf.previous.push_back(std::move(a));
    }
  }
  return vf;
}

// A set that has grown 4x in two epochs past a few thousand vectors rarely stops growing, and
// its epochs get slower faster than it grows (4x3.95 under incprune: 435 vectors at epoch 8,
// 4,836 at epoch 10, whose epoch takes seconds).
bool VectorSetExploding(const std::vector<int>& sizes) {
  constexpr int kMinVectors = 2000;
  const size_t n = sizes.size();
  return n >= 3 && sizes[n - 1] >= kMinVectors && sizes[n - 1] >= 4 * sizes[n - 3];
}

diag::Expected<SolveResult> RunValueIteration(const ir::Model& m, const SolverOptions& opts,
                                              const StopControl& stop, const BackupFn& backup) {
  std::optional<int> horizon = opts.horizon ? opts.horizon : m.horizon;
  if (!horizon && !(m.discount < 1.0))
    return diag::Error("model '" + m.name +
                       "' is undiscounted (discount 1): exact value iteration needs --horizon N");
  if (horizon && *horizon < 0) return diag::Error("--horizon must be >= 0");
  if (opts.exact.epsilon <= 0.0 && !horizon) return diag::Error("--epsilon must be > 0");

  Projection model(m);
  BackupContext ctx;
  ctx.model = &model;
  ctx.tolerance = opts.exact.prune_tolerance;
  // "auto": the dense simplex while its O(k |S|) pivots are cheap, CLP beyond (docs/solvers.md).
  const std::string lp_name = opts.exact.lp == "auto" ? (model.S <= kDenseLpMaxStates ? "dense" : "clp") : opts.exact.lp;
  ctx.lp_backend = lp_name;
  ctx.threads = opts.threads > 0 ? opts.threads
                                 : std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
  ctx.stop = &stop;
  for (int w = 0; w < ctx.threads; ++w) {
    auto lp = MakeDominanceLp(lp_name);
    if (!lp) return diag::Error("unknown LP back end '" + opts.exact.lp + "' (known: auto, clp, dense, exact)");
    ctx.lp_pool.push_back(std::move(lp));
  }
  if (ctx.threads >= 2) ctx.workers = std::make_unique<WorkerPool>(2);

  const double threshold =
      m.discount < 1.0 ? opts.exact.epsilon * (1.0 - m.discount) / (2.0 * m.discount) : 0.0;
  Progress progress(opts.progress);

  VectorSet cur;  // V_0 = {0}
  cur.values = Eigen::MatrixXd::Zero(model.S, 1);
  cur.action = {0};
  cur.successor.assign(model.Z, -1);
  cur.witness = {Eigen::VectorXd()};
  VectorSet prev;
  bool have_prev = false;

  SolveResult result;
  SolveStats& st = result.stats;
  st.solver = opts.solver;
  st.lp_backend = lp_name;
  st.prune_tolerance = opts.exact.prune_tolerance;
  st.peak_vectors = 1;
  st.bellman_residual = std::numeric_limits<double>::infinity();
  int epoch = 0;
  std::vector<int> sizes;  // the vector set's size after each epoch
  bool warned_growth = false;
  while (true) {
    if (horizon && epoch >= *horizon) break;
    if (stop.ShouldStop()) break;
    VectorSet next;
    if (!backup(cur, ctx, &next)) {
      if (!ctx.error.empty()) return diag::Error(ctx.error);
      break;  // stopped mid-epoch: keep the last complete value function
    }
    ++epoch;
    double weak = WeakBound(next.values, cur.values);
    double residual = std::max(weak, WeakBound(cur.values, next.values));
    prev = std::move(cur);
    cur = std::move(next);
    have_prev = true;
    st.iterations = epoch;
    st.bellman_residual = residual;
    st.peak_vectors = std::max<int64_t>(st.peak_vectors, cur.size());
    progress.Report(fmt::format("{}: epoch {}, {} vectors, residual {:.3e}, {:.2f} s", opts.solver,
                                epoch, cur.size(), residual, stop.Elapsed()));
    // Said while it happens, once.
    sizes.push_back(cur.size());
    if (!warned_growth && VectorSetExploding(sizes)) {
      warned_growth = true;
      progress.Report(fmt::format("{}: note: the vector set grew from {} to {} in two epochs and may keep growing "
                                  "exponentially; Ctrl-C keeps the last complete epoch, and the point-based "
                                  "solvers (sarsop, hsvi2, perseus, pbvi) bound their work by a gap instead: "
                                  "--solver sarsop",
                                  opts.solver, sizes[sizes.size() - 3], cur.size()),
                      true);
    }
    st.converged = weak <= threshold;
    if (!horizon && st.converged) break;
    if (opts.exact.max_vectors > 0 && static_cast<int64_t>(cur.size()) > opts.exact.max_vectors) {
      st.converged = false;
      break;
    }
  }
  st.interrupted = StopControl::Interrupted();
  st.timed_out = !st.converged && !st.interrupted && stop.TimedOut();
  st.seconds = stop.Elapsed();
  progress.Report(fmt::format("{}: {} after {} epochs, {} vectors, residual {:.3e}, {:.2f} s, {} LPs",
                              opts.solver, st.converged ? "converged" : "stopped", epoch, cur.size(),
                              st.bellman_residual, st.seconds, ctx.lps.load()),
                  true);
  result.value_function = ToValueFunction(cur, have_prev ? &prev : nullptr, st.converged);
  return result;
}

}  // namespace ipomdpc::solve::exact
