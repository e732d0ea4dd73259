#include "policy/evaluate.hpp"

#include <Eigen/SparseCore>
#include <Eigen/UmfPackSupport>
#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <utility>

#include "solve/discounted_solve.hpp"

namespace ipomdpc::policy {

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
  const solve::StopControl* stop = opts.stop;
  auto stopped = [&](const char* where) {
    return diag::Error(std::string("policy evaluation stopped by ") +
                       (solve::StopControl::Interrupted() ? "an interrupt" : "the time limit") + " " + where);
  };
  const bool budgeted = stop && (stop->HasDeadline() || solve::StopControl::Interrupted());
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
  } else if (dim > kDirectMaxDimUnbudgeted || (budgeted && dim > kDirectMaxDim)) {
    // The LU's dense fill-in costs seconds from a few thousand unknowns on, and it can be neither
    // bounded nor interrupted; the iterative solve is certified to the same tolerance.
    solve::DiscountedSolveOptions so;
    so.tolerance = opts.tolerance;
    so.max_iterations = opts.max_iterations;
    so.stop = stop;
    solve::DiscountedSolution it = solve::SolveDiscounted(sys.P, sys.R, gamma, {}, so);
    if (it.stopped) {
      if (!opts.bound_when_cut) return stopped("before it converged");
      error_bound = std::max(it.bound, std::numeric_limits<double>::min());
    }
    x = std::move(it.x);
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
  std::vector<Weighted> actions(N), succ(static_cast<size_t>(N) * A * Z);
  for (int n = 0; n < N; ++n) {
    actions[n] = {{g.action[n], 1.0}};
    for (int z = 0; z < Z; ++z)
      succ[(static_cast<size_t>(n) * A + g.action[n]) * Z + z] = {{g.Next(n, z), 1.0}};
  }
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

}  // namespace ipomdpc::policy
