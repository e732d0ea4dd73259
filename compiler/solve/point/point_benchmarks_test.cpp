// The point-based solvers on the shared benchmark models (../shared/benchmarks/, read with the
// Cassandra front end) against values we did not compute: the exact V(b0) from pomdp-solve
// (README.md there: tiger.95 19.371368, cheese.95 3.486207, mini-hall2 2.714281, shuttle.95
// 32.889725, network 293.185287), RockSample[4,4]'s published value (about 18.0, Smith &
// Simmons 2004/2005, Kurniawati et al. 2008) and its sanity bound 10 * 0.95^3, and the Monte Carlo
// return of the computed policy (policy::Simulate).

#include <gtest/gtest.h>

#include <string>

#include "policy/simulate.hpp"
#include "solve/solver.hpp"
#include "support/models.hpp"
#include "support/sanitizer.hpp"

namespace ipomdpc::solve {
namespace {

SolveResult SolveWith(const ir::Model& m, const std::string& solver, double seconds, double precision) {
  SolverOptions opts;
  opts.solver = solver;
  opts.point.precision = precision;
  opts.time_limit = seconds;
  auto s = MakeSolver(opts);
  EXPECT_TRUE(s.ok());
  StopControl stop(opts.time_limit);
  auto r = (**s)(m, stop);
  EXPECT_TRUE(r.ok());
  return r.ok() ? *r : SolveResult{};
}

struct Case {
  const char* file;
  double exact;
};
constexpr Case kExact[] = {{"tiger.95.POMDP", 19.371368},   {"cheese.95.POMDP", 3.486207},
                           {"mini-hall2.POMDP", 2.714281},  {"shuttle.95.POMDP", 32.889725},
                           {"network.POMDP", 293.185287}};
// pomdp-solve prints 6 decimals.
constexpr double kPrinted = 1e-6;

class Exact : public ::testing::TestWithParam<std::string> {};

TEST_P(Exact, BoundsBracketTheExactValue) {
  const std::string solver = GetParam();
  const bool searches = solver == "hsvi2" || solver == "sarsop";
  for (const Case& c : kExact) {
    SCOPED_TRACE(c.file);
    ir::Model m = support::LoadModel(c.file);
    const bool network = std::string(c.file) == "network.POMDP";
    SolveResult r = SolveWith(m, solver, searches ? (network ? 2.0 : 20.0) : 0.5, 1e-3);
    ASSERT_TRUE(r.stats.lower && r.stats.upper);
    EXPECT_LE(*r.stats.lower, c.exact + kPrinted);
    EXPECT_GE(*r.stats.upper, c.exact - kPrinted);
    if (searches && !network) {
      // The gap closes to the precision, so both bounds are within 1e-3 of the exact value.
      EXPECT_TRUE(r.stats.converged);
      EXPECT_LE(*r.stats.upper - *r.stats.lower, 1e-3);
      EXPECT_NEAR(*r.stats.lower, c.exact, 1e-3 + kPrinted);
    }
    // The returned vectors give the reported lower bound at b0.
    EXPECT_NEAR(r.value_function.ValueAt(m.start), *r.stats.lower, 1e-9 * (1 + std::abs(c.exact)));
  }
}

INSTANTIATE_TEST_SUITE_P(Point, Exact, ::testing::Values("pbvi", "perseus", "hsvi2", "sarsop"));

TEST(RockSample44, LowerWithinOnePercentOfUpperNearPublished) {
  ir::Model m = support::LoadModel("RockSample_4_4.pomdp");
  ASSERT_EQ(m.num_states(), 257);
  for (const char* solver : {"hsvi2", "sarsop"}) {
    SCOPED_TRACE(solver);
    SolveResult r = SolveWith(m, solver, 20.0, 1e-3);
    double lo = *r.stats.lower, up = *r.stats.upper;
    EXPECT_LE(up - lo, 0.01 * std::abs(up));
    EXPECT_GE(lo, 10 * 0.95 * 0.95 * 0.95);  // walking east to the exit
    EXPECT_NEAR(lo, 18.0, 0.2);              // published: 18.0 (HSVI), 17.9-18.0 (SARSOP)
  }
}

TEST(RockSample44, BeliefSetSolversLeaveTheBlindBound) {
  // PBVI and Perseus within 2 s: well above walking east (10 * 0.95^3, the blind start bound)
  // and within 10% of the value HSVI2 certifies (gap <= 1e-3). Perseus used to end each stage
  // after one backup and stayed at exactly 8.57 for > 8 s (its lower reaches 16.8-17.9 by 0.6 s
  // over seeds 1-7 now; 10% leaves room for the random belief set).
  ir::Model m = support::LoadModel("RockSample_4_4.pomdp");
  ASSERT_EQ(m.num_states(), 257);
  SolveResult exact = SolveWith(m, "hsvi2", 20.0, 1e-3);
  ASSERT_TRUE(exact.stats.converged);
  const double v = *exact.stats.lower;
  for (const char* solver : {"pbvi", "perseus"}) {
    SCOPED_TRACE(solver);
    SolveResult r = SolveWith(m, solver, 2.0 * support::kSanitizerSlowdown, 1e-3);
    double lo = *r.stats.lower;
    EXPECT_GE(lo, 10 * 0.95 * 0.95 * 0.95 + 1);
    EXPECT_GE(lo, 0.9 * v);
    EXPECT_LE(lo, *exact.stats.upper + 1e-9);
  }
}

TEST(Simulation, ReturnAgreesWithTheLowerBound) {
  // tiger.95 solved to a gap of 1e-3: the simulated discounted return of the alpha-vector policy
  // must contain the bound in its 95% interval (SARSOP's shipped log: mean 19.26, CI (18.99,
  // 19.54) over 1000 runs). 300 steps make the truncation (0.95^300 * 200 < 1e-4) negligible.
  // Under the sanitizers 1000 runs, as SARSOP's log: with 4000 (each step picks the best of
  // ~700 vectors) the ASan+UBSan build passed the 600-s test limit on the shared 2-core machine.
  for (const char* file : {"tiger.95.POMDP", "shuttle.95.POMDP"}) {
    SCOPED_TRACE(file);
    ir::Model m = support::LoadModel(file);
    SolveResult r = SolveWith(m, "sarsop", 20.0, 1e-3);
    policy::SimulateOptions so;
    so.runs = support::kSanitized ? 1000 : 4000;
    so.steps = 300;
    so.seed = 7;
    so.threads = 1;
    auto sim = policy::Simulate(m, r.value_function, so);
    ASSERT_TRUE(sim.ok());
    EXPECT_LE(sim->ci_low, *r.stats.upper);
    EXPECT_GE(sim->ci_high, *r.stats.lower);
  }
}

}  // namespace
}  // namespace ipomdpc::solve
