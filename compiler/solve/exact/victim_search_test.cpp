// Behaviour of the exact policy on models/victim_search.ipomdp (the paper, section 3.1): the
// robot should seize the initiative when the operator keeps exploiting an area that is already
// exhausted, and follow otherwise (a fresh area being exploited, or an operator exploring).
// This checks what the policy does, not its bytes.

#include <gtest/gtest.h>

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

}  // namespace
}  // namespace ipomdpc::solve
