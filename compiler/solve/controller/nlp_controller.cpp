#include "solve/controller/nlp_controller.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <string>

#include "core/belief_update.hpp"
#include "core/random.hpp"
#include "solve/controller/controller_common.hpp"
#include "solve/controller/nlp_problem.hpp"
#include "solve/point/bounds.hpp"

namespace ipomdpc::solve::controller {

namespace {

// A random starting controller near a deterministic one (node 0 the start): each node puts
// `peak` of its mass on a random action and, per observation, on a random successor; the rest is
// spread uniformly. When `base` is given (the warm start, a belief-grounded start), its choices
// replace the random ones.
core::StochasticController RandomController(const ir::Model& m, int N, uint64_t seed,
                                              const core::PolicyGraph* base, double peak = 0.95) {
  core::StochasticController c;
  c.num_nodes = N;
  c.num_actions = m.num_actions();
  c.num_observations = m.num_observations();
  const int A = c.num_actions, Z = c.num_observations;
  c.psi.resize(static_cast<size_t>(N) * A);
  c.eta.resize(static_cast<size_t>(N) * A * Z * N);
  core::SplitMix64 rng(seed);
  auto pick = [&](int k) { return static_cast<int>(rng.Next() % static_cast<uint64_t>(k)); };
  for (int q = 0; q < N; ++q) {
    const bool from_base = base && q < base->num_nodes();
    const int act = from_base ? base->action[q] : pick(A);
    for (int a = 0; a < A; ++a) c.Psi(q, a) = (1 - peak) / A + (a == act ? peak : 0.0);
    for (int a = 0; a < A; ++a)
      for (int z = 0; z < Z; ++z) {
        const int nx = from_base ? base->Next(q, z) : pick(N);
        for (int q2 = 0; q2 < N; ++q2) c.Eta(q, a, z, q2) = (1 - peak) / N + (q2 == nx ? peak : 0.0);
      }
  }
  return c;
}

// QMDP's Q(s, a) as an |S| x |A| matrix: the point solvers' bounds (solve/point/bounds.hpp).
Eigen::MatrixXd QmdpValues(const ir::Model& m) {
  const point::PointModel pm(m);
  const point::ActionVectors q = point::QmdpVectors(pm, point::MdpValues(pm));
  Eigen::MatrixXd out(m.num_states(), m.num_actions());
  for (int a = 0; a < m.num_actions(); ++a) out.col(a) = q.vectors[static_cast<size_t>(a)];
  return out;
}

// A random belief-grounded deterministic controller (node 0 the start): N distinct beliefs
// sampled by random walks from b0 (random action, observation drawn by its probability), one
// node per belief with QMDP's best action there, and per observation the node whose belief is
// nearest (L1) the updated belief.
core::PolicyGraph BeliefGroundedController(const ir::Model& m, const Eigen::MatrixXd& q, int N,
                                           uint64_t seed, int walks_per_node) {
  const int A = m.num_actions(), Z = m.num_observations();
  core::SplitMix64 rng(seed);
  std::vector<Eigen::VectorXd> beliefs{m.start};
  for (int attempt = 0; attempt < walks_per_node * N && static_cast<int>(beliefs.size()) < N; ++attempt) {
    const Eigen::VectorXd& b = beliefs[rng.Next() % beliefs.size()];
    const int a = static_cast<int>(rng.Next() % static_cast<uint64_t>(A));
    Eigen::VectorXd pred = core::Predict(m, b, a);
    Eigen::VectorXd pz = core::ObservationProbabilities(m, pred, a);
    double u = rng.Uniform() * pz.sum();
    int z = 0;
    while (z + 1 < Z && u >= pz[z]) u -= pz[z++];
    Eigen::VectorXd nb;
    if (core::Update(m, pred, a, z, &nb) <= 0) continue;
    bool fresh = true;
    for (const auto& x : beliefs) fresh = fresh && (x - nb).lpNorm<1>() > 1e-6;
    if (fresh) beliefs.push_back(nb);
  }
  core::PolicyGraph g;
  g.num_observations = Z;
  for (int i = 0; i < N; ++i) {
    const Eigen::VectorXd& b = beliefs[static_cast<size_t>(i) % beliefs.size()];
    int a = 0;
    (q.transpose() * b).maxCoeff(&a);
    g.action.push_back(a);
    Eigen::VectorXd pred = core::Predict(m, b, a);
    for (int z = 0; z < Z; ++z) {
      Eigen::VectorXd nb;
      int best = 0;
      if (core::Update(m, pred, a, z, &nb) > 0) {
        double d = std::numeric_limits<double>::infinity();
        for (size_t j = 0; j < beliefs.size(); ++j)
          if (double dj = (beliefs[j] - nb).lpNorm<1>(); dj < d) d = dj, best = static_cast<int>(j);
      }
      g.next.push_back(best);
    }
  }
  return g;
}

// The warm start with its start node moved to node 0 (the NLP's start node), successors
// renumbered and clipped to N nodes; values are dropped.
core::PolicyGraph StartFirst(const core::PolicyGraph& warm, int N) {
  std::vector<int> perm(warm.num_nodes());
  for (int i = 0; i < warm.num_nodes(); ++i) perm[i] = i;
  std::swap(perm[0], perm[warm.start]);  // perm: new index -> old
  std::vector<int> inv(perm.size());
  for (size_t i = 0; i < perm.size(); ++i) inv[perm[i]] = static_cast<int>(i);
  core::PolicyGraph p;
  p.num_observations = warm.num_observations;
  for (int i = 0; i < warm.num_nodes(); ++i) {
    p.action.push_back(warm.action[perm[i]]);
    for (int z = 0; z < warm.num_observations; ++z) p.next.push_back(std::min(N - 1, inv[warm.Next(perm[i], z)]));
  }
  return p;
}

// The best result so far: the NLP's best stochastic controller and the best deterministic graph
// (any restart's rounding, a polished belief-grounded start, or the warm start).
struct Best {
  NlpResult result;
  Best() {
    result.deterministic_value = -std::numeric_limits<double>::infinity();
    result.stochastic_value = -std::numeric_limits<double>::infinity();
  }
  void Deterministic(const core::PolicyGraph& g, double value) {
    if (value > result.deterministic_value) {
      result.deterministic_value = value;
      result.deterministic = g;
    }
  }
};

// The warm start competes as it is, so the result is never worse than it. Past the limit: the
// warm start as it is (Polish would evaluate it once more first), with the node values it
// carries when it has them (BPI's: one LU evaluation fewer past the deadline, about 1 CPU s on
// search_and_safety's 1,920 states).
void ConsiderWarmStart(const ir::Model& m, const core::PolicyGraph& warm, const PolishSchedule& polish,
                       const StopControl& stop, Best& best) {
  const bool late = stop.ShouldStop();
  core::PolicyGraph g = late ? warm : Polish(m, warm, stop, polish);
  const bool has_values = g.values.size() == static_cast<size_t>(g.num_nodes()) && g.start >= 0 &&
                          g.start < g.num_nodes() && g.values[g.start].size() == m.start.size();
  if (late && has_values) {
    const double v = g.values[g.start].dot(m.start);
    if (v > best.result.deterministic_value) {
      best.result.deterministic_value = v;
      best.result.deterministic = g;
      best.result.from_warm_start = true;
    }
  } else if (auto dev = core::Evaluate(m, g, EvaluateUnder(stop));
             dev && dev->value_at_start > best.result.deterministic_value) {
    best.result.deterministic_value = dev->value_at_start;
    SetValues(g, dev->V);
    best.result.deterministic = g;
    best.result.from_warm_start = true;
  }
}

// One RunNlp: its settings, the NLP's structure (built on the first restart that runs: for 1920
// states and observations it takes seconds and 0.5 GB, not worth building past the limit), the
// QMDP values (on the first belief-grounded start) and the best results so far.
class NlpRun {
 public:
  NlpRun(const ir::Model& m, const SolverOptions& opts, const StopControl& stop, const core::PolicyGraph* warm)
      : m_(m),
        co_(opts.controller),
        stop_(stop),
        warm_(warm && warm->num_nodes() > 0 ? warm : nullptr),
        N_(std::max(1, co_.max_nodes.value_or(co_.nlp_max_nodes))),
        layout_(m, N_),
        eval_(EvaluateUnder(stop)),  // bounded past the limit
        progress_(opts.progress) {}

  int nodes() const { return N_; }
  Best& best() { return best_; }

  // Restart r's start near a deterministic graph: the warm start first (restart 0, its start
  // node first), then belief-grounded starts (even k), which give the NLP a controller that
  // already acts on beliefs it can reach, and purely random ones (odd k), for diversity. A
  // belief-grounded start competes itself (polished), so a restart never returns less than where
  // it started.
  core::StochasticController Start(int r, uint64_t seed, NlpRestart& rec) {
    core::PolicyGraph base;
    const core::PolicyGraph* basep = nullptr;
    if (r == 0 && warm_) {
      base = StartFirst(*warm_, N_);
      basep = &base;
    }
    const int k = r - (warm_ ? 1 : 0);
    double peak = co_.nlp.random_peak;
    rec.kind = k < 0 ? "warm" : k % 2 == 0 ? "belief" : "random";
    if (k >= 0 && k % 2 == 0) {
      if (qmdp_.size() == 0) qmdp_ = QmdpValues(m_);
      base = BeliefGroundedController(m_, qmdp_, N_, seed, co_.nlp.belief_walks_per_node);
      basep = &base;
      peak = co_.nlp.belief_peak;
      core::PolicyGraph polished = Polish(m_, base, stop_, co_.polish);
      auto pev = core::Evaluate(m_, polished, eval_);
      if (pev) rec.start_value = pev->value_at_start;
      if (pev) best_.Deterministic(polished, pev->value_at_start);
    }
    return RandomController(m_, N_, seed, basep, peak);
  }

  // Ipopt from c0 with its exact values (a feasible point); the optimum back to a controller,
  // and its rounding polished, both evaluated exactly and recorded. No solution (Ipopt failed,
  // or was cut off at the limit) records nothing.
  std::optional<diag::Diagnostic> Optimize(int r, const core::StochasticController& c0, NlpRestart rec) {
    auto ev0 = core::Evaluate(m_, c0, eval_);
    if (!ev0) return ev0.take_error();
    if (!structure_) structure_ = AnalyzeNlp(m_, N_);
    auto outcome = SolveNlp(m_, *structure_, layout_.Pack(c0, ev0->V), co_.nlp, stop_);
    if (!outcome) return outcome.take_error();
    if (outcome->x.empty()) return std::nullopt;
    const core::StochasticController c = layout_.Unpack(outcome->x, c0);
    auto ev = core::Evaluate(m_, c, eval_);
    if (!ev) return ev.take_error();
    const double sv = ev->value_at_start;
    core::PolicyGraph g = Polish(m_, Determinize(c), stop_, co_.polish);
    auto dev = core::Evaluate(m_, g, eval_);
    if (!dev) return dev.take_error();
    progress_.Report("nlp: restart " + std::to_string(r) + ", " + std::to_string(N_) + " nodes, NLP " +
                         std::to_string(outcome->objective) + ", stochastic " + std::to_string(sv) +
                         ", deterministic " + std::to_string(dev->value_at_start),
                     true);
    best_.result.restarts = r + 1;
    rec.stochastic_value = sv;
    rec.deterministic_value = dev->value_at_start;
    best_.result.log.push_back(rec);
    if (sv > best_.result.stochastic_value) {
      best_.result.stochastic_value = sv;
      best_.result.stochastic = c;
    }
    best_.Deterministic(g, dev->value_at_start);
    return std::nullopt;
  }

 private:
  const ir::Model& m_;
  const ControllerOptions& co_;
  const StopControl& stop_;
  const core::PolicyGraph* warm_;  // null: none, or empty
  const int N_;
  const VariableLayout layout_;
  const core::EvaluateOptions eval_;
  Progress progress_;
  std::shared_ptr<const NlpStructure> structure_;
  Eigen::MatrixXd qmdp_;
  Best best_;
};

}  // namespace

diag::Expected<NlpResult> RunNlp(const ir::Model& m, const SolverOptions& opts, const StopControl& stop,
                                 const core::PolicyGraph* warm_start) {
  if (m.discount >= 1.0) return diag::Error("nlp needs a discount below 1");
  NlpRun run(m, opts, stop, warm_start);
  core::SplitMix64 root(opts.seed);
  for (int r = 0; r < opts.controller.nlp.restarts && (!stop.ShouldStop() || (r == 0 && !warm_start)); ++r) {
    const uint64_t seed = root.Next();
    NlpRestart rec;
    const core::StochasticController c0 = run.Start(r, seed, rec);
    if (auto error = run.Optimize(r, c0, rec)) return std::move(*error);
  }
  // The warm start itself competes, so the result is never worse than it.
  if (warm_start && warm_start->num_nodes() > 0 && warm_start->num_nodes() <= run.nodes())
    ConsiderWarmStart(m, *warm_start, opts.controller.polish, stop, run.best());
  if (run.best().result.deterministic.num_nodes() == 0) return diag::Error("nlp: Ipopt returned no solution");
  return std::move(run.best().result);
}

}  // namespace ipomdpc::solve::controller
