#include "solve/controller/bpi.hpp"

#include <algorithm>
#include <cmath>
#include <deque>
#include <optional>
#include <set>
#include <string>

#include "core/belief_update.hpp"
#include "solve/controller/controller_common.hpp"
#include "solve/controller/lp.hpp"
#include "solve/solver.hpp"

namespace ipomdpc::solve::controller {

namespace {

using core::StochasticController;

// Adds a deterministic node (action a, successors next) to c.
void AddNode(StochasticController& c, int a, const std::vector<int>& next) {
  const int oldN = c.num_nodes, A = c.num_actions, Z = c.num_observations;
  StochasticController d = c;
  d.num_nodes = oldN + 1;
  d.psi.assign(static_cast<size_t>(d.num_nodes) * A, 0.0);
  d.eta.assign(static_cast<size_t>(d.num_nodes) * A * Z * d.num_nodes, 0.0);
  for (int n = 0; n < oldN; ++n)
    for (int k = 0; k < A; ++k) {
      d.Psi(n, k) = c.Psi(n, k);
      for (int z = 0; z < Z; ++z)
        for (int n2 = 0; n2 < oldN; ++n2) d.Eta(n, k, z, n2) = c.Eta(n, k, z, n2);
    }
  d.Psi(oldN, a) = 1.0;
  for (int k = 0; k < A; ++k)
    for (int z = 0; z < Z; ++z) d.Eta(oldN, k, z, next[z]) = 1.0;  // only k == a matters
  c = std::move(d);
}

// The node-improvement LP for node n:
//   max eps  s.t.  V(n,s) + eps <= sum_a [c_a R(s,a) + gamma sum_z sum_n' c_azn' G_az(s,n')]  for all s
//                  sum_a c_a = 1,  sum_n' c_azn' = c_a,  c >= 0.
// Columns: eps, c_a (A), c_azn' (A Z N). Rows: S Bellman rows, 1, A Z.
struct NodeLp {
  double eps = 0;
  std::vector<double> psi;  // A
  std::vector<double> eta;  // (a Z + z) N + n'  (conditional on a)
  Eigen::VectorXd tangent;  // normalized duals of the Bellman rows
  bool ok = false;
};

NodeLp ImproveNode(const ir::Model& m, const Eigen::MatrixXd& V, const std::vector<Eigen::MatrixXd>& G, int n,
                   const StopControl& stop) {
  const int S = m.num_states(), A = m.num_actions(), Z = m.num_observations();
  const int N = static_cast<int>(V.rows());
  Lp lp;
  lp.rows = S + 1 + A * Z;
  lp.cols = 1 + A + A * Z * N;
  lp.obj.assign(lp.cols, 0.0);
  lp.obj[0] = 1.0;
  lp.col_lo.assign(lp.cols, 0.0);
  lp.col_hi.assign(lp.cols, kInf);
  lp.col_lo[0] = -kInf;
  for (int s = 0; s < S; ++s) {
    lp.row_lo.push_back(-kInf);
    lp.row_hi.push_back(-V(n, s));
  }
  lp.row_lo.push_back(1.0);
  lp.row_hi.push_back(1.0);
  for (int k = 0; k < A * Z; ++k) {
    lp.row_lo.push_back(0.0);
    lp.row_hi.push_back(0.0);
  }
  // eps: +1 in every Bellman row.
  for (int s = 0; s < S; ++s) lp.Add(s, 1.0);
  lp.EndColumn();
  // c_a: -R(s,a) in Bellman rows, 1 in the sum row, -1 in each (a,z) row.
  for (int a = 0; a < A; ++a) {
    for (int s = 0; s < S; ++s)
      if (m.R(s, a) != 0) lp.Add(s, -m.R(s, a));
    lp.Add(S, 1.0);
    for (int z = 0; z < Z; ++z) lp.Add(S + 1 + a * Z + z, -1.0);
    lp.EndColumn();
  }
  // c_azn': -gamma G_az(s, n') in Bellman rows, 1 in row (a,z).
  for (int a = 0; a < A; ++a)
    for (int z = 0; z < Z; ++z) {
      const auto& Gaz = G[static_cast<size_t>(a) * Z + z];
      for (int n2 = 0; n2 < N; ++n2) {
        for (int s = 0; s < S; ++s)
          if (Gaz(s, n2) != 0) lp.Add(s, -m.discount * Gaz(s, n2));
        lp.Add(S + 1 + a * Z + z, 1.0);
        lp.EndColumn();
      }
    }
  LpSolution sol = SolveLp(lp, &stop);
  NodeLp out;
  if (!sol.optimal) return out;
  out.ok = true;
  out.eps = sol.x[0];
  out.psi.assign(sol.x.begin() + 1, sol.x.begin() + 1 + A);
  out.eta.assign(static_cast<size_t>(A) * Z * N, 0.0);
  for (int a = 0; a < A; ++a) {
    const double ca = out.psi[a];
    for (int z = 0; z < Z; ++z) {
      double sum = 0;
      for (int n2 = 0; n2 < N; ++n2) sum += std::max(0.0, sol.x[1 + A + (a * Z + z) * N + n2]);
      for (int n2 = 0; n2 < N; ++n2) {
        double v = std::max(0.0, sol.x[1 + A + (a * Z + z) * N + n2]);
        out.eta[(static_cast<size_t>(a) * Z + z) * N + n2] =
            ca > 1e-12 && sum > 0 ? v / sum : (n2 == n ? 1.0 : 0.0);
      }
    }
  }
  double psum = 0;
  for (double& p : out.psi) psum += (p = std::max(0.0, p));
  for (double& p : out.psi) p /= psum;
  out.tangent = Eigen::VectorXd(S);
  for (int s = 0; s < S; ++s) out.tangent[s] = std::abs(sol.row_dual[s]);
  const double t = out.tangent.sum();
  if (t > 0)
    out.tangent /= t;
  else
    out.tangent = m.start;
  return out;
}

// Beliefs reached from b0 by the rounded controller, breadth-first, at most `cap`.
std::vector<Eigen::VectorXd> ReachableBeliefs(const ir::Model& m, const core::PolicyGraph& g, int depth,
                                              size_t cap) {
  std::vector<Eigen::VectorXd> out{m.start};
  std::deque<std::tuple<int, Eigen::VectorXd, int>> q;
  q.emplace_back(g.start, m.start, 0);
  while (!q.empty() && out.size() < cap) {
    auto [n, b, d] = q.front();
    q.pop_front();
    if (d >= depth) continue;
    const int a = g.action[n];
    Eigen::VectorXd pred = core::Predict(m, b, a);
    for (int z = 0; z < g.num_observations && out.size() < cap; ++z) {
      Eigen::VectorXd nb;
      if (core::Update(m, pred, a, z, &nb) > 0) {
        out.push_back(nb);
        q.emplace_back(g.Next(n, z), nb, d + 1);
      }
    }
  }
  return out;
}

// The initial controller: the best one-action self-loop at b0.
diag::Expected<StochasticController> InitialController(const ir::Model& m, const core::EvaluateOptions& eval) {
  const int A = m.num_actions(), Z = m.num_observations();
  StochasticController c;
  c.num_actions = A;
  c.num_observations = Z;
  double best = -std::numeric_limits<double>::infinity();
  int best_a = 0;
  for (int a = 0; a < A; ++a) {
    core::PolicyGraph one;
    one.num_observations = Z;
    one.action = {a};
    one.next.assign(Z, 0);
    auto ev = core::Evaluate(m, one, eval);
    if (!ev) return ev.take_error();
    if (ev->value_at_start > best) {
      best = ev->value_at_start;
      best_a = a;
    }
  }
  AddNode(c, best_a, std::vector<int>(Z, 0));
  return c;
}

// One improvement sweep: every node's LP against the values V of c. `next` is c with each node
// whose LP lifts it by more than `min_lift` replaced; the LPs' tangent beliefs seed the escape.
struct Improvement {
  StochasticController next;
  std::vector<Eigen::VectorXd> tangents;
  bool any = false;  ///< some node improved
};

Improvement ImproveNodes(const ir::Model& m, const StochasticController& c, const Eigen::MatrixXd& V,
                         double min_lift, const StopControl& stop) {
  const int A = m.num_actions(), Z = m.num_observations();
  auto G = SuccessorValues(m, V);
  Improvement out;
  out.next = c;
  for (int n = 0; n < c.num_nodes && !stop.ShouldStop(); ++n) {
    NodeLp r = ImproveNode(m, V, G, n, stop);
    if (!r.ok) continue;
    out.tangents.push_back(r.tangent);
    if (r.eps <= min_lift) continue;
    out.any = true;
    for (int a = 0; a < A; ++a) {
      out.next.Psi(n, a) = r.psi[a];
      for (int z = 0; z < Z; ++z)
        for (int n2 = 0; n2 < c.num_nodes; ++n2)
          out.next.Eta(n, a, z, n2) = r.eta[(static_cast<size_t>(a) * Z + z) * c.num_nodes + n2];
    }
  }
  return out;
}

// Escape: the best deterministic one-step backups (through c's nodes, values `ev`) at the beliefs
// reached from b0 by the rounded controller and at the tangent beliefs and their successors, those
// gaining more than `min_gain` over c, distinct, best first; as many as half the nodes (at least
// one, within the budget) are added to c. Returns how many were added (0: c has converged for its
// size).
int AddEscapeNodes(const ir::Model& m, StochasticController& c, const core::Evaluation& ev,
                   const std::vector<Eigen::VectorXd>& tangents, double min_gain, int max_nodes,
                   const BpiSchedule& schedule, const StopControl& stop) {
  const int A = m.num_actions(), Z = m.num_observations();
  auto G = SuccessorValues(m, ev.V);
  std::vector<Eigen::VectorXd> beliefs =
      ReachableBeliefs(m, Determinize(c), schedule.escape_depth, static_cast<size_t>(schedule.escape_beliefs));
  // Polled: with many observations (search_and_safety: 1920) these backups take seconds.
  for (const auto& t : tangents) {
    if (stop.ShouldStop()) break;
    beliefs.push_back(t);
    for (int a = 0; a < A; ++a) {
      Eigen::VectorXd pred = core::Predict(m, t, a);
      for (int z = 0; z < Z; ++z) {
        Eigen::VectorXd nb;
        if (core::Update(m, pred, a, z, &nb) > 0) beliefs.push_back(nb);
      }
    }
  }
  struct Cand {
    double gain;
    int action;
    std::vector<int> next;
    bool operator<(const Cand& o) const {
      if (gain != o.gain) return gain > o.gain;
      if (action != o.action) return action < o.action;
      return next < o.next;
    }
  };
  std::vector<Cand> cands;
  for (const auto& b : beliefs) {
    if (stop.ShouldStop()) break;
    Backup bk = BackupAt(m, G, b);
    const double gain = bk.value - (ev.V * b).maxCoeff();
    if (gain > min_gain) cands.push_back({gain, bk.action, bk.next});
  }
  std::sort(cands.begin(), cands.end());
  std::set<std::pair<int, std::vector<int>>> added;
  const int room = max_nodes - c.num_nodes;
  const int want = std::max(1, std::min(room, (c.num_nodes + 1) / 2));
  for (const auto& cd : cands) {
    if (static_cast<int>(added.size()) >= want) break;
    if (!added.insert({cd.action, cd.next}).second) continue;
    AddNode(c, cd.action, cd.next);
  }
  return static_cast<int>(added.size());
}

// A controller whose every node is deterministic rounds to `g` exactly.
bool RoundsTo(const StochasticController& c, const core::PolicyGraph& g) {
  for (int n = 0; n < c.num_nodes; ++n) {
    const int a = g.action[n];
    if (c.Psi(n, a) != 1.0) return false;
    for (int z = 0; z < c.num_observations; ++z)
      if (c.Eta(n, a, z, g.next[static_cast<size_t>(n) * c.num_observations + z]) != 1.0) return false;
  }
  return true;
}

// The deterministic finish: c rounded, polished and grown to the budget (past the limit, only
// rounded), and evaluated exactly. `evaluated` is c's last evaluation when still valid.
diag::Expected<BpiResult> Finish(const ir::Model& m, const StochasticController& c,
                                 std::optional<core::Evaluation> evaluated, int max_nodes,
                                 const PolishSchedule& polish, const StopControl& stop) {
  const core::EvaluateOptions eval = EvaluateUnder(stop);
  BpiResult res;
  if (!evaluated) {
    auto ev = core::Evaluate(m, c, eval);
    if (!ev) return ev.take_error();
    evaluated = *ev;
  }
  res.stochastic = c;
  res.stochastic.start = BestNodeAt(evaluated->V, m.start);
  res.stochastic_value = evaluated->V.row(res.stochastic.start).dot(m.start);
  const bool late = stop.ShouldStop();
  if (late) {
    // Past the limit (or Ctrl-C) already: the rounded controller as it is, evaluated once.
    res.deterministic = Determinize(res.stochastic);
  } else {
    res.deterministic = Grow(m, Polish(m, Determinize(res.stochastic), stop, polish), max_nodes, stop, polish);
  }
  // A controller that is deterministic already rounds to itself: its values are known.
  auto dev = late && RoundsTo(res.stochastic, res.deterministic) ? diag::Expected<core::Evaluation>(*evaluated)
                                                                 : core::Evaluate(m, res.deterministic, eval);
  if (!dev) return dev.take_error();
  res.deterministic.start = BestNodeAt(dev->V, m.start);
  SetValues(res.deterministic, dev->V);
  res.deterministic_value = dev->V.row(res.deterministic.start).dot(m.start);
  return res;
}

}  // namespace

diag::Expected<BpiResult> RunBpi(const ir::Model& m, const SolverOptions& opts, const StopControl& stop) {
  const ControllerOptions& co = opts.controller;
  const BpiSchedule& schedule = co.bpi;
  const int max_nodes = std::max(1, co.max_nodes.value_or(co.bpi_max_nodes));
  Progress progress(opts.progress);
  if (m.discount >= 1.0) return diag::Error("bpi needs a discount below 1");
  // Every evaluation polls the limit: on large models (search_and_safety, 1920 states) one costs
  // a sizeable share of a second, and past the limit it returns its bounded first pass.
  auto initial = InitialController(m, EvaluateUnder(stop));
  if (!initial) return initial.take_error();
  StochasticController c = std::move(*initial);
  // With a time limit, BPI proper gets its share of it; the deterministic finish (Polish, Grow)
  // the rest.
  const double remaining = stop.Remaining();
  StopControl bpi_stop = std::isfinite(remaining) ? StopControl(schedule.time_share * remaining) : StopControl();
  const core::EvaluateOptions bpi_eval = EvaluateUnder(bpi_stop);
  double last_value = -std::numeric_limits<double>::infinity();
  int stall = 0, iterations = 0;
  // The last evaluation of c, while c has not changed since (each one is an LU solve of |S| x
  // nodes unknowns, seconds on search_and_safety: not repeated after the loop when still valid).
  std::optional<core::Evaluation> evaluated;
  for (int iter = 0; iter < schedule.max_iterations && !bpi_stop.ShouldStop(); ++iter) {
    iterations = iter + 1;
    auto ev = core::Evaluate(m, c, bpi_eval);
    if (!ev) return ev.take_error();
    evaluated = *ev;
    if (ev->error_bound > 0) break;  // cut by the limit: improving against bounds is pointless
    const Eigen::MatrixXd& V = ev->V;
    c.start = BestNodeAt(V, m.start);
    const double value = V.row(c.start).dot(m.start);
    const double scale = std::max(1.0, V.cwiseAbs().maxCoeff());
    progress.Report("bpi: iteration " + std::to_string(iter) + ", " + std::to_string(c.num_nodes) +
                    " nodes, value at b0 " + std::to_string(value) + ", " + std::to_string(stop.Elapsed()) +
                    " s");
    // Improve every node against the current values.
    Improvement improved = ImproveNodes(m, c, V, schedule.improve_tolerance * scale, bpi_stop);
    const bool progressed = value > last_value + schedule.progress_tolerance * scale;
    stall = progressed ? 0 : stall + 1;
    last_value = std::max(last_value, value);
    if (improved.any && stall < schedule.stall_iterations) {
      c = std::move(improved.next);
      evaluated.reset();
      continue;
    }
    // Escape: new nodes where a one-step backup beats the controller.
    if (c.num_nodes >= max_nodes) break;
    if (improved.any) c = std::move(improved.next);
    auto ev2 = core::Evaluate(m, c, bpi_eval);
    if (!ev2) return ev2.take_error();
    evaluated = *ev2;
    if (ev2->error_bound > 0) break;
    if (AddEscapeNodes(m, c, *ev2, improved.tangents, schedule.escape_gain_tolerance * scale, max_nodes, schedule,
                       bpi_stop) == 0)
      break;  // no belief where a new node helps: converged for this size
    evaluated.reset();  // new nodes: c changed
    stall = 0;
  }
  auto res = Finish(m, c, std::move(evaluated), max_nodes, co.polish, stop);
  if (res) res->iterations = iterations;
  return res;
}

}  // namespace ipomdpc::solve::controller
