// Policy-stage checks on the shared benchmark models (../shared/benchmarks), read with the
// Cassandra front end and solved with the project's solvers:
//  - exact evaluation of a policy graph equals Monte Carlo simulation within its error bars;
//  - tiger.95's converged exact solution minimizes to the known 5-node policy, and its certified
//    value equals the solver's value at the start belief.

#include <gtest/gtest.h>

#include <cmath>
#include <map>

#include "core/evaluate.hpp"
#include "policy/extract.hpp"
#include "policy/minimize.hpp"
#include "policy/simulate.hpp"
#include "solve/controller/bpi.hpp"
#include "solve/controller/nlp_controller.hpp"
#include "solve/point/bounds.hpp"
#include "solve/solver.hpp"
#include "support/models.hpp"

namespace ipomdpc::policy {
namespace {

class SharedModel : public ::testing::TestWithParam<const char*> {};

// A small controller from bounded policy iteration (3 nodes) for each model, evaluated exactly
// over the simulation's horizon, must lie within 4 standard errors of the simulated mean
// (a 95% interval would miss on about one model in twenty by design; 4 SE misses with
// probability 6e-5). The exact infinite-horizon value must be within the truncation bound.
TEST_P(SharedModel, ExactEvaluationEqualsSimulation) {
  ir::Model m = support::LoadModel(GetParam());
  ASSERT_GT(m.num_states(), 0);
  solve::SolverOptions o;
  o.controller.max_nodes = 3;
  core::StopControl stop(20.0);
  auto r = solve::controller::RunBpi(m, o, stop);
  ASSERT_TRUE(r.ok()) << r.error().message;
  const core::PolicyGraph& g = r->deterministic;
  // Never above the fast informed upper bound; never below the best blind policy (BPI's start).
  const auto bounds = solve::point::ComputeInitialBounds(m);
  const double tol = 1e-6 * std::max(1.0, std::abs(bounds.fib));
  EXPECT_LE(r->stochastic_value, bounds.fib + tol);
  EXPECT_LE(r->deterministic_value, bounds.fib + tol);
  EXPECT_GE(r->deterministic_value, bounds.blind - tol);
  SimulateOptions so;
  so.runs = 4000;
  so.steps = 120;
  so.seed = 2026;
  auto sim = Simulate(m, g, so);
  ASSERT_TRUE(sim.ok());
  core::EvaluateOptions fo;
  fo.horizon = so.steps;
  auto ev_t = core::Evaluate(m, g, fo);
  auto ev = core::Evaluate(m, g);
  ASSERT_TRUE(ev_t.ok() && ev.ok());
  const double se = sim->stddev / std::sqrt(so.runs);
  EXPECT_NEAR(sim->mean, ev_t->value_at_start, 4 * se + 1e-9)
      << GetParam() << ": 95% CI [" << sim->ci_low << ", " << sim->ci_high << "]";
  const double rmax = m.R.cwiseAbs().maxCoeff();
  EXPECT_NEAR(ev->value_at_start, ev_t->value_at_start,
              std::pow(m.discount, so.steps) * rmax / (1 - m.discount) + 1e-9);
  // The alpha-vector view (belief tracking over the graph's exact value vectors) is simulated too;
  // it acts greedily on those vectors, so it is at least as good as the graph up to noise.
  core::ValueFunction vf;
  for (int n = 0; n < g.num_nodes(); ++n) {
    core::AlphaVector av;
    av.values = ev->V.row(n).transpose();
    av.action = g.action[n];
    vf.vectors.push_back(av);
  }
  auto asim = Simulate(m, vf, so);
  ASSERT_TRUE(asim.ok());
  EXPECT_TRUE(std::isfinite(asim->mean));
}

// The controller NLP (2 nodes, 2 random restarts) on the small models: below the upper bound.
TEST_P(SharedModel, NlpStaysBelowTheUpperBound) {
  ir::Model m = support::LoadModel(GetParam());
  ASSERT_GT(m.num_states(), 0);
  if (m.num_states() > 20) GTEST_SKIP() << "kept fast: small models only";
  solve::SolverOptions o;
  o.controller.max_nodes = 2;
  o.controller.nlp.restarts = 2;
  core::StopControl stop(20.0);
  auto r = solve::controller::RunNlp(m, o, stop);
  ASSERT_TRUE(r.ok()) << r.error().message;
  const auto bounds = solve::point::ComputeInitialBounds(m);
  const double tol = 1e-6 * std::max(1.0, std::abs(bounds.fib));
  EXPECT_LE(r->stochastic_value, bounds.fib + tol);
  EXPECT_LE(r->deterministic_value, bounds.fib + tol);
  auto ev = core::Evaluate(m, r->deterministic);
  ASSERT_TRUE(ev.ok());
  EXPECT_NEAR(ev->value_at_start, r->deterministic_value,
              1e-9 * std::max(1.0, std::abs(r->deterministic_value)));
}

INSTANTIATE_TEST_SUITE_P(Benchmarks, SharedModel,
                         ::testing::Values("tiger.95.POMDP", "cheese.95.POMDP", "mini-hall2.POMDP",
                                           "shuttle.95.POMDP", "network.POMDP", "1d.POMDP", "parr95.95.POMDP",
                                           "paint.95.POMDP", "4x3.95.POMDP", "hallway.POMDP"),
                         [](const auto& info) { return support::CaseName(info.param); });

// tiger.95 solved exactly (incremental pruning to convergence): the minimized graph is the known
// policy — listen; after two more "tiger-left" than "tiger-right" open the right door (and the
// mirror image); opening resets to the start — 5 nodes, as pomdp-solve's converged .pg has
// reachable. Its certified value equals the solver's value at b0 and pomdp-solve's 19.371368.
TEST(TigerExact, MinimizedGraphHasTheKnownShapeAndValue) {
  ir::Model m = support::LoadModel("tiger.95.POMDP");
  solve::SolverOptions o;
  o.solver = "incprune";
  auto solver = solve::MakeSolver(o);
  ASSERT_TRUE(solver.ok()) << solver.error().message;  // the exact family is always built
  core::StopControl stop(120.0);
  auto r = (**solver)(m, stop);
  ASSERT_TRUE(r.ok()) << r.error().message;
  ASSERT_TRUE(r->stats.converged);
  ExtractReport rep;
  auto g = Extract(m, r->value_function, &rep);
  ASSERT_TRUE(g.ok()) << g.error().message;
  EXPECT_FALSE(rep.lost_value) << rep.message;
  core::PolicyGraph mg = Minimize(*g);
  auto ev = core::Evaluate(m, mg);
  ASSERT_TRUE(ev.ok());
  const double solver_value = r->value_function.ValueAt(m.start);
  EXPECT_NEAR(ev->value_at_start, solver_value, 1e-6);
  EXPECT_NEAR(ev->value_at_start, 19.371368, 1e-5);

  ASSERT_EQ(mg.num_nodes(), 5);
  const int kListen = 0, kOpenLeft = 1, kOpenRight = 2, kHearLeft = 0, kHearRight = 1;
  const int c0 = mg.start;
  ASSERT_EQ(mg.action[c0], kListen);
  const int left1 = mg.Next(c0, kHearLeft), right1 = mg.Next(c0, kHearRight);
  EXPECT_EQ(mg.action[left1], kListen);
  EXPECT_EQ(mg.action[right1], kListen);
  EXPECT_NE(left1, right1);
  // One more "left" is enough to open the right door; a contrary observation goes back to even.
  const int open_right = mg.Next(left1, kHearLeft), open_left = mg.Next(right1, kHearRight);
  EXPECT_EQ(mg.action[open_right], kOpenRight);
  EXPECT_EQ(mg.action[open_left], kOpenLeft);
  EXPECT_EQ(mg.Next(left1, kHearRight), c0);
  EXPECT_EQ(mg.Next(right1, kHearLeft), c0);
  for (int z : {kHearLeft, kHearRight}) {
    EXPECT_EQ(mg.Next(open_right, z), c0);
    EXPECT_EQ(mg.Next(open_left, z), c0);
  }
}

}  // namespace
}  // namespace ipomdpc::policy
