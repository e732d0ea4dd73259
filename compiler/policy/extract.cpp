#include "policy/extract.hpp"

#include <algorithm>
#include <cmath>
#include <deque>

#include "policy/belief_update.hpp"
#include "policy/evaluate.hpp"
#include "policy/minimize.hpp"

namespace ipomdpc::policy {

namespace {

// One-step backup of node i's vector through its successors' vectors (max-norm residual).
double BackupResidual(const ir::Model& m, const PolicyGraph& g, const std::vector<Eigen::VectorXd>& alpha,
                      int i) {
  const int S = m.num_states();
  const int a = g.action[i];
  double worst = 0;
  for (int s = 0; s < S; ++s) {
    double v = m.R(s, a);
    for (ir::SparseMatrix::InnerIterator t(m.T[a], s); t; ++t)
      for (ir::SparseMatrix::InnerIterator o(m.O[a], t.col()); o; ++o)
        v += m.discount * t.value() * o.value() * alpha[g.Next(i, static_cast<int>(o.col()))][t.col()];
    worst = std::max(worst, std::abs(v - alpha[i][s]));
  }
  return worst;
}

std::string Fmt(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.9g", std::isnan(v) ? std::fabs(v) : v);  // "nan", never "-nan"
  return buf;
}

}  // namespace

diag::Expected<PolicyGraph> Extract(const ir::Model& m, const solve::ValueFunction& vf, ExtractReport* report,
                                    const EvaluateOptions& eval) {
  ExtractReport local;
  ExtractReport& rep = report ? *report : local;
  rep = ExtractReport{};
  const auto& vs = vf.vectors;
  const int K = static_cast<int>(vs.size());
  const int S = m.num_states(), Z = m.num_observations(), A = m.num_actions();
  if (K == 0) return diag::Error("cannot extract a policy graph from an empty value function");
  for (const auto& v : vs) {
    if (v.values.size() != S) return diag::Error("alpha vector size does not match the model's states");
    if (v.action < 0 || v.action >= A) return diag::Error("alpha vector action out of range");
  }
  const int start_vec = vf.BestAt(m.start);
  rep.solver_value = vs[start_vec].values.dot(m.start);

  bool use_successors = vf.closed;
  if (use_successors)
    for (const auto& v : vs) {
      if (v.successor.size() != static_cast<size_t>(Z)) use_successors = false;
      for (int j : v.successor)
        if (j >= K) use_successors = false;
    }

  PolicyGraph g;
  g.num_observations = Z;
  std::vector<Eigen::VectorXd> alpha;  // per node
  int missing = 0;                     // successors the solver left open for a possible observation
  if (use_successors) {
    rep.from_successors = true;
    g.action.resize(K);
    g.next.resize(static_cast<size_t>(K) * Z);
    for (int i = 0; i < K; ++i) {
      g.action[i] = vs[i].action;
      alpha.push_back(vs[i].values);
      for (int z = 0; z < Z; ++z) {
        int j = vs[i].successor[z];
        if (j < 0) {
          // Impossible observations only matter if some state can produce them after this action.
          bool possible = false;
          for (int s = 0; s < S && !possible; ++s)
            for (ir::SparseMatrix::InnerIterator o(m.O[vs[i].action], s); o; ++o)
              if (o.col() == z && o.value() > 0) possible = true;
          if (possible) ++missing;
          j = start_vec;
        }
        g.next[static_cast<size_t>(i) * Z + z] = j;
      }
    }
    g.start = start_vec;
  } else {
    // Belief method: a node per vector reached; successors are the vectors best at the updated
    // beliefs, from the belief at which the node was first reached (breadth-first from b0).
    std::vector<int> node_of(K, -1);
    std::deque<std::pair<int, Eigen::VectorXd>> queue;  // (node, belief)
    auto add = [&](int vec, const Eigen::VectorXd& b) {
      node_of[vec] = g.num_nodes();
      g.action.push_back(vs[vec].action);
      g.next.resize(g.next.size() + Z, -1);
      alpha.push_back(vs[vec].values);
      queue.emplace_back(node_of[vec], b);
    };
    add(start_vec, m.start);
    g.start = 0;
    while (!queue.empty()) {
      auto [node, b] = std::move(queue.front());
      queue.pop_front();
      const int a = g.action[node];
      Eigen::VectorXd pred = Predict(m, b, a);
      for (int z = 0; z < Z; ++z) {
        Eigen::VectorXd nb;
        double p = Update(m, pred, a, z, &nb);
        int target = 0;
        if (p > 0) {
          int j = vf.BestAt(nb);
          if (node_of[j] < 0) {
            add(j, nb);
          }
          target = node_of[j];
        }
        g.next[static_cast<size_t>(node) * Z + z] = target;
      }
    }
  }
  g.values = alpha;
  g = RemoveUnreachable(g);
  for (int i = 0; i < g.num_nodes(); ++i)
    rep.backup_residual = std::max(rep.backup_residual, BackupResidual(m, g, g.values, i));

  const double scale = std::max(1.0, vs[start_vec].values.cwiseAbs().maxCoeff());
  const double tol = 1e-6 * scale;
  // Successors the solver left open (-1) point to the start node; that is harmless exactly when
  // the vectors remain a fixed point of the graph, so only the backup residual decides closedness.
  rep.closed = rep.backup_residual <= tol;
  EvaluateOptions eo = eval;
  eo.bound_when_cut = true;
  auto ev = Evaluate(m, g, eo);
  if (ev && ev->error_bound > 0) {  // cut: bounds only; the values stay the solver's
    rep.value_bounds = {ev->value_at_start - ev->error_bound, ev->value_at_start + ev->error_bound};
    ev = diag::Error(std::string("policy evaluation stopped by ") +
                     (solve::StopControl::Interrupted() ? "an interrupt" : "the time limit") +
                     " (value within [" + Fmt(rep.value_bounds->first) + ", " +
                     Fmt(rep.value_bounds->second) + "])");
  }
  if (ev) {
    rep.evaluated = true;
    rep.certified_value = ev->value_at_start;
    rep.lost_value = rep.certified_value < rep.solver_value - tol;
    for (int i = 0; i < g.num_nodes(); ++i) g.values[i] = ev->V.row(i).transpose();
  }
  std::string msg;
  if (missing > 0 && !rep.closed)
    msg += std::to_string(missing) +
           " successor(s) missing for possible observations (sent to the start node); ";
  if (rep.backup_residual > tol)
    msg += "not closed: the vectors are not a fixed point of the graph (max backup residual " +
           Fmt(rep.backup_residual) + "); ";
  if (rep.lost_value)
    msg += "the graph's exact value at the start belief is " + Fmt(rep.certified_value) + ", " +
           Fmt(rep.solver_value - rep.certified_value) + " below the value function's " +
           Fmt(rep.solver_value) + "; ";
  if (!ev) msg += "exact evaluation failed: " + ev.error().message + "; ";
  if (!msg.empty()) msg.resize(msg.size() - 2);
  rep.message = msg;
  return g;
}

}  // namespace ipomdpc::policy
