// The policy stage as a user runs it: `ipomdpc solve --json` (minimized node count, certified
// value, --merge-tolerance), `ipomdpc compile --max-nodes/--merge-tolerance` and
// `ipomdpc pareto --json` (deterministic), run as subprocesses on the shared benchmarks.
// Oracles: pomdp-solve's converged values (shared/benchmarks/README.md), SARSOP's upper bound on
// tiger.95, and always-listen on tiger.95 = -1 / (1 - 0.95) = -20 by hand.

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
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
constexpr double kTigerUpper = 19.3721;  // SARSOP's upper bound at precision 1e-3

using ipomdpc::support::CliRun;
using ipomdpc::support::Ipomdpc;
using ipomdpc::support::ReadFile;

nlohmann::json SolveJson(const std::string& model, const std::string& extra = "") {
  CliRun r = Ipomdpc("solve " + kPomdp + model + " --solver incprune --lp dense --json -q " + extra);
  EXPECT_EQ(r.code, 0) << r.err;
  return r.code == 0 ? nlohmann::json::parse(r.out) : nlohmann::json::object();
}

// For converged exact solutions the minimized graph's certified value equals the solver's value
// at the start belief, and pomdp-solve's converged value; the graph is no larger than the
// reachable part of pomdp-solve's converged .pg.
struct Converged {
  const char* model;
  double pomdp_solve_value;
  int pomdp_solve_reachable_nodes;
};
// What gtest prints for the parameter (CTest's names): the model, not the struct's bytes.
void PrintTo(const Converged& c, std::ostream* os) { *os << c.model; }

class ConvergedExact : public ::testing::TestWithParam<Converged> {};

TEST_P(ConvergedExact, CertifiedValueEqualsTheValueAtStart) {
  const Converged& c = GetParam();
  nlohmann::json j = SolveJson(c.model);
  ASSERT_TRUE(j.value("converged", false)) << j.dump(2);
  ASSERT_TRUE(j["certified_value"].is_number()) << j.dump(2);
  const double certified = j["certified_value"], at_start = j["value_at_start"];
  EXPECT_NEAR(certified, at_start, 1e-6);
  EXPECT_NEAR(certified, c.pomdp_solve_value, 1e-5);
  EXPECT_NEAR(j["value_at_start_minus_certified"].get<double>(), at_start - certified, 1e-12);
  const int nodes = j["policy_graph_nodes"], extracted = j["policy_graph_extracted_nodes"];
  EXPECT_GE(nodes, 1);
  EXPECT_LE(nodes, extracted);
  EXPECT_LE(nodes, c.pomdp_solve_reachable_nodes);
  EXPECT_FALSE(j.contains("merge_tolerance"));
}

INSTANTIATE_TEST_SUITE_P(SharedBenchmarks, ConvergedExact,
                         ::testing::Values(Converged{"tiger.95.POMDP", 19.371368, 5},
                                           Converged{"cheese.95.POMDP", 3.486207, 6},
                                           Converged{"mini-hall2.POMDP", 2.714281, 8}),
                         [](const auto& info) { return ipomdpc::support::CaseName(info.param.model); });

// tiger.95's minimized graph has 5 nodes (three listen nodes, two open nodes). A tolerance larger
// than the spread of the listen nodes' value vectors merges them into the start node: always
// listen, 1 node, worth exactly -20. The reported loss must be the difference of the two exact
// evaluations (the unmerged run's certified value minus the merged one).
TEST(MergeTolerance, LargerThanTheSpreadCollapsesTigerAndReportsTheExactLoss) {
  nlohmann::json plain = SolveJson("tiger.95.POMDP");
  nlohmann::json merged = SolveJson("tiger.95.POMDP", "--merge-tolerance 1000");
  ASSERT_TRUE(plain["certified_value"].is_number() && merged["certified_value"].is_number())
      << merged.dump(2);
  EXPECT_EQ(plain["policy_graph_nodes"], 5);
  EXPECT_EQ(merged["policy_graph_nodes"], 1);
  EXPECT_EQ(merged["policy_graph_nodes_before_merge"], 5);
  EXPECT_NEAR(merged["certified_value"].get<double>(), -20.0, 1e-9);
  EXPECT_NEAR(merged["certified_value_before_merge"].get<double>(), plain["certified_value"].get<double>(),
              1e-9);
  EXPECT_NEAR(merged["value_lost_by_merge"].get<double>(),
              plain["certified_value"].get<double>() - merged["certified_value"].get<double>(), 1e-9);
  EXPECT_GT(merged["value_lost_by_merge"].get<double>(), 39.0);
}

// --merge-tolerance 0 keeps the graph whole (issue 16): no merge at all, nothing reported; on a
// point-based solve, where the default merges within the solver's gap, the graph is the whole one.
TEST(MergeTolerance, ZeroKeepsTheGraphWhole) {
  nlohmann::json j = SolveJson("tiger.95.POMDP", "--merge-tolerance 0");
  EXPECT_FALSE(j.contains("value_lost_by_merge")) << j.dump(2);
  EXPECT_EQ(j["policy_graph_nodes"], 5);
  EXPECT_NEAR(j["certified_value"].get<double>(), 19.371368, 1e-5);
  const auto sarsop = [](const std::string& extra) {
    CliRun r = Ipomdpc("solve " + kPomdp + "4x3.95.POMDP --solver sarsop --json -q " + extra);
    EXPECT_EQ(r.code, 0) << r.err;
    return r.code == 0 ? nlohmann::json::parse(r.out) : nlohmann::json::object();
  };
  nlohmann::json whole = sarsop("--merge-tolerance 0");
  nlohmann::json merged = sarsop("");
  EXPECT_FALSE(whole.contains("value_lost_by_merge")) << whole.dump(2);
  ASSERT_TRUE(merged["value_lost_by_merge"].is_number()) << merged.dump(2);
  EXPECT_EQ(merged["policy_graph_nodes_before_merge"], whole["policy_graph_nodes"]);
  EXPECT_LT(merged["policy_graph_nodes"].get<int>(), whole["policy_graph_nodes"].get<int>());
  EXPECT_LE(merged["merge_tolerance"].get<double>(), 1e-3);  // the gap, at most the precision
}

TEST(MergeTolerance, SolveTextSaysItOnce) {
  CliRun r = Ipomdpc("solve " + kPomdp + "tiger.95.POMDP --solver incprune --lp dense -q --merge-tolerance 1000");
  ASSERT_EQ(r.code, 0) << r.err;
  const std::string all = r.out + r.err;
  size_t count = 0;
  for (size_t p = all.find("5 -> 1 nodes"); p != std::string::npos; p = all.find("5 -> 1 nodes", p + 1)) ++count;
  EXPECT_EQ(count, 1u) << "stdout:\n" << r.out << "stderr:\n" << r.err;
  EXPECT_NE(r.out.find("merge:           tolerance 1000, 5 -> 1 nodes, value lost 39.37136"), std::string::npos)
      << r.out;
}

TEST(MergeTolerance, CompileMergesTooAndSaysWhatItLost) {
  const fs::path out = fs::temp_directory_path() / ("ipomdpc_merge_" + std::to_string(::getpid()) + ".json");
  CliRun r = Ipomdpc("compile " + kPomdp +
                     "tiger.95.POMDP --solver incprune --lp dense --quiet --format json "
                     "--merge-tolerance 1000 -o " +
                     out.string());
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.err.find("--merge-tolerance 1000: 5 -> 1 nodes"), std::string::npos) << r.err;
  auto j = nlohmann::json::parse(ReadFile(out));
  fs::remove(out);
  EXPECT_EQ(j["nodes"].size(), 1u);
  EXPECT_NEAR(j["certified_value"].get<double>(), -20.0, 1e-9);
}

TEST(Compile, MaxNodesBoundsTheControllerSolversGraph) {
  const fs::path out =
      fs::temp_directory_path() / ("ipomdpc_maxnodes_" + std::to_string(::getpid()) + ".json");
  for (int n : {2, 8}) {
    SCOPED_TRACE(n);
    CliRun r =
        Ipomdpc("compile " + kPomdp + "tiger.95.POMDP --solver bpi --quiet --format json --max-nodes " +
                std::to_string(n) + " -o " + out.string());
    ASSERT_EQ(r.code, 0) << r.err;
    auto j = nlohmann::json::parse(ReadFile(out));
    EXPECT_LE(j["nodes"].size(), static_cast<size_t>(n));
    EXPECT_LE(j["certified_value"].get<double>(), kTigerUpper);
    // 8 nodes hold the 5-node optimal policy; bounded policy iteration finds it.
    if (n == 8) {
      EXPECT_NEAR(j["certified_value"].get<double>(), 19.371368, 1e-5);
    }
  }
  fs::remove(out);
  EXPECT_NE(Ipomdpc("compile " + kPomdp + "tiger.95.POMDP --max-nodes 0 -o " + out.string()).code, 0);
}

// pareto --json: byte-identical across runs (no timing unless --timing); the documented keys;
// certified values never above the upper bound and never falling with a larger budget.
TEST(Pareto, JsonIsDeterministicAndTimingIsOptIn) {
  const std::string args = "pareto " + kPomdp + "tiger.95.POMDP --max-nodes 1,2,4 --json";
  CliRun a = Ipomdpc(args), b = Ipomdpc(args);
  ASSERT_EQ(a.code, 0) << a.err;
  ASSERT_EQ(b.code, 0) << b.err;
  EXPECT_EQ(a.out, b.out);
  auto j = nlohmann::json::parse(a.out);
  ASSERT_EQ(j.size(), 3u);
  double last = -1e300;
  for (const auto& p : j) {
    EXPECT_FALSE(p.contains("seconds"));
    ASSERT_TRUE(p.contains("nodes") && p.contains("value") && p.contains("graph_nodes"));
    ASSERT_TRUE(p.contains("optimal") && p.contains("bound") && p.contains("bound_source") && p.contains("complete"));
    EXPECT_LE(p["graph_nodes"].get<int>(), p["nodes"].get<int>());
    // Up to 4 nodes the branch and bound finishes: proven, bound = value.
    EXPECT_TRUE(p["optimal"].get<bool>());
    EXPECT_EQ(p["bound_source"], "bnb");
    EXPECT_NEAR(p["bound"].get<double>(), p["value"].get<double>(), 1e-9);
    EXPECT_TRUE(p["complete"].get<bool>());
    EXPECT_LE(p["value"].get<double>(), kTigerUpper);
    EXPECT_GE(p["value"].get<double>(), last);
    last = p["value"];
  }
  EXPECT_NEAR(j[0]["value"].get<double>(), -20.0, 1e-9);  // one node: always listen
  // Four nodes: above the -16.749 BPI and the NLP found before the search (its optimum).
  EXPECT_GT(j[2]["value"].get<double>(), -16.0);
  CliRun t = Ipomdpc(args + " --timing");
  ASSERT_EQ(t.code, 0) << t.err;
  for (const auto& p : nlohmann::json::parse(t.out)) EXPECT_TRUE(p["seconds"].is_number());
}

// A search cut by its limit (cheese.95 with 3 nodes does not finish in 0.5 s): the point says so
// (not optimal, the search's bound above its value); the budget after it skips the search (bound:
// the search's upper bound on every policy, at least cheese.95's exact 3.486207). BPI was not
// cut: exit 0.
TEST(Pareto, ACutSearchIsNotClaimedOptimal) {
  CliRun r = Ipomdpc("pareto " + kPomdp + "cheese.95.POMDP --max-nodes 3,4 --no-nlp --bnb-time-limit 0.5 --json");
  ASSERT_EQ(r.code, 0) << r.err;
  auto j = nlohmann::json::parse(r.out);
  ASSERT_EQ(j.size(), 2u);
  EXPECT_FALSE(j[0]["optimal"].get<bool>());
  EXPECT_EQ(j[0]["bound_source"], "bnb");
  EXPECT_GT(j[0]["bound"].get<double>(), j[0]["value"].get<double>());
  EXPECT_FALSE(j[1]["optimal"].get<bool>());
  EXPECT_EQ(j[1]["bound_source"], "sawtooth");
  EXPECT_GE(j[1]["bound"].get<double>(), 3.486207 - 1e-6);
  EXPECT_GE(j[1]["value"].get<double>(), j[0]["value"].get<double>());
}

}  // namespace
