// `ipomdpc check/info/export` on .POMDP files, run as a subprocess: output, exit codes, files.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "support/cli.hpp"

namespace {

const std::string kBench = std::string(IPOMDPC_BENCHMARKS_DIR) + "/pomdp/";

using Result = ipomdpc::support::CliRun;
using ipomdpc::support::Ipomdpc;

TEST(Cli, CheckPrintsASummaryAndExitsZero) {
  Result r = Ipomdpc("check " + kBench + "tiger.95.POMDP");
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.err, "");
  EXPECT_NE(r.out.find("2 states, 3 actions and 2 observations; discount 0.95, values reward"), std::string::npos)
      << r.out;
}

TEST(Cli, InfoJsonHasTheDocumentedKeys) {
  Result r = Ipomdpc("info --json " + kBench + "hallway.POMDP");
  ASSERT_EQ(r.code, 0) << r.err;
  auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["format"], "pomdp");
  EXPECT_EQ(j["states"], 60);
  EXPECT_EQ(j["actions"], 5);
  EXPECT_EQ(j["observations"], 21);
  EXPECT_EQ(j["discount"], 0.95);
  EXPECT_EQ(j["values"], "reward");
  EXPECT_TRUE(j["nonzeros"].contains("T") && j["nonzeros"].contains("O") && j["nonzeros"].contains("R"));
  EXPECT_EQ(j["model_hash"].get<std::string>().size(), 64u);
  // Deterministic: the same bytes twice.
  EXPECT_EQ(Ipomdpc("info --json " + kBench + "hallway.POMDP").out, r.out);
}

TEST(Cli, BadModelExitsOneWithTheDiagnostic) {
  const std::string bad = std::string(IPOMDPC_SOURCE_DIR) + "/tests/bad/pomdp/row-sum.POMDP";
  Result r = Ipomdpc("check " + bad);
  EXPECT_EQ(r.code, 1);
  EXPECT_EQ(r.out, "");
  EXPECT_EQ(r.err, bad + ":18:1: error: T: action 'listen' from state 'tiger-left' sums to 0.97\n"
                         "T: listen : tiger-left 0.82 0.15\n^\n");
  EXPECT_EQ(Ipomdpc("info " + bad + " --tolerance 0.05").code, 0);
  Result missing = Ipomdpc("info /nonexistent/x.POMDP");
  EXPECT_EQ(missing.code, 1);
  EXPECT_EQ(missing.err, "ipomdpc: error: cannot open '/nonexistent/x.POMDP': No such file or directory\n");
}

TEST(Cli, RenormalizeWarnsPerRowWithinItsBound) {
  const auto path = std::filesystem::temp_directory_path() / ("ipomdpc_renorm_" + std::to_string(::getpid()) + ".POMDP");
  std::ofstream(path) << "discount: 0.9\nvalues: reward\nstates: a b\nactions: x\nobservations: o\n"
                         "T: x identity\nT: x : b 0.005 0.99\nO: x uniform\nR: x : * : * : * 1\n";
  Result r = Ipomdpc("check --renormalize " + path.string());
  EXPECT_EQ(r.code, 0);
  EXPECT_EQ(r.err, path.string() + ":7:1: warning: T: action 'x' from state 'b' sums to 0.995; renormalized "
                                   "[-Wrenormalized]\nT: x : b 0.005 0.99\n^\n");
  EXPECT_EQ(Ipomdpc("check " + path.string()).code, 1);
  // Off by more than the 1e-2 bound: still an error.
  const std::string bad = std::string(IPOMDPC_SOURCE_DIR) + "/tests/bad/pomdp/row-sum.POMDP";
  EXPECT_EQ(Ipomdpc("check --renormalize " + bad).code, 1);
  std::filesystem::remove(path);
}

TEST(Cli, UsageErrorsExitTwo) {
  EXPECT_EQ(Ipomdpc("check").code, 2);
  EXPECT_EQ(Ipomdpc("info --no-such-flag x.POMDP").code, 2);
  EXPECT_EQ(Ipomdpc("export " + kBench + "tiger.95.POMDP --format xml -o x").code, 2);
  EXPECT_EQ(Ipomdpc("--version").code, 0);
}

TEST(Cli, ExportWritesAFileThatChecksToTheSameHash) {
  const auto dir = std::filesystem::temp_directory_path() / ("ipomdpc_cli_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const std::string out = (dir / "shuttle.POMDP").string();
  Result e = Ipomdpc("export " + kBench + "shuttle.95.POMDP --format pomdp -o " + out);
  ASSERT_EQ(e.code, 0) << e.err;
  auto hash = [](const std::string& info) { return nlohmann::json::parse(info)["model_hash"]; };
  EXPECT_EQ(hash(Ipomdpc("info --json " + out).out), hash(Ipomdpc("info --json " + kBench + "shuttle.95.POMDP").out));
  // Nothing but the output file is left behind (the temporary was renamed).
  int files = 0;
  for (const auto& f : std::filesystem::directory_iterator(dir)) files += f.is_regular_file();
  EXPECT_EQ(files, 1);
  // A failed export writes nothing.
  Result bad = Ipomdpc("export " + std::string(IPOMDPC_SOURCE_DIR) + "/tests/bad/pomdp/truncated.POMDP -o " +
                    (dir / "t.POMDP").string());
  EXPECT_EQ(bad.code, 1);
  EXPECT_FALSE(std::filesystem::exists(dir / "t.POMDP"));
  std::filesystem::remove_all(dir);
}

}  // namespace
