#include "solve/controller/controller_solvers.hpp"

#include <gtest/gtest.h>

#include "core/evaluate.hpp"
#include "policy/extract.hpp"
#include "policy/minimize.hpp"
#include "support/models.hpp"
#include "solve/controller/bpi.hpp"
#include "solve/controller/nlp_controller.hpp"

namespace ipomdpc::solve {
namespace {

// tiger.95's optimal value at the uniform belief (pomdp-solve, converged; shared/benchmarks).
constexpr double kTigerExact = 19.371368;
// SARSOP's upper bound at precision 1e-3 (shared/benchmarks README): no policy may beat it.
constexpr double kTigerUpper = 19.3721;

TEST(Bpi, TigerImprovesAndStaysBelowTheUpperBound) {
  auto m = support::Tiger95();
  SolverOptions o;
  o.controller.max_nodes = 8;
  o.progress = true;
  StopControl stop(30.0);
  auto r = controller::RunBpi(m, o, stop);
  ASSERT_TRUE(r.ok()) << r.error().message;
  std::printf("bpi: stochastic %.6f, deterministic %.6f (%d nodes)\n", r->stochastic_value,
              r->deterministic_value, r->deterministic.num_nodes());
  EXPECT_LE(r->stochastic_value, kTigerUpper);
  EXPECT_LE(r->deterministic_value, kTigerUpper);
  EXPECT_LE(r->deterministic.num_nodes(), 8);
  // Better than always listening (-20), the best one-node controller.
  EXPECT_GT(r->deterministic_value, -20.0 + 1.0);
  auto ev = core::Evaluate(m, r->deterministic);
  ASSERT_TRUE(ev.ok());
  EXPECT_NEAR(ev->value_at_start, r->deterministic_value, 1e-9);
}

// Without a warm start (belief-grounded and purely random starts, alternating): below the bound,
// never below the best one-node controller.
TEST(Nlp, RestartsWithoutWarmStartStayBelowTheUpperBound) {
  auto m = support::Tiger95();
  SolverOptions o;
  o.controller.max_nodes = 5;
  o.controller.nlp.restarts = 4;
  o.seed = 3;
  StopControl stop(60.0);
  auto r = controller::RunNlp(m, o, stop);
  ASSERT_TRUE(r.ok()) << r.error().message;
  EXPECT_LE(r->stochastic_value, kTigerUpper);
  EXPECT_LE(r->deterministic_value, kTigerUpper);
  EXPECT_GE(r->deterministic_value, -20.0 - 1e-9);  // at least as good as its rounding of a local optimum
  auto ev = core::Evaluate(m, r->deterministic);
  ASSERT_TRUE(ev.ok());
  EXPECT_NEAR(ev->value_at_start, r->deterministic_value, 1e-9);
}

// Without BPI's warm start, 8 nodes and two restarts (one belief-grounded, one purely random)
// reach the exact value within 1% on tiger.95 (bench/policy/nlp_restarts: 9 of 10 seeds for the
// belief-grounded start, 0 of 10 for the purely random one). Seeds 1-3 are checked.
TEST(Nlp, BeliefGroundedRestartsReachTheExactValueWithoutAWarmStart) {
  auto m = support::Tiger95();
  for (uint64_t seed : {1, 2, 3}) {
    SCOPED_TRACE(seed);
    SolverOptions o;
    o.controller.max_nodes = 8;
    o.controller.nlp.restarts = 2;
    o.seed = seed;
    StopControl stop(60.0);
    auto r = controller::RunNlp(m, o, stop);
    ASSERT_TRUE(r.ok()) << r.error().message;
    ASSERT_EQ(r->log.size(), 2u);
    EXPECT_EQ(r->log[0].kind, "belief");
    EXPECT_EQ(r->log[1].kind, "random");
    EXPECT_LE(r->deterministic_value, kTigerUpper);
    EXPECT_GE(r->deterministic_value, kTigerExact - 0.01 * std::abs(kTigerExact));
    auto ev = core::Evaluate(m, r->deterministic);
    ASSERT_TRUE(ev.ok());
    EXPECT_NEAR(ev->value_at_start, r->deterministic_value, 1e-9);
  }
}

// The `nlp` solver (first restart near BPI's controller) with enough nodes: within 1% of exact.
TEST(Nlp, SolverWithEnoughNodesReachesTheExactValueWithinOnePercent) {
  auto m = support::Tiger95();
  SolverOptions o;
  o.solver = "nlp";
  o.controller.max_nodes = 8;
  auto s = MakeSolver(o);
  ASSERT_TRUE(s.ok());
  StopControl stop(60.0);
  auto r = (**s)(m, stop);
  ASSERT_TRUE(r.ok()) << r.error().message;
  ASSERT_TRUE(r->stats.lower.has_value());
  EXPECT_LE(*r->stats.lower, kTigerUpper);
  EXPECT_GE(*r->stats.lower, kTigerExact - 0.01 * std::abs(kTigerExact));
}

TEST(ControllerSolvers, RegisteredAndHandOverAClosedGraph) {
  auto m = support::Tiger95();
  SolverOptions o;
  o.solver = "bpi";
  o.controller.max_nodes = 4;
  auto s = MakeSolver(o);
  ASSERT_TRUE(s.ok()) << s.error().message;
  StopControl stop(30.0);
  auto r = (**s)(m, stop);
  ASSERT_TRUE(r.ok());
  EXPECT_TRUE(r->value_function.closed);
  policy::ExtractReport rep;
  auto g = policy::Extract(m, r->value_function, &rep);
  ASSERT_TRUE(g.ok());
  EXPECT_TRUE(rep.closed) << rep.message;
  EXPECT_FALSE(rep.lost_value) << rep.message;
  ASSERT_TRUE(r->stats.lower.has_value());
  EXPECT_NEAR(rep.certified_value, *r->stats.lower, 1e-7);
  EXPECT_LE(policy::Minimize(*g).num_nodes(), 4);
  // The graph handed over as it is extracts to the same graph as its closed value function.
  ASSERT_TRUE(r->graph.has_value());
  policy::ExtractReport graph_rep;
  auto from_graph = policy::Extract(m, *r->graph, &graph_rep);
  ASSERT_TRUE(from_graph.ok()) << from_graph.error().message;
  EXPECT_EQ(from_graph->start, g->start);
  EXPECT_EQ(from_graph->action, g->action);
  EXPECT_EQ(from_graph->next, g->next);
  ASSERT_EQ(from_graph->values.size(), g->values.size());
  for (size_t n = 0; n < g->values.size(); ++n) EXPECT_EQ(from_graph->values[n], g->values[n]) << n;
  EXPECT_EQ(graph_rep.certified_value, rep.certified_value);
}

}  // namespace
}  // namespace ipomdpc::solve
