#include "core/evaluate.hpp"

#include <Eigen/SparseCore>
#include <Eigen/UmfPackSupport>
#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <string>
#include <utility>

#include "core/visits.hpp"
#include "core/discounted_solve.hpp"
#include "core/worker_pool.hpp"

namespace ipomdpc::core {

namespace {

using ColSparse = Eigen::SparseMatrix<double, Eigen::ColMajor, int>;
using RowSparse = Eigen::SparseMatrix<double, Eigen::RowMajor, int>;
using Weighted = std::vector<std::pair<int, double>>;

struct System {
  RowSparse P;        ///< (n, s) -> (n', s') transition probabilities under the controller
  Eigen::VectorXd R;  ///< expected immediate reward per (n, s)
};

// Builds P and R for a controller given by actions[n] = [(a, p)] and succ[(n * A + a) * Z + z] =
// [(n', p)]. Entries are accumulated in a fixed order, so the result is deterministic.
System BuildSystem(const ir::Model& m, int num_nodes, const std::vector<Weighted>& actions,
                   const std::vector<Weighted>& succ) {
  const int A = m.num_actions(), Z = m.num_observations();
  const int S = m.num_states();
  const int64_t dim = static_cast<int64_t>(num_nodes) * S;
  std::vector<Eigen::Triplet<double, int>> trips;
  System sys;
  sys.R = Eigen::VectorXd::Zero(dim);
  for (int n = 0; n < num_nodes; ++n) {
    for (const auto& [a, pa] : actions[n]) {
      if (pa <= 0) continue;
      const auto& T = m.T[a];
      const auto& O = m.O[a];
      for (int s = 0; s < S; ++s) {
        const int row = n * S + s;
        sys.R[row] += pa * m.R(s, a);
        for (ir::SparseMatrix::InnerIterator t(T, s); t; ++t) {
          const int s2 = t.col();
          for (ir::SparseMatrix::InnerIterator o(O, s2); o; ++o) {
            const double w = pa * t.value() * o.value();
            if (w == 0) continue;
            const auto& next = succ[(static_cast<size_t>(n) * A + a) * Z + o.col()];
            for (const auto& [n2, pn] : next)
              if (pn > 0) trips.emplace_back(row, n2 * S + s2, w * pn);
          }
        }
      }
    }
  }
  sys.P.resize(dim, dim);
  sys.P.setFromTriplets(trips.begin(), trips.end());
  return sys;
}

diag::Expected<Evaluation> Solve(const ir::Model& m, const System& sys, int num_nodes, int start,
                                 const EvaluateOptions& opts) {
  const int S = m.num_states();
  const double gamma = m.discount;
  const int64_t dim = sys.R.size();
  Eigen::VectorXd x;
  std::optional<int> horizon = opts.horizon;
  if (!horizon && gamma >= 1.0) {
    if (m.horizon) {
      horizon = m.horizon;
    } else {
      return diag::Error("cannot evaluate a policy graph with discount 1 and no horizon");
    }
  }
  const StopControl* stop = opts.stop;
  auto stopped = [&](const char* where) {
    return diag::Error(std::string("policy evaluation stopped by ") +
                       StopControl::CauseOf(opts.stop) + " " + where);
  };
  double error_bound = 0;
  if (horizon) {
    x = Eigen::VectorXd::Zero(dim);
    for (int h = 0; h < *horizon; ++h) {
      if (stop && stop->ShouldStop())
        return stopped(("at step " + std::to_string(h) + " of " + std::to_string(*horizon)).c_str());
      x = sys.R + gamma * (sys.P * x);
    }
  } else if (opts.iterative) {
    x = sys.R;
    const double factor = gamma / (1.0 - gamma);
    double bound = -1;  // error bound of x (-1: no sweep yet)
    for (int64_t it = 0;; ++it) {
      const bool stop_now = stop && stop->ShouldStop();
      if (stop_now || it >= opts.max_iterations) {
        if (opts.bound_when_cut && bound >= 0) {
          error_bound = bound;
          break;
        }
        if (stop_now) return stopped(("after " + std::to_string(it) + " iterations").c_str());
        break;  // as before: the last iterate (10^7 sweeps by default)
      }
      Eigen::VectorXd y = sys.R + gamma * (sys.P * x);
      const double delta = (y - x).lpNorm<Eigen::Infinity>();
      x.swap(y);
      bound = factor * delta;
      if (bound <= opts.tolerance) break;
    }
  } else {
    ColSparse A(dim, dim);
    {
      ColSparse I(dim, dim);
      I.setIdentity();
      A = I - gamma * ColSparse(sys.P);
    }
    A.makeCompressed();
    Eigen::UmfPackLU<ColSparse> lu;
    lu.compute(A);
    if (lu.info() != Eigen::Success)
      return diag::Error("exact policy evaluation: the sparse LU failed (singular system)");
    x = lu.solve(sys.R);
    if (lu.info() != Eigen::Success || !x.allFinite())
      return diag::Error("exact policy evaluation: the sparse LU solve failed");
  }
  Evaluation ev;
  ev.error_bound = error_bound;
  if (!horizon) {
    ev.residual = (x - gamma * (sys.P * x) - sys.R).lpNorm<Eigen::Infinity>();
  } else {
    ev.residual = 0;
  }
  ev.V.resize(num_nodes, S);
  for (int n = 0; n < num_nodes; ++n)
    for (int s = 0; s < S; ++s) ev.V(n, s) = x[static_cast<int64_t>(n) * S + s];
  ev.value_at_start = num_nodes > 0 ? ev.V.row(start).dot(m.start) : 0.0;
  return ev;
}

// Whether Evaluate solves iteratively without forming the system (see evaluate.hpp): large
// systems, or under a deadline those over kDirectMaxDim unknowns, with no horizon and gamma < 1.
bool MatrixFree(const ir::Model& m, int64_t dim, const EvaluateOptions& opts) {
  if (opts.iterative || opts.horizon || m.discount >= 1.0) return false;
  const bool budgeted =
      opts.stop && (opts.stop->HasDeadline() || (opts.stop->HeedsInterrupt() && StopControl::Interrupted()));
  return dim > kDirectMaxDimUnbudgeted || (budgeted && dim > kDirectMaxDim);
}

// Largest row sum of the controller's transition (T's rows times O's, at least 1).
double TransitionMass(const ir::Model& m) {
  double mt = 1, mo = 1;
  for (int a = 0; a < m.num_actions(); ++a) {
    for (int s = 0; s < m.num_states(); ++s) {
      double t = 0, o = 0;
      for (ir::SparseMatrix::InnerIterator it(m.T[a], s); it; ++it) t += it.value();
      for (ir::SparseMatrix::InnerIterator it(m.O[a], s); it; ++it) o += it.value();
      mt = std::max(mt, t);
      mo = std::max(mo, o);
    }
  }
  return mt * mo;
}

// x = R + gamma P x for a graph's or controller's values (`apply`: x -> P x) by SolveDiscounted
// from `guess`, with their residuals in *ev. Cut by the limit: an error, or with
// opts.bound_when_cut the iterate so far and its error bound in *ev.
diag::Expected<Eigen::VectorXd> SolveValues(const ir::Model& m, const ApplyFn& apply, const Eigen::VectorXd& R,
                                            const Eigen::VectorXd& guess, const EvaluateOptions& opts,
                                            Evaluation* ev) {
  DiscountedSolveOptions so;
  so.tolerance = opts.tolerance;
  so.max_iterations = opts.max_iterations;
  so.stop = opts.stop;
  DiscountedSolution sol = SolveDiscounted(apply, TransitionMass(m), R, m.discount, guess, so);
  if (sol.stopped) {
    if (!opts.bound_when_cut)
      return diag::Error(std::string("policy evaluation stopped by ") +
                         StopControl::CauseOf(opts.stop) +
                         " before it converged");
    ev->error_bound = std::max(sol.bound, std::numeric_limits<double>::min());
  }
  ev->residual = sol.residual;
  ev->guess_residual = guess.size() > 0 ? sol.guess_residual : -1;
  return std::move(sol.x);
}

// The controller's value without its matrix: (P x)(n, s) = sum_a psi(n, a) sum_s' T_a(s, s')
// y_na(s'), y_na(s') = sum_z O_a(s', z) sum_n' eta(n, a, z, n') x(n', s'), node by node (one
// O pass and one T_a product per node and action, no storage), in parallel over nodes.
diag::Expected<Evaluation> SolveMatrixFree(const ir::Model& m, int num_nodes, int start,
                                           const std::vector<Weighted>& actions,
                                           const std::vector<Weighted>& succ, const EvaluateOptions& opts,
                                           const Eigen::VectorXd& guess = {}) {
  const int S = m.num_states(), A = m.num_actions(), Z = m.num_observations();
  const int64_t dim = static_cast<int64_t>(num_nodes) * S;
  Eigen::VectorXd R = Eigen::VectorXd::Zero(dim);
  for (int n = 0; n < num_nodes; ++n)
    for (const auto& [a, pa] : actions[n])
      if (pa > 0)
        for (int s = 0; s < S; ++s) R[static_cast<int64_t>(n) * S + s] += pa * m.R(s, a);
  const int threads = std::max(1, opts.threads);
  std::unique_ptr<WorkerPool> pool;
  if (threads > 1 && num_nodes > 1) pool = std::make_unique<WorkerPool>(threads);
  std::vector<std::vector<double>> scratch(threads, std::vector<double>(S));
  auto node_rows = [&](int n, const double* x, double* out, std::vector<double>& y) {
    double* row = out + static_cast<int64_t>(n) * S;
    std::fill(row, row + S, 0.0);
    for (const auto& [a, pa] : actions[n]) {
      if (pa <= 0) continue;
      const auto& T = m.T[a];
      const auto& O = m.O[a];
      const auto* oo = O.outerIndexPtr();
      const auto* oi = O.innerIndexPtr();
      const auto* ov = O.valuePtr();
      for (int s2 = 0; s2 < S; ++s2) {
        double w = 0;
        for (int k = oo[s2]; k < oo[s2 + 1]; ++k) {
          const auto& next = succ[(static_cast<size_t>(n) * A + a) * Z + oi[k]];
          double xs = 0;
          for (const auto& [n2, pn] : next) xs += pn * x[static_cast<int64_t>(n2) * S + s2];
          w += ov[k] * xs;
        }
        y[s2] = w;
      }
      const auto* to = T.outerIndexPtr();
      const auto* ti = T.innerIndexPtr();
      const auto* tv = T.valuePtr();
      for (int s = 0; s < S; ++s) {
        double acc = 0;
        for (int j = to[s]; j < to[s + 1]; ++j) acc += tv[j] * y[ti[j]];
        row[s] += pa * acc;
      }
    }
  };
  ApplyFn apply = [&](const Eigen::VectorXd& x, Eigen::VectorXd* out) {
    out->resize(dim);
    if (!pool) {
      for (int n = 0; n < num_nodes; ++n) node_rows(n, x.data(), out->data(), scratch[0]);
      return;
    }
    pool->Run(num_nodes, [&](int n, int worker) { node_rows(n, x.data(), out->data(), scratch[worker]); });
  };
  Evaluation ev;
  auto x = SolveValues(m, apply, R, guess, opts, &ev);
  if (!x) return x.take_error();
  ev.V.resize(num_nodes, S);
  for (int n = 0; n < num_nodes; ++n)
    for (int s = 0; s < S; ++s) ev.V(n, s) = (*x)[static_cast<int64_t>(n) * S + s];
  ev.value_at_start = num_nodes > 0 ? ev.V.row(start).dot(m.start) : 0.0;
  return ev;
}

// The stacked value vectors of a graph that carries them (the solver's), as a starting point.
Eigen::VectorXd ValuesOf(const PolicyGraph& g, int S) {
  if (g.values.size() != static_cast<size_t>(g.num_nodes())) return {};
  Eigen::VectorXd x(static_cast<int64_t>(g.num_nodes()) * S);
  for (int n = 0; n < g.num_nodes(); ++n) {
    if (g.values[n].size() != S) return {};
    x.segment(static_cast<int64_t>(n) * S, S) = g.values[n];
  }
  return x;
}

// The graph's values at its visited pairs only (visits.hpp): the same linear system restricted to
// the pairs reached from b0, which is closed under the graph's transitions, solved iteratively
// without forming it (from the graph's own values when it has them: a point-based solver's plans
// are their own fixed point, so the first residual already certifies them). Unvisited pairs keep
// the graph's values (or 0): Evaluation::visited_pairs says how many were evaluated.
diag::Expected<Evaluation> SolveVisited(const ir::Model& m, const PolicyGraph& g, const Visits& v,
                                        const EvaluateOptions& opts) {
  const int S = m.num_states();
  const int64_t n_pairs = static_cast<int64_t>(v.pairs.size());
  Eigen::VectorXd R(n_pairs), guess;
  for (int64_t i = 0; i < n_pairs; ++i) R[i] = m.R(v.pairs[i].second, g.action[v.pairs[i].first]);
  // The graph's own values at the pairs, read in place (no stacked copy of nodes x states).
  const bool has_values = g.values.size() == static_cast<size_t>(g.num_nodes()) &&
                          std::all_of(g.values.begin(), g.values.end(),
                                      [S](const Eigen::VectorXd& x) { return x.size() == S; });
  if (has_values) {
    guess.resize(n_pairs);
    for (int64_t i = 0; i < n_pairs; ++i) guess[i] = g.values[v.pairs[i].first][v.pairs[i].second];
  }
  const int threads = std::max(1, opts.threads);
  std::unique_ptr<WorkerPool> pool;
  if (threads > 1) pool = std::make_unique<WorkerPool>(threads);
  auto rows = [&](const double* x, double* out, int64_t begin, int64_t end) {
    for (int64_t i = begin; i < end; ++i) {
      const auto [n, s] = v.pairs[i];
      const int a = g.action[n];
      const auto& T = m.T[a];
      const auto& O = m.O[a];
      double acc = 0;
      for (int j = T.outerIndexPtr()[s]; j < T.outerIndexPtr()[s + 1]; ++j) {
        const double t = T.valuePtr()[j];
        if (!(t > 0)) continue;
        const int s2 = T.innerIndexPtr()[j];
        double w = 0;
        for (int k = O.outerIndexPtr()[s2]; k < O.outerIndexPtr()[s2 + 1]; ++k) {
          const double o = O.valuePtr()[k];
          if (!(o > 0)) continue;
          const int n2 = g.Next(n, O.innerIndexPtr()[k]);
          w += o * x[v.index[static_cast<size_t>(n2) * S + s2]];
        }
        acc += t * w;
      }
      out[i] = acc;
    }
  };
  constexpr int64_t kChunk = 4096;
  const int tasks = static_cast<int>((n_pairs + kChunk - 1) / kChunk);
  ApplyFn apply = [&](const Eigen::VectorXd& x, Eigen::VectorXd* out) {
    out->resize(n_pairs);
    if (!pool || tasks < 2) {
      rows(x.data(), out->data(), 0, n_pairs);
      return;
    }
    pool->Run(tasks, [&](int task, int) {
      rows(x.data(), out->data(), task * kChunk, std::min(n_pairs, (task + 1) * kChunk));
    });
  };
  Evaluation ev;
  auto x = SolveValues(m, apply, R, guess, opts, &ev);
  if (!x) return x.take_error();
  ev.visited_pairs = n_pairs;
  ev.V = Eigen::MatrixXd::Zero(g.num_nodes(), S);
  if (has_values)
    for (int n = 0; n < g.num_nodes(); ++n) ev.V.row(n) = g.values[n].transpose();
  for (int64_t i = 0; i < n_pairs; ++i) ev.V(v.pairs[i].first, v.pairs[i].second) = (*x)[i];
  ev.value_at_start = ev.V.row(g.start).dot(m.start);
  return ev;
}

std::optional<diag::Diagnostic> CheckGraph(const ir::Model& m, const PolicyGraph& g) {
  const int n = g.num_nodes();
  if (n == 0) return diag::Error("policy graph has no nodes");
  if (g.num_observations != m.num_observations())
    return diag::Error("policy graph has " + std::to_string(g.num_observations) +
                       " observations, the model " + std::to_string(m.num_observations()));
  if (g.next.size() != static_cast<size_t>(n) * g.num_observations)
    return diag::Error("policy graph successor table has the wrong size");
  if (g.start < 0 || g.start >= n) return diag::Error("policy graph start node out of range");
  for (int i = 0; i < n; ++i) {
    if (g.action[i] < 0 || g.action[i] >= m.num_actions())
      return diag::Error("policy graph node " + std::to_string(i) + " has action " +
                         std::to_string(g.action[i]) + " out of range");
    for (int z = 0; z < g.num_observations; ++z) {
      int nx = g.Next(i, z);
      if (nx < 0 || nx >= n)
        return diag::Error("policy graph node " + std::to_string(i) + " observation " + std::to_string(z) +
                           " has successor " + std::to_string(nx) + " out of range");
    }
  }
  return std::nullopt;
}

}  // namespace

diag::Expected<Evaluation> Evaluate(const ir::Model& m, const PolicyGraph& g, const EvaluateOptions& opts) {
  if (auto err = CheckGraph(m, g)) return *err;
  const int N = g.num_nodes(), A = m.num_actions(), Z = m.num_observations();
  const int64_t dim = static_cast<int64_t>(N) * m.num_states();
  const bool matrix_free = MatrixFree(m, dim, opts);
  if (matrix_free) {
    // Large: only the pairs visited from b0 when they are fewer (a nearly observable model's).
    if (opts.visits && !opts.visits->index.empty() &&
        static_cast<int64_t>(opts.visits->pairs.size()) <= dim / 2)
      return SolveVisited(m, g, *opts.visits, opts);
    Visits v = opts.visits ? Visits{} : VisitedPairs(m, g, dim / 2);
    if (!v.index.empty()) return SolveVisited(m, g, v, opts);
  }
  // The graph as a controller (nodes x actions x observations lists: built only here, as they
  // are large on a model with many observations: about 1.6 GB for 600 nodes, 3 actions and
  // 25,600 observations).
  std::vector<Weighted> actions(N), succ(static_cast<size_t>(N) * A * Z);
  for (int n = 0; n < N; ++n) {
    actions[n] = {{g.action[n], 1.0}};
    for (int z = 0; z < Z; ++z)
      succ[(static_cast<size_t>(n) * A + g.action[n]) * Z + z] = {{g.Next(n, z), 1.0}};
  }
  if (matrix_free) return SolveMatrixFree(m, N, g.start, actions, succ, opts, ValuesOf(g, m.num_states()));
  auto sys = BuildSystem(m, N, actions, succ);
  return Solve(m, sys, g.num_nodes(), g.start, opts);
}

diag::Expected<Evaluation> Evaluate(const ir::Model& m, const StochasticController& c,
                                    const EvaluateOptions& opts) {
  const int N = c.num_nodes, A = c.num_actions, Z = c.num_observations;
  if (N <= 0) return diag::Error("controller has no nodes");
  if (A != m.num_actions() || Z != m.num_observations() || c.psi.size() != static_cast<size_t>(N) * A ||
      c.eta.size() != static_cast<size_t>(N) * A * Z * N || c.start < 0 || c.start >= N)
    return diag::Error("stochastic controller does not match the model's sizes");
  std::vector<Weighted> actions(N), succ(static_cast<size_t>(N) * A * Z);
  for (int n = 0; n < N; ++n)
    for (int a = 0; a < A; ++a) {
      if (c.Psi(n, a) <= 0) continue;
      actions[n].emplace_back(a, c.Psi(n, a));
      for (int z = 0; z < Z; ++z)
        for (int n2 = 0; n2 < N; ++n2)
          if (c.Eta(n, a, z, n2) > 0)
            succ[(static_cast<size_t>(n) * A + a) * Z + z].emplace_back(n2, c.Eta(n, a, z, n2));
    }
  if (MatrixFree(m, static_cast<int64_t>(N) * m.num_states(), opts))
    return SolveMatrixFree(m, N, c.start, actions, succ, opts);
  auto sys = BuildSystem(m, N, actions, succ);
  return Solve(m, sys, N, c.start, opts);
}

diag::Expected<double> ValueLost(const ir::Model& m, const PolicyGraph& before, const PolicyGraph& after,
                                 const EvaluateOptions& opts) {
  auto b = Evaluate(m, before, opts);
  if (!b) return b.take_error();
  auto a = Evaluate(m, after, opts);
  if (!a) return a.take_error();
  return b->value_at_start - a->value_at_start;
}

}  // namespace ipomdpc::core
