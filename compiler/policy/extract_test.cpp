#include "policy/extract.hpp"

#include <gtest/gtest.h>

#include "core/evaluate.hpp"
#include "support/models.hpp"

namespace ipomdpc::policy {
namespace {

// The exact values of "listen once, open the opposite door, start over" (see evaluate_test):
// node 0 listen (v0, v0); node 1 open-right (10 + g v0, -100 + g v0); node 2 open-left mirrored.
core::ValueFunction ListenOnceThenOpenVectors(bool with_successors) {
  const double g = 0.95, v0 = -7.175 / 0.0975;
  core::ValueFunction vf;
  vf.vectors.resize(4);
  vf.vectors[0].values = Eigen::Vector2d(v0, v0);
  vf.vectors[0].action = 0;
  vf.vectors[1].values = Eigen::Vector2d(10 + g * v0, -100 + g * v0);
  vf.vectors[1].action = 2;
  vf.vectors[2].values = Eigen::Vector2d(-100 + g * v0, 10 + g * v0);
  vf.vectors[2].action = 1;
  // A dominated vector that nothing reaches.
  vf.vectors[3].values = Eigen::Vector2d(-500, -500);
  vf.vectors[3].action = 0;
  if (with_successors) {
    vf.vectors[0].successor = {1, 2};
    vf.vectors[1].successor = {0, 0};
    vf.vectors[2].successor = {0, 0};
    vf.vectors[3].successor = {3, 3};
    vf.closed = true;
  }
  return vf;
}

TEST(Extract, ClosedValueFunctionUsesSuccessorsAndDropsUnreachable) {
  auto m = support::Tiger95();
  ExtractReport rep;
  auto g = Extract(m, ListenOnceThenOpenVectors(true), &rep);
  ASSERT_TRUE(g.ok()) << g.error().message;
  EXPECT_TRUE(rep.from_successors);
  EXPECT_TRUE(rep.closed) << rep.message;
  EXPECT_FALSE(rep.lost_value);
  EXPECT_EQ(g->num_nodes(), 3);
  EXPECT_EQ(g->start, 0);
  EXPECT_EQ(g->action, (std::vector<int>{0, 2, 1}));
  EXPECT_NEAR(rep.certified_value, -7.175 / 0.0975, 1e-9);
  EXPECT_NEAR(rep.solver_value, rep.certified_value, 1e-9);
  EXPECT_LT(rep.backup_residual, 1e-9);
}

// Without successors, the belief method looks at the updated beliefs: after listening from the
// uniform belief and hearing the tiger left, b = (0.85, 0.15), vector 0 is worth v0 = -73.59 and
// vector 1 only 0.85 (10 + g v0) + 0.15 (-100 + g v0) = -6.5 + g v0 = -76.41, so the graph listens
// forever: one node worth -20, better than the vectors claim, but not closed (the vector is not
// the backup of listen-forever).
TEST(Extract, BeliefMethodFromUnclosedVectors) {
  auto m = support::Tiger95();
  ExtractReport rep;
  auto g = Extract(m, ListenOnceThenOpenVectors(false), &rep);
  ASSERT_TRUE(g.ok());
  EXPECT_FALSE(rep.from_successors);
  EXPECT_EQ(g->num_nodes(), 1);
  EXPECT_EQ(g->action[0], 0);
  EXPECT_NEAR(rep.certified_value, -20.0, 1e-9);
  EXPECT_FALSE(rep.lost_value);
  EXPECT_FALSE(rep.closed);
  EXPECT_NE(rep.message.find("not closed"), std::string::npos);
  EXPECT_NEAR(g->values[0][0], -20.0, 1e-9);  // exact values replace the vectors
}

// The belief method searches the best vectors of a node's successors in parallel (here 200
// vectors x 21 observations, enough for the worker pool): the graph must not depend on it.
TEST(Extract, BeliefMethodGraphIsTheSameForOneAndTwoThreads) {
  const ir::Model m = support::LoadModel("hallway.POMDP");
  ASSERT_EQ(m.num_states(), 60);
  core::ValueFunction vf;
  uint64_t x = 12345;
  auto next = [&x] {  // a fixed LCG: the same vectors on every machine
    x = x * 6364136223846793005ULL + 1442695040888963407ULL;
    return static_cast<double>(x >> 11) / 9007199254740992.0;
  };
  for (int k = 0; k < 200; ++k) {
    core::AlphaVector v;
    v.values = Eigen::VectorXd(m.num_states());
    for (int s = 0; s < m.num_states(); ++s) v.values[s] = next();
    v.action = static_cast<int>(next() * m.num_actions());
    vf.vectors.push_back(std::move(v));
  }
  core::EvaluateOptions one, two;
  one.threads = 1;
  two.threads = 2;
  auto g1 = Extract(m, vf, nullptr, one);
  auto g2 = Extract(m, vf, nullptr, two);
  ASSERT_TRUE(g1.ok() && g2.ok());
  EXPECT_GT(g1->num_nodes(), 10);  // a graph with some branching, not a single node
  EXPECT_EQ(g1->num_nodes(), g2->num_nodes());
  EXPECT_EQ(g1->start, g2->start);
  EXPECT_EQ(g1->action, g2->action);
  EXPECT_EQ(g1->next, g2->next);
}

// A lying value function: claims 100 everywhere for always-listen. The graph is worth -20.
TEST(Extract, ReportsValueLoss) {
  auto m = support::Tiger95();
  core::ValueFunction vf;
  vf.vectors.resize(1);
  vf.vectors[0].values = Eigen::Vector2d(100, 100);
  vf.vectors[0].action = 0;
  vf.vectors[0].successor = {0, 0};
  vf.closed = true;
  ExtractReport rep;
  auto g = Extract(m, vf, &rep);
  ASSERT_TRUE(g.ok());
  EXPECT_TRUE(rep.lost_value);
  EXPECT_FALSE(rep.closed);
  EXPECT_NEAR(rep.solver_value - rep.certified_value, 120.0, 1e-9);
  EXPECT_NE(rep.message.find("below"), std::string::npos);
}

TEST(Extract, EmptyValueFunctionIsAnError) {
  auto m = support::Tiger95();
  EXPECT_FALSE(Extract(m, core::ValueFunction{}).ok());
}

}  // namespace
}  // namespace ipomdpc::policy
