#include "policy/certify.hpp"

#include <gtest/gtest.h>

#include "support/models.hpp"

namespace ipomdpc::policy {
namespace {

// tiger.95's optimal policy written down by hand, with redundancy: 0 even, 1 one left, 2 one
// right, 3 open-right, 4 open-left, 5 a copy of 0 that open-left returns to. As a closed value
// function: vectors = the graph's exact values, successors = its edges. Oracle: pomdp-solve's
// converged V(b0) = 19.371368 (shared/benchmarks README).
core::ValueFunction RedundantTigerValueFunction(const ir::Model& m) {
  core::PolicyGraph g;
  g.num_observations = 2;
  g.action = {0, 0, 0, 2, 1, 0};
  g.next = {1, 2, /*1*/ 3, 0, /*2*/ 0, 4, /*3*/ 0, 0, /*4*/ 5, 5, /*5*/ 1, 2};
  auto ev = core::Evaluate(m, g);
  EXPECT_TRUE(ev.ok());
  core::ValueFunction vf;
  vf.closed = true;
  for (int n = 0; n < g.num_nodes(); ++n) {
    core::AlphaVector av;
    av.values = ev->V.row(n).transpose();
    av.action = g.action[n];
    av.successor = {g.Next(n, 0), g.Next(n, 1)};
    vf.vectors.push_back(av);
  }
  return vf;
}

TEST(Certify, MinimizesARedundantTigerGraphToFiveNodesWithPomdpSolvesValue) {
  auto m = support::Tiger95();
  auto c = Certify(m, RedundantTigerValueFunction(m));
  ASSERT_TRUE(c.ok()) << c.error().message;
  EXPECT_EQ(c->extracted_nodes, 6);  // all reachable; 5 behaves as 0
  EXPECT_EQ(c->minimized_nodes, 5);
  EXPECT_EQ(c->graph.num_nodes(), 5);
  ASSERT_TRUE(c->certified_value.has_value());
  EXPECT_NEAR(*c->certified_value, 19.371368, 5e-7);
  EXPECT_FALSE(c->value_lost.has_value());
  EXPECT_EQ(c->notes, "");
}

// An evaluation cut short (a deadline; here max_iterations, deterministically) gives no certified
// value but bounds that bracket it (the uncut Certify's value, 19.371368), and a warning naming
// them.
TEST(Certify, CutEvaluationGivesBoundsInsteadOfAValue) {
  auto m = support::Tiger95();
  auto full = Certify(m, RedundantTigerValueFunction(m));
  ASSERT_TRUE(full.ok() && full->certified_value);
  CertifyOptions o;
  o.eval.iterative = true;
  o.eval.max_iterations = 50;
  auto c = Certify(m, RedundantTigerValueFunction(m), o);
  ASSERT_TRUE(c.ok()) << c.error().message;
  EXPECT_FALSE(c->certified_value.has_value());
  ASSERT_TRUE(c->value_bounds.has_value());
  EXPECT_LE(c->value_bounds->first, *full->certified_value);
  EXPECT_GE(c->value_bounds->second, *full->certified_value);
  EXPECT_LT(c->value_bounds->second - c->value_bounds->first, 100.0);  // 0.95^50: not vacuous
  // The extraction's own (cut) evaluation bounds the same value (compile falls back to it when the
  // final evaluation gets no sweep before the deadline).
  ASSERT_TRUE(c->extract.value_bounds.has_value());
  EXPECT_FALSE(c->extract.evaluated);
  EXPECT_LE(c->extract.value_bounds->first, *full->certified_value);
  EXPECT_GE(c->extract.value_bounds->second, *full->certified_value);
  EXPECT_NE(c->notes.find("no certified value, but its value at the start belief lies in ["),
            std::string::npos)
      << c->notes;
}

TEST(Certify, MergeToleranceReportsTheExactLoss) {
  auto m = support::Tiger95();
  auto vf = RedundantTigerValueFunction(m);
  CertifyOptions o;
  o.merge_tolerance = 0.0;
  auto zero = Certify(m, vf, o);
  ASSERT_TRUE(zero.ok());
  EXPECT_EQ(zero->graph.num_nodes(), 5);
  ASSERT_TRUE(zero->value_lost.has_value());
  EXPECT_NEAR(*zero->value_lost, 0.0, 1e-9);
  o.merge_tolerance = 1e3;  // larger than every listen node's distance: always listen, -20
  auto all = Certify(m, vf, o);
  ASSERT_TRUE(all.ok());
  EXPECT_EQ(all->graph.num_nodes(), 1);
  ASSERT_TRUE(all->certified_value && all->value_before_merge && all->value_lost);
  EXPECT_NEAR(*all->certified_value, -20.0, 1e-9);
  EXPECT_NEAR(*all->value_before_merge, 19.371368, 5e-7);
  EXPECT_NEAR(*all->value_lost, 19.371368 + 20.0, 5e-7);
  EXPECT_NE(all->notes.find("5 -> 1 nodes"), std::string::npos) << all->notes;
  // The merged graph's values are its own exact values (always listen: -20 in both states).
  ASSERT_EQ(all->graph.values.size(), 1u);
  EXPECT_NEAR(all->graph.values[0][0], -20.0, 1e-9);
}

}  // namespace
}  // namespace ipomdpc::policy
