// The exact solvers on the shared benchmark models (../shared/benchmarks/pomdp), against the
// exact values in ../shared/benchmarks/README.md (pomdp-solve, converged, same stopping rule).
// Only the models that converge in seconds are here; shuttle.95 and network are in
// bench/exact (minutes). Set POMDP_SOLVE to also compare with pomdp-solve's own run.

#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <ostream>
#include <sstream>

#include "solve/solver.hpp"
#include "support/models.hpp"

namespace ipomdpc::solve {
namespace {

SolveResult Solve(const ir::Model& m, const std::string& solver) {
  SolverOptions o;
  o.solver = solver;
  o.exact.lp = "dense";
  auto s = MakeSolver(o);
  StopControl stop(120.0);
  auto r = (**s)(m, stop);
  EXPECT_TRUE(r.ok());
  return std::move(*r);
}

using support::SetDistance;

struct Case {
  const char* file;
  double value;  // README: exact V(b0), pomdp-solve converged (6 decimals)
  int epochs;    // README: pomdp-solve incprune epochs
};
// What gtest prints for the parameter (CTest's names): the model, not the struct's bytes.
void PrintTo(const Case& c, std::ostream* os) { *os << c.file; }

class BenchmarkTest : public ::testing::TestWithParam<Case> {};

TEST_P(BenchmarkTest, IncpruneAndWitnessReproduceTheExactValue) {
  const Case& c = GetParam();
  ir::Model m = support::LoadModel(c.file);
  SolveResult inc = Solve(m, "incprune");
  ASSERT_TRUE(inc.stats.converged) << c.file;
  EXPECT_NEAR(inc.value_function.ValueAt(m.start), c.value, 1e-6) << c.file;
  EXPECT_NEAR(inc.stats.iterations, c.epochs, 3) << c.file;
  SolveResult wit = Solve(m, "witness");
  ASSERT_TRUE(wit.stats.converged) << c.file;
  EXPECT_NEAR(wit.value_function.ValueAt(m.start), c.value, 1e-6) << c.file;
  EXPECT_EQ(wit.value_function.vectors.size(), inc.value_function.vectors.size()) << c.file;
  EXPECT_LT(SetDistance(wit.value_function, inc.value_function), 1e-6) << c.file;
}

INSTANTIATE_TEST_SUITE_P(Shared, BenchmarkTest,
                         ::testing::Values(Case{"tiger.95.POMDP", 19.371368, 477},
                                           Case{"cheese.95.POMDP", 3.486207, 444},
                                           Case{"mini-hall2.POMDP", 2.714281, 440}),
                         [](const auto& info) { return support::CaseName(info.param.file); });

// Optional: pomdp-solve's own answer on the same machine (skipped unless POMDP_SOLVE is set).
TEST(PomdpSolve, SameValueAsPomdpSolveWhenAvailable) {
  const char* bin = std::getenv("POMDP_SOLVE");
  if (!bin || !*bin) GTEST_SKIP() << "POMDP_SOLVE not set";
  for (const char* f : {"tiger.95.POMDP", "cheese.95.POMDP"}) {
    std::string model = std::string(IPOMDPC_BENCHMARKS_DIR) + "/pomdp/" + f;
    std::string prefix = ::testing::TempDir() + "/ps_" + f;
    std::string cmd = std::string(bin) + " -pomdp " + model + " -method incprune -o " + prefix + " > /dev/null 2>&1";
    ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
    std::ifstream in(prefix + ".alpha");
    ir::Model m = support::LoadModel(f);
    double best = -1e300;
    std::string line;
    while (std::getline(in, line)) {
      if (line.empty()) continue;
      std::getline(in, line);
      std::istringstream vs(line);
      double v, dot = 0;
      for (int s = 0; s < m.num_states() && vs >> v; ++s) dot += v * m.start[s];
      best = std::max(best, dot);
    }
    SolveResult inc = Solve(m, "incprune");
    EXPECT_NEAR(inc.value_function.ValueAt(m.start), best, 1e-6) << f;
  }
}

}  // namespace
}  // namespace ipomdpc::solve
