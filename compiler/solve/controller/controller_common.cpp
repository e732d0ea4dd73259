#include "solve/controller/controller_common.hpp"

#include <deque>
#include <limits>

#include "core/belief_update.hpp"

namespace ipomdpc::solve::controller {

std::vector<Eigen::MatrixXd> SuccessorValues(const ir::Model& m, const Eigen::MatrixXd& V) {
  const int S = m.num_states(), A = m.num_actions(), Z = m.num_observations();
  const int N = static_cast<int>(V.rows());
  std::vector<Eigen::MatrixXd> G(static_cast<size_t>(A) * Z, Eigen::MatrixXd::Zero(S, N));
  for (int a = 0; a < A; ++a)
    for (int s = 0; s < S; ++s)
      for (ir::SparseMatrix::InnerIterator t(m.T[a], s); t; ++t)
        for (ir::SparseMatrix::InnerIterator o(m.O[a], t.col()); o; ++o)
          G[static_cast<size_t>(a) * Z + o.col()].row(s) +=
              (t.value() * o.value()) * V.col(t.col()).transpose();
  return G;
}

Backup BackupAt(const ir::Model& m, const std::vector<Eigen::MatrixXd>& G, const Eigen::VectorXd& b) {
  const int A = m.num_actions(), Z = m.num_observations();
  Backup best;
  best.value = -std::numeric_limits<double>::infinity();
  for (int a = 0; a < A; ++a) {
    double v = m.R.col(a).dot(b);
    std::vector<int> next(Z, 0);
    for (int z = 0; z < Z; ++z) {
      Eigen::VectorXd w = G[static_cast<size_t>(a) * Z + z].transpose() * b;
      Eigen::Index k = 0;
      v += m.discount * w.maxCoeff(&k);
      next[z] = static_cast<int>(k);
    }
    if (v > best.value) {
      best.value = v;
      best.action = a;
      best.next = std::move(next);
    }
  }
  return best;
}

core::PolicyGraph Determinize(const core::StochasticController& c) {
  core::PolicyGraph g;
  g.num_observations = c.num_observations;
  g.start = c.start;
  for (int n = 0; n < c.num_nodes; ++n) {
    int a = 0;
    for (int k = 1; k < c.num_actions; ++k)
      if (c.Psi(n, k) > c.Psi(n, a)) a = k;
    g.action.push_back(a);
    for (int z = 0; z < c.num_observations; ++z) {
      int best = 0;
      for (int n2 = 1; n2 < c.num_nodes; ++n2)
        if (c.Eta(n, a, z, n2) > c.Eta(n, a, z, best)) best = n2;
      g.next.push_back(best);
    }
  }
  return g;
}

int BestNodeAt(const Eigen::MatrixXd& V, const Eigen::VectorXd& b) {
  Eigen::VectorXd v = V * b;
  int best = 0;
  for (int i = 1; i < v.size(); ++i)
    if (v[i] > v[best]) best = i;
  return best;
}

void SetValues(core::PolicyGraph& g, const Eigen::MatrixXd& V) {
  g.values.clear();
  for (int n = 0; n < g.num_nodes(); ++n) g.values.push_back(V.row(n).transpose());
}

namespace {

// The belief at which each node is first reached from b0 (breadth-first); empty when unreached.
std::vector<Eigen::VectorXd> FirstBeliefs(const ir::Model& m, const core::PolicyGraph& g) {
  std::vector<Eigen::VectorXd> bel(g.num_nodes());
  std::deque<int> q;
  bel[g.start] = m.start;
  q.push_back(g.start);
  while (!q.empty()) {
    int n = q.front();
    q.pop_front();
    Eigen::VectorXd pred = core::Predict(m, bel[n], g.action[n]);
    for (int z = 0; z < g.num_observations; ++z) {
      int nx = g.Next(n, z);
      if (bel[nx].size() != 0) continue;
      Eigen::VectorXd nb;
      if (core::Update(m, pred, g.action[n], z, &nb) > 0) {
        bel[nx] = nb;
        q.push_back(nx);
      }
    }
  }
  return bel;
}

}  // namespace

core::PolicyGraph Polish(const ir::Model& m, core::PolicyGraph g, const StopControl& stop,
                         const PolishSchedule& schedule) {
  const core::EvaluateOptions eval = EvaluateUnder(stop);
  auto ev = core::Evaluate(m, g, eval);
  if (!ev || ev->error_bound > 0) return g;
  g.start = BestNodeAt(ev->V, m.start);
  double value = ev->V.row(g.start).dot(m.start);
  const double tol = 1e-10 * std::max(1.0, std::abs(value));
  for (int round = 0; round < schedule.rounds && !stop.ShouldStop(); ++round) {
    bool improved = false;
    auto bel = FirstBeliefs(m, g);
    auto G = SuccessorValues(m, ev->V);
    for (int n = 0; n < g.num_nodes() && !stop.ShouldStop(); ++n) {
      if (bel[n].size() == 0) continue;
      Backup bk = BackupAt(m, G, bel[n]);
      if (bk.value <= ev->V.row(n).dot(bel[n]) + tol) continue;
      core::PolicyGraph trial = g;
      trial.action[n] = bk.action;
      for (int z = 0; z < g.num_observations; ++z)
        trial.next[static_cast<size_t>(n) * g.num_observations + z] = bk.next[z];
      auto tev = core::Evaluate(m, trial, eval);
      if (!tev || tev->error_bound > 0) continue;
      trial.start = BestNodeAt(tev->V, m.start);
      double tv = tev->V.row(trial.start).dot(m.start);
      if (tv > value + tol) {
        g = std::move(trial);
        ev = std::move(tev);
        value = tv;
        improved = true;
      }
    }
    if (!improved) break;
  }
  SetValues(g, ev->V);
  return g;
}

namespace {

// Beliefs reached from b0 following g, breadth-first over (node, belief) pairs, at most `cap`.
std::vector<Eigen::VectorXd> ReachedBeliefs(const ir::Model& m, const core::PolicyGraph& g, size_t cap) {
  std::vector<Eigen::VectorXd> out{m.start};
  std::deque<std::pair<int, size_t>> q{{g.start, 0}};
  while (!q.empty() && out.size() < cap) {
    auto [n, bi] = q.front();
    q.pop_front();
    const int a = g.action[n];
    Eigen::VectorXd pred = core::Predict(m, out[bi], a);
    for (int z = 0; z < g.num_observations && out.size() < cap; ++z) {
      Eigen::VectorXd nb;
      if (core::Update(m, pred, a, z, &nb) > 0) {
        out.push_back(nb);
        q.emplace_back(g.Next(n, z), out.size() - 1);
      }
    }
  }
  return out;
}

}  // namespace

core::PolicyGraph Grow(const ir::Model& m, core::PolicyGraph g, int max_nodes, const StopControl& stop,
                       const PolishSchedule& schedule) {
  const core::EvaluateOptions eval = EvaluateUnder(stop);
  auto ev = core::Evaluate(m, g, eval);
  if (!ev || ev->error_bound > 0) return g;
  double value = ev->V.row(g.start).dot(m.start);
  while (g.num_nodes() < max_nodes && !stop.ShouldStop()) {
    const double tol = 1e-10 * std::max(1.0, std::abs(value));
    auto G = SuccessorValues(m, ev->V);
    auto beliefs = ReachedBeliefs(m, g, static_cast<size_t>(schedule.grow_beliefs));
    // Candidates by gain, best first (ties: belief order), distinct (action, successors).
    std::vector<std::pair<double, Backup>> cands;
    for (const auto& b : beliefs) {
      if (stop.ShouldStop()) break;  // each backup costs A Z S N (search_and_safety: 128 took 1 s)
      Backup bk = BackupAt(m, G, b);
      const double gain = bk.value - (ev->V * b).maxCoeff();
      if (gain > tol) cands.emplace_back(gain, std::move(bk));
    }
    std::stable_sort(cands.begin(), cands.end(),
                     [](const auto& x, const auto& y) { return x.first > y.first; });
    bool grown = false;
    for (size_t k = 0; k < cands.size() && k < static_cast<size_t>(schedule.grow_candidates) && !grown && !stop.ShouldStop();
         ++k) {
      core::PolicyGraph trial = g;
      trial.action.push_back(cands[k].second.action);
      for (int z = 0; z < g.num_observations; ++z) trial.next.push_back(cands[k].second.next[z]);
      trial = Polish(m, trial, stop, schedule);
      auto tev = core::Evaluate(m, trial, eval);
      if (!tev || tev->error_bound > 0) continue;
      const double tv = tev->V.row(trial.start).dot(m.start);
      if (tv > value + tol) {
        g = std::move(trial);
        ev = std::move(tev);
        value = tv;
        grown = true;
      }
    }
    if (!grown) break;
  }
  SetValues(g, ev->V);
  return g;
}

ValueFunction ToValueFunction(const core::PolicyGraph& g, const Eigen::MatrixXd& V) {
  ValueFunction vf;
  vf.closed = true;
  for (int n = 0; n < g.num_nodes(); ++n) {
    AlphaVector av;
    av.values = V.row(n).transpose();
    av.action = g.action[n];
    for (int z = 0; z < g.num_observations; ++z) av.successor.push_back(g.Next(n, z));
    vf.vectors.push_back(std::move(av));
  }
  return vf;
}

}  // namespace ipomdpc::solve::controller
