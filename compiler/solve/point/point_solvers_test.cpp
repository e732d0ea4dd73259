// Point-based solvers and bounds against reference values we did not compute:
// tiger.95's exact V(b0) = 19.371368 (pomdp-solve incprune, converged; also SARSOP's bounds
// [19.3711, 19.3721] in AdaCompNUS/sarsop examples/POMDPX/Tiger.log), see
// ../shared/benchmarks/README.md. The model is built in code (tests/support: Cassandra's tiger.95).

#include <gtest/gtest.h>

#include "solve/point/belief_tree.hpp"
#include "solve/point/bounds.hpp"
#include "solve/point/point_solvers.hpp"
#include "solve/solver.hpp"
#include "support/models.hpp"

namespace ipomdpc::solve::point {
namespace {

constexpr double kTigerExact = 19.371368;

TEST(Bounds, TigerOrdering) {
  ir::Model m = support::Tiger95();
  InitialBounds b = ComputeInitialBounds(m);
  EXPECT_LE(b.blind, kTigerExact);
  EXPECT_GE(b.fib, kTigerExact);
  EXPECT_GE(b.qmdp, b.fib - 1e-9);
  EXPECT_GE(b.mdp, b.qmdp - 1e-9);
  // Listening forever earns -1 per step: -1 / (1 - 0.95) = -20; opening a door blindly earns
  // (-45 + ...) which is worse, so the blind bound is exactly -20.
  EXPECT_NEAR(b.blind, -20.0, 1e-6);
  EXPECT_EQ(m.actions[b.blind_action], "listen");
  // The MDP knows where the tiger is: 10 per step, 10 / 0.05 = 200.
  EXPECT_NEAR(b.mdp, 200.0, 1e-6);
}

class TigerSolver : public ::testing::TestWithParam<std::string> {};

TEST_P(TigerSolver, BoundsBracketExactValue) {
  ir::Model m = support::Tiger95();
  SolverOptions opts;
  opts.solver = GetParam();
  opts.point.precision = 1e-3;
  // PBVI and Perseus have no search towards b0: their upper bound comes from the sawtooth over
  // their own belief set and need not close, so they run for a short fixed time.
  bool searches = GetParam() == "hsvi2" || GetParam() == "sarsop";
  opts.time_limit = searches ? 20.0 : 1.0;
  auto solver = MakeSolver(opts);
  ASSERT_TRUE(solver.ok());
  StopControl stop(opts.time_limit);
  auto res = (**solver)(m, stop);
  ASSERT_TRUE(res.ok());
  ASSERT_TRUE(res->stats.lower && res->stats.upper);
  EXPECT_LE(*res->stats.lower, kTigerExact + 1e-6);
  EXPECT_GE(*res->stats.upper, kTigerExact - 1e-6);
  if (searches) {
    EXPECT_LE(*res->stats.upper - *res->stats.lower, 1e-3 + 1e-12);
    EXPECT_TRUE(res->stats.converged);
  }
  EXPECT_NEAR(*res->stats.lower, kTigerExact, 1e-3);
  // The value function agrees with the reported lower bound and carries actions and witnesses.
  EXPECT_NEAR(res->value_function.ValueAt(m.start), *res->stats.lower, 1e-9);
  for (const auto& v : res->value_function.vectors) {
    EXPECT_GE(v.action, 0);
    EXPECT_LT(v.action, 3);
    EXPECT_TRUE(v.witness.has_value());
  }
}

INSTANTIATE_TEST_SUITE_P(All, TigerSolver, ::testing::Values("pbvi", "perseus", "hsvi2", "sarsop"));

// --max-memory (PointOptions::max_memory): far above the process it changes nothing; below it
// the search ends before its first trial with the initial bounds, and says so.
class MemoryLimit : public ::testing::TestWithParam<std::string> {};

TEST_P(MemoryLimit, FarAboveChangesNothingBelowStopsAtOnce) {
  ir::Model m = support::Tiger95();
  auto run = [&](uint64_t max_memory) {
    SolverOptions opts;
    opts.solver = GetParam();
    opts.point.precision = 1e-3;
    opts.point.max_memory = max_memory;
    auto solver = MakeSolver(opts);
    EXPECT_TRUE(solver.ok());
    StopControl stop(std::nullopt);
    auto res = (**solver)(m, stop);
    EXPECT_TRUE(res.ok());
    return std::move(*res);
  };
  const SolveResult free = run(0), roomy = run(uint64_t{1} << 50), tight = run(1);
  ASSERT_EQ(free.value_function.vectors.size(), roomy.value_function.vectors.size());
  for (size_t i = 0; i < free.value_function.vectors.size(); ++i)
    EXPECT_EQ(free.value_function.vectors[i].values, roomy.value_function.vectors[i].values);
  EXPECT_EQ(*free.stats.lower, *roomy.stats.lower);
  EXPECT_FALSE(roomy.stats.memory_stopped);
  EXPECT_EQ(roomy.stats.memory_refused_vectors, 0);
  EXPECT_TRUE(tight.stats.memory_stopped);
  EXPECT_EQ(tight.stats.iterations, 0);
  EXPECT_FALSE(tight.stats.converged);
  EXPECT_LE(*tight.stats.lower, kTigerExact + 1e-6);
  EXPECT_GE(*tight.stats.upper, kTigerExact - 1e-6);
}

INSTANTIATE_TEST_SUITE_P(Search, MemoryLimit, ::testing::Values("hsvi2", "sarsop"));

}  // namespace
}  // namespace ipomdpc::solve::point
