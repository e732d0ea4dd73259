// Lowering: sema::Program -> ir::Model, by evaluating every rule at every interactive state.

#include "sema/lower.hpp"
#include "sema/planner.hpp"

#include <algorithm>
#include <climits>
#include <cmath>
#include <functional>

#include "ir/dbn.hpp"
#include "parse/ipomdp/parser.hpp"
#include "sema/eval.hpp"
#include "sema/size_limit.hpp"

namespace ipomdpc::sema {

namespace {

using diag::Diagnostic;
using Loc = ast::Location;

struct Failure {
  Diagnostic d;
};

constexpr double kSumTolerance = 1e-9;

std::string Num(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.10g", std::isnan(v) ? std::fabs(v) : v);  // "nan", never "-nan"
  return buf;
}

// A sparse distribution over one component's values, accumulated in a dense scratch array.
struct Acc {
  std::vector<double> prob;
  std::vector<int> touched;
  void Reset(int n) {
    if (static_cast<int>(prob.size()) < n) prob.assign(n, 0.0);
    for (int i : touched) prob[i] = 0.0;
    touched.clear();
  }
  void Add(int i, double p) {
    if (prob[i] == 0.0) touched.push_back(i);
    prob[i] += p;
  }
  // Sorted (index, probability) pairs with p > 0.
  void Take(std::vector<std::pair<int, double>>& out) {
    std::sort(touched.begin(), touched.end());
    out.clear();
    for (int i : touched)
      if (prob[i] > 0.0) out.push_back({i, prob[i]});
  }
};

class Lowerer {
 public:
  Lowerer(const Program& p, DbnReads reads, diag::Sink& sink)
      : p_(p), sink_(sink), dbn_(p, std::move(reads), static_cast<int>(p.robot_actions.size())) {
    const int k = static_cast<int>(p_.comps.size());
    stride_.assign(k, 1);
    for (int c = k - 2; c >= 0; --c) stride_[c] = stride_[c + 1] * p_.comps[c + 1].size();
    num_states_ = k == 0 ? 1 : stride_[0] * p_.comps[0].size();
    acc_.resize(k);
    dists_.resize(k);
    const int ko = static_cast<int>(p_.observations.size());
    obs_stride_.assign(ko, 1);
    for (int c = ko - 2; c >= 0; --c) obs_stride_[c] = obs_stride_[c + 1] * ObsSize(c + 1);
    num_obs_ = ko == 0 ? 1 : obs_stride_[0] * ObsSize(0);
    obs_acc_.resize(ko);
    obs_dists_.resize(ko);
    // A factor of one value is a constant (e.g. a range 0..n-1 at n = 1): it adds nothing to the
    // names or the structure, so a model keeps its IR when a size parameter collapses a factor.
    // The mixed-radix index is the same with or without it (its stride factor is 1).
    named_.assign(k, true);
    for (int c = 0; c < k; ++c) named_[c] = !IsConstantFactor(c);
    if (std::none_of(named_.begin(), named_.end(), [](bool b) { return b; })) named_.assign(k, true);
    obs_named_.assign(ko, true);
    for (int o = 0; o < ko; ++o) obs_named_[o] = !IsConstantFactor(p_.observations[o].of);
    if (std::none_of(obs_named_.begin(), obs_named_.end(), [](bool b) { return b; })) obs_named_.assign(ko, true);
  }

  ir::Model Run() {
    ir::Model m;
    m.name = p_.name;
    m.format = "ipomdp";
    m.discount = p_.discount;
    m.horizon = p_.horizon;
    m.values = ir::Values::kReward;
    const int S = num_states_, A = static_cast<int>(p_.robot_actions.size());
    const int k = static_cast<int>(p_.comps.size());
    m.states.reserve(S);
    std::vector<int> idx(k);
    for (int s = 0; s < S; ++s) {
      Decode(s, idx.data());
      m.states.push_back(StateName(idx.data()));
    }
    m.actions = p_.robot_actions;
    BuildObservationNames(m);
    BuildStart(m);
    m.R = Eigen::MatrixXd::Zero(S, A);
    std::vector<int> next(k);
    for (int a = 0; a < A; ++a) {
      std::vector<int32_t> outer(S + 1, 0), inner;
      std::vector<double> values;
      for (int s = 0; s < S; ++s) {
        Decode(s, idx.data());
        Env env{idx.data(), nullptr, a};
        size_t row_begin = values.size();
        NextDistributions(env);
        for (int c = 0; c < k; ++c) dbn_.RecordTransition(a, c, idx.data(), dists_[c]);
        AppendProduct(dists_, stride_, inner, values);
        if (values.size() > static_cast<size_t>(INT32_MAX))
          Fail(p_.model_loc, "action '" + p_.robot_actions[a] + "' has more than 2^31 transition nonzeros");
        outer[s + 1] = static_cast<int32_t>(values.size());
        // Rewards: terms on (s, a) directly, terms on s' as the expectation over this row.
        double r = 0.0;
        for (const auto& term : p_.rewards) {
          if (!term.body.uses_next) {
            r += term.sign * EvalReward(term, env);
            continue;
          }
          double e = 0.0;
          for (size_t j = row_begin; j < values.size(); ++j) {
            Decode(inner[j], next.data());
            Env env2{idx.data(), next.data(), a};
            e += values[j] * EvalReward(term, env2);
          }
          r += term.sign * e;
        }
        m.R(s, a) = r;
      }
      m.T.push_back(ToSparse(S, S, outer, inner, values));
      m.O.push_back(BuildObservations(a));
    }
    FillStructure(m);
    m.dbn = FinishDbn();
    Warn(m);
    return m;
  }

 private:
  int ObsSize(int o) const { return p_.comps[p_.observations[o].of].size(); }
  bool IsConstantFactor(int c) const {
    return (p_.comps[c].kind == Component::kFactor || p_.comps[c].kind == Component::kHumanNode) &&
           p_.comps[c].size() == 1;
  }

  void Decode(int s, int* idx) const {
    for (size_t c = 0; c < p_.comps.size(); ++c) {
      idx[c] = s / stride_[c];
      s %= stride_[c];
    }
  }

  std::string StateName(const int* idx) const {
    std::string n;
    for (size_t c = 0; c < p_.comps.size(); ++c) {
      if (!named_[c]) continue;
      if (!n.empty()) n += '/';
      n += p_.comps[c].labels[idx[c]];
    }
    return n;
  }

  static ir::SparseMatrix ToSparse(int rows, int cols, std::vector<int32_t>& outer, std::vector<int32_t>& inner,
                                   std::vector<double>& values) {
    Eigen::Map<const ir::SparseMatrix> map(rows, cols, static_cast<int32_t>(values.size()), outer.data(),
                                           inner.data(), values.data());
    ir::SparseMatrix m = map;
    std::vector<int32_t>().swap(inner);
    std::vector<double>().swap(values);
    return m;
  }

  // Appends the product of per-component distributions (first component most significant) as
  // one sorted row.
  static void AppendProduct(const std::vector<std::vector<std::pair<int, double>>>& dists,
                            const std::vector<int>& stride, std::vector<int32_t>& inner,
                            std::vector<double>& values) {
    const size_t k = dists.size();
    if (k == 0) {
      inner.push_back(0);
      values.push_back(1.0);
      return;
    }
    std::vector<size_t> pos(k, 0);
    for (const auto& d : dists)
      if (d.empty()) return;
    for (;;) {
      int col = 0;
      double p = 1.0;
      for (size_t c = 0; c < k; ++c) {
        col += dists[c][pos[c]].first * stride[c];
        p *= dists[c][pos[c]].second;
      }
      if (p > 0.0) {
        inner.push_back(col);
        values.push_back(p);
      }
      size_t c = k;
      while (c > 0) {
        --c;
        if (++pos[c] < dists[c].size()) break;
        pos[c] = 0;
        if (c == 0) return;
      }
    }
  }

  // ---- Evaluation with error context -------------------------------------------------------
  struct Where {
    enum Kind { kTransition, kObservation, kStart, kReward } kind;
    const std::string* origin;
    const Env* env;
  };

  std::string Describe(const Where& w) const {
    std::string s = "in " + *w.origin;
    if (!conds_.empty()) {
      s += ", case '" + *conds_.back() + "'";
    }
    switch (w.kind) {
      case Where::kTransition:
      case Where::kReward:
        s += ", e.g. in state '" + StateName(w.env->cur) + "' with action '" + p_.robot_actions[w.env->action] + "'";
        if (w.env->next) s += " going to '" + StateName(w.env->next) + "'";
        break;
      case Where::kObservation:
        s += ", e.g. on entering state '" + StateName(w.env->cur) + "' after action '" +
             p_.robot_actions[w.env->action] + "'";
        break;
      case Where::kStart:
        break;
    }
    return s;
  }

  [[noreturn]] void Fail(const Loc& loc, std::string message) { throw Failure{diag::Error(loc, std::move(message))}; }

  // Picks the rule of a block that applies at env (exactly one, or `otherwise`).
  const CRule& Choose(const CBody& b, const Env& env, const Where& w, bool allow_none, bool& none) {
    const CRule* chosen = nullptr;
    const CRule* otherwise = nullptr;
    none = false;
    for (const CRule& r : b.rules) {
      if (!r.condition) {
        otherwise = &r;
        continue;
      }
      if (Eval(*r.condition, env) == 0.0) continue;
      if (chosen) {
        Diagnostic d = diag::Error(r.loc, "this case overlaps an earlier one: both '" + chosen->condition_text +
                                              "' and '" + r.condition_text + "' apply " + Describe(w));
        d.notes.push_back(diag::Note(chosen->loc, "the earlier case is here"));
        throw Failure{std::move(d)};
      }
      chosen = &r;
    }
    if (!chosen) chosen = otherwise;
    if (!chosen) {
      if (allow_none) {
        none = true;
        return b.rules.front();
      }
      Fail(b.loc, "no case applies " + Describe(w) + "; add a case or 'otherwise'");
    }
    return *chosen;
  }

  int ToIndex(double v, const Component& tc, const Loc& loc, const Where& w) {
    if (tc.type.kind == Type::kInt) {
      if (!(std::isfinite(v) && v == std::floor(v)))
        Fail(loc, "the value " + Num(v) + " of '" + tc.name + "' is not an integer " + Describe(w));
      double i = v - tc.lo;
      if (i < 0 || i >= tc.size())
        Fail(loc, "the value " + Num(v) + " is outside the domain " + std::to_string(tc.lo) + ".." +
                      std::to_string(tc.lo + tc.size() - 1) + " of '" + tc.name + "' " + Describe(w) +
                      (w.kind == Where::kStart ? std::string()  // a start value is a constant: just a wrong one
                                               : "; write clamp(...) to saturate"));
      return static_cast<int>(i);
    }
    return static_cast<int>(v);
  }

  void EvalDist(const CBody& b, const Env& env, const Component& tc, Acc& acc, const Where& w) {
    if (b.is_block) {
      bool none;
      const CRule& r = Choose(b, env, w, false, none);
      if (r.condition) conds_.push_back(&r.condition_text);
      EvalDist(r.body[0], env, tc, acc, w);
      if (r.condition) conds_.pop_back();
      return;
    }
    const CDist& d = b.dist;
    switch (d.kind) {
      case CDist::kUniform: {
        double p = 1.0 / tc.size();
        for (int i = 0; i < tc.size(); ++i) acc.Add(i, p);
        return;
      }
      case CDist::kValue:
        acc.Add(ToIndex(Eval(d.value, env), tc, d.value_loc, w), 1.0);
        return;
      case CDist::kLiteral: {
        double sum = 0.0;
        for (const auto& e : d.entries) {
          double p = Eval(e.probability, env);
          if (!std::isfinite(p) || p < 0.0 || p > 1.0 + kSumTolerance)
            Fail(e.loc, "the probability " + Num(p) + " is not in [0, 1] " + Describe(w));
          sum += p;
          if (p == 0.0) continue;  // an outcome that cannot happen need not be in the domain
          acc.Add(ToIndex(Eval(e.value, env), tc, e.value_loc, w), p);
        }
        if (std::fabs(sum - 1.0) > kSumTolerance)
          Fail(d.loc, "the probabilities sum to " + Num(sum) + ", not 1, " + Describe(w));
        return;
      }
    }
  }

  double EvalReward(const RewardTerm& t, const Env& env) {
    Where w{Where::kReward, &t.name, &env};
    const CBody* b = &t.body;
    while (b->is_block) {
      bool none;
      const CRule& r = Choose(*b, env, w, true, none);
      if (none) return 0.0;
      b = &r.body[0];
    }
    double v = Eval(b->dist.value, env);
    if (!std::isfinite(v)) {
      std::string origin = "reward '" + t.name + "'";
      Where w2{Where::kReward, &origin, &env};
      Fail(b->dist.value_loc, "the value is not finite " + Describe(w2));
    }
    return v;
  }

  void NextDistributions(const Env& env) {
    for (size_t c = 0; c < p_.comps.size(); ++c) NextDistribution(static_cast<int>(c), env);
  }

  // P(s'_c | s, a) into dists_[c].
  void NextDistribution(int c, const Env& env) {
    const Component& comp = p_.comps[c];
    auto& out = dists_[c];
    if (comp.kind == Component::kModel || (comp.kind == Component::kFactor && !p_.transitions[c])) {
      out.assign(1, {env.cur[c], 1.0});
      return;
    }
    Acc& acc = acc_[c];
    acc.Reset(comp.size());
    const int m = p_.model_comp >= 0 ? env.cur[p_.model_comp] : 0;
    const PlannerModel* pm = comp.kind == Component::kFactor || m >= static_cast<int>(p_.planners.size()) || !p_.planners[m]
                                 ? nullptr
                                 : &*p_.planners[m];
    // A planner that sees part of the state: its controller's node after the current step
    // (sema/planner.hpp); a node past the model's own count (another planner's) is read as 0.
    const auto next_node = [&]() {
      int n = env.cur[p_.node_comp];
      if (n >= pm->nodes) n = 0;
      const int a = env.cur[p_.human_comp];
      return pm->node_next[(static_cast<size_t>(n) * p_.comps[p_.human_comp].size() + a) * pm->human_observations +
                           HumanObservation(p_, *pm, env.cur)];
    };
    if (comp.kind == Component::kHumanNode) {
      out.assign(1, {pm && pm->partial && !pm->node_next.empty() ? next_node() : 0, 1.0});
      return;
    }
    if (comp.kind == Component::kHumanAction) {
      const double* row = nullptr;  // a planner's policy, solved before lowering
      if (pm && !pm->partial && !pm->task_policy.empty())
        row = pm->task_policy.data() + static_cast<size_t>(TaskIndex(p_, env.cur)) * comp.size();
      else if (pm && pm->partial && !pm->node_policy.empty())
        row = pm->node_policy.data() + static_cast<size_t>(next_node()) * comp.size();
      if (row) {
        for (int a = 0; a < comp.size(); ++a)
          if (row[a] > 0.0) acc.Add(a, row[a]);
        acc.Take(out);
        return;
      }
      std::string origin = "model '" + p_.model_names[m] + "' of '" + p_.human_name + "'";
      Where w{Where::kTransition, &origin, &env};
      EvalDist(p_.policies[m], env, comp, acc, w);
    } else {
      Where w{Where::kTransition, &p_.transition_origin[c].what, &env};
      EvalDist(*p_.transitions[c], env, comp, acc, w);
    }
    acc.Take(out);
  }

  // The DBN: components whose recorded parents were refuted are recorded again at every (s, a).
  std::shared_ptr<const ir::Dbn> FinishDbn() {
    const int S = num_states_, A = static_cast<int>(p_.robot_actions.size());
    const std::vector<int> trans = dbn_.RefutedTransitions(), obs = dbn_.RefutedObservations();
    std::vector<int> idx(p_.comps.size());
    for (int a = 0; a < A && !(trans.empty() && obs.empty()); ++a)
      for (int s = 0; s < S; ++s) {
        Decode(s, idx.data());
        Env env{idx.data(), nullptr, a};
        for (int c : trans) {
          NextDistribution(c, env);
          dbn_.RecordTransition(a, c, idx.data(), dists_[c]);
        }
        for (int o : obs) {
          ObservationDistribution(o, env);
          dbn_.RecordObservation(a, o, idx.data(), obs_dists_[o]);
        }
      }
    return dbn_.Finish();
  }

  // ---- Observations and start ---------------------------------------------------------------
  void BuildObservationNames(ir::Model& m) const {
    const int ko = static_cast<int>(p_.observations.size());
    if (ko == 0) {
      m.observations = {"none"};
      return;
    }
    m.observations.reserve(num_obs_);
    for (int z = 0; z < num_obs_; ++z) {
      std::string n;
      int rest = z;
      for (int o = 0; o < ko; ++o) {
        const int v = rest / obs_stride_[o];
        rest %= obs_stride_[o];
        if (!obs_named_[o]) continue;
        if (!n.empty()) n += '/';
        n += p_.comps[p_.observations[o].of].labels[v];
      }
      m.observations.push_back(std::move(n));
    }
  }

  // P(z_o | s', a) into obs_dists_[o]; env.cur is the state entered.
  void ObservationDistribution(int o, const Env& env) {
    const ObsComponent& oc = p_.observations[o];
    if (!oc.noise) {
      obs_dists_[o].assign(1, {env.cur[oc.of], 1.0});
      return;
    }
    const Component& tc = p_.comps[oc.of];
    obs_acc_[o].Reset(tc.size());
    std::string origin = "observation '" + oc.name + "'";
    Where w{Where::kObservation, &origin, &env};
    EvalDist(*oc.noise, env, tc, obs_acc_[o], w);
    obs_acc_[o].Take(obs_dists_[o]);
  }

  ir::SparseMatrix BuildObservations(int a) {
    const int S = num_states_;
    std::vector<int32_t> outer(S + 1, 0), inner;
    std::vector<double> values;
    std::vector<int> idx(p_.comps.size());
    for (int s = 0; s < S; ++s) {
      Decode(s, idx.data());
      Env env{idx.data(), nullptr, a};
      for (size_t o = 0; o < p_.observations.size(); ++o) {
        ObservationDistribution(static_cast<int>(o), env);
        dbn_.RecordObservation(a, static_cast<int>(o), idx.data(), obs_dists_[o]);
      }
      AppendProduct(obs_dists_, obs_stride_, inner, values);
      outer[s + 1] = static_cast<int32_t>(values.size());
    }
    return ToSparse(S, num_obs_, outer, inner, values);
  }

  void BuildStart(ir::Model& m) {
    std::vector<std::vector<std::pair<int, double>>> dists(p_.comps.size());
    Env env{};
    for (size_t c = 0; c < p_.comps.size(); ++c) {
      const Component& comp = p_.comps[c];
      if (comp.kind == Component::kModel) {
        for (size_t j = 0; j < p_.model_priors.size(); ++j)
          if (p_.model_priors[j] > 0) dists[c].push_back({static_cast<int>(j), p_.model_priors[j]});
        continue;
      }
      if (comp.kind == Component::kHumanNode) {  // every controller starts at its node 0
        dists[c].push_back({0, 1.0});
        continue;
      }
      acc_[c].Reset(comp.size());
      std::string origin = "the start distribution of '" + comp.name + "'";
      Where w{Where::kStart, &origin, &env};
      EvalDist(*p_.start[c], env, comp, acc_[c], w);
      acc_[c].Take(dists[c]);
    }
    std::vector<int32_t> inner;
    std::vector<double> values;
    AppendProduct(dists, stride_, inner, values);
    m.start = Eigen::VectorXd::Zero(num_states_);
    for (size_t j = 0; j < inner.size(); ++j) m.start(inner[j]) = values[j];
  }

  void FillStructure(ir::Model& m) const {
    ir::Structure st;
    for (size_t c = 0; c < p_.comps.size(); ++c)
      if (named_[c]) st.state_factors.push_back({p_.comps[c].name, p_.comps[c].labels});
    for (size_t o = 0; o < p_.observations.size(); ++o)
      if (obs_named_[o])
        st.observation_factors.push_back({p_.observations[o].name, p_.comps[p_.observations[o].of].labels});
    auto join = [](const std::vector<std::string>& v) {
      std::string s;
      for (size_t i = 0; i < v.size(); ++i) s += (i ? ", " : "") + v[i];
      return s;
    };
    st.notes.push_back("planning agent '" + p_.robot_name + "': actions " + join(p_.robot_actions));
    if (p_.human_comp >= 0) {
      const Component& h = p_.comps[p_.human_comp];
      std::string line = "modelled agent '" + p_.human_name + "': actions " + join(h.labels) + "; " +
                         std::to_string(p_.model_names.size()) + " model(s) P(a'|s,a): ";
      for (size_t j = 0; j < p_.model_names.size(); ++j)
        line += (j ? ", " : "") + p_.model_names[j] + " (prior " + Num(p_.model_priors[j]) + ")";
      st.notes.push_back(line);
      // The nesting: each planner's own problem (level 0) and how it was solved.
      for (size_t j = 0; j < p_.planners.size(); ++j) {
        if (!p_.planners[j]) continue;
        const PlannerModel& pm = *p_.planners[j];
        std::string assume;
        for (size_t r = 0; r < pm.assume.size(); ++r)
          if (pm.assume[r] > 0) assume += (assume.empty() ? "" : ", ") + p_.robot_actions[r] + ": " + Num(pm.assume[r]);
        if (pm.partial) {
          std::string sees;
          for (int c : pm.observes) sees += (sees.empty() ? "" : ", ") + p_.comps[c].name;
          st.notes.push_back(
              "model '" + p_.model_names[j] + "' plans (level 0): a POMDP of " + std::to_string(pm.task_states) +
              " states x " + std::to_string(h.size()) + " actions x " + std::to_string(pm.human_observations) +
              " observations (it sees " + (sees.empty() ? std::string("nothing") : sees) + "), discount " +
              Num(pm.discount) + ", assuming " + p_.robot_name + " {" + assume + "}; " + pm.solver + ", bounds [" +
              Num(pm.lower) + ", " + Num(pm.upper) + "] at its start belief; a controller of " +
              std::to_string(pm.nodes) + " node(s) (beliefs reached from the start: " +
              std::to_string(pm.beliefs_reached) +
              (pm.beliefs_reached > pm.nodes_before_merging
                   ? ", the first " + std::to_string(pm.nodes_before_merging) +
                         " kept, the rest sent to the nearest, L1 distance up to " + Num(pm.merge_distance)
                   : std::string()) +
              (pm.nodes < pm.nodes_before_merging
                   ? "; equivalent nodes merged: " + std::to_string(pm.nodes_before_merging) + " to " +
                         std::to_string(pm.nodes)
                   : std::string()) +
              "); P(a'|n) proportional to exp(" + Num(pm.rationality) + " Q_H(n, a')), worth " +
              Num(pm.policy_value) + " at its start belief (exact evaluation)");
          continue;
        }
        st.notes.push_back("model '" + p_.model_names[j] + "' plans (level 0): a fully observed MDP of " +
                           std::to_string(pm.task_states) + " states x " + std::to_string(h.size()) +
                           " actions, discount " + Num(pm.discount) + ", assuming " + p_.robot_name + " {" + assume +
                           "}; value iteration, " + std::to_string(pm.iterations) + " sweeps (last change " +
                           Num(pm.residual) + "); P(a'|s) proportional to exp(" + Num(pm.rationality) +
                           " Q_H(s, a')), worth " + Num(pm.policy_value) +
                           " at its start belief (exact evaluation; the optimum " + Num(pm.optimal_value) + ")");
      }
    }
    std::string sp, constants;
    for (size_t c = 0; c < p_.comps.size(); ++c) {
      if (!named_[c]) {
        constants += (constants.empty() ? "" : ", ") + p_.comps[c].name;
        continue;
      }
      sp += (sp.empty() ? "" : " x ") + p_.comps[c].name + "(" + std::to_string(p_.comps[c].size()) + ")";
    }
    st.notes.push_back("interactive state IS = " + sp + " = " + std::to_string(num_states_) + " states" +
                       (p_.model_comp >= 0 ? " (the model M_j is latent)" : ""));
    if (!constants.empty()) st.notes.push_back("constant factors (one value, left out of the names): " + constants);
    std::string obs;
    for (size_t o = 0; o < p_.observations.size(); ++o) {
      if (!obs_named_[o]) continue;
      obs += (obs.empty() ? "" : " x ") + p_.observations[o].name + (p_.observations[o].noise ? " (noisy)" : " (exact)");
    }
    st.notes.push_back("observation Z = " + (obs.empty() ? std::string("none") : obs) + " = " +
                       std::to_string(num_obs_) + " observations");
    for (const auto& r : p_.rewards) st.notes.push_back(std::string(r.sign < 0 ? "cost '" : "reward '") + r.name + "'");
    m.structure = std::move(st);
  }

  void Warn(const ir::Model& m) {
    const int S = num_states_;
    std::vector<char> seen(S, 0);
    std::vector<int> queue;
    for (int s = 0; s < S; ++s)
      if (m.start(s) > 0) {
        seen[s] = 1;
        queue.push_back(s);
      }
    for (size_t q = 0; q < queue.size(); ++q) {
      int s = queue[q];
      for (const auto& t : m.T)
        for (ir::SparseMatrix::InnerIterator it(t, s); it; ++it)
          if (it.value() > 0 && !seen[it.col()]) {
            seen[it.col()] = 1;
            queue.push_back(static_cast<int>(it.col()));
          }
    }
    // The human's controller node is unreachable in most combinations with the task state (a
    // node stands for a belief, reached only where that belief is): a state counts as
    // unreachable only when no node makes it reachable.
    if (p_.node_comp >= 0 && p_.comps[p_.node_comp].size() > 1) {
      const int ns = stride_[p_.node_comp], nn = p_.comps[p_.node_comp].size();
      for (int s = 0; s < S; ++s) {
        if (seen[s] != 1) continue;
        const int base = s - ((s / ns) % nn) * ns;
        for (int n = 0; n < nn; ++n)
          if (!seen[base + n * ns]) seen[base + n * ns] = 2;
      }
    }
    const int unreachable = static_cast<int>(std::count(seen.begin(), seen.end(), 0));
    if (unreachable > 0) {
      int example = static_cast<int>(std::find(seen.begin(), seen.end(), 0) - seen.begin());
      sink_.Report(diag::Warning(p_.model_loc, "unreachable-state",
                                 std::to_string(unreachable) + " of " + std::to_string(S) +
                                     " interactive states cannot be reached from the start distribution, e.g. '" +
                                     m.states[example] + "'"));
    }
    if (p_.observations.empty()) return;
    std::vector<char> observed(num_obs_, 0);
    for (const auto& o : m.O)
      for (int s = 0; s < S; ++s)
        if (seen[s])
          for (ir::SparseMatrix::InnerIterator it(o, s); it; ++it)
            if (it.value() > 0) observed[it.col()] = 1;
    int never = static_cast<int>(std::count(observed.begin(), observed.end(), 0));
    if (never > 0) {
      int example = static_cast<int>(std::find(observed.begin(), observed.end(), 0) - observed.begin());
      sink_.Report(diag::Warning(p_.observations[0].loc, "never-observed",
                                 std::to_string(never) + " of " + std::to_string(num_obs_) +
                                     " observations can never occur, e.g. '" + m.observations[example] + "'"));
    }
  }

  const Program& p_;
  diag::Sink& sink_;
  std::vector<int> stride_, obs_stride_;
  std::vector<bool> named_, obs_named_;  ///< components that appear in names and the structure
  int num_states_ = 1, num_obs_ = 1;
  std::vector<Acc> acc_, obs_acc_;
  std::vector<std::vector<std::pair<int, double>>> dists_, obs_dists_;
  std::vector<const std::string*> conds_;
  DbnRecorder dbn_;
};

}  // namespace

diag::Expected<ir::Model> LowerProgram(const Program& program, diag::Sink& sink) {
  return LowerProgram(program, AnalyzeReads(program), sink);
}

diag::Expected<ir::Model> LowerProgram(const Program& program, DbnReads reads, diag::Sink& sink) {
  try {
    return Lowerer(program, std::move(reads), sink).Run();
  } catch (Failure& f) {
    return std::move(f.d);
  }
}

namespace {

// Where ir::Validate's rows come from: a row of T or O is the product of every factor's
// transition (or observation) rule, so it points at the first one; the start belief and the
// rewards at their first declaration. The model line when there is none.
ir::LocateFn DeclarationOf(const Program& p) {
  // The first body that is set, else `otherwise`.
  auto first = [](const std::vector<std::optional<CBody>>& bodies, const diag::Location& otherwise) {
    for (const auto& b : bodies)
      if (b) return b->loc;
    return otherwise;
  };
  return [&p, first](const ir::RowRef& r) -> diag::Location {
    switch (r.kind) {
      case ir::RowRef::kTransition:
        return first(p.transitions, p.policies.empty() ? p.model_loc : p.policies[0].loc);
      case ir::RowRef::kObservation:
        return p.observations.empty() ? p.model_loc : p.observations[0].loc;
      case ir::RowRef::kStart:
        return first(p.start, p.model_loc);
      case ir::RowRef::kReward:
        return p.rewards.empty() ? p.model_loc : p.rewards[0].loc;
    }
    return p.model_loc;
  };
}

}  // namespace

diag::Expected<ir::Model> Lower(const ast::File& file, const LowerOptions& opts, diag::Sink& sink) {
  auto program = Resolve(file, opts.defines, sink);
  if (!program) return program.take_error();
  // Estimated from the declared sizes before anything is allocated.
  if (auto too_big = CheckModelSize(*program, opts.max_memory)) return std::move(*too_big);
  NameRangeValues(*program);
  if (auto error = PlanHumanModels(*program, opts.solve_planner)) return std::move(*error);
  // The controllers' nodes have joined the interactive state.
  if (program->node_comp >= 0)
    if (auto too_big = CheckModelSize(*program, opts.max_memory)) return std::move(*too_big);
  auto model = LowerProgram(*program, sink);
  if (!model) return model;
  if (auto error = ir::FirstValidationError(*model, opts.validate, sink, DeclarationOf(*program)))
    return std::move(*error);
  return model;
}

diag::Expected<ir::Model> LoadIpomdpFile(const std::string& path, const LowerOptions& opts, diag::Sink& sink) {
  auto source = diag::ReadSourceFile(path);
  if (!source) return source.take_error();
  auto file = parse::ipomdp::Parse(*source);
  if (!file) return file.take_error();
  return Lower(*file, opts, sink);
}

diag::Expected<Define> ParseDefine(const std::string& arg) {
  size_t eq = arg.find('=');
  if (eq == std::string::npos || eq == 0)
    return diag::UsageError("-D " + arg + ": expected name=value");
  return Define{arg.substr(0, eq), arg.substr(eq + 1)};
}

}  // namespace ipomdpc::sema
