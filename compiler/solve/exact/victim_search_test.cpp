// Behaviour of the exact policy on models/victim_search.ipomdp (the paper, section 3.1): the
// robot should seize the initiative when the operator keeps exploiting an area that is already
// exhausted, and follow otherwise (a fresh area being exploited, or an operator exploring).
// This checks what the policy does, not its bytes.

#include <gtest/gtest.h>

#include "pipeline/load.hpp"
#include "solve/exact/mdp.hpp"
#include "solve/solver.hpp"
#include "support/models.hpp"

namespace ipomdpc::solve {
namespace {

TEST(VictimSearch, SeizesWhenTheOperatorExploitsAnExhaustedArea) {
  const ir::Model model = support::LoadModel("victim_search.ipomdp");
  ASSERT_GT(model.num_states(), 0);
  const ir::Model* m = &model;
  SolverOptions o;
  o.solver = "incprune";
  o.exact.lp = "dense";
  auto s = MakeSolver(o);
  ASSERT_TRUE(s.ok());
  StopControl stop(120.0);
  auto r = (**s)(*m, stop);
  ASSERT_TRUE(r.ok());
  ASSERT_TRUE(r->stats.converged);
  const ValueFunction& vf = r->value_function;
  const int follow = 0, seize = 1;
  ASSERT_EQ(m->actions[follow], "follow");
  ASSERT_EQ(m->actions[seize], "seize");
  auto action_in = [&](const std::string& state) {
    auto it = std::find(m->states.begin(), m->states.end(), state);
    EXPECT_NE(it, m->states.end()) << state;
    Eigen::VectorXd b = Eigen::VectorXd::Zero(m->num_states());
    b[it - m->states.begin()] = 1.0;
    return vf.vectors[vf.BestAt(b)].action;
  };
  // Exhausted area, operator exploiting: seize.
  EXPECT_EQ(action_in("exploit/level9/victim0"), seize);
  EXPECT_EQ(action_in("exploit/level9/victim1"), seize);
  // Fresh area, operator exploiting: follow.
  EXPECT_EQ(action_in("exploit/level0/victim0"), follow);
  // An exploring operator is followed at every level.
  for (int level = 0; level < 10; ++level)
    for (int v = 0; v < 2; ++v)
      EXPECT_EQ(action_in("explore/level" + std::to_string(level) + "/victim" + std::to_string(v)), follow)
          << level;
  // Threshold shape: while exploiting, once seizing pays at some level it pays at every higher one.
  bool seized = false;
  for (int level = 0; level < 10; ++level) {
    int a = action_in("exploit/level" + std::to_string(level) + "/victim0");
    if (seized) {
      EXPECT_EQ(a, seize) << level;
    }
    seized = seized || a == seize;
  }
  EXPECT_TRUE(seized);
}

// --solver mdp on the fully observable models (every factor observed exactly): the same optimal
// values as incremental pruning at every state and at b0, |A| vectors whose successors are the
// vectors best at the observed state, and an error for a model with a noisy observation.
TEST(VictimSearch, MdpSolverMatchesIncrementalPruningOnFullyObservableModels) {
  struct Case {
    const char* model;
    std::vector<std::pair<std::string, std::string>> defines;
  };
  const std::vector<Case> cases = {{"victim_search.ipomdp", {}},
                                   {"safety_initiative.ipomdp", {{"joystick_accuracy", "1"}}}};
  for (const Case& c : cases) {
    SCOPED_TRACE(c.model);
    diag::Sink sink;
    pipeline::LoadOptions lo;
    lo.defines = c.defines;
    auto m = pipeline::LoadModel(support::ModelPath(c.model), lo, sink);
    ASSERT_TRUE(m.ok()) << m.error().message;
    EXPECT_FALSE(exact::NotFullyObservable(*m));
    EXPECT_EQ(DefaultSolverFor(*m), "mdp");  // over 16 observations: not incprune by size
    auto solve = [&](const char* name) {
      SolverOptions o;
      o.solver = name;
      o.exact.lp = "dense";
      auto s = MakeSolver(o);
      EXPECT_TRUE(s.ok());
      StopControl stop(120.0);
      auto r = (**s)(*m, stop);
      EXPECT_TRUE(r.ok()) << (r.ok() ? "" : r.error().message);
      EXPECT_TRUE(r->stats.converged);
      return std::move(r->value_function);
    };
    const ValueFunction mdp = solve("mdp"), ip = solve("incprune");
    ASSERT_TRUE(mdp.closed);
    ASSERT_EQ(static_cast<int>(mdp.vectors.size()), m->num_actions());
    EXPECT_NEAR(mdp.ValueAt(m->start), ip.ValueAt(m->start), 1e-6);
    for (int s = 0; s < m->num_states(); ++s) {
      Eigen::VectorXd b = Eigen::VectorXd::Zero(m->num_states());
      b[s] = 1.0;
      EXPECT_NEAR(mdp.ValueAt(b), ip.ValueAt(b), 1e-6) << m->states[s];
      EXPECT_EQ(mdp.vectors[mdp.BestAt(b)].action, ip.vectors[ip.BestAt(b)].action) << m->states[s];
    }
    // After z the plan continues with the vector best at the state z names.
    for (const AlphaVector& alpha : mdp.vectors)
      for (int z = 0; z < m->num_observations(); ++z) {
        if (alpha.successor[z] < 0) continue;
        Eigen::VectorXd b = Eigen::VectorXd::Zero(m->num_states());
        for (int s = 0; s < m->num_states(); ++s) b[s] = m->O[alpha.action].coeff(s, z);
        EXPECT_EQ(alpha.successor[z], mdp.BestAt(b));
      }
  }
  const ir::Model noisy_model = support::LoadModel("safety_initiative.ipomdp");
  const ir::Model* noisy = &noisy_model;
  ASSERT_TRUE(exact::NotFullyObservable(*noisy));
  EXPECT_NE(exact::NotFullyObservable(*noisy)->find("observation '"), std::string::npos);
  SolverOptions o;
  o.solver = "mdp";
  auto s = MakeSolver(o);
  ASSERT_TRUE(s.ok());
  StopControl stop;
  auto r = (**s)(*noisy, stop);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().message.find("fully observable"), std::string::npos) << r.error().message;
}

}  // namespace
}  // namespace ipomdpc::solve
