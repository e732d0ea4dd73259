#include "policy/extract.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <deque>
#include <limits>
#include <memory>
#include <optional>

#include "ir/belief.hpp"
#include "ir/dbn_choice.hpp"
#include "core/evaluate.hpp"
#include "core/visits.hpp"
#include "core/worker_pool.hpp"
#include "policy/minimize.hpp"

namespace ipomdpc::policy {

using core::EvaluateOptions;
using core::PolicyGraph;
using core::Visits;

namespace {

// |backup of node i's vector at state s through its successors' vectors - the vector there|.
double BackupError(const ir::Model& m, const PolicyGraph& g, const std::vector<Eigen::VectorXd>& alpha, int i, int s) {
  const int a = g.action[i];
  double v = m.R(s, a);
  for (ir::SparseMatrix::InnerIterator t(m.T[a], s); t; ++t)
    for (ir::SparseMatrix::InnerIterator o(m.O[a], t.col()); o; ++o)
      v += m.discount * t.value() * o.value() * alpha[g.Next(i, static_cast<int>(o.col()))][t.col()];
  return std::abs(v - alpha[i][s]);
}

// One-step backup of node i's vector through its successors' vectors (max-norm residual).
double BackupResidual(const ir::Model& m, const PolicyGraph& g, const std::vector<Eigen::VectorXd>& alpha,
                      int i) {
  double worst = 0;
  for (int s = 0; s < m.num_states(); ++s) worst = std::max(worst, BackupError(m, g, alpha, i, s));
  return worst;
}

// The same over the pairs the graph visits from b0 only.
double VisitedBackupResidual(const ir::Model& m, const PolicyGraph& g, const std::vector<Eigen::VectorXd>& alpha,
                             const Visits& visits) {
  double worst = 0;
  for (const auto& [i, s] : visits.pairs) worst = std::max(worst, BackupError(m, g, alpha, i, s));
  return worst;
}

std::string Fmt(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.9g", std::isnan(v) ? std::fabs(v) : v);  // "nan", never "-nan"
  return buf;
}

// The graph of the solver's own successor choices: node i = vector i. Successors the solver left
// open (-1) go to the start vector; `missing` counts those an observation can reach. With
// `indices_only` each node's value is its vector's index (a 1-vector) instead of the vector, so
// that the graph can be renumbered and pruned without copying |S| doubles per vector
// (WithVectors puts them in afterwards).
PolicyGraph FromSuccessors(const ir::Model& m, const core::ValueFunction& vf, int start_vec, int* missing,
                           bool indices_only = false) {
  const auto& vs = vf.vectors;
  const int K = static_cast<int>(vs.size()), S = m.num_states(), Z = m.num_observations();
  // Impossible observations only matter if some state can produce them after the action:
  // emits[a][z], read off O_a's nonzeros once (a point-based solver's plans leave most of a
  // large model's observations open: search_and_safety at 10^5 states, 25,600 of them).
  std::vector<std::vector<char>> emits(static_cast<size_t>(m.num_actions()));
  auto emitted = [&](int a, int z) {
    auto& e = emits[static_cast<size_t>(a)];
    if (e.empty()) {
      e.assign(static_cast<size_t>(Z), 0);
      for (int s = 0; s < S; ++s)
        for (ir::SparseMatrix::InnerIterator o(m.O[a], s); o; ++o)
          if (o.value() > 0) e[static_cast<size_t>(o.col())] = 1;
    }
    return e[static_cast<size_t>(z)] != 0;
  };
  PolicyGraph g;
  g.num_observations = Z;
  g.action.resize(K);
  g.next.resize(static_cast<size_t>(K) * Z);
  for (int i = 0; i < K; ++i) {
    g.action[i] = vs[i].action;
    g.values.push_back(indices_only ? Eigen::VectorXd::Constant(1, i) : vs[i].values);
    for (int z = 0; z < Z; ++z) {
      int j = vs[i].successor[z];
      if (j < 0) {
        if (emitted(vs[i].action, z)) ++*missing;
        j = start_vec;
      }
      g.next[static_cast<size_t>(i) * Z + z] = j;
    }
  }
  g.start = start_vec;
  return RemoveUnreachable(g);
}

// FromSuccessors(..., indices_only) with each node's vector put in place of its index.
void WithVectors(const core::ValueFunction& vf, PolicyGraph& g) {
  for (auto& v : g.values) v = vf.vectors[static_cast<size_t>(v[0])].values;
}

// Largest transposed copy of the vectors ByBeliefs makes for its best-vector search.
constexpr double kTransposedBytes = 512.0 * 1024 * 1024;

// The belief method: a node per vector reached; successors are the vectors best at the updated
// beliefs, from the belief at which the node was first reached (breadth-first from b0).
// `stop` (may be null) is polled once a node: past it, the nodes still queued keep their
// successors at the start node (a valid graph, worth less) and *cut is set.
PolicyGraph ByBeliefs(const ir::Model& m, const core::ValueFunction& vf, int start_vec,
                      const core::StopControl* stop, int threads, bool* cut) {
  const auto& vs = vf.vectors;
  const int K = static_cast<int>(vs.size()), Z = m.num_observations();
  PolicyGraph g;
  g.num_observations = Z;
  std::vector<int> node_of(K, -1);
  std::deque<std::pair<int, ir::SparseBelief>> queue;  // (node, belief)
  auto add = [&](int vec, ir::SparseBelief b) {
    node_of[vec] = g.num_nodes();
    g.action.push_back(vs[vec].action);
    g.next.resize(g.next.size() + Z, 0);  // impossible observations: the start node
    g.values.push_back(vs[vec].values);
    queue.emplace_back(node_of[vec], std::move(b));
  };
  add(start_vec, ir::SparseBelief::FromDense(m.start));
  g.start = 0;
  ir::ChosenBeliefUpdater updater(m);  // as the point-based solvers: the same successor beliefs
  std::vector<ir::Successor> succ;
  // The vectors transposed (row s: every vector's value at s), so that the best vector at a
  // sparse belief is a few contiguous passes instead of a gather per vector (search_and_safety,
  // 2,500 vectors: 5.2 s -> well under one); the same sums in the same order as BestAt, so the
  // same choices. Only while the copy is small next to the vectors' own memory.
  const size_t S = static_cast<size_t>(m.num_states());
  std::vector<double> rows;
  if (static_cast<double>(K) * S * sizeof(double) <= kTransposedBytes) {
    rows.resize(S * static_cast<size_t>(K));
    for (int j = 0; j < K; ++j)
      for (size_t s = 0; s < S; ++s) rows[s * K + j] = vs[j].values[static_cast<Eigen::Index>(s)];
  }
  // The best vectors of a node's successors are searched in parallel (K^2 x observations x
  // support multiply-adds in all: pentagon's 2,660 vectors, 3.9 s on one core), each worker
  // with its own sums; the nodes are then numbered in order, so the graph never depends on it.
  std::unique_ptr<core::WorkerPool> pool;
  if (threads > 1 && static_cast<int64_t>(K) * Z >= 4096) pool = std::make_unique<core::WorkerPool>(threads);
  std::vector<std::vector<double>> sums(pool ? static_cast<size_t>(pool->size()) : 1);
  auto best_at = [&](const ir::SparseBelief& b, int worker) {
    if (rows.empty()) return vf.BestAt(b);
    std::vector<double>& out = sums[static_cast<size_t>(worker)];
    out.assign(static_cast<size_t>(K), 0.0);
    for (size_t k = 0; k < b.idx.size(); ++k) {
      const double w = b.val[k];
      const double* row = rows.data() + static_cast<size_t>(b.idx[k]) * K;
      for (int j = 0; j < K; ++j) out[j] += w * row[j];
    }
    int best = -1;
    double best_v = -std::numeric_limits<double>::infinity();
    for (int j = 0; j < K; ++j)
      if (out[j] > best_v) {
        best_v = out[j];
        best = j;
      }
    return best;
  };
  std::vector<int> best;
  const auto began = core::StopControl::Clock::now();
  int done = 0;
  while (!queue.empty()) {
    // Also given up early when, at the pace so far, the nodes found and about as many more as
    // are queued would not be done in the time left.
    if (stop && stop->HasDeadline() && done >= 16) {
      const double per_node = std::chrono::duration<double>(core::StopControl::Clock::now() - began).count() / done;
      const double expected = std::min<double>(K, g.num_nodes() + static_cast<double>(queue.size())) - done;
      if (per_node * expected > stop->Remaining()) {
        *cut = true;
        break;
      }
    }
    if (stop && stop->ShouldStop()) {
      *cut = true;
      break;
    }
    ++done;
    auto [node, b] = std::move(queue.front());
    queue.pop_front();
    const int a = g.action[node];
    updater.Successors(b, a, &succ);
    best.assign(succ.size(), -1);
    if (pool && succ.size() > 1) {
      pool->Run(static_cast<int>(succ.size()), [&](int k, int w) { best[k] = best_at(succ[k].b, w); });
    } else {
      for (size_t k = 0; k < succ.size(); ++k) best[k] = best_at(succ[k].b, 0);
    }
    for (size_t k = 0; k < succ.size(); ++k) {
      const int j = best[k];
      if (node_of[j] < 0) add(j, std::move(succ[k].b));
      g.next[static_cast<size_t>(node) * Z + succ[k].z] = node_of[j];
    }
  }
  return RemoveUnreachable(g);
}

// Closedness, exact evaluation and the report of one extracted graph (its values = the vectors).
// `visits` (when not empty) are g's visits from b0: closedness is then judged at those pairs.
void Finish(const ir::Model& m, PolicyGraph& g, const Visits& given, int missing, const EvaluateOptions& eval,
            ExtractReport& rep) {
  const int64_t dim = static_cast<int64_t>(g.num_nodes()) * m.num_states();
  // A large graph without its visits: found here when they are at most half of the pairs (as
  // Evaluate would), so that closedness is judged where the graph goes, not over every state
  // (600 nodes x 102,400 states x 712 terms per pair: minutes).
  Visits found;
  const bool looked = given.index.empty() && dim > core::kDirectMaxDimUnbudgeted;
  if (looked) found = core::VisitedPairs(m, g, std::min<int64_t>(kMaxVisitedPairs, dim / 2));
  const Visits& visits = given.index.empty() ? found : given;
  bool residual_from_evaluation = false;
  rep.backup_residual = 0;
  if (visits.index.empty()) {
    for (int i = 0; i < g.num_nodes(); ++i)
      rep.backup_residual = std::max(rep.backup_residual, BackupResidual(m, g, g.values, i));
  } else if (dim <= core::kDirectMaxDimUnbudgeted) {
    rep.backup_residual = VisitedBackupResidual(m, g, g.values, visits);
  } else {
    residual_from_evaluation = true;  // the evaluation starts from g.values and measures it
  }
  double scale = 1;
  for (const auto& v : g.values) scale = std::max(scale, v.cwiseAbs().maxCoeff());
  const double tol = 1e-6 * scale;
  // Successors the solver left open (-1) point to the start node; that is harmless exactly when
  // the vectors remain a fixed point of the graph, so only the backup residual decides closedness.
  rep.closed = rep.backup_residual <= tol;
  EvaluateOptions eo = eval;
  eo.bound_when_cut = true;
  // (Also when none were found: over half the pairs are visited, Evaluate need not look again.)
  if (!visits.index.empty() || looked) eo.visits = &visits;
  auto ev = core::Evaluate(m, g, eo);
  if (residual_from_evaluation) {
    rep.backup_residual = ev && ev->guess_residual >= 0 ? ev->guess_residual : 0;
    rep.closed = rep.backup_residual <= tol;
  }
  if (ev && ev->error_bound > 0) {  // cut: bounds only; the values stay the solver's
    rep.value_bounds = {ev->value_at_start - ev->error_bound, ev->value_at_start + ev->error_bound};
    ev = diag::Error(std::string("policy evaluation stopped by ") +
                     core::StopControl::CauseOf(eval.stop) +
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
  if (rep.backup_residual > tol && !rep.rooted)
    msg += "not closed: the vectors are not a fixed point of the graph (max backup residual " +
           Fmt(rep.backup_residual) + "); ";
  if (rep.lost_value)
    msg += "the graph's exact value at the start belief is " + Fmt(rep.certified_value) + ", " +
           Fmt(rep.solver_value - rep.certified_value) + " below the value function's " +
           Fmt(rep.solver_value) + "; ";
  if (!ev) msg += "exact evaluation failed: " + ev.error().message + "; ";
  if (!msg.empty()) msg.resize(msg.size() - 2);
  rep.message = msg;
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

diag::Expected<PolicyGraph> Extract(const ir::Model& m, const PolicyGraph& graph, ExtractReport* report,
                                    const EvaluateOptions& eval) {
  ExtractReport local;
  ExtractReport& rep = report ? *report : local;
  rep = ExtractReport{};
  const int N = graph.num_nodes();
  if (N == 0 || graph.values.size() != static_cast<size_t>(N))
    return diag::Error("a solver's policy graph needs a value vector per node");
  if (graph.num_observations != m.num_observations() ||
      graph.next.size() != static_cast<size_t>(N) * graph.num_observations)
    return diag::Error("the solver's policy graph does not fit the model's observations");
  for (int x : graph.next)
    if (x < 0 || x >= N) return diag::Error("the solver's policy graph has a successor out of range");
  for (int n = 0; n < N; ++n) {
    if (graph.values[n].size() != m.num_states())
      return diag::Error("alpha vector size does not match the model's states");
    if (graph.action[n] < 0 || graph.action[n] >= m.num_actions()) return diag::Error("alpha vector action out of range");
  }
  // As FromSuccessors for the closed value function of these vectors and successors.
  PolicyGraph g = graph;
  g.start = BestNodeAt(g.values, m.start);
  rep.solver_value = g.values[g.start].dot(m.start);
  rep.from_successors = true;
  g = RemoveUnreachable(g);
  Finish(m, g, Visits{}, 0, eval, rep);
  return g;
}

namespace {
// The plans' graph's cost per visited pair: a T row times O rows, about three passes (the
// visits, the backup residual or the evaluation's, the pruning).
double PlansPairSeconds(const ir::Model& m) {
  const double S = m.num_states(), A = std::max(1, m.num_actions());
  const double row = (static_cast<double>(m.TransitionNonzeros()) / (A * S)) *
                     (static_cast<double>(m.ObservationNonzeros()) / (A * S));
  return row * 3 * 1.5e-9;
}

// Its cost per vector: the successor table and the export of each vector.
double PlansCopySeconds(const ir::Model& m, int64_t vectors) {
  return 2e-9 * static_cast<double>(vectors) * (m.num_states() + m.num_observations());
}
}  // namespace

double PlansSeconds(const ir::Model& m, int64_t vectors) {
  // As if four tenths of vectors x states pairs were visited (search_and_safety, about 4,200
  // vectors: the plans' graph took 18.7 s after a 120-s solve at load 6, a slowdown of about 2;
  // the first estimate, a tenth, was four times short).
  return 0.4 * static_cast<double>(vectors) * m.num_states() * PlansPairSeconds(m) + PlansCopySeconds(m, vectors);
}

diag::Expected<PolicyGraph> Extract(const ir::Model& m, const core::ValueFunction& vf, ExtractReport* report,
                                    const EvaluateOptions& eval) {
  ExtractReport local;
  ExtractReport& rep = report ? *report : local;
  rep = ExtractReport{};
  rep.rooted = vf.rooted;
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

  if (use_successors && !vf.rooted) {  // the exact solvers' graphs
    int missing = 0;
    PolicyGraph g = FromSuccessors(m, vf, start_vec, &missing);
    rep.from_successors = true;
    Finish(m, g, Visits{}, missing, eval, rep);
    return g;
  }
  // The vectors best at the beliefs the graph reaches: often worth more than the vectors say
  // (each node looks one step ahead at the final set), but not always.
  // Under a time limit, with the plans to fall back on, it gets the time left less the plans'
  // share (twice their estimate, and 15% of the time left for the stages after extraction): its
  // search and its iterative evaluation can take longer than the limit leaves (pentagon after a
  // 40-s solve: 2,660 vectors, 3.9 s to build, more to evaluate), and cut it is not certified,
  // where the plans' graph (exact vectors: their evaluation converges at once) is worth the
  // lower bound.
  std::optional<core::StopControl> soft;
  if (use_successors && eval.stop && eval.stop->HasDeadline())
    soft = core::StopControl::DeadlineOnly(core::StopControl::Clock::now(),
                                           std::max(0.0, 0.85 * eval.stop->Remaining() - 2 * PlansSeconds(m, K)));
  EvaluateOptions belief_eval = eval;
  if (soft) belief_eval.stop = &*soft;
  bool cut = false;
  PolicyGraph g = ByBeliefs(m, vf, start_vec, belief_eval.stop, eval.threads, &cut);
  Finish(m, g, Visits{}, 0, belief_eval, rep);
  if (cut && rep.evaluated) {  // cut, the graph is still closed and evaluated: say how it was cut
    rep.message += std::string(rep.message.empty() ? "" : "; ") +
                   "the belief method's graph was cut by the time limit (its open nodes return to the start)";
  }
  const bool stopped = eval.stop ? eval.stop->ShouldStop() : core::StopControl::Interrupted();
  if (!use_successors || (rep.evaluated && !rep.lost_value) || stopped) return g;
  auto not_tried = [&] {
    rep.message += std::string(rep.message.empty() ? "" : "; ") +
                   "the solver's plans (worth the lower bound) were not tried: too little time left";
    return g;
  };
  // Under a time limit: only when the plans' graph can be built and certified in time, by the
  // estimate (PlansSeconds) and, as its cost is that of its visited pairs (a few passes over
  // each), unknown before they are followed, by following them only up to the number the time
  // left allows. (Without the estimate, the 10^5-state member's 1,569 nodes built their visit
  // index, 0.6 GB, and found more pairs than 30 s allow: the process peaked 0.4 GB higher.)
  int64_t max_pairs = kMaxVisitedPairs;
  if (eval.stop && eval.stop->HasDeadline()) {
    const double left = eval.stop->Remaining() - PlansCopySeconds(m, K);
    if (eval.stop->Remaining() < PlansSeconds(m, K) || left <= 0) return not_tried();
    max_pairs = std::min<double>(max_pairs, std::max(1.0, 0.5 * left / PlansPairSeconds(m)));
  }
  // A point-based solver's plans (rooted): each vector is the backup of the vectors its plan
  // names, so followed from b0 they are worth exactly the value function there. Edges never
  // taken from b0 go to the start node and the nodes only they reached are dropped. Built on the
  // vectors' indices, with the vectors of the nodes kept put in at the end (a copy of every
  // vector, and another in the renumbering, took the 10^5-state member past 9 GB).
  ExtractReport by_beliefs = rep;
  ExtractReport plans = rep;
  plans.from_successors = true;
  int missing = 0;
  PolicyGraph p = FromSuccessors(m, vf, start_vec, &missing, /*indices_only=*/true);
  Visits visits;
  const int before = p.num_nodes();
  {
    Visits all = core::VisitedPairs(m, p, max_pairs);
    if (all.index.empty() && max_pairs < kMaxVisitedPairs) return not_tried();
    p = core::PruneUnvisited(m, p, all, &visits);
  }
  WithVectors(vf, p);
  plans.unvisited_nodes = before - p.num_nodes();
  Finish(m, p, visits, missing, eval, plans);
  // The plans' graph is larger (every vector it names): kept when it is worth clearly more, by
  // over a thousandth of the value (4x3.95 with sarsop: 1.88988 with 3,086 nodes against
  // 1.88960 with 53; search_and_safety after 10 s: 34.89 against 31.9).
  const double margin = 1e-3 * std::max(1.0, std::abs(plans.certified_value));
  if (plans.evaluated && (!by_beliefs.evaluated || plans.certified_value > by_beliefs.certified_value + margin)) {
    rep = plans;
    rep.belief_graph_value = by_beliefs.evaluated ? std::optional<double>(by_beliefs.certified_value) : std::nullopt;
    return p;
  }
  return g;
}

}  // namespace ipomdpc::policy
