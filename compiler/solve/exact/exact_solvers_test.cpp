#include "solve/exact/exact_solvers.hpp"

#include <gtest/gtest.h>

#include <map>

#include "support/models.hpp"
#include "solve/exact/value_iteration.hpp"

namespace ipomdpc::solve {
namespace {

SolveResult Solve(const ir::Model& m, const std::string& solver, SolverOptions opts = {}) {
  opts.solver = solver;
  auto s = MakeSolver(opts);
  EXPECT_TRUE(s.ok());
  StopControl stop(opts.time_limit);
  auto r = (**s)(m, stop);
  EXPECT_TRUE(r.ok()) << (r.ok() ? "" : r.error().message);
  return std::move(*r);
}

// Converged tiger.95 solutions, computed once per solver for all tests.
const SolveResult& ConvergedTiger(const std::string& solver) {
  static std::map<std::string, SolveResult> cache;
  auto it = cache.find(solver);
  if (it == cache.end()) {
    SolverOptions o;
    o.exact.lp = "dense";  // the fast back end; CLP and CGAL are checked against it below
    it = cache.emplace(solver, Solve(support::Tiger95(), solver, o)).first;
  }
  return it->second;
}

using support::SetDistance;

TEST(ExactSolvers, Registered) {
  auto names = SolverNames();
  for (const char* n : {"enum", "witness", "incprune"})
    EXPECT_NE(std::find(names.begin(), names.end(), n), names.end()) << n;
}

// tiger.95's exact value at the uniform start is 19.371368 (pomdp-solve, converged; SARSOP's
// bounds [19.3711, 19.3721] bracket it): ../shared/benchmarks/README.md.
class TigerTest : public ::testing::TestWithParam<std::string> {};

TEST_P(TigerTest, ConvergesToTheKnownValue) {
  ir::Model m = support::Tiger95();
  const SolveResult& r = ConvergedTiger(GetParam());
  EXPECT_TRUE(r.stats.converged);
  EXPECT_NEAR(r.value_function.ValueAt(m.start), 19.371368, 1e-6);
  // pomdp-solve needs 477 epochs with the same rule.
  EXPECT_NEAR(r.stats.iterations, 477, 3);
  EXPECT_TRUE(r.value_function.closed);
  // Closed policy graph: every successor indexes the final set.
  for (const auto& v : r.value_function.vectors)
    for (int s : v.successor) {
      EXPECT_GE(s, 0);
      EXPECT_LT(s, static_cast<int>(r.value_function.vectors.size()));
    }
}

TEST_P(TigerTest, PolicyListensUntilConfidentThenOpensTheOtherDoor) {
  ir::Model m = support::Tiger95();
  const SolveResult& r = ConvergedTiger(GetParam());
  const auto& vf = r.value_function;
  auto action_at = [&](double p_left) {
    Eigen::Vector2d b(p_left, 1 - p_left);
    return vf.vectors[vf.BestAt(b)].action;
  };
  EXPECT_EQ(action_at(0.5), 0);   // listen when unsure
  EXPECT_EQ(action_at(0.98), 2);  // tiger surely left: open right
  EXPECT_EQ(action_at(0.02), 1);  // tiger surely right: open left
  // Monotone: listen on one interval around 0.5, open outside it.
  int changes = 0;
  for (int i = 1; i <= 100; ++i) changes += action_at(i / 100.0) != action_at((i - 1) / 100.0);
  EXPECT_EQ(changes, 2);
  // From the start node, hearing the tiger on the left twice (0.5 -> 0.85 -> 0.97) leads to
  // opening the right door; one hearing is not enough.
  int node = vf.BestAt(m.start);
  EXPECT_EQ(vf.vectors[node].action, 0);
  node = vf.vectors[node].successor[0];
  EXPECT_EQ(vf.vectors[node].action, 0);
  node = vf.vectors[node].successor[0];
  EXPECT_EQ(vf.vectors[node].action, 2);
}

INSTANTIATE_TEST_SUITE_P(Solvers, TigerTest, ::testing::Values("enum", "witness", "incprune"));

TEST(ExactSolvers, SameValueFunctionFromEveryAlgorithm) {
  const SolveResult &e = ConvergedTiger("enum"), &w = ConvergedTiger("witness"),
                    &i = ConvergedTiger("incprune");
  EXPECT_EQ(e.value_function.vectors.size(), i.value_function.vectors.size());
  EXPECT_EQ(w.value_function.vectors.size(), i.value_function.vectors.size());
  EXPECT_LT(SetDistance(e.value_function, i.value_function), 1e-6);
  EXPECT_LT(SetDistance(w.value_function, i.value_function), 1e-6);
}

// The growth note: the sizes of 4x3.95 under incprune (epochs 8-10) are flagged; a large set that
// holds steady (network.95 peaks near 1,100) and a small one that quadruples are not.
TEST(ExactSolvers, ExplodingVectorSetsAreToldApartFromLargeSteadyOnes) {
  EXPECT_TRUE(exact::VectorSetExploding({435, 1400, 4836}));
  EXPECT_FALSE(exact::VectorSetExploding({435, 4836}));  // two epochs of history needed
  EXPECT_FALSE(exact::VectorSetExploding({2500, 2600, 2700}));
  EXPECT_FALSE(exact::VectorSetExploding({100, 250, 1000}));
}

TEST(ExactSolvers, AutoLpPicksTheDenseBackEndForSmallModels) {
  ir::Model m = support::Tiger95();
  SolveResult r = Solve(m, "incprune");  // default: --lp auto
  EXPECT_EQ(r.stats.lp_backend, "dense");
}

TEST(ExactSolvers, ClpBackendGivesTheSameConvergedSolution) {
  ir::Model m = support::Tiger95();
  SolverOptions opts;
  opts.exact.lp = "clp";
  SolveResult r = Solve(m, "incprune", opts);
  EXPECT_EQ(r.stats.lp_backend, "clp");
  EXPECT_TRUE(r.stats.converged);
  EXPECT_NEAR(r.value_function.ValueAt(m.start), 19.371368, 1e-6);
  EXPECT_LT(SetDistance(r.value_function, ConvergedTiger("incprune").value_function), 1e-6);
}

TEST(ExactSolvers, HorizonOneIsTheBestImmediateReward) {
  ir::Model m = support::Tiger95();
  SolverOptions o;
  o.horizon = 1;
  SolveResult r = Solve(m, "incprune", o);
  EXPECT_EQ(r.stats.iterations, 1);
  EXPECT_EQ(r.value_function.vectors.size(), 3u);  // each action wins somewhere
  EXPECT_DOUBLE_EQ(r.value_function.ValueAt(m.start), -1.0);
  EXPECT_FALSE(r.value_function.closed);
}

TEST(ExactSolvers, DeterministicAcrossThreadCounts) {
  ir::Model m = support::Tiger95();
  SolverOptions one, two;
  one.exact.lp = two.exact.lp = "dense";
  one.threads = 1;
  two.threads = 2;
  one.horizon = two.horizon = 30;  // the largest sets (~100 vectors) occur around here
  for (const char* s : {"incprune", "witness", "enum"}) {
    SolveResult a = Solve(m, s, one), b = Solve(m, s, two);
    ASSERT_EQ(a.value_function.vectors.size(), b.value_function.vectors.size()) << s;
    for (size_t k = 0; k < a.value_function.vectors.size(); ++k) {
      const auto& x = a.value_function.vectors[k];
      const auto& y = b.value_function.vectors[k];
      EXPECT_EQ(x.action, y.action);
      EXPECT_EQ(x.successor, y.successor);
      for (int st = 0; st < x.values.size(); ++st) EXPECT_EQ(x.values[st], y.values[st]) << s;
    }
  }
}

TEST(ExactSolvers, ExactLpBackendAgreesWithClp) {
  ir::Model m = support::Tiger95();
  SolverOptions clp, ex;
  clp.horizon = ex.horizon = 8;
  ex.exact.lp = "exact";
  for (const char* s : {"incprune", "witness"}) {
    SolveResult a = Solve(m, s, clp), b = Solve(m, s, ex);
    EXPECT_EQ(b.stats.lp_backend, "exact");
    EXPECT_EQ(a.value_function.vectors.size(), b.value_function.vectors.size()) << s;
    EXPECT_LT(SetDistance(a.value_function, b.value_function), 1e-9) << s;
  }
}

TEST(ExactSolvers, TimeLimitReturnsTheLastCompleteEpoch) {
  ir::Model m = support::Tiger95();
  SolverOptions o;
  o.time_limit = 0.0;
  SolveResult r = Solve(m, "incprune", o);
  EXPECT_TRUE(r.stats.timed_out);
  EXPECT_FALSE(r.stats.converged);
  EXPECT_EQ(r.stats.iterations, 0);
  ASSERT_EQ(r.value_function.vectors.size(), 1u);  // V_0 = {0}
}

// max_vectors bounds the work by a count: the run ends after the first epoch whose set is
// larger, not converged and not timed out, whatever the machine's speed.
TEST(ExactSolvers, MaxVectorsStopsAfterTheFirstLargerEpoch) {
  const SolveResult& full = ConvergedTiger("incprune");
  ASSERT_TRUE(full.stats.converged);
  ASSERT_GT(full.value_function.vectors.size(), 3u);
  SolverOptions o;
  o.exact.lp = "dense";
  o.exact.max_vectors = 3;
  SolveResult r = Solve(support::Tiger95(), "incprune", o);
  EXPECT_FALSE(r.stats.converged);
  EXPECT_FALSE(r.stats.timed_out);
  EXPECT_GT(r.value_function.vectors.size(), 3u);
  EXPECT_LT(r.stats.iterations, full.stats.iterations);
  // A limit the converged set stays within changes nothing.
  o.exact.max_vectors = static_cast<int64_t>(full.stats.peak_vectors);
  SolveResult same = Solve(support::Tiger95(), "incprune", o);
  EXPECT_TRUE(same.stats.converged);
  EXPECT_EQ(same.stats.iterations, full.stats.iterations);
}

TEST(ExactSolvers, UndiscountedWithoutHorizonIsAnError) {
  ir::Model m = support::Tiger95();
  m.discount = 1.0;
  SolverOptions o;
  o.solver = "incprune";
  auto s = MakeSolver(o);
  ASSERT_TRUE(s.ok());
  StopControl stop;
  auto r = (**s)(m, stop);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().message.find("--horizon"), std::string::npos);
}

TEST(WeakBound, IsPomdpSolvesOneSidedRule) {
  Eigen::MatrixXd cur(2, 1), prev(2, 2);
  cur << 1.0, 2.0;
  prev << 1.0, 0.0, 2.5, 0.0;
  EXPECT_DOUBLE_EQ(exact::WeakBound(cur, prev), 0.5);
  EXPECT_DOUBLE_EQ(exact::WeakBound(prev, cur), 2.0);
}

}  // namespace
}  // namespace ipomdpc::solve
