#include "sema/planner.hpp"

#include <algorithm>
#include <cmath>
#include <map>

#include "ir/model.hpp"
#include "sema/lower.hpp"

namespace ipomdpc::sema {

std::vector<double> Softmax(const std::vector<double>& q, double rationality) {
  std::vector<double> p(q.size(), 0.0);
  if (q.empty()) return p;
  const double top = *std::max_element(q.begin(), q.end());
  double sum = 0;
  for (size_t a = 0; a < q.size(); ++a) {
    // exp(-inf) = 0 at an infinite rationality: the maxima alone, evenly.
    const double x = rationality * (q[a] - top);
    p[a] = q[a] == top ? 1.0 : std::exp(x);
    sum += p[a];
  }
  for (double& x : p) x /= sum;
  return p;
}

namespace {

constexpr int kMaxSweeps = 1'000'000;
constexpr double kSameBelief = 1e-9;  // L1 distance under which two beliefs share a node

std::vector<int> Strides(const Program& p) {
  const int k = static_cast<int>(p.comps.size());
  std::vector<int> stride(k, 1);
  for (int c = k - 2; c >= 0; --c) stride[c] = stride[c + 1] * p.comps[c + 1].size();
  return stride;
}

void Decode(const Program& p, const std::vector<int>& stride, int x, int* idx) {
  for (size_t c = 0; c < p.comps.size(); ++c) idx[c] = (x / stride[c]) % p.comps[c].size();
}

// The human's POMDP for model m (states: task states in TaskIndex order; actions: the human's;
// observations: what it sees of the state entered), from `h` as for SolveMdp. z_of[t]: the
// observation task state t emits.
ir::Model BuildHumanPomdp(const Program& p, const ir::Model& h, int m, const PlannerModel& pm,
                          std::vector<int>& z_of, int& num_z) {
  const std::vector<int> stride = Strides(p);
  const int S = h.num_states(), R = h.num_actions(), k = static_cast<int>(p.comps.size());
  const int hc = p.human_comp, mc = p.model_comp, nh = p.comps[hc].size();
  std::vector<int> idx(k);
  // Representatives: human action 0, model m, node 0, in increasing index = TaskIndex order.
  std::vector<int> rep, task_of(S);
  for (int x = 0; x < S; ++x) {
    Decode(p, stride, x, idx.data());
    task_of[x] = TaskIndex(p, idx.data());
    bool is_rep = idx[hc] == 0 && (mc < 0 || idx[mc] == m) && (p.node_comp < 0 || idx[p.node_comp] == 0);
    if (is_rep) rep.push_back(x);
  }
  const int T = static_cast<int>(rep.size());
  ir::Model out;
  out.name = p.name + "." + p.model_names[m];
  out.format = "ipomdp";
  out.discount = pm.discount;
  out.actions = p.comps[hc].labels;
  num_z = 1;
  for (int c : pm.observes) num_z *= p.comps[c].size();
  z_of.assign(T, 0);
  out.states.reserve(T);
  for (int t = 0; t < T; ++t) {
    Decode(p, stride, rep[t], idx.data());
    z_of[t] = HumanObservation(p, pm, idx.data());
    std::string name;
    for (int c = 0; c < k; ++c)
      if (p.comps[c].kind == Component::kFactor && p.comps[c].size() > 1)
        name += (name.empty() ? "" : "/") + p.comps[c].labels[idx[c]];
    out.states.push_back(name.empty() ? "s" + std::to_string(t) : name);
  }
  for (int z = 0; z < num_z; ++z) {
    std::string name;
    int rest = z;
    for (size_t i = pm.observes.size(); i-- > 0;) {
      const Component& c = p.comps[pm.observes[i]];
      name = c.labels[rest % c.size()] + (name.empty() ? "" : "/") + name;
      rest /= c.size();
    }
    out.observations.push_back(name.empty() ? "none" : name);
  }
  out.R = Eigen::MatrixXd::Zero(T, nh);
  for (int a = 0; a < nh; ++a) {
    std::vector<Eigen::Triplet<double, int32_t>> trip, obs;
    for (int t = 0; t < T; ++t) {
      const int x = rep[t] + a * stride[hc];
      for (int r = 0; r < R; ++r) {
        if (pm.assume[r] == 0.0) continue;
        out.R(t, a) += pm.assume[r] * h.R(x, r);
        for (ir::SparseMatrix::InnerIterator it(h.T[r], x); it; ++it)
          trip.emplace_back(t, task_of[it.col()], pm.assume[r] * it.value());
      }
      obs.emplace_back(t, z_of[t], 1.0);
    }
    ir::SparseMatrix Ta(T, T), Oa(T, num_z);
    Ta.setFromTriplets(trip.begin(), trip.end());
    Oa.setFromTriplets(obs.begin(), obs.end());
    out.T.push_back(std::move(Ta));
    out.O.push_back(std::move(Oa));
  }
  // The human's start belief: the task part of the start of model m.
  out.start = Eigen::VectorXd::Zero(T);
  for (int x = 0; x < S; ++x) {
    if (h.start(x) == 0.0) continue;
    Decode(p, stride, x, idx.data());
    if (mc < 0 || idx[mc] == m) out.start(task_of[x]) += h.start(x);
  }
  const double sum = out.start.sum();
  if (sum > 0) out.start /= sum;
  return out;
}

// Merges the controller's equivalent nodes (Moore's partition refinement): nodes with the same
// action distribution whose successors, per action and observation, are equivalent. Node 0
// stays the start; the others are numbered by their first member. Fills pm.nodes, node_policy,
// node_next (from the per-node successors in pm.node_next, `edges` per node) and
// nodes_before_merging.
void Minimize(const std::vector<std::vector<double>>& rows, int edges, PlannerModel& pm) {
  const int n = static_cast<int>(rows.size());
  std::vector<int> cls(n);
  size_t classes = 0;
  {
    std::map<std::vector<double>, int> first;
    for (int i = 0; i < n; ++i) cls[i] = first.emplace(rows[i], static_cast<int>(first.size())).first->second;
    classes = first.size();
  }
  for (;;) {
    std::map<std::vector<int>, int> first;
    std::vector<int> next(n);
    for (int i = 0; i < n; ++i) {
      std::vector<int> key{cls[i]};
      for (int e = 0; e < edges; ++e) key.push_back(cls[pm.node_next[static_cast<size_t>(i) * edges + e]]);
      next[i] = first.emplace(std::move(key), static_cast<int>(first.size())).first->second;
    }
    cls = std::move(next);
    if (first.size() == classes) break;  // refining split no class: stable
    classes = first.size();
  }
  // Classes numbered by their first member: the start's class is 0.
  std::vector<int> number(n, -1), member;
  for (int i = 0; i < n; ++i)
    if (number[cls[i]] < 0) {
      number[cls[i]] = static_cast<int>(member.size());
      member.push_back(i);
    }
  std::vector<int> next;
  std::vector<double> policy;
  for (int i : member) {
    policy.insert(policy.end(), rows[i].begin(), rows[i].end());
    for (int e = 0; e < edges; ++e) next.push_back(number[cls[pm.node_next[static_cast<size_t>(i) * edges + e]]]);
  }
  pm.nodes_before_merging = n;
  pm.nodes = static_cast<int>(member.size());
  pm.node_policy = std::move(policy);
  pm.node_next = std::move(next);
}

// The value at the start belief of the human's stochastic policy in its own problem `h` (the
// task states; PlannerModel::policy_value): at node n (always 0 when it sees everything) in task
// state t it draws a from its row, and moves to next(n, a, z(t')) with the task state t' entered.
// Evaluated by sweeps to 1e-12 of the reward scale.
double EvaluateHumanPolicy(const ir::Model& h, const std::vector<int>& z_of, const PlannerModel& pm) {
  const int S = h.num_states(), A = h.num_actions(), N = pm.partial ? pm.nodes : 1;
  const auto row = [&](int n, int t) {
    return pm.partial ? &pm.node_policy[static_cast<size_t>(n) * A] : &pm.task_policy[static_cast<size_t>(t) * A];
  };
  const auto next = [&](int n, int a, int t2) {
    return pm.partial ? pm.node_next[(static_cast<size_t>(n) * A + a) * pm.human_observations + z_of[t2]] : 0;
  };
  std::vector<double> v(static_cast<size_t>(N) * S, 0.0), w(v.size());
  const double g = h.discount;
  const double scale = std::max(1.0, h.R.cwiseAbs().maxCoeff());
  const double tolerance = 1e-12 * scale * (1.0 - g) / std::max(g, 1e-12);
  for (int sweep = 0; sweep < kMaxSweeps; ++sweep) {
    double change = 0;
    for (int n = 0; n < N; ++n)
      for (int t = 0; t < S; ++t) {
        const double* pa = row(n, t);
        double x = 0;
        for (int a = 0; a < A; ++a) {
          if (pa[a] == 0.0) continue;
          double e = 0;
          for (ir::SparseMatrix::InnerIterator it(h.T[a], t); it; ++it)
            e += it.value() * v[static_cast<size_t>(next(n, a, static_cast<int>(it.col()))) * S + it.col()];
          x += pa[a] * (h.R(t, a) + g * e);
        }
        w[static_cast<size_t>(n) * S + t] = x;
        change = std::max(change, std::fabs(x - v[static_cast<size_t>(n) * S + t]));
      }
    v.swap(w);
    if (change <= tolerance) break;
  }
  double value = 0;
  for (int t = 0; t < S; ++t) value += h.start(t) * v[t];  // node 0
  return value;
}

// Q_MDP of the human's problem `h` with its observations ignored: Q(., a) per action, by value
// iteration until V is within 1e-12 of V_H relative to the reward scale (|V - V*| <= g/(1-g) *
// change). The policy of a planner that sees everything, and the QMDP vectors of one that sees
// part when there is no POMDP solver.
struct MdpSolution {
  std::vector<Eigen::VectorXd> q;
  Eigen::VectorXd v;
  int sweeps = 0;
  double residual = 0;
};

MdpSolution SolveHumanMdp(const ir::Model& h) {
  const int S = h.num_states(), A = h.num_actions();
  MdpSolution out;
  out.v = Eigen::VectorXd::Zero(S);
  out.q.assign(A, Eigen::VectorXd::Zero(S));
  const double g = h.discount;
  const double scale = std::max(1.0, h.R.cwiseAbs().maxCoeff());
  const double tolerance = 1e-12 * scale * (1.0 - g) / std::max(g, 1e-12);
  while (out.sweeps < kMaxSweeps) {
    for (int a = 0; a < A; ++a) out.q[a] = h.R.col(a) + g * (h.T[a] * out.v);
    Eigen::VectorXd next = out.q[0];
    for (int a = 1; a < A; ++a) next = next.cwiseMax(out.q[a]);
    out.residual = (next - out.v).cwiseAbs().maxCoeff();
    out.v = std::move(next);
    ++out.sweeps;
    if (out.residual <= tolerance) break;
  }
  return out;
}

}  // namespace

int TaskIndex(const Program& p, const int* idx) {
  int t = 0;
  for (size_t c = 0; c < p.comps.size(); ++c)
    if (p.comps[c].kind == Component::kFactor) t = t * p.comps[c].size() + idx[c];
  return t;
}

int HumanObservation(const Program& p, const PlannerModel& pm, const int* idx) {
  int z = 0;
  for (int c : pm.observes) z = z * p.comps[c].size() + idx[c];
  return z;
}

void BuildController(const ir::Model& h, const std::vector<int>& z_of, int num_z,
                     const std::vector<Eigen::VectorXd>& vectors, PlannerModel& pm) {
  const int S = h.num_states(), A = h.num_actions();
  const auto value = [&](const Eigen::VectorXd& b) {
    double best = -INFINITY;
    for (const auto& v : vectors) best = std::max(best, v.dot(b));
    return vectors.empty() ? 0.0 : best;
  };
  std::vector<Eigen::VectorXd> beliefs{h.start};
  pm.beliefs_reached = 1;
  pm.merge_distance = 0;
  // The node of belief b: an equal one's, a new one while there is room, else the nearest.
  const auto node_of = [&](const Eigen::VectorXd& b) {
    int nearest = 0;
    double d_min = INFINITY;
    for (size_t n = 0; n < beliefs.size(); ++n) {
      double d = 0;  // L1, given up once it is no nearer
      for (int s = 0; s < S && d < d_min; ++s) d += std::fabs(beliefs[n](s) - b(s));
      if (d < d_min) d_min = d, nearest = static_cast<int>(n);
    }
    if (d_min <= kSameBelief) return nearest;
    ++pm.beliefs_reached;
    if (static_cast<int>(beliefs.size()) < kMaxControllerNodes) {
      beliefs.push_back(b);
      return static_cast<int>(beliefs.size()) - 1;
    }
    pm.merge_distance = std::max(pm.merge_distance, d_min);
    return nearest;
  };
  std::vector<std::vector<double>> q_rows;
  pm.node_next.clear();
  Eigen::VectorXd pred(S), bz = Eigen::VectorXd::Zero(S);
  std::vector<std::vector<int>> emitting(num_z);  // the states that emit each observation
  for (int s = 0; s < S; ++s) emitting[z_of[s]].push_back(s);
  for (size_t n = 0; n < beliefs.size(); ++n) {
    std::vector<double> q(A, 0.0);
    for (int a = 0; a < A; ++a) {
      const Eigen::VectorXd b = beliefs[n];  // a copy: node_of may grow `beliefs`
      pred.setZero();
      for (int s = 0; s < S; ++s) {
        if (b(s) == 0.0) continue;
        for (ir::SparseMatrix::InnerIterator it(h.T[a], s); it; ++it) pred(it.col()) += b(s) * it.value();
      }
      q[a] = h.R.col(a).dot(b);
      for (int z = 0; z < num_z; ++z) {
        const std::vector<int>& emit = emitting[z];
        if (emit.empty()) {  // nothing emits z: the human never sees it
          pm.node_next.push_back(static_cast<int>(n));
          continue;
        }
        double pz = 0;
        for (int s : emit) pz += pred(s);
        // What the human's model calls impossible (the robot did not act as assumed): it starts
        // over from what it sees, every state consistent with it alike.
        for (int s : emit) bz(s) = pz > 0 ? pred(s) / pz : 1.0 / static_cast<double>(emit.size());
        if (pz > 0) q[a] += pm.discount * pz * value(bz);
        pm.node_next.push_back(node_of(bz));
        for (int s : emit) bz(s) = 0.0;
      }
    }
    q_rows.push_back(std::move(q));
  }
  pm.human_observations = num_z;
  std::vector<std::vector<double>> rows;
  for (const auto& q : q_rows) rows.push_back(Softmax(q, pm.rationality));
  Minimize(rows, A * num_z, pm);
}

std::optional<diag::Diagnostic> PlanHumanModels(Program& p, const PlannerSolver& solve) {
  // The task dynamics with the human's reward. The human's next action is drawn uniformly there
  // (every planner still unsolved); the human's problem reads only the task part of each
  // successor, so that choice does not matter.
  Program human = p;
  for (size_t m = 0; m < p.planners.size(); ++m) {
    if (!p.planners[m]) continue;
    PlannerModel& pm = *p.planners[m];
    human.rewards = pm.rewards;
    diag::Sink scratch;  // its warnings are the robot model's, reported when that is lowered
    auto h = LowerProgram(human, scratch);
    if (!h) return h.take_error();
    std::vector<int> z_of;
    int num_z = 1;
    ir::Model pomdp = BuildHumanPomdp(p, *h, static_cast<int>(m), pm, z_of, num_z);
    pm.task_states = pomdp.num_states();
    if (!pm.partial) {
      const MdpSolution mdp = SolveHumanMdp(pomdp);
      pm.iterations = mdp.sweeps;
      pm.residual = mdp.residual;
      pm.optimal_value = mdp.v.dot(pomdp.start);
      const int nh = pomdp.num_actions();
      pm.task_policy.assign(static_cast<size_t>(pm.task_states) * nh, 0.0);
      std::vector<double> q(nh);
      for (int t = 0; t < pm.task_states; ++t) {
        for (int a = 0; a < nh; ++a) q[a] = mdp.q[a](t);
        const std::vector<double> pa = Softmax(q, pm.rationality);
        std::copy(pa.begin(), pa.end(), pm.task_policy.begin() + static_cast<ptrdiff_t>(t) * nh);
      }
      pm.policy_value = EvaluateHumanPolicy(pomdp, z_of, pm);
      continue;
    }
    const std::string what = "planner model '" + p.model_names[m] + "' of '" + p.human_name + "'";
    diag::Expected<PlannerSolution> solution = diag::Error("");
    if (solve) {
      solution = solve(pomdp, what);
    } else {  // sema on its own (tests, fuzzing): the QMDP vectors, an upper bound on V_H
      MdpSolution mdp = SolveHumanMdp(pomdp);
      PlannerSolution qmdp;
      qmdp.lower = qmdp.upper = mdp.v.dot(pomdp.start);
      qmdp.vectors = std::move(mdp.q);
      qmdp.solver = "QMDP vectors (no POMDP solver: sema on its own)";
      solution = std::move(qmdp);
    }
    if (!solution) return solution.take_error();
    pm.solver = solution->solver;
    pm.lower = solution->lower;
    pm.upper = solution->upper;
    BuildController(pomdp, z_of, num_z, solution->vectors, pm);
    pm.policy_value = EvaluateHumanPolicy(pomdp, z_of, pm);
  }
  if (p.node_comp >= 0) {
    int nodes = 1;
    for (const auto& pm : p.planners)
      if (pm && pm->partial) nodes = std::max(nodes, pm->nodes);
    Component& c = p.comps[p.node_comp];
    c.labels.clear();
    for (int n = 0; n < nodes; ++n) c.labels.push_back("n" + std::to_string(n));
  }
  return std::nullopt;
}

}  // namespace ipomdpc::sema
