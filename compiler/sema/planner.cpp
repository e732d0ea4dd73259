#include "sema/planner.hpp"

#include <algorithm>
#include <cmath>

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

// The human's MDP for model m, solved; fills pm.policy over every interactive state.
void Solve(const Program& p, const ir::Model& h, int m, PlannerModel& pm) {
  const int k = static_cast<int>(p.comps.size());
  std::vector<int> stride(k, 1);
  for (int c = k - 2; c >= 0; --c) stride[c] = stride[c + 1] * p.comps[c + 1].size();
  const int S = h.num_states(), A = static_cast<int>(h.actions.size());
  const int hc = p.human_comp, mc = p.model_comp;
  const int nh = p.comps[hc].size();
  const auto idx = [&](int x, int c) { return (x / stride[c]) % p.comps[c].size(); };
  // key(x): the task state of x, as the index of its state with human action 0 and model m.
  const auto key = [&](int x) {
    int t = x - idx(x, hc) * stride[hc];
    if (mc >= 0) t += (m - idx(x, mc)) * stride[mc];
    return t;
  };
  std::vector<int> tasks;  // the human MDP's states
  for (int x = 0; x < S; ++x)
    if (key(x) == x) tasks.push_back(x);
  pm.task_states = static_cast<int>(tasks.size());
  // Expected reward per (task state, human action), over the robot's assumed actions.
  std::vector<double> R(static_cast<size_t>(S) * nh, 0.0), V(S, 0.0), Vn(S, 0.0), Q(static_cast<size_t>(S) * nh, 0.0);
  for (int t : tasks)
    for (int a = 0; a < nh; ++a)
      for (int r = 0; r < A; ++r) R[static_cast<size_t>(t) * nh + a] += pm.assume[r] * h.R(t + a * stride[hc], r);
  const double g = pm.discount;
  double scale = 1.0;
  for (double r : R) scale = std::max(scale, std::fabs(r));
  // Stop when V is within 1e-12 of V_H relative to the reward scale: |V - V*| <= g/(1-g) * change.
  const double tolerance = 1e-12 * scale * (1.0 - g) / std::max(g, 1e-12);
  int sweep = 0;
  double change = 0;
  for (; sweep < kMaxSweeps; ++sweep) {
    change = 0;
    for (int t : tasks) {
      double best = -INFINITY;
      for (int a = 0; a < nh; ++a) {
        const int x = t + a * stride[hc];
        double q = R[static_cast<size_t>(t) * nh + a];
        for (int r = 0; r < A; ++r) {
          if (pm.assume[r] == 0.0) continue;
          double e = 0;
          for (ir::SparseMatrix::InnerIterator it(h.T[r], x); it; ++it) e += it.value() * V[key(it.col())];
          q += g * pm.assume[r] * e;
        }
        Q[static_cast<size_t>(t) * nh + a] = q;
        best = std::max(best, q);
      }
      Vn[t] = best;
      change = std::max(change, std::fabs(best - V[t]));
    }
    for (int t : tasks) V[t] = Vn[t];
    if (change <= tolerance) {
      ++sweep;
      break;
    }
  }
  pm.iterations = sweep;
  pm.residual = change;
  pm.policy.assign(static_cast<size_t>(S) * nh, 0.0);
  std::vector<double> q(nh);
  for (int x = 0; x < S; ++x) {
    const int t = key(x);
    for (int a = 0; a < nh; ++a) q[a] = Q[static_cast<size_t>(t) * nh + a];
    const std::vector<double> pa = Softmax(q, pm.rationality);
    std::copy(pa.begin(), pa.end(), pm.policy.begin() + static_cast<size_t>(x) * nh);
  }
}

}  // namespace

std::optional<diag::Diagnostic> PlanHumanModels(Program& p) {
  for (size_t m = 0; m < p.planners.size(); ++m) {
    if (!p.planners[m]) continue;
    PlannerModel& pm = *p.planners[m];
    // The task dynamics with the human's reward. The human's next action is drawn uniformly
    // there (or by a planner solved before this one); Solve reads only the task part of each
    // successor, so that choice does not matter. The discount is the planner's own (Solve's).
    Program human = p;
    human.rewards = pm.rewards;
    diag::Sink scratch;  // its warnings are the robot model's, reported when that is lowered
    auto h = LowerProgram(human, scratch);
    if (!h) return h.take_error();
    Solve(p, *h, static_cast<int>(m), pm);
  }
  return std::nullopt;
}

}  // namespace ipomdpc::sema
