// `ipomdpc bounds MODEL --json` as a user runs it (a subprocess). Oracles not computed by us:
// tiger.95's MDP, QMDP and blind bounds derived by hand below, and pomdp-solve's converged exact
// values from shared/benchmarks/README.md, which every bound must bracket.

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <ostream>
#include <string>

#include "support/cli.hpp"
#include "support/models.hpp"

namespace {

namespace fs = std::filesystem;

const std::string kPomdp = std::string(IPOMDPC_BENCHMARKS_DIR) + "/pomdp/";

using ipomdpc::support::CliRun;
using ipomdpc::support::Ipomdpc;

nlohmann::json Bounds(const std::string& model) {
  CliRun r = Ipomdpc("bounds " + kPomdp + model + " --json");
  EXPECT_EQ(r.code, 0) << r.err;
  return r.code == 0 ? nlohmann::json::parse(r.out) : nlohmann::json::object();
}

// tiger.95 (gamma 0.95, b0 uniform). Knowing the state, the best is to open the tiger-free door
// every step (+10, the problem resets to a uniform state): V_MDP = 10 / 0.05 = 200 in both
// states. QMDP at b0 = max_a sum_s b0(s) Q_MDP(s, a): listen -1 + 0.95 * 200 = 189; opening a
// door 0.5 (10 + 190) + 0.5 (-100 + 190) = 145; so 189. Blind: always listening earns
// -1 / 0.05 = -20, opening the same door forever 0.5 * 10 - 0.5 * 100 = -45 per step.
TEST(BoundsCli, TigerMatchesTheHandDerivedBounds) {
  nlohmann::json j = Bounds("tiger.95.POMDP");
  ASSERT_TRUE(j.contains("upper") && j.contains("lower")) << j.dump();
  EXPECT_NEAR(j["upper"]["mdp"].get<double>(), 200.0, 1e-6);
  EXPECT_NEAR(j["upper"]["qmdp"].get<double>(), 189.0, 1e-6);
  EXPECT_NEAR(j["lower"]["blind"].get<double>(), -20.0, 1e-6);
  EXPECT_EQ(j["lower"]["blind_action"], "listen");
  // FIB is tighter than QMDP and still above the exact 19.371368.
  EXPECT_LT(j["upper"]["fib"].get<double>(), 189.0);
  EXPECT_GT(j["upper"]["fib"].get<double>(), 19.371368);
}

struct Exact {
  const char* file;
  double value;  // pomdp-solve's converged V(b0), shared/benchmarks/README.md
};
// What gtest prints for the parameter (CTest's names): the model, not the struct's bytes.
void PrintTo(const Exact& c, std::ostream* os) { *os << c.file; }

class BoundsBracket : public ::testing::TestWithParam<Exact> {};

TEST_P(BoundsBracket, BlindBelowExactBelowFibBelowQmdpBelowMdp) {
  const Exact e = GetParam();
  nlohmann::json j = Bounds(e.file);
  ASSERT_TRUE(j.contains("upper")) << j.dump();
  const double blind = j["lower"]["blind"], fib = j["upper"]["fib"], qmdp = j["upper"]["qmdp"],
               mdp = j["upper"]["mdp"];
  const double tol = 1e-6 * (1.0 + std::abs(e.value));
  EXPECT_LE(blind, e.value + tol);
  EXPECT_LE(e.value, fib + tol);
  EXPECT_LE(fib, qmdp + tol);
  EXPECT_LE(qmdp, mdp + tol);
  EXPECT_NEAR(j["gap"].get<double>(), fib - blind, 1e-9 * (1.0 + std::abs(fib)));
}

INSTANTIATE_TEST_SUITE_P(SharedBenchmarks, BoundsBracket,
                         ::testing::Values(Exact{"tiger.95.POMDP", 19.371368}, Exact{"cheese.95.POMDP", 3.486207},
                                           Exact{"mini-hall2.POMDP", 2.714281},
                                           Exact{"shuttle.95.POMDP", 32.889725},
                                           Exact{"network.POMDP", 293.185287}),
                         [](const auto& info) { return ipomdpc::support::CaseName(info.param.file); });

TEST(BoundsCli, MissingFileIsAnErrorWithoutOutput) {
  CliRun r = Ipomdpc("bounds " + kPomdp + "no-such-model.POMDP --json");
  EXPECT_NE(r.code, 0);
  EXPECT_TRUE(r.out.empty()) << r.out;
  EXPECT_NE(r.err.find("error:"), std::string::npos) << r.err;
}

}  // namespace
