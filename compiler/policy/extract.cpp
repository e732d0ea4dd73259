#include "policy/extract.hpp"

#include <algorithm>
#include <cmath>
#include <deque>
#include <limits>
#include <optional>

#include "core/belief_update.hpp"
#include "core/evaluate.hpp"
#include "policy/minimize.hpp"

namespace ipomdpc::policy {

namespace {

// One-step backup of node i's vector through its successors' vectors (max-norm residual).
double BackupResidual(const ir::Model& m, const core::PolicyGraph& g, const std::vector<Eigen::VectorXd>& alpha,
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

std::optional<diag::Diagnostic> CheckVector(const ir::Model& m, const Eigen::VectorXd& values, int action) {
  if (values.size() != m.num_states()) return diag::Error("alpha vector size does not match the model's states");
  if (action < 0 || action >= m.num_actions()) return diag::Error("alpha vector action out of range");
  return std::nullopt;
}

// Whether the solver's successor indices are a graph: closed, one per observation, in range.
bool HasSuccessorGraph(const ir::Model& m, const core::ValueFunction& vf) {
  if (!vf.closed) return false;
  const int K = static_cast<int>(vf.vectors.size());
  for (const auto& v : vf.vectors) {
    if (v.successor.size() != static_cast<size_t>(m.num_observations())) return false;
    for (int j : v.successor)
      if (j >= K) return false;
  }
  return true;
}

// The solver's own graph (a closed value function): node i is vector i. A successor the solver
// left open (-1) leads to the start; `missing` counts those for observations that can occur.
core::PolicyGraph GraphFromSuccessors(const ir::Model& m, const core::ValueFunction& vf, int start, int* missing) {
  const auto& vs = vf.vectors;
  const int K = static_cast<int>(vs.size()), S = m.num_states(), Z = m.num_observations();
  core::PolicyGraph g;
  g.num_observations = Z;
  g.action.resize(K);
  g.next.resize(static_cast<size_t>(K) * Z);
  for (int i = 0; i < K; ++i) {
    g.action[i] = vs[i].action;
    g.values.push_back(vs[i].values);
    for (int z = 0; z < Z; ++z) {
      int j = vs[i].successor[z];
      if (j < 0) {
        // Impossible observations only matter if some state can produce them after this action.
        bool possible = false;
        for (int s = 0; s < S && !possible; ++s)
          for (ir::SparseMatrix::InnerIterator o(m.O[vs[i].action], s); o; ++o)
            if (o.col() == z && o.value() > 0) possible = true;
        if (possible) ++*missing;
        j = start;
      }
      g.next[static_cast<size_t>(i) * Z + z] = j;
    }
  }
  g.start = start;
  return g;
}

// The belief method: a node per vector reached; successors are the vectors best at the updated
// beliefs, from the belief at which the node was first reached (breadth-first from b0).
core::PolicyGraph GraphFromBeliefs(const ir::Model& m, const core::ValueFunction& vf, int start) {
  const auto& vs = vf.vectors;
  const int Z = m.num_observations();
  core::PolicyGraph g;
  g.num_observations = Z;
  std::vector<int> node_of(vs.size(), -1);
  std::deque<std::pair<int, Eigen::VectorXd>> queue;  // (node, belief)
  auto add = [&](int vec, const Eigen::VectorXd& b) {
    node_of[vec] = g.num_nodes();
    g.action.push_back(vs[vec].action);
    g.next.resize(g.next.size() + Z, -1);
    g.values.push_back(vs[vec].values);
    queue.emplace_back(node_of[vec], b);
  };
  add(start, m.start);
  g.start = 0;
  while (!queue.empty()) {
    auto [node, b] = std::move(queue.front());
    queue.pop_front();
    const int a = g.action[node];
    Eigen::VectorXd pred = core::Predict(m, b, a);
    for (int z = 0; z < Z; ++z) {
      Eigen::VectorXd nb;
      double p = core::Update(m, pred, a, z, &nb);
      int target = 0;
      if (p > 0) {
        int j = vf.BestAt(nb);
        if (node_of[j] < 0) add(j, nb);
        target = node_of[j];
      }
      g.next[static_cast<size_t>(node) * Z + z] = target;
    }
  }
  return g;
}

// The common end: unreachable nodes removed, the backup residual (closedness), the exact
// evaluation (whose values replace the vectors) and the report's message. `scale` is the start
// vector's largest |value| (at least 1).
core::PolicyGraph Finish(const ir::Model& m, core::PolicyGraph g, double scale, int missing,
                         const core::EvaluateOptions& eval, ExtractReport& rep) {
  g = RemoveUnreachable(g);
  for (int i = 0; i < g.num_nodes(); ++i)
    rep.backup_residual = std::max(rep.backup_residual, BackupResidual(m, g, g.values, i));

  const double tol = 1e-6 * scale;
  // Successors the solver left open (-1) point to the start node; that is harmless exactly when
  // the vectors remain a fixed point of the graph, so only the backup residual decides closedness.
  rep.closed = rep.backup_residual <= tol;
  core::EvaluateOptions eo = eval;
  eo.bound_when_cut = true;
  auto ev = core::Evaluate(m, g, eo);
  if (ev && ev->error_bound > 0) {  // cut: bounds only; the values stay the solver's
    rep.value_bounds = {ev->value_at_start - ev->error_bound, ev->value_at_start + ev->error_bound};
    ev = diag::Error(std::string("policy evaluation stopped by ") +
                     (core::StopControl::Interrupted() ? "an interrupt" : "the time limit") +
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

// The node best at b0 by its value vector (ties: lowest index), as ValueFunction::BestAt.
int BestNodeAt(const std::vector<Eigen::VectorXd>& values, const Eigen::VectorXd& b) {
  int best = -1;
  double best_v = -std::numeric_limits<double>::infinity();
  for (size_t i = 0; i < values.size(); ++i) {
    const double v = values[i].dot(b);
    if (v > best_v) {
      best_v = v;
      best = static_cast<int>(i);
    }
  }
  return best;
}

}  // namespace

diag::Expected<core::PolicyGraph> Extract(const ir::Model& m, const core::ValueFunction& vf, ExtractReport* report,
                                          const core::EvaluateOptions& eval) {
  ExtractReport local;
  ExtractReport& rep = report ? *report : local;
  rep = ExtractReport{};
  if (vf.vectors.empty()) return diag::Error("cannot extract a policy graph from an empty value function");
  for (const auto& v : vf.vectors)
    if (auto e = CheckVector(m, v.values, v.action)) return *e;
  const int start = vf.BestAt(m.start);
  rep.solver_value = vf.vectors[start].values.dot(m.start);
  const double scale = std::max(1.0, vf.vectors[start].values.cwiseAbs().maxCoeff());
  int missing = 0;  // successors the solver left open for a possible observation
  core::PolicyGraph g;
  if (HasSuccessorGraph(m, vf)) {
    rep.from_successors = true;
    g = GraphFromSuccessors(m, vf, start, &missing);
  } else {
    g = GraphFromBeliefs(m, vf, start);
  }
  return Finish(m, std::move(g), scale, missing, eval, rep);
}

diag::Expected<core::PolicyGraph> Extract(const ir::Model& m, const core::PolicyGraph& graph, ExtractReport* report,
                                          const core::EvaluateOptions& eval) {
  ExtractReport local;
  ExtractReport& rep = report ? *report : local;
  rep = ExtractReport{};
  if (graph.num_nodes() == 0 || graph.values.size() != static_cast<size_t>(graph.num_nodes()))
    return diag::Error("a solver's policy graph needs a value vector per node");
  if (graph.num_observations != m.num_observations() ||
      graph.next.size() != static_cast<size_t>(graph.num_nodes()) * graph.num_observations)
    return diag::Error("the solver's policy graph does not fit the model's observations");
  for (int x : graph.next)
    if (x < 0 || x >= graph.num_nodes()) return diag::Error("the solver's policy graph has a successor out of range");
  for (int n = 0; n < graph.num_nodes(); ++n)
    if (auto e = CheckVector(m, graph.values[n], graph.action[n])) return *e;
  core::PolicyGraph g = graph;
  g.start = BestNodeAt(g.values, m.start);
  rep.from_successors = true;
  rep.solver_value = g.values[g.start].dot(m.start);
  const double scale = std::max(1.0, g.values[g.start].cwiseAbs().maxCoeff());
  return Finish(m, std::move(g), scale, /*missing=*/0, eval, rep);
}

}  // namespace ipomdpc::policy
