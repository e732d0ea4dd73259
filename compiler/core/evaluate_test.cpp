#include "core/evaluate.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "core/discounted_solve.hpp"
#include "policy/minimize.hpp"
#include "support/models.hpp"

namespace ipomdpc::core {
namespace {

// Always listen: V = -1 / (1 - 0.95) = -20 in every state.
PolicyGraph AlwaysListen() {
  PolicyGraph g;
  g.num_observations = 2;
  g.action = {0};
  g.next = {0, 0};
  return g;
}

// Listen once, open the door opposite the heard tiger, start over. By symmetry V0(L) = V0(R) = v0
// with v0 = -1 + 0.95 * (0.85 * (10 + 0.95 v0) + 0.15 * (-100 + 0.95 v0)), so
// v0 = (-1 - 6.5 * 0.95) / (1 - 0.95^2) = -7.175 / 0.0975.
PolicyGraph ListenOnceThenOpen() {
  PolicyGraph g;
  g.num_observations = 2;
  g.action = {0, 2, 1};  // listen, open-right, open-left
  g.next = {1, 2, 0, 0, 0, 0};
  return g;
}

TEST(Evaluate, AlwaysListenIsMinusTwenty) {
  auto m = support::Tiger95();
  auto ev = Evaluate(m, AlwaysListen());
  ASSERT_TRUE(ev.ok()) << ev.error().message;
  EXPECT_NEAR(ev->value_at_start, -20.0, 1e-12);
  EXPECT_NEAR(ev->V(0, 0), -20.0, 1e-12);
  EXPECT_NEAR(ev->V(0, 1), -20.0, 1e-12);
  EXPECT_LT(ev->residual, 1e-12);
}

TEST(Evaluate, ListenOnceThenOpenMatchesHandDerivation) {
  auto m = support::Tiger95();
  auto ev = Evaluate(m, ListenOnceThenOpen());
  ASSERT_TRUE(ev.ok());
  const double v0 = -7.175 / 0.0975;
  EXPECT_NEAR(ev->value_at_start, v0, 1e-10);
  EXPECT_NEAR(ev->V(1, 0), 10 + 0.95 * v0, 1e-10);  // open-right with the tiger left
  EXPECT_NEAR(ev->V(1, 1), -100 + 0.95 * v0, 1e-10);
  EXPECT_NEAR(ev->V(2, 0), -100 + 0.95 * v0, 1e-10);  // open-left with the tiger left
}

TEST(Evaluate, IterativeAgreesWithLu) {
  auto m = support::Tiger95();
  EvaluateOptions it;
  it.iterative = true;
  it.tolerance = 1e-9;
  auto a = Evaluate(m, ListenOnceThenOpen());
  auto b = Evaluate(m, ListenOnceThenOpen(), it);
  ASSERT_TRUE(a.ok() && b.ok());
  EXPECT_NEAR(a->value_at_start, b->value_at_start, 1e-8);
}

// A value iteration cut after k sweeps (here by max_iterations, as a deadline would) returns its
// iterate with the bound gamma/(1-gamma) ||V_k - V_{k-1}||: every exact V(n, s) (LU) lies within
// it, and it shrinks with k. Without bound_when_cut the cut iterate is returned as before.
TEST(Evaluate, CutValueIterationBracketsTheExactValues) {
  auto m = support::Tiger95();
  auto exact = Evaluate(m, ListenOnceThenOpen());
  ASSERT_TRUE(exact.ok());
  double previous = std::numeric_limits<double>::infinity();
  for (int k : {1, 5, 20, 100}) {
    SCOPED_TRACE(k);
    EvaluateOptions cut;
    cut.iterative = true;
    cut.max_iterations = k;
    cut.bound_when_cut = true;
    auto ev = Evaluate(m, ListenOnceThenOpen(), cut);
    ASSERT_TRUE(ev.ok()) << ev.error().message;
    EXPECT_GT(ev->error_bound, 0);
    EXPECT_LT(ev->error_bound, previous);
    previous = ev->error_bound;
    EXPECT_LE((ev->V - exact->V).cwiseAbs().maxCoeff(), ev->error_bound);
    EXPECT_LE(std::abs(ev->value_at_start - exact->value_at_start), ev->error_bound);
  }
  EvaluateOptions zero;
  zero.iterative = true;
  zero.max_iterations = 0;  // no sweep: nothing to bound
  zero.bound_when_cut = true;
  auto none = Evaluate(m, ListenOnceThenOpen(), zero);
  ASSERT_TRUE(none.ok());
  EXPECT_EQ(none->error_bound, 0);
  EXPECT_EQ(Evaluate(m, ListenOnceThenOpen())->error_bound, 0);  // LU: exact
}

// A solve whose limit has already passed does no iteration (a chunk started past the limit ran
// on for up to a second on hallway under load): it returns its start with the start's residual
// bound, which holds (checked against the direct solution of the same 2x2 system).
TEST(SolveDiscounted, PastTheLimitReturnsTheStartWithAValidBound) {
  // x = r + 0.9 P x with P = [[0.5, 0.5], [0, 1]], r = (1, 2): x1 = 20, x0 = (1 + 9) / 0.55.
  RowSparse P(2, 2);
  P.insert(0, 0) = 0.5;
  P.insert(0, 1) = 0.5;
  P.insert(1, 1) = 1.0;
  P.makeCompressed();
  const Eigen::Vector2d r(1, 2), exact(10 / 0.55, 20);
  const StopControl expired(0.0);
  DiscountedSolveOptions o;
  o.stop = &expired;
  DiscountedSolution cut = SolveDiscounted(P, r, 0.9, Eigen::Vector2d(5, 5), o);
  EXPECT_TRUE(cut.stopped);
  EXPECT_EQ(cut.iterations, 0);
  EXPECT_EQ(cut.x, Eigen::Vector2d(5, 5));
  EXPECT_GT(cut.bound, 0);
  EXPECT_LE((cut.x - exact).cwiseAbs().maxCoeff(), cut.bound);
  DiscountedSolution full = SolveDiscounted(P, r, 0.9, Eigen::Vector2d(5, 5), DiscountedSolveOptions{});
  EXPECT_TRUE(full.converged);
  EXPECT_NEAR(full.x[0], exact[0], 1e-8);
  EXPECT_NEAR(full.x[1], exact[1], 1e-8);
}

TEST(Evaluate, FiniteHorizon) {
  auto m = support::Tiger95();
  EvaluateOptions h;
  h.horizon = 3;
  auto ev = Evaluate(m, AlwaysListen(), h);
  ASSERT_TRUE(ev.ok());
  EXPECT_NEAR(ev->value_at_start, -1 - 0.95 - 0.95 * 0.95, 1e-12);
  // Horizon 2 of listen-then-open from the uniform belief: -1 + 0.95 * (0.85 * 10 + 0.15 * -100).
  h.horizon = 2;
  auto ev2 = Evaluate(m, ListenOnceThenOpen(), h);
  ASSERT_TRUE(ev2.ok());
  EXPECT_NEAR(ev2->value_at_start, -1 + 0.95 * (8.5 - 15), 1e-12);
}

// One node choosing listen or open-left with probability 1/2, always returning to itself.
// With a = V(L), c = V(R): a = -50.5 + 0.95 (0.75 a + 0.25 c), c = 4.5 + 0.95 (0.25 a + 0.75 c),
// so a + c = -46 / 0.05 = -920 and the value at the uniform belief is -460.
TEST(Evaluate, StochasticControllerMatchesHandDerivation) {
  auto m = support::Tiger95();
  StochasticController c;
  c.num_nodes = 1;
  c.num_actions = 3;
  c.num_observations = 2;
  c.psi = {0.5, 0.5, 0};
  c.eta.assign(6, 1.0);
  auto ev = Evaluate(m, c);
  ASSERT_TRUE(ev.ok()) << ev.error().message;
  EXPECT_NEAR(ev->value_at_start, -460.0, 1e-9);
  EXPECT_NEAR(ev->V(0, 0) - ev->V(0, 1), -55.0 / 0.525, 1e-9);
}

TEST(Evaluate, RejectsMalformedGraphs) {
  auto m = support::Tiger95();
  PolicyGraph g = AlwaysListen();
  g.next = {0, 3};
  EXPECT_FALSE(Evaluate(m, g).ok());
  g = AlwaysListen();
  g.action = {7};
  EXPECT_FALSE(Evaluate(m, g).ok());
  m.discount = 1.0;
  EXPECT_FALSE(Evaluate(m, AlwaysListen()).ok());
}

TEST(Evaluate, ValueLost) {
  auto m = support::Tiger95();
  auto lost = ValueLost(m, AlwaysListen(), ListenOnceThenOpen());
  ASSERT_TRUE(lost.ok());
  EXPECT_NEAR(*lost, -20.0 + 7.175 / 0.0975, 1e-10);
}

}  // namespace
}  // namespace ipomdpc::core

namespace ipomdpc::core {
namespace {

// tiger.95's optimal policy written down by hand: listen; two net "tiger-left"s open the right
// door, two net "tiger-right"s the left one; opening resets. Its exact value must be pomdp-solve's
// converged V(b0) = 19.371368 (shared/benchmarks README), an oracle we did not compute.
PolicyGraph TigerOptimalByHand() {
  PolicyGraph g;
  g.num_observations = 2;
  // 0 even, 1 one left, 2 one right, 3 open-right, 4 open-left
  g.action = {0, 0, 0, 2, 1};
  g.next = {1, 2, /*1*/ 3, 0, /*2*/ 0, 4, /*3*/ 0, 0, /*4*/ 0, 0};
  return g;
}

TEST(Evaluate, HandWrittenTigerPolicyHasPomdpSolvesValue) {
  auto m = support::Tiger95();
  auto ev = Evaluate(m, TigerOptimalByHand());
  ASSERT_TRUE(ev.ok());
  EXPECT_NEAR(ev->value_at_start, 19.371368, 5e-7);
}

// Merging every listen node (tolerance 1e3) leaves "always listen" (-20): the value lost,
// computed exactly, is 19.371368 + 20.
TEST(Evaluate, MergeToleranceValueLost) {
  auto m = support::Tiger95();
  PolicyGraph g = TigerOptimalByHand();
  auto ev = Evaluate(m, g);
  ASSERT_TRUE(ev.ok());
  for (int n = 0; n < g.num_nodes(); ++n) g.values.push_back(ev->V.row(n).transpose());
  policy::MinimizeOptions o;
  o.merge_tolerance = 1e3;
  PolicyGraph merged = policy::Minimize(g, o);
  EXPECT_EQ(merged.num_nodes(), 1);
  auto lost = ValueLost(m, g, merged);
  ASSERT_TRUE(lost.ok());
  EXPECT_NEAR(*lost, 19.371368 + 20.0, 5e-7);
  // A tolerance below the gap between the listen nodes' vectors merges nothing.
  o.merge_tolerance = 1e-3;
  EXPECT_EQ(policy::Minimize(g, o).num_nodes(), 5);
}

}  // namespace
}  // namespace ipomdpc::core
