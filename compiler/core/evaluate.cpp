#include "core/evaluate.hpp"

#include <Eigen/SparseCore>
#include <Eigen/IterativeLinearSolvers>
#include <Eigen/UmfPackSupport>
#include <algorithm>
#include <limits>
#include <cmath>
#include <string>
#include <utility>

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

// Residual of x in (I - gamma P) x = R, as a bound on the max-norm error of x: P is
// (sub)stochastic, so ||(I - gamma P)^-1||_inf <= 1 / (1 - gamma) and
//   ||x* - x||_inf <= ||R + gamma P x - x||_inf / (1 - gamma).
double ResidualBound(const System& sys, double gamma, const Eigen::VectorXd& x) {
  return (sys.R + gamma * (sys.P * x) - x).lpNorm<Eigen::Infinity>() / (1.0 - gamma);
}

// The iterative solve of a large system (no horizon, gamma < 1): BiCGSTAB on I - gamma P in
// chunks of kKrylovChunk iterations, each chunk certified by the residual bound above, with value
// iteration (a contraction, always converging) taking over when the Krylov method stalls or
// breaks down. The first chunk always runs, so a cut evaluation has a bound; after it the stop is
// polled between chunks. Cost per chunk: O(kKrylovChunk nnz(P)), like building P once.
struct IterativeOutcome {
  Eigen::VectorXd x;
  double bound = 0;       ///< certified max-norm error of x
  bool converged = false; ///< bound <= tolerance
  bool stopped = false;   ///< cut by the stop (or max_iterations)
};

IterativeOutcome SolveIteratively(const System& sys, double gamma, const EvaluateOptions& opts) {
  constexpr int kKrylovChunk = 20;
  const StopControl* stop = opts.stop;
  IterativeOutcome out;
  out.x = sys.R;
  out.bound = ResidualBound(sys, gamma, out.x);
  // What rounding leaves of the residual (a few ulps of the largest values, amplified by
  // 1 / (1 - gamma)): a tolerance below it is met at the floor.
  const double floor =
      64 * Eigen::NumTraits<double>::epsilon() * sys.R.lpNorm<Eigen::Infinity>() / ((1.0 - gamma) * (1.0 - gamma));
  const double tolerance = std::max(opts.tolerance, floor);
  if (out.bound <= tolerance) {
    out.converged = true;
    return out;
  }
  const int64_t dim = sys.R.size();
  RowSparse A(dim, dim);
  {
    RowSparse I(dim, dim);
    I.setIdentity();
    A = I - gamma * sys.P;
  }
  A.makeCompressed();
  Eigen::BiCGSTAB<RowSparse> krylov;
  krylov.compute(A);
  krylov.setTolerance(Eigen::NumTraits<double>::epsilon());
  krylov.setMaxIterations(kKrylovChunk);
  bool use_krylov = true;
  int stalls = 0;
  int64_t work = 0;  // iterations (Krylov) or sweeps (value iteration) so far
  for (int64_t chunk = 0;; ++chunk) {
    if (chunk > 0 && ((stop && stop->ShouldStop()) || work >= opts.max_iterations)) {
      out.stopped = true;
      return out;
    }
    Eigen::VectorXd y;
    if (use_krylov) {
      y = krylov.solveWithGuess(sys.R, out.x);
      work += std::max<int64_t>(1, krylov.iterations());
      if (krylov.info() == Eigen::NumericalIssue || !y.allFinite()) {
        use_krylov = false;
        continue;
      }
    } else {
      y = out.x;
      const int64_t sweeps = std::min<int64_t>(kKrylovChunk, std::max<int64_t>(1, opts.max_iterations - work));
      for (int64_t k = 0; k < sweeps; ++k) y = sys.R + gamma * (sys.P * y);
      work += sweeps;
    }
    const double bound = ResidualBound(sys, gamma, y);
    // A Krylov chunk that does not halve the residual has stalled; value iteration (rate
    // gamma per sweep) only when the residual does not go down at all.
    if (bound >= out.bound || (use_krylov && bound > 0.5 * out.bound)) ++stalls;
    if (bound < out.bound) {
      out.x.swap(y);
      out.bound = bound;
    }
    if (out.bound <= tolerance) {
      out.converged = true;
      return out;
    }
    if (use_krylov && stalls >= 3) {  // breakdown or rounding: value iteration takes over
      use_krylov = false;
      stalls = 0;
    } else if (!use_krylov && stalls >= 8) {
      // Value iteration no longer lowers the residual: this is the floor of double rounding.
      out.converged = true;
      return out;
    }
  }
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
                       (StopControl::Interrupted() ? "an interrupt" : "the time limit") + " " + where);
  };
  const bool budgeted = stop && (stop->HasDeadline() || StopControl::Interrupted());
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
    IterativeOutcome it = SolveIteratively(sys, gamma, opts);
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

}  // namespace ipomdpc::core
