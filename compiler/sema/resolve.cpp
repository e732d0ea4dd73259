// Resolve: ast::File -> sema::Program. Names, types, parameters (with -D overrides); every
// expression and rule body goes through the expression compiler (expr_compiler.hpp).

#include <cmath>
#include <cstdlib>
#include <map>
#include <set>

#include "ir/model.hpp"
#include "sema/expr_compiler.hpp"
#include "sema/program.hpp"

namespace ipomdpc::sema {

namespace {

using diag::Diagnostic;
using Loc = ast::Location;

class Resolver {
 public:
  Resolver(const ast::File& f, const std::vector<Define>& defines, diag::Sink& sink)
      : f_(f), defines_(defines), sink_(sink), scope_(f, p_), compiler_(scope_) {}

  Program Run() {
    p_.source = f_.source;
    if (f_.model_name) {
      p_.name = f_.model_name->text;
      p_.model_loc = f_.model_name->loc;
    } else {
      std::string n = f_.source ? f_.source->name() : "model";
      size_t slash = n.find_last_of('/');
      if (slash != std::string::npos) n = n.substr(slash + 1);
      size_t dot = n.find('.');
      if (dot != std::string::npos && dot > 0) n = n.substr(0, dot);
      p_.name = n;
      p_.model_loc = Loc{f_.source, 0};
    }
    ResolveParams();
    ResolveFactors();
    ResolveAgents();
    for (const auto& l : f_.lets) {
      DeclareGlobal(l.name, "let");
      scope_.lets[l.name.text] = Scope::Let{&l, false, false};
    }
    ResolveDiscount();
    ResolveTransitions();
    ResolvePolicies();
    ResolveObservations();
    ResolveRewards();
    ResolveStart();
    WarnUnused();
    return std::move(p_);
  }

 private:
  // ---- Names -----------------------------------------------------------------------------
  void DeclareGlobal(const ast::Name& n, const char* kind) {
    auto it = scope_.globals.find(n.text);
    if (it != scope_.globals.end())
      FailWithNote(n.loc, "'" + n.text + "' is already declared", it->second, "previous declaration is here");
    scope_.globals[n.text] = n.loc;
    (void)kind;
  }

  int AddEnumSet(std::string what, const std::vector<ast::ValueDecl>& values, std::vector<std::string>* labels) {
    EnumSet set;
    set.what = std::move(what);
    std::map<std::string, Loc> seen, seen_labels;
    for (const auto& v : values) {
      if (seen.count(v.name.text))
        FailWithNote(v.name.loc, "duplicate value '" + v.name.text + "'", seen[v.name.text], "first declared here");
      seen[v.name.text] = v.name.loc;
      std::string label = v.display ? *v.display : v.name.text;
      if (label.empty() || label.find_first_of(" \t/") != std::string::npos)
        Fail(v.name.loc, "display name '" + label + "' must be non-empty and hold no spaces or '/'");
      if (seen_labels.count(label))
        FailWithNote(v.name.loc, "duplicate display name '" + label + "'", seen_labels[label], "first used here");
      seen_labels[label] = v.name.loc;
      set.idents.push_back(v.name.text);
      if (labels) labels->push_back(label);
    }
    p_.enum_sets.push_back(std::move(set));
    return static_cast<int>(p_.enum_sets.size()) - 1;
  }

  // ---- Parameters -------------------------------------------------------------------------
  static bool ParseNumber(const std::string& s, double& out) {
    if (s.empty()) return false;
    char* end = nullptr;
    out = std::strtod(s.c_str(), &end);
    return end && *end == '\0' && std::isfinite(out);
  }

  void ResolveParams() {
    std::set<std::string> declared;
    for (const auto& prm : f_.params) declared.insert(prm.name.text);
    for (const Define& d : defines_) {
      if (declared.count(d.name)) continue;
      std::vector<std::string> cands(declared.begin(), declared.end());
      std::string msg = "-D " + d.name + "=" + d.value + ": the model has no parameter '" + d.name + "'";
      std::string hint = diag::DidYouMean(d.name, cands);
      if (!hint.empty()) msg += "; " + hint;
      throw ResolveError{diag::UsageError(msg)};
    }
    for (const auto& prm : f_.params) {
      DeclareGlobal(prm.name, "param");
      CExpr v = compiler_.Compile(*prm.value, Ctx::kConst, nullptr);
      double value = v.value;
      Type type = v.type;
      if (type.kind == Type::kEnum) Fail(prm.value->loc, "a parameter must be a number or a bool");
      bool from_define = false;
      const Define* def = nullptr;
      for (const Define& d : defines_)
        if (d.name == prm.name.text) def = &d;
      if (def) {
        from_define = true;
        std::string where = "-D " + def->name + "=" + def->value;
        if (type.kind == Type::kBool) {
          if (def->value == "true" || def->value == "1") value = 1;
          else if (def->value == "false" || def->value == "0") value = 0;
          else throw ResolveError{diag::UsageError(where + ": parameter '" + def->name + "' is a bool; give true or false")};
        } else {
          double x;
          if (!ParseNumber(def->value, x))
            throw ResolveError{diag::UsageError(where + ": '" + def->value + "' is not a number")};
          if (type.kind == Type::kInt && !IsIntegral(x))
            throw ResolveError{diag::UsageError(where + ": parameter '" + def->name + "' is an integer")};
          value = x;
        }
      }
      if (prm.lo) {
        if (type.kind == Type::kBool) Fail(prm.lo->loc, "a bool parameter has no range");
        CExpr lo = compiler_.Compile(*prm.lo, Ctx::kConst, nullptr), hi = compiler_.Compile(*prm.hi, Ctx::kConst, nullptr);
        if (!lo.type.numeric() || !hi.type.numeric()) Fail(prm.lo->loc, "a parameter range needs numbers");
        if (value < lo.value || value > hi.value) {
          std::string range = "[" + ir::FormatDouble(lo.value) + ", " + ir::FormatDouble(hi.value) + "]";
          if (from_define)
            throw ResolveError{diag::UsageError(prm.name.loc, "parameter '" + prm.name.text + "' = " +
                                                                  ir::FormatDouble(value) + " (set by -D) is outside its range " +
                                                                  range)};
          Fail(prm.value->loc, "parameter '" + prm.name.text + "' = " + ir::FormatDouble(value) +
                                   " is outside its range " + range);
        }
      }
      scope_.params[prm.name.text] = Scope::Param{&prm, value, type, false};
    }
  }

  double ConstNumber(const ast::Expr& e, const char* what) {
    CExpr c = compiler_.Compile(e, Ctx::kConst, nullptr);
    if (!c.type.numeric()) Fail(e.loc, std::string(what) + " must be a number, not " + scope_.TypeName(c.type));
    return c.value;
  }
  int ConstInt(const ast::Expr& e, const char* what) {
    CExpr c = compiler_.Compile(e, Ctx::kConst, nullptr);
    if (c.type.kind != Type::kInt || !IsIntegral(c.value))
      Fail(e.loc, std::string(what) + " must be an integer");
    if (std::fabs(c.value) > 1e9) Fail(e.loc, std::string(what) + " is out of range (at most 10^9 in size)");
    return static_cast<int>(c.value);
  }

  // ---- Factors and agents -----------------------------------------------------------------
  void ResolveFactors() {
    for (const auto& sf : f_.factors) {
      DeclareGlobal(sf.name, "state");
      Component c;
      c.kind = Component::kFactor;
      c.name = sf.name.text;
      c.loc = sf.loc;
      std::string prefix = sf.label ? *sf.label : sf.name.text;
      switch (sf.type) {
        case ast::StateFactor::Type::kBool:
          c.type = Type{Type::kBool};
          c.labels = {prefix + "0", prefix + "1"};
          break;
        case ast::StateFactor::Type::kRange: {
          int lo = ConstInt(*sf.lo, "the lower bound of a range");
          int hi = ConstInt(*sf.hi, "the upper bound of a range");
          if (hi < lo)
            Fail(sf.lo->loc, "the range " + std::to_string(lo) + ".." + std::to_string(hi) + " of '" + c.name + "' is empty");
          if (static_cast<int64_t>(hi) - lo >= 10'000'000)
            Fail(sf.lo->loc, "the range of '" + c.name + "' has more than 10 million values");
          c.type = Type{Type::kInt};
          c.lo = lo;
          c.range_size = hi - lo + 1;  // labelled by NameRangeValues, after the size checks
          c.range_prefix = prefix;
          break;
        }
        case ast::StateFactor::Type::kEnum:
          if (sf.label) Fail(sf.loc, "an enumeration's values are its labels; 'label' is for bool and range factors");
          c.type = Type{Type::kEnum, AddEnumSet("value of '" + c.name + "'", sf.values, &c.labels)};
          break;
      }
      factor_comps_.push_back(std::move(c));
    }
  }

  void ResolveAgents() {
    const ast::Agent* robot = nullptr;
    const ast::Agent* human = nullptr;
    for (const auto& a : f_.agents) {
      DeclareGlobal(a.name, "agent");
      if (a.actions.empty()) Fail(a.name.loc, "agent '" + a.name.text + "' declares no actions");
      if (a.models.empty()) {
        if (robot)
          FailWithNote(a.name.loc,
                       "agent '" + a.name.text + "' has no models, but '" + robot->name.text +
                           "' is already the planning agent; give the other agent at least one model "
                           "(its policy)",
                       robot->name.loc, "the planning agent is declared here");
        robot = &a;
      } else {
        if (human)
          FailWithNote(a.name.loc, "only one modelled agent is supported; '" + human->name.text + "' is one already",
                       human->name.loc, "declared here");
        human = &a;
      }
    }
    if (!robot)
      Fail(f_.agents.empty() ? Loc{f_.source, 0} : f_.agents[0].loc,
           "no planning agent: declare one agent without models (the robot) and its actions");
    p_.robot_name = robot->name.text;
    scope_.robot_set = AddEnumSet("action of " + robot->name.text, robot->actions, &p_.robot_actions);
    if (human) {
      p_.human_name = human->name.text;
      Component hc;
      hc.kind = Component::kHumanAction;
      hc.name = human->name.text;
      hc.loc = human->loc;
      hc.type = Type{Type::kEnum, AddEnumSet("action of " + human->name.text, human->actions, &hc.labels)};
      human_ = human;
      if (human->models.size() > 1) {
        Component mc;
        mc.kind = Component::kModel;
        mc.name = human->name.text + "_model";
        mc.loc = human->models[0].loc;
        std::vector<ast::ValueDecl> vals;
        for (const auto& m : human->models) vals.push_back({m.name, std::nullopt});
        mc.type = Type{Type::kEnum, AddEnumSet("model of " + human->name.text, vals, &mc.labels)};
        p_.model_comp = static_cast<int>(p_.comps.size());
        p_.comps.push_back(std::move(mc));
      }
      p_.human_comp = static_cast<int>(p_.comps.size());
      p_.comps.push_back(std::move(hc));
      // The controller node of the planners that see part of the state: one value until
      // PlanHumanModels has built their controllers (sema/planner.hpp).
      for (const auto& m : human->models)
        if (m.planner && !m.planner->observes.empty() && p_.node_comp < 0) {
          Component nc;
          nc.kind = Component::kHumanNode;
          nc.name = human->name.text + "_node";
          nc.loc = m.loc;
          nc.type = Type{Type::kInt};
          nc.labels = {"n0"};
          p_.node_comp = static_cast<int>(p_.comps.size());
          p_.comps.push_back(std::move(nc));
        }
    }
    for (auto& c : factor_comps_) p_.comps.push_back(std::move(c));
    factor_comps_.clear();
    p_.transitions.assign(p_.comps.size(), std::nullopt);
    p_.transition_origin.assign(p_.comps.size(), Origin{});
    p_.start.assign(p_.comps.size(), std::nullopt);
    int64_t n = 1;
    std::string product;  // names the sizes in the error
    for (const auto& c : p_.comps) {
      n *= c.size();
      product += (product.empty() ? "" : " x ") + c.name + "(" + std::to_string(c.size()) + ")";
      if (n > 100'000'000)
        Fail(c.loc, "the interactive state space has more than 100 million states: " + product + " = " +
                        std::to_string(n) + " states");
    }
  }

  void ResolveDiscount() {
    if (!f_.discount) Fail(p_.model_loc, "the model has no 'discount' declaration");
    p_.discount = ConstNumber(*f_.discount, "the discount");
    if (!(p_.discount > 0.0 && p_.discount <= 1.0))
      Fail(f_.discount->loc, "discount " + ir::FormatDouble(p_.discount) + " is outside (0, 1]");
    if (f_.horizon) {
      int h = ConstInt(*f_.horizon, "the horizon");
      if (h < 1) Fail(f_.horizon->loc, "the horizon must be at least 1");
      p_.horizon = h;
    }
  }

  // ---- Dynamics, observations, rewards, start ---------------------------------------------
  void ResolveTransitions() {
    std::map<int, Loc> seen;
    for (const auto& t : f_.transitions) {
      int c = scope_.ComponentByName(t.factor.text);
      if (c < 0) FailUnknown(t.factor, "state factor", scope_.ComponentNames());
      if (p_.comps[c].kind == Component::kHumanAction)
        Fail(t.factor.loc, "'" + t.factor.text + "' is an agent: its next action comes from its models, not from a transition");
      if (seen.count(c))
        FailWithNote(t.loc, "a second transition for '" + t.factor.text + "'", seen[c], "the first one is here");
      seen[c] = t.loc;
      p_.transitions[c] = compiler_.CompileBody(t.body, Ctx::kDynamics, c, false);
      p_.transition_origin[c] = Origin{"the transition of '" + t.factor.text + "'"};
    }
  }

  void ResolvePolicies() {
    if (!human_) return;
    int with_prior = 0;
    for (const auto& m : human_->models) {
      p_.model_names.push_back(m.name.text);
      if (m.planner) {
        // The human's own problem is lowered with this uniform choice of its next action
        // (PlanHumanModels reads only the task part of each successor); the robot's model is
        // lowered with the planner's solved policy instead (PlannerModel::task_policy or its
        // controller).
        CBody uniform;
        uniform.loc = m.loc;
        uniform.dist.kind = CDist::kUniform;
        uniform.dist.loc = m.loc;
        p_.policies.push_back(std::move(uniform));
        p_.planners.push_back(ResolvePlanner(m));
      } else {
        p_.policies.push_back(compiler_.CompileBody(m.policy, Ctx::kDynamics, p_.human_comp, false));
        p_.planners.push_back(std::nullopt);
      }
      if (m.prior) {
        ++with_prior;
        double pr = ConstNumber(*m.prior, "a prior");
        if (pr < 0.0 || pr > 1.0) Fail(m.prior->loc, "the prior " + ir::FormatDouble(pr) + " is outside [0, 1]");
        p_.model_priors.push_back(pr);
      } else {
        p_.model_priors.push_back(0.0);
      }
    }
    size_t n = human_->models.size();
    if (with_prior == 0) {
      p_.model_priors.assign(n, 1.0 / static_cast<double>(n));
    } else if (with_prior != static_cast<int>(n)) {
      for (const auto& m : human_->models)
        if (!m.prior) Fail(m.name.loc, "model '" + m.name.text + "' has no prior; give every model of '" +
                                           human_->name.text + "' a prior, or none (uniform)");
    } else {
      double sum = 0;
      for (double x : p_.model_priors) sum += x;
      if (std::fabs(sum - 1.0) > 1e-9)
        Fail(human_->models[0].prior->loc, "the priors of the models of '" + human_->name.text + "' sum to " +
                                               ir::FormatDouble(sum) + ", not 1");
    }
  }

  // `model m plans { ... }`: the human's own reward, rationality, discount, assumption about the
  // robot, and what it sees (the whole state without `observe`).
  PlannerModel ResolvePlanner(const ast::AgentModel& m) {
    const ast::Planner& a = *m.planner;
    PlannerModel pm;
    pm.loc = m.loc;
    const std::string who = "planner model '" + m.name.text + "'";
    std::vector<char> seen(p_.comps.size(), 0);
    for (const auto& o : a.observes) {
      const int c = scope_.ComponentByName(o.text);
      if (c >= 0 && p_.comps[c].kind == Component::kHumanAction)
        Fail(o.loc, "a planner knows its own action: its 'observe' lists the state factors it sees");
      if (c < 0 || p_.comps[c].kind != Component::kFactor)
        FailUnknown(o, "state factor", scope_.ComponentNames());
      if (seen[c]) Fail(o.loc, "'" + o.text + "' is observed twice by " + who);
      seen[c] = 1;
    }
    pm.observe_loc = a.observe_loc;
    for (size_t c = 0; c < p_.comps.size(); ++c) {
      if (p_.comps[c].kind != Component::kFactor) continue;
      if (seen[c]) pm.observes.push_back(static_cast<int>(c));
      else if (!a.observes.empty() && p_.comps[c].size() > 1) pm.partial = true;
    }
    if (!a.reward) Fail(m.name.loc, who + " has no 'reward': a planner needs its own reward");
    {
      const std::string why = "the reward of " + who + " reads '" + p_.robot_name +
                              "': the human plans with the robot's action fixed by 'assume', so its reward may "
                              "read the state and its own action only";
      scope_.robot_action_forbidden = why.c_str();
      RewardTerm t;
      t.name = "reward of " + who;
      t.loc = a.reward_loc;
      t.body = compiler_.CompileBody(*a.reward, Ctx::kReward, -1, true);
      scope_.robot_action_forbidden = nullptr;
      pm.rewards.push_back(std::move(t));
    }
    if (!a.rationality) Fail(m.name.loc, who + " has no 'rationality' (the softmax's inverse temperature, >= 0)");
    pm.rationality = ConstNumber(*a.rationality, "the rationality");
    if (!(pm.rationality >= 0.0) || !std::isfinite(pm.rationality))
      Fail(a.rationality->loc, "the rationality " + ir::FormatDouble(pm.rationality) +
                                   " must be finite and at least 0 (0: actions at random; larger: closer to the "
                                   "optimum)");
    if (a.discount) {
      pm.discount = ConstNumber(*a.discount, "the discount");
      if (!(pm.discount >= 0.0 && pm.discount < 1.0))
        Fail(a.discount->loc, "the discount of " + who + " is " + ir::FormatDouble(pm.discount) +
                                  ": a planner's discount must be in [0, 1)");
    } else {
      pm.discount = p_.discount;
      if (!(pm.discount < 1.0))
        Fail(m.name.loc, who + " takes the model's discount " + ir::FormatDouble(pm.discount) +
                             ", but a planner's must be below 1: give it 'discount'");
    }
    const size_t na = p_.robot_actions.size();
    pm.assume.assign(na, 0.0);
    if (!a.assume) {
      if (na > 1)
        Fail(m.name.loc, who + " has no 'assume " + p_.robot_name +
                             " ...': say which action (or distribution of actions) the human expects of the robot");
      pm.assume.assign(na, 1.0);
      return pm;
    }
    if (a.assume_agent->text != p_.robot_name)
      Fail(a.assume_agent->loc, "'assume' names the planning agent ('" + p_.robot_name + "'), not '" +
                                    a.assume_agent->text + "'");
    const auto action_of = [&](const ast::Expr& e) {
      if (e.kind == ast::Expr::Kind::kName)
        for (size_t i = 0; i < na; ++i)
          if (p_.robot_actions[i] == e.name) return static_cast<int>(i);
      Fail(e.loc, "expected an action of '" + p_.robot_name + "'");
      return -1;
    };
    const ast::Dist& d = *a.assume;
    if (d.kind == ast::Dist::Kind::kUniform) {
      pm.assume.assign(na, 1.0 / static_cast<double>(na));
    } else if (d.kind == ast::Dist::Kind::kValue) {
      pm.assume[action_of(*d.value)] = 1.0;
    } else {
      double sum = 0;
      for (const auto& e : d.entries) {
        const double pr = ConstNumber(*e.probability, "a probability");
        if (!(pr >= 0.0 && pr <= 1.0))
          Fail(e.probability->loc, "the probability " + ir::FormatDouble(pr) + " is outside [0, 1]");
        pm.assume[action_of(*e.value)] += pr;
        sum += pr;
      }
      if (std::fabs(sum - 1.0) > 1e-9)
        Fail(d.loc, "the robot's actions as the human assumes them sum to " + ir::FormatDouble(sum) + ", not 1");
    }
    return pm;
  }

  void ResolveObservations() {
    std::map<std::string, Loc> seen;
    for (const auto& o : f_.observes) {
      if (seen.count(o.name.text))
        FailWithNote(o.name.loc, "'" + o.name.text + "' is observed twice", seen[o.name.text], "first here");
      seen[o.name.text] = o.name.loc;
      ObsComponent oc;
      oc.name = o.name.text;
      oc.loc = o.name.loc;
      const ast::Name& of = o.of ? *o.of : o.name;
      oc.of = scope_.ComponentByName(of.text);
      if (oc.of < 0) FailUnknown(of, "state factor or agent", scope_.ComponentNames());
      if (o.of) {
        if (scope_.ComponentByName(o.name.text) >= 0 || scope_.globals.count(o.name.text))
          Fail(o.name.loc, "the observation '" + o.name.text + "' needs a name of its own");
        oc.noise = compiler_.CompileBody(o.body, Ctx::kObserve, oc.of, false);
      }
      p_.observations.push_back(std::move(oc));
    }
  }

  void ResolveRewards() {
    std::map<std::string, Loc> seen;
    for (const auto& r : f_.rewards) {
      if (seen.count(r.name.text))
        FailWithNote(r.name.loc, "a second reward or cost named '" + r.name.text + "'", seen[r.name.text], "the first one is here");
      seen[r.name.text] = r.name.loc;
      RewardTerm t;
      t.name = r.name.text;
      t.loc = r.loc;
      t.sign = r.is_cost ? -1.0 : 1.0;
      t.body = compiler_.CompileBody(r.body, Ctx::kReward, -1, true);
      p_.rewards.push_back(std::move(t));
    }
  }

  void ResolveStart() {
    std::map<int, Loc> seen;
    for (const auto& s : f_.starts) {
      int c = scope_.ComponentByName(s.target.text);
      if (c < 0) FailUnknown(s.target, "state factor or agent", scope_.ComponentNames());
      if (seen.count(c))
        FailWithNote(s.loc, "a second start distribution for '" + s.target.text + "'", seen[c], "the first one is here");
      seen[c] = s.loc;
      ast::Body b;
      b.loc = s.dist.loc;
      b.dist = s.dist;
      p_.start[c] = compiler_.CompileBody(b, Ctx::kConst, c, false);
    }
    for (size_t c = 0; c < p_.comps.size(); ++c) {
      if (p_.comps[c].kind == Component::kModel || p_.comps[c].kind == Component::kHumanNode || p_.start[c]) continue;
      Fail(p_.comps[c].loc, "no start distribution for '" + p_.comps[c].name + "'; add e.g. 'start " +
                                p_.comps[c].name + " = uniform'");
    }
  }

  void WarnUnused() {
    for (const auto& prm : f_.params) {
      const Scope::Param& info = scope_.params[prm.name.text];
      if (!info.used)
        sink_.Report(diag::Warning(prm.name.loc, "unused-parameter", "parameter '" + prm.name.text + "' is never used"));
    }
    for (const auto& l : f_.lets)
      if (!scope_.lets[l.name.text].used)
        sink_.Report(diag::Warning(l.name.loc, "unused-let", "'" + l.name.text + "' is never used"));
  }

  const ast::File& f_;
  const std::vector<Define>& defines_;
  diag::Sink& sink_;
  Program p_;
  Scope scope_;
  ExprCompiler compiler_;
  std::vector<Component> factor_comps_;
  const ast::Agent* human_ = nullptr;
};

}  // namespace

diag::Expected<Program> Resolve(const ast::File& file, const std::vector<Define>& defines, diag::Sink& sink) {
  try {
    return Resolver(file, defines, sink).Run();
  } catch (ResolveError& f) {
    return std::move(f.d);
  }
}

void NameRangeValues(Program& program) {
  for (Component& c : program.comps) {
    if (!c.labels.empty() || c.range_size == 0) continue;
    c.labels.reserve(static_cast<size_t>(c.range_size));
    for (int i = 0; i < c.range_size; ++i) c.labels.push_back(c.range_prefix + std::to_string(c.lo + i));
  }
}

}  // namespace ipomdpc::sema
