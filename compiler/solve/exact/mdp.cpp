#include "solve/exact/mdp.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>


namespace ipomdpc::solve::exact {

namespace {

// state_of[a][z]: the one next state observation z names after action a, or -1 (z cannot occur).
// Empty when the model is not fully observable; `why` says where.
std::vector<std::vector<int>> ObservedStates(const ir::Model& m, std::string* why) {
  const int A = m.num_actions(), Z = m.num_observations();
  std::vector<std::vector<int>> state_of(static_cast<size_t>(A), std::vector<int>(static_cast<size_t>(Z), -1));
  for (int a = 0; a < A; ++a) {
    const ir::SparseMatrix& o = m.O[static_cast<size_t>(a)];
    for (int s = 0; s < o.outerSize(); ++s) {
      for (ir::SparseMatrix::InnerIterator it(o, s); it; ++it) {
        if (!(it.value() > 0)) continue;
        int& owner = state_of[static_cast<size_t>(a)][static_cast<size_t>(it.col())];
        if (owner >= 0 && owner != s) {
          if (why)
            *why = fmt::format("after action '{}', observation '{}' can come from state '{}' and from '{}'",
                               m.actions[static_cast<size_t>(a)], m.observations[static_cast<size_t>(it.col())],
                               m.states[static_cast<size_t>(owner)], m.states[static_cast<size_t>(s)]);
          return {};
        }
        owner = s;
      }
    }
  }
  return state_of;
}

}  // namespace

std::optional<std::string> NotFullyObservable(const ir::Model& m) {
  std::string why;
  if (ObservedStates(m, &why).empty()) return why;
  return std::nullopt;
}

diag::Expected<SolveResult> SolveFullyObservable(const ir::Model& m, const SolverOptions& opts,
                                                 const StopControl& stop) {
  if (opts.horizon || m.horizon)
    return diag::Error("--solver mdp solves the infinite-horizon discounted problem; for a finite horizon use "
                       "an exact POMDP solver (--solver incprune)");
  if (!(m.discount < 1.0))
    return diag::Error("model '" + m.name + "' is undiscounted (discount 1): --solver mdp needs a discount below 1");
  if (opts.exact.epsilon <= 0.0) return diag::Error("--epsilon must be > 0");
  std::string why;
  const std::vector<std::vector<int>> state_of = ObservedStates(m, &why);
  if (state_of.empty())
    return diag::Error("--solver mdp needs a fully observable model (every observation naming one state), and '" +
                       m.name + "' is not: " + why);

  const int S = m.num_states(), A = m.num_actions(), Z = m.num_observations();
  const double gamma = m.discount;
  const double threshold = opts.exact.epsilon * (1.0 - gamma) / (2.0 * gamma);
  Progress progress(opts.progress);
  SolveResult result;
  SolveStats& st = result.stats;
  st.solver = opts.solver;
  st.bellman_residual = std::numeric_limits<double>::infinity();

  // Value iteration from V = 0: V <- max_a (R_a + gamma T_a V).
  Eigen::VectorXd v = Eigen::VectorXd::Zero(S);
  std::vector<Eigen::VectorXd> q(static_cast<size_t>(A));
  auto sweep = [&](const Eigen::VectorXd& from) {
    for (int a = 0; a < A; ++a) q[static_cast<size_t>(a)] = m.R.col(a) + gamma * (m.T[static_cast<size_t>(a)] * from);
  };
  while (!stop.ShouldStop()) {
    sweep(v);
    Eigen::VectorXd next = q[0];
    for (int a = 1; a < A; ++a) next = next.cwiseMax(q[static_cast<size_t>(a)]);
    st.bellman_residual = (next - v).cwiseAbs().maxCoeff();
    v = std::move(next);
    ++st.iterations;
    progress.Report(fmt::format("mdp: sweep {}, residual {:.3e}, {:.2f} s", st.iterations, st.bellman_residual,
                                stop.Elapsed()));
    if (st.bellman_residual <= threshold) {
      st.converged = true;
      break;
    }
  }
  sweep(v);  // the action values of the last V (when stopped before the first sweep: of V = 0)

  // The vectors: Q(., a) for each action, its successor after z the vector of the action best at
  // the state z names (ties: the lowest action index).
  std::vector<int> best(static_cast<size_t>(S), 0);
  for (int s = 0; s < S; ++s)
    for (int a = 1; a < A; ++a)
      if (q[static_cast<size_t>(a)](s) > q[static_cast<size_t>(best[static_cast<size_t>(s)])](s))
        best[static_cast<size_t>(s)] = a;
  ValueFunction& vf = result.value_function;
  for (int a = 0; a < A; ++a) {
    AlphaVector alpha;
    alpha.values = q[static_cast<size_t>(a)];
    alpha.action = a;
    alpha.successor.assign(static_cast<size_t>(Z), -1);
    for (int z = 0; z < Z; ++z) {
      const int s = state_of[static_cast<size_t>(a)][static_cast<size_t>(z)];
      if (s >= 0) alpha.successor[static_cast<size_t>(z)] = best[static_cast<size_t>(s)];
    }
    vf.vectors.push_back(std::move(alpha));
  }
  vf.closed = true;
  st.peak_vectors = A;
  st.interrupted = StopControl::Interrupted();
  st.timed_out = !st.converged && !st.interrupted && stop.TimedOut();
  st.seconds = stop.Elapsed();
  progress.Report(fmt::format("mdp: {} after {} sweeps, residual {:.3e}, {:.2f} s",
                              st.converged ? "converged" : "stopped", st.iterations, st.bellman_residual, st.seconds),
                  true);
  return result;
}

}  // namespace ipomdpc::solve::exact
