#include "policy/simulate.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "core/evaluate.hpp"
#include "support/models.hpp"

namespace ipomdpc::policy {
namespace {

core::PolicyGraph ListenOnceThenOpen() {
  core::PolicyGraph g;
  g.num_observations = 2;
  g.action = {0, 2, 1};
  g.next = {1, 2, 0, 0, 0, 0};
  return g;
}

TEST(Simulate, AlwaysListenIsDeterministic) {
  auto m = support::Tiger95();
  core::PolicyGraph g;
  g.num_observations = 2;
  g.action = {0};
  g.next = {0, 0};
  SimulateOptions o;
  o.runs = 50;
  o.steps = 40;
  auto r = Simulate(m, g, o);
  ASSERT_TRUE(r.ok());
  const double expect = -(1 - std::pow(0.95, 40)) / 0.05;
  EXPECT_NEAR(r->mean, expect, 1e-9);
  EXPECT_NEAR(r->ci_high - r->ci_low, 0.0, 1e-9);
  // The same through an alpha-vector policy with one vector.
  core::ValueFunction vf;
  vf.vectors.resize(1);
  vf.vectors[0].values = Eigen::Vector2d(-20, -20);
  vf.vectors[0].action = 0;
  auto r2 = Simulate(m, vf, o);
  ASSERT_TRUE(r2.ok());
  EXPECT_NEAR(r2->mean, expect, 1e-9);
}

// The exact finite-horizon value lies in the 95% interval of the simulated mean (a test that can
// fail: with a wrong evaluation or a biased sampler it would).
TEST(Simulate, MatchesExactFiniteHorizonValue) {
  auto m = support::Tiger95();
  SimulateOptions o;
  o.runs = 20000;
  o.steps = 30;
  o.seed = 12345;
  auto r = Simulate(m, ListenOnceThenOpen(), o);
  ASSERT_TRUE(r.ok());
  core::EvaluateOptions eo;
  eo.horizon = 30;
  auto ev = core::Evaluate(m, ListenOnceThenOpen(), eo);
  ASSERT_TRUE(ev.ok());
  EXPECT_LE(r->ci_low, ev->value_at_start);
  EXPECT_GE(r->ci_high, ev->value_at_start);
  EXPECT_LT(r->ci_high - r->ci_low, 3.0);
}

TEST(Simulate, SameResultForAnyThreadCount) {
  auto m = support::Tiger95();
  SimulateOptions o;
  o.runs = 999;
  o.steps = 25;
  o.seed = 7;
  o.threads = 1;
  auto a = Simulate(m, ListenOnceThenOpen(), o);
  o.threads = 3;
  auto b = Simulate(m, ListenOnceThenOpen(), o);
  ASSERT_TRUE(a.ok() && b.ok());
  EXPECT_EQ(a->mean, b->mean);
  EXPECT_EQ(a->stddev, b->stddev);
  o.seed = 8;
  auto c = Simulate(m, ListenOnceThenOpen(), o);
  ASSERT_TRUE(c.ok());
  EXPECT_NE(a->mean, c->mean);
}

}  // namespace
}  // namespace ipomdpc::policy
