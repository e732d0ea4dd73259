// SARSOP's files and saved policies through the CLI, as a SARSOP user would run them:
//  - compile --save-policy writes the run's JSON graph; compile --policy of it gives the same
//    header byte for byte without solving (no solver progress line under --progress), and
//    --format dot/json draw exactly that graph;
//  - solve -o NAME.policy, then simulate/compile --policy NAME.policy;
//  - a policy file made for another model is refused (model_hash);
//  - with SARSOP_POMDPSOL and SARSOP_POMDPEVAL: pomdpsol's .policy of tiger and hallway simulates
//    to a mean inside pomdpeval's confidence interval and compiles to a certified value inside
//    pomdpsol's bounds (skipped without them).
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <regex>
#include <set>
#include <sstream>

#include "support/cli.hpp"
#include "support/files.hpp"

namespace {

namespace fs = std::filesystem;
using ipomdpc::support::CliRun;
using ipomdpc::support::Ipomdpc;

std::string Slurp(const fs::path& p) { return ipomdpc::support::ReadFile(p); }

const std::string kPomdp = std::string(IPOMDPC_BENCHMARKS_DIR) + "/pomdp/";

fs::path TempDir(const std::string& tag) {
  const fs::path d = fs::temp_directory_path() / ("ipomdpc_sarsop_" + tag + "_" + std::to_string(::getpid()));
  fs::create_directories(d);
  return d;
}

TEST(SavedPolicy, CompilesToTheSameHeaderWithoutSolvingAndEveryFormatDrawsThatGraph) {
  const fs::path d = TempDir("saved");
  const std::string model = kPomdp + "hallway.POMDP";
  // SARSOP to a gap of 0.5 at b0: a deterministic stopping rule, so that the first run's policy
  // stage (extraction, exact evaluation) always completes and its header is the reference. A
  // time limit would make it depend on the machine's load: when the limit cuts the first run's
  // evaluation, the second run, which solves nothing, has the time to finish it (a certified
  // value where the first header has none). Runs cut by a limit: tests/firstrun.
  const std::string opts = " --solver sarsop --precision 0.5 -q";
  CliRun first = Ipomdpc("compile " + model + opts + " -o " + (d / "first.hpp").string() + " --save-policy " +
                         (d / "graph.json").string());
  ASSERT_EQ(first.code, 0) << first.err;
  // --progress: the solver, were it called, would say so on stderr ("sarsop: ... lower ...").
  CliRun again = Ipomdpc("compile " + model + opts + " --progress --policy " + (d / "graph.json").string() + " -o " +
                         (d / "again.hpp").string());
  ASSERT_EQ(again.code, 0) << again.err;
  EXPECT_EQ(Slurp(d / "again.hpp"), Slurp(d / "first.hpp"));
  EXPECT_EQ(again.err.find("sarsop:"), std::string::npos) << again.err;
  CliRun with_progress = Ipomdpc("compile " + model + " --solver sarsop --time-limit 0.5 --progress -o " +
                                 (d / "progress.hpp").string());
  EXPECT_NE(with_progress.err.find("sarsop:"), std::string::npos) << "the check above would see a solver call";

  const nlohmann::json saved = nlohmann::json::parse(Slurp(d / "graph.json"));
  ASSERT_TRUE(saved.contains("nodes"));
  ASSERT_EQ(Ipomdpc("compile " + model + opts + " --policy " + (d / "graph.json").string() + " --format json -o " +
                    (d / "again.json").string()).code, 0);
  EXPECT_EQ(nlohmann::json::parse(Slurp(d / "again.json"))["nodes"], saved["nodes"]);
  ASSERT_TRUE(saved.contains("certified_value")) << "the first run's graph was not evaluated";
  EXPECT_EQ(nlohmann::json::parse(Slurp(d / "again.json"))["certified_value"], saved.at("certified_value"));
  // The DOT picture: one box per node, and exactly the graph's edges.
  ASSERT_EQ(Ipomdpc("compile " + model + opts + " --policy " + (d / "graph.json").string() + " --format dot -o " +
                    (d / "graph.dot").string()).code, 0);
  const std::string dot = Slurp(d / "graph.dot");
  std::set<std::pair<int, int>> dot_edges, json_edges;
  int boxes = 0;
  const std::regex edge(R"(  n(\d+) -> n(\d+) \[)"), box(R"(  n(\d+) \[label=)");
  for (std::sregex_iterator it(dot.begin(), dot.end(), edge), end; it != end; ++it)
    dot_edges.insert({std::stoi((*it)[1]), std::stoi((*it)[2])});
  for (std::sregex_iterator it(dot.begin(), dot.end(), box), end; it != end; ++it) ++boxes;
  for (size_t n = 0; n < saved["nodes"].size(); ++n)
    for (int next : saved["nodes"][n]["next"]) json_edges.insert({static_cast<int>(n), next});
  EXPECT_EQ(boxes, static_cast<int>(saved["nodes"].size()));
  EXPECT_EQ(dot_edges, json_edges);
  fs::remove_all(d);
}

TEST(SavedPolicy, AFileForAnotherModelIsRefused) {
  const fs::path d = TempDir("hash");
  ASSERT_EQ(Ipomdpc("compile " + kPomdp + "tiger.95.POMDP --solver incprune -q --format json -o " +
                    (d / "tiger.json").string()).code, 0);
  std::string text = Slurp(kPomdp + "tiger.95.POMDP");
  text.replace(text.find("discount: 0.95"), 14, "discount: 0.90");
  std::ofstream(d / "tiger90.POMDP") << text;
  CliRun r = Ipomdpc("compile " + (d / "tiger90.POMDP").string() + " --policy " + (d / "tiger.json").string() +
                     " -o " + (d / "x.hpp").string());
  EXPECT_NE(r.code, 0);
  EXPECT_NE(r.err.find("the policy was made for another model"), std::string::npos) << r.err;
  fs::remove_all(d);
}

TEST(SarsopPolicyFile, SolveWritesItAndSimulateAndCompileReadIt) {
  const fs::path d = TempDir("own");
  const std::string model = kPomdp + "tiger.95.POMDP";
  ASSERT_EQ(Ipomdpc("solve " + model + " --solver incprune -q -o " + (d / "tiger.policy").string()).code, 0);
  const std::string text = Slurp(d / "tiger.policy");
  EXPECT_NE(text.find("<AlphaVector vectorLength=\"2\" numObsValue=\"1\""), std::string::npos) << text;
  CliRun sim = Ipomdpc("simulate " + model + " --policy " + (d / "tiger.policy").string() +
                       " --runs 4000 --steps 100 --json");
  ASSERT_EQ(sim.code, 0) << sim.err;
  const nlohmann::json s = nlohmann::json::parse(sim.out);
  EXPECT_LE(s["ci95"][0].get<double>(), 19.3713);  // pomdp-solve's converged tiger.95 value
  EXPECT_GE(s["ci95"][1].get<double>(), 19.3713);
  CliRun c = Ipomdpc("compile " + model + " --policy " + (d / "tiger.policy").string() + " --format json -o " +
                     (d / "g.json").string());
  ASSERT_EQ(c.code, 0) << c.err;
  const nlohmann::json g = nlohmann::json::parse(Slurp(d / "g.json"));
  EXPECT_NEAR(g["certified_value"].get<double>(), 19.3713, 1e-3);
  EXPECT_EQ(g["solver"], "pomdpsol");
  fs::remove_all(d);
}

// pomdpsol's policies of tiger and hallway: simulated by ipomdpc to a mean inside pomdpeval's
// confidence interval, compiled to a certified value inside pomdpsol's bounds (hallway's vectors
// come without plans; their graph alone is worth less than pomdpsol's lower bound, 0.82 against
// 0.955 after 5 s, and point backups at the beliefs their policy reaches close the gap).
TEST(SarsopPolicyFile, PomdpsolPoliciesAgreeWithPomdpeval) {
  const char* sol = std::getenv("SARSOP_POMDPSOL");
  const char* eval = std::getenv("SARSOP_POMDPEVAL");
  if (!sol || !eval || !fs::exists(sol) || !fs::exists(eval)) GTEST_SKIP() << "SARSOP_POMDPSOL/SARSOP_POMDPEVAL not set";
  const fs::path d = TempDir("pomdpsol");
  // pomdpeval looks one step ahead at every step: on hallway 100 runs take minutes here. It sums
  // the expected reward of each step's belief, so its interval is narrower than that of the
  // sampled rewards ipomdpc simulates: ipomdpc runs more (tiger: 100,000 runs, under a second).
  struct Case {
    const char* name;
    int eval_runs, runs;
  };
  for (auto [name, sims, runs] : {Case{"tiger.95.POMDP", 2000, 100000}, Case{"hallway.POMDP", 100, 4000}}) {
    SCOPED_TRACE(name);
    const std::string model = kPomdp + name, policy = (d / (std::string(name) + ".policy")).string();
    const std::string log = (d / "sol.txt").string(), elog = (d / "eval.txt").string();
    ASSERT_EQ(std::system((std::string(sol) + " --timeout 5 -o " + policy + " " + model + " > " + log + " 2>&1").c_str()), 0);
    // The last row of pomdpsol's table: time, trials, backups, lower, upper, precision, ...
    const std::string out = Slurp(log);
    const std::regex row(R"(\n\s*[0-9.]+\s+\d+\s+\d+\s+(-?[0-9.e+-]+)\s+(-?[0-9.e+-]+)\s+[0-9.e+-]+\s+\d+\s+\d+\s*\n)");
    double lower = 0, upper = 0;
    bool found = false;
    for (std::sregex_iterator it(out.begin(), out.end(), row), end; it != end; ++it) {
      lower = std::stod((*it)[1]);
      upper = std::stod((*it)[2]);
      found = true;
    }
    ASSERT_TRUE(found) << out;
    ASSERT_EQ(std::system((std::string(eval) + " " + model + " --policy-file " + policy +
                           " --simLen 100 --srand 1 --simNum " + std::to_string(sims) + " > " + elog + " 2>&1").c_str()), 0);
    const std::string e = Slurp(elog);
    std::smatch em;
    ASSERT_TRUE(std::regex_search(e, em, std::regex(R"(\n\s*\d+\s+(-?[0-9.e+-]+)\s+\((-?[0-9.e+-]+),\s*(-?[0-9.e+-]+)\))")))
        << e;
    const double e_lo = std::stod(em[2]), e_hi = std::stod(em[3]);
    CliRun sim = Ipomdpc("simulate " + model + " --policy " + policy + " --runs " + std::to_string(runs) +
                         " --steps 100 --json");
    ASSERT_EQ(sim.code, 0) << sim.err;
    const nlohmann::json s = nlohmann::json::parse(sim.out);
    // ipomdpc's mean inside pomdpeval's 95% interval.
    EXPECT_GE(s["mean"].get<double>(), e_lo) << sim.out << e;
    EXPECT_LE(s["mean"].get<double>(), e_hi) << sim.out << e;
    CliRun c = Ipomdpc("compile " + model + " --policy " + policy + " --format json -q -o " + (d / "g.json").string());
    ASSERT_EQ(c.code, 0) << c.err;
    const double certified = nlohmann::json::parse(Slurp(d / "g.json"))["certified_value"];
    // pomdpsol prints its bounds to 6 significant digits.
    EXPECT_GE(certified, lower - 1e-4 * std::max(1.0, std::abs(lower))) << out;
    EXPECT_LE(certified, upper + 1e-4 * std::max(1.0, std::abs(upper))) << out;
  }
  fs::remove_all(d);
}

}  // namespace
