// First-run scenarios (issue 16): each trap a new user met, run as that user runs it (the
// `ipomdpc` binary, tests/support's RunProgram), checking the behaviour that replaced it:
// - a default solve/compile ends within its default budget with a certified value (4x3.95 and
//   a small latent-state model, tests/firstrun/fatigue.ipomdp), and says which defaults it took;
// - exit codes: 0 only for a complete run, 3 for one cut by the time limit (outputs only with
//   --write-partial, marked partial), 130 for SIGINT (and no header);
// - every file `solve -o` writes is read by `simulate --policy` and `compile --policy`, for
//   every solver `--solver` lists;
// - outputs checked before any solving; `compile -o -` is stdout;
// - option errors: human messages, exit 2, "did you mean" for commands, options, solvers and
//   warning names; -D on a model without parameters warns;
// - messages: no "not closed" note for point-based solvers, no residual line for them, the
//   exact solvers' explosion named with the point-based alternatives, the default merge said;
// - the "first policy in five minutes" commands of README.md and docs/cli.md are the tested
//   script's (tests/firstrun/first_policy.sh, its own CTest test).
// Time bounds are asserted only in the optimised build (support::kSanitized), with margins of
// at least 2x.
#include <gtest/gtest.h>

#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include "support/cli.hpp"
#include "support/files.hpp"
#include "support/sanitizer.hpp"

namespace {

namespace fs = std::filesystem;
using ipomdpc::support::CliOptions;
using ipomdpc::support::CliRun;
using ipomdpc::support::kSanitized;
using ipomdpc::support::ReadFile;
using ipomdpc::support::RunProgram;

const std::string kExe = IPOMDPC_EXE;
const std::string kBench = std::string(IPOMDPC_BENCHMARKS_DIR) + "/pomdp/";
const std::string kFatigue = std::string(IPOMDPC_SOURCE_DIR) + "/tests/firstrun/fatigue.ipomdp";
constexpr double kDefaultBudget = 60;  // solve::kDefaultTimeLimitSeconds, as the note prints it

bool Has(const std::string& text, const std::string& what) { return text.find(what) != std::string::npos; }

// A private folder for a test's outputs.
fs::path Scratch(const std::string& name) {
  fs::path d = fs::temp_directory_path() / ("ipomdpc_firstrun_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

CliRun Ipc(const std::vector<std::string>& args, const fs::path& cwd = {}, double sigint_after = -1) {
  CliOptions o;
  o.cwd = cwd;
  o.sigint_after = sigint_after;
  return RunProgram(kExe, args, o);
}

// The number after `key` on its line of `text` (e.g. "certified value: "), or NaN.
double NumberAfter(const std::string& text, const std::string& key) {
  const size_t at = text.find(key);
  if (at == std::string::npos) return std::nan("");
  return std::strtod(text.c_str() + at + key.size(), nullptr);
}

// ---- A default that always ends ---------------------------------------------------------------

void ExpectDefaultSolveEnds(const std::string& model, double value_lo, double value_hi) {
  const CliRun r = Ipc({"solve", model});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(Has(r.err, "solver sarsop (the default")) << r.err;
  EXPECT_TRUE(Has(r.err, "time limit 60 s (the default")) << r.err;
  EXPECT_TRUE(Has(r.out, "run:             complete")) << r.out;
  const double v = NumberAfter(r.out, "certified value: ");
  EXPECT_GE(v, value_lo) << r.out;
  EXPECT_LE(v, value_hi) << r.out;
  if (!kSanitized) {
    EXPECT_LT(r.seconds, kDefaultBudget / 2) << "the default solve took " << r.seconds << " s";
  }
}

void ExpectDefaultCompileEnds(const std::string& model, const std::string& name, double value_lo, double value_hi) {
  const fs::path dir = Scratch("compile_" + name);
  const CliRun r = Ipc({"compile", model, "-o", "out.hpp"}, dir);
  ASSERT_EQ(r.code, 0) << r.err;
  const std::string header = ReadFile(dir / "out.hpp");
  EXPECT_TRUE(Has(header, "//   run:             complete")) << header.substr(0, 800);
  EXPECT_TRUE(Has(header, "inline constexpr bool kRunComplete = true;"));
  const double v = NumberAfter(header, "//   certified value: ");
  EXPECT_GE(v, value_lo) << header.substr(0, 800);
  EXPECT_LE(v, value_hi);
  if (!kSanitized) {
    EXPECT_LT(r.seconds, kDefaultBudget / 2) << "the default compile took " << r.seconds << " s";
  }
  fs::remove_all(dir);
}

// 4x3.95: pomdp-solve's optimum is 1.8902 (SARSOP's bounds at precision 1e-3 bracket it).
TEST(DefaultRun, SolveOf4x3EndsCertified) { ExpectDefaultSolveEnds(kBench + "4x3.95.POMDP", 1.886, 1.8905); }
TEST(DefaultRun, CompileOf4x3EndsCertified) {
  ExpectDefaultCompileEnds(kBench + "4x3.95.POMDP", "4x3", 1.886, 1.8905);
}
// fatigue: incremental pruning's exact value is 33.32759 (ipomdpc solve --solver incprune).
TEST(DefaultRun, SolveOfALatentStateModelEndsCertified) { ExpectDefaultSolveEnds(kFatigue, 33.32, 33.3277); }
TEST(DefaultRun, CompileOfALatentStateModelEndsCertified) {
  ExpectDefaultCompileEnds(kFatigue, "fatigue", 33.32, 33.3277);
}

// The exact solver that explodes (4x3.95 with incremental pruning) says so and names the
// point-based solvers; cut by its limit it exits 3.
TEST(DefaultRun, AnExplodingExactSolverNamesThePointBasedOnes) {
  const CliRun r = Ipc({"solve", kBench + "4x3.95.POMDP", "--solver", "incprune", "--time-limit", "3"});
  EXPECT_EQ(r.code, 3) << r.err;
  EXPECT_TRUE(Has(r.err, "vector set can grow exponentially")) << r.err;
  EXPECT_TRUE(Has(r.err, "--solver sarsop")) << r.err;
  EXPECT_TRUE(Has(r.out, "run:             partial (time limit)")) << r.out;
  EXPECT_TRUE(Has(r.out, "stopped early: not certified")) << r.out;  // the solver's value, labelled
}

// Point-based graphs are merged within the solver's gap by default, and it is said;
// --merge-tolerance 0 keeps them whole.
TEST(DefaultRun, PointBasedGraphsAreMergedWithinTheGap) {
  const std::string m = kBench + "4x3.95.POMDP";
  const CliRun merged = Ipc({"solve", m, "-q"});
  ASSERT_EQ(merged.code, 0) << merged.err;
  EXPECT_TRUE(Has(merged.out, "(within the solver's gap; --merge-tolerance 0 keeps the graph whole)")) << merged.out;
  const CliRun whole = Ipc({"solve", m, "-q", "--merge-tolerance", "0"});
  ASSERT_EQ(whole.code, 0) << whole.err;
  EXPECT_FALSE(Has(whole.out, "merge:")) << whole.out;
  const double merged_nodes = NumberAfter(merged.out, "policy graph:    ");
  const double whole_nodes = NumberAfter(whole.out, "policy graph:    ");
  EXPECT_LT(merged_nodes, whole_nodes) << merged.out << whole.out;
  // The value lost is exact and within the gap (at most the precision, 1e-3). Merging can also
  // gain (the merged graph is another policy), but never past the upper bound: lost >= -gap.
  const double lost = NumberAfter(merged.out.substr(merged.out.find("value lost")), "value lost ");
  EXPECT_GE(lost, -1e-3);
  EXPECT_LE(lost, 1e-3);
}

// ---- Exit codes --------------------------------------------------------------------------------

// hallway does not converge in 2 s: exit 3, no header; with --write-partial a header marked
// partial, still exit 3.
TEST(ExitCodes, TimeLimitGivesThreeAndWritesOnlyWhenAsked) {
  const fs::path dir = Scratch("partial");
  const std::string m = kBench + "hallway.POMDP";
  const CliRun cut = Ipc({"compile", m, "--time-limit", "2", "-o", "h.hpp"}, dir);
  EXPECT_EQ(cut.code, 3) << cut.err;
  EXPECT_FALSE(fs::exists(dir / "h.hpp"));
  EXPECT_TRUE(Has(cut.err, "--write-partial")) << cut.err;
  const CliRun partial = Ipc({"compile", m, "--time-limit", "2", "-o", "h.hpp", "--write-partial"}, dir);
  EXPECT_EQ(partial.code, 3) << partial.err;
  ASSERT_TRUE(fs::exists(dir / "h.hpp"));
  const std::string header = ReadFile(dir / "h.hpp");
  EXPECT_TRUE(Has(header, "//   run:             PARTIAL: stopped by the time limit")) << header.substr(0, 800);
  EXPECT_TRUE(Has(header, "kRunComplete = false;"));
  const CliRun solve = Ipc({"solve", m, "--time-limit", "2", "-o", "p"}, dir);
  EXPECT_EQ(solve.code, 3) << solve.err;
  EXPECT_FALSE(fs::exists(dir / "p.alpha"));
  fs::remove_all(dir);
}

// SIGINT on compile: 130, as shells expect, and no header (unless --write-partial: then a certified one).
TEST(ExitCodes, SigintOnCompileGives130AndNoHeader) {
  const fs::path dir = Scratch("sigint");
  const CliRun r = Ipc({"compile", kBench + "hallway.POMDP", "--time-limit", "60", "-o", "h.hpp"}, dir, 2.0);
  ASSERT_GE(r.sigint_at, 0) << "finished before the SIGINT: " << r.err;
  EXPECT_EQ(r.code, 130) << r.err;
  EXPECT_FALSE(fs::exists(dir / "h.hpp"));
  const CliRun s = Ipc({"solve", kBench + "hallway.POMDP", "--time-limit", "60"}, dir, 2.0);
  EXPECT_EQ(s.code, 130) << s.err;
  EXPECT_TRUE(Has(s.out, "run:             partial (interrupted)")) << s.out;
  // The first Ctrl-C stops the solver only: the policy found so far is still certified.
  EXPECT_TRUE(std::regex_search(s.out, std::regex(R"(certified value: +-?[0-9])"))) << s.out;
  const CliRun w = Ipc({"compile", kBench + "hallway.POMDP", "--time-limit", "60", "-o", "h.hpp", "--write-partial"},
                       dir, 2.0);
  EXPECT_EQ(w.code, 130) << w.err;
  ASSERT_TRUE(fs::exists(dir / "h.hpp")) << w.err;
  const std::string header = ReadFile(dir / "h.hpp");
  EXPECT_TRUE(Has(header, "kRunComplete = false;"));
  EXPECT_TRUE(std::regex_search(header, std::regex(R"(//   certified value: -?[0-9])"))) << header.substr(0, 900);
  fs::remove_all(dir);
}

// ---- solve -o round trips ----------------------------------------------------------------------

// The solvers `--solver` accepts, from `ipomdpc solve --help` ("--solver TEXT:{a,b,...}").
std::vector<std::string> Solvers() {
  const CliRun help = Ipc({"solve", "--help"});
  std::smatch m;
  std::vector<std::string> names;
  if (!std::regex_search(help.out, m, std::regex(R"(--solver TEXT:\{([a-z0-9,]+)\})"))) return names;
  std::stringstream list(m[1].str());
  for (std::string n; std::getline(list, n, ',');) names.push_back(n);
  return names;
}

TEST(RoundTrip, EverySolveOutputIsReadBySimulateAndCompile) {
  const std::vector<std::string> solvers = Solvers();
  ASSERT_GE(solvers.size(), 9u);
  const fs::path dir = Scratch("roundtrip");
  // mdp takes fully observable models only (every observation names the state): victim_search.
  const std::string observed = std::string(IPOMDPC_SOURCE_DIR) + "/models/victim_search.ipomdp";
  for (const std::string& hidden : std::vector<std::string>{kBench + "tiger.95.POMDP", kBench + "cheese.95.POMDP"}) {
    for (const std::string& s : solvers) {
      const std::string& model = s == "mdp" ? observed : hidden;
      const CliRun solve = Ipc({"solve", model, "--solver", s, "-q", "--time-limit", "10", "--write-partial", "-o", "p"}, dir);
      ASSERT_TRUE(solve.code == 0 || solve.code == 3) << s << ": " << solve.err;
      std::vector<std::string> files{"p.alpha", "p.pg", "p.json"};
      for (const std::string& f : files) {
        ASSERT_TRUE(fs::exists(dir / f)) << s << " wrote no " << f;
        const CliRun sim = Ipc({"simulate", model, "--policy", f, "--runs", "20"}, dir);
        EXPECT_EQ(sim.code, 0) << s << ", simulate --policy " << f << ": " << sim.err;
        EXPECT_TRUE(Has(sim.out, "mean discounted return")) << sim.out;
        const CliRun comp = Ipc({"compile", model, "--policy", f, "-q", "-o", "c.hpp"}, dir);
        EXPECT_EQ(comp.code, 0) << s << ", compile --policy " << f << ": " << comp.err;
      }
      const CliRun pol = Ipc({"solve", model, "--solver", s, "-q", "--time-limit", "10", "--write-partial", "-o", "p.policy"}, dir);
      ASSERT_TRUE(pol.code == 0 || pol.code == 3) << s << ": " << pol.err;
      EXPECT_EQ(Ipc({"simulate", model, "--policy", "p.policy", "--runs", "20"}, dir).code, 0) << s;
      for (const char* f : {"p.alpha", "p.pg", "p.json", "p.policy", "c.hpp"}) fs::remove(dir / f);
    }
  }
  fs::remove_all(dir);
}

// solve -o PREFIX.json keeps the vectors in the model's sense: a cost model reads back the same.
TEST(RoundTrip, SolveJsonOfACostModelReadsBackTheSameValue) {
  const fs::path dir = Scratch("cost");
  const std::string m = std::string(IPOMDPC_SOURCE_DIR) + "/models/victim_search_cost.ipomdp";
  const CliRun solve = Ipc({"solve", m, "--solver", "sarsop", "-q", "--precision", "0.5", "-o", "p"}, dir);
  ASSERT_EQ(solve.code, 0) << solve.err;
  const CliRun a = Ipc({"compile", m, "--policy", "p.alpha", "-q", "--format", "json", "-o", "a.json"}, dir);
  const CliRun j = Ipc({"compile", m, "--policy", "p.json", "-q", "--format", "json", "-o", "j.json"}, dir);
  ASSERT_EQ(a.code, 0) << a.err;
  ASSERT_EQ(j.code, 0) << j.err;
  const double va = NumberAfter(ReadFile(dir / "a.json"), "\"certified_value\": ");
  const double vj = NumberAfter(ReadFile(dir / "j.json"), "\"certified_value\": ");
  EXPECT_NEAR(va, vj, 1e-9 * std::max(1.0, std::abs(va)));
  fs::remove_all(dir);
}

// ---- Outputs checked first ---------------------------------------------------------------------

TEST(Outputs, AreCheckedBeforeSolving) {
  const CliRun r = Ipc({"compile", kBench + "hallway.POMDP", "--time-limit", "30", "-o", "/nonexistent/x.hpp"});
  EXPECT_EQ(r.code, 1) << r.err;
  EXPECT_TRUE(Has(r.err, "-o /nonexistent/x.hpp: directory '/nonexistent' does not exist")) << r.err;
  if (!kSanitized) {
    EXPECT_LT(r.seconds, 5.0) << "it solved first";
  }
  const CliRun s = Ipc({"solve", kBench + "hallway.POMDP", "--time-limit", "30", "-o", "/nonexistent/p"});
  EXPECT_EQ(s.code, 1) << s.err;
  if (!kSanitized) {
    EXPECT_LT(s.seconds, 5.0) << "it solved first";
  }
  const CliRun dash = Ipc({"solve", kBench + "tiger.95.POMDP", "-o", "-"});
  EXPECT_EQ(dash.code, 2) << dash.err;  // three files cannot go to stdout
}

TEST(Outputs, CompileDashIsStdout) {
  const fs::path dir = Scratch("dash");
  const CliRun r = Ipc({"compile", kBench + "tiger.95.POMDP", "-q", "-o", "-"}, dir);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.out.rfind("// Generated by ipomdpc from model 'tiger.95'", 0), 0u) << r.out.substr(0, 200);
  EXPECT_FALSE(fs::exists(dir / "-"));
  const CliRun p = Ipc({"solve", kBench + "tiger.95.POMDP", "-q", "--format", "sarsop-policy", "-o", "-"}, dir);
  ASSERT_EQ(p.code, 0) << p.err;
  EXPECT_TRUE(Has(p.out, "<Policy")) << p.out.substr(0, 200);
  EXPECT_FALSE(fs::exists(dir / "-"));
  EXPECT_EQ(Ipc({"compile", kBench + "tiger.95.POMDP", "-o", "t.hpp", "--save-policy", "-"}, dir).code, 2);
  fs::remove_all(dir);
}

// ---- Option errors -----------------------------------------------------------------------------

// A usage error: exit 2 and `message` on stderr.
struct UsageCase {
  std::vector<std::string> args;
  std::string message;
};

void ExpectUsageErrors(const std::vector<UsageCase>& cases) {
  for (const UsageCase& c : cases) {
    const CliRun r = Ipc(c.args);
    EXPECT_EQ(r.code, 2) << c.message << ": " << r.err;
    EXPECT_TRUE(Has(r.err, c.message)) << r.err;
    EXPECT_FALSE(Has(r.err, "17976931348623157")) << r.err;  // no range up to DBL_MAX
  }
}

TEST(Options, NumbersGetHumanMessages) {
  const std::string m = kBench + "tiger.95.POMDP";
  ExpectUsageErrors({{{"solve", m, "--time-limit", "-1"}, "--time-limit: must be >= 0, not -1"},
                     {{"solve", m, "--time-limit", "abc"}, "'abc' is not a number"},
                     {{"solve", m, "--precision", "0"}, "must be > 0"},
                     {{"solve", m, "--max-nodes", "2.5"}, "'2.5' is not a whole number"}});
}

TEST(Options, NamesGetADidYouMean) {
  const std::string m = kBench + "tiger.95.POMDP";
  ExpectUsageErrors({{{"frobnicate"}, "unknown command 'frobnicate' (the commands: check, info, export, solve"},
                     {{"slove", m}, "did you mean 'solve'?"},  // a transposition
                     {{"check", m, "-Wno-unused-param"},
                      "no warning is named 'unused-param'; did you mean 'unused-parameter'?"},
                     {{"solve", m, "--solver", "sarsp"}, "did you mean 'sarsop'?"},
                     {{"solve", m, "--tim-limit", "3"}, "did you mean '--time-limit'?"}});
}

TEST(Options, UsageErrorsExitTwo) {
  const std::string tiger = std::string(IPOMDPC_SOURCE_DIR) + "/models/tiger.ipomdp";
  for (const std::vector<std::string>& args :
       {std::vector<std::string>{"check", tiger, "-D", "accuracy=abc"},
        std::vector<std::string>{"check", tiger, "-D", "accuracy=2"},
        std::vector<std::string>{"check", tiger, "-D", "acuracy=0.8"},
        std::vector<std::string>{"check", tiger, "-D", "=1"},
        std::vector<std::string>{"compile", kBench + "tiger.95.POMDP", "-o", "/tmp/x.hpp", "--safe-action", "jump"}}) {
    const CliRun r = Ipc(args);
    EXPECT_EQ(r.code, 2) << args[2] << " " << args.back() << ": " << r.err;
  }
}

TEST(Options, DefineOnAModelWithoutParametersWarns) {
  const CliRun r = Ipc({"check", kBench + "tiger.95.POMDP", "-D", "x=1"});
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(Has(r.err, "has no parameters (only .ipomdp models do); -D is ignored [-Wdefine-ignored]")) << r.err;
  EXPECT_EQ(Ipc({"check", kBench + "tiger.95.POMDP", "-D", "x=1", "-Werror=define-ignored"}).code, 1);
}

// ---- Messages ----------------------------------------------------------------------------------

TEST(Messages, PointBasedSolvesSayNothingMeaningless) {
  const CliRun r = Ipc({"solve", kBench + "cheese.95.POMDP", "--solver", "sarsop", "-q"});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_FALSE(Has(r.err, "not closed")) << r.err;
  EXPECT_FALSE(Has(r.out, "residual:")) << r.out;
  const CliRun exact = Ipc({"solve", kBench + "tiger.95.POMDP", "--solver", "incprune", "-q"});
  EXPECT_TRUE(Has(exact.out, "residual:")) << exact.out;
}

// A Cassandra file cut before its R: lines reads as a model whose every reward is 0: a warning
// names the missing rewards.
TEST(Messages, ACassandraFileWithoutRewardsWarns) {
  const fs::path dir = Scratch("cut");
  const std::string tiger = ReadFile(kBench + "tiger.95.POMDP");
  const size_t r = tiger.find("\nR:");
  ASSERT_NE(r, std::string::npos);
  std::ofstream(dir / "cut.POMDP") << tiger.substr(0, r + 1);
  const CliRun cut = Ipc({"check", "cut.POMDP"}, dir);
  EXPECT_EQ(cut.code, 0) << cut.err;
  EXPECT_TRUE(Has(cut.err, "warning: no 'R:' entries: every reward of the model is 0")) << cut.err;
  EXPECT_TRUE(Has(cut.err, "[-Wmissing-rewards]")) << cut.err;
  const CliRun whole = Ipc({"check", kBench + "tiger.95.POMDP"});
  EXPECT_FALSE(Has(whole.err, "missing-rewards")) << whole.err;
  fs::remove_all(dir);
}

// No environment variable changes a result (IPOMDPC_TRIAL_RATIO once did).
TEST(Messages, TheEnvironmentChangesNoResult) {
  const std::string m = kBench + "4x3.95.POMDP";
  const CliRun plain = ipomdpc::support::RunShell(kExe + " solve " + m + " -q --json --time-limit 0");
  const CliRun env = ipomdpc::support::RunShell("IPOMDPC_TRIAL_RATIO=0.05 " + kExe + " solve " + m + " -q --json --time-limit 0");
  ASSERT_EQ(plain.code, 0) << plain.err;
  const std::regex seconds("\"seconds\": [0-9.e+-]+");
  EXPECT_EQ(std::regex_replace(plain.out, seconds, ""), std::regex_replace(env.out, seconds, ""));
}

// ---- The first policy in five minutes ----------------------------------------------------------

// The commands of the section in README.md and docs/cli.md ("build/ipomdpc ..." and "c++ ...")
// are lines of tests/firstrun/first_policy.sh, which CTest runs (firstrun_first_policy).
TEST(FirstPolicy, DocumentedCommandsAreTheTestedScripts) {
  const std::string script = ReadFile(fs::path(IPOMDPC_SOURCE_DIR) / "tests/firstrun/first_policy.sh");
  for (const char* doc : {"README.md", "docs/cli.md"}) {
    const std::string text = ReadFile(fs::path(IPOMDPC_SOURCE_DIR) / doc);
    const size_t section = text.find("First policy in five minutes");
    ASSERT_NE(section, std::string::npos) << doc;
    const size_t next = text.find("\n## ", section);
    std::stringstream lines(text.substr(section, next == std::string::npos ? std::string::npos : next - section));
    int commands = 0;
    for (std::string line; std::getline(lines, line);) {
      if (line.rfind("build/ipomdpc ", 0) != 0 && line.rfind("c++ ", 0) != 0) continue;
      ++commands;
      EXPECT_TRUE(Has(script, "\n" + line + "\n")) << doc << ": '" << line << "' is not in first_policy.sh";
    }
    EXPECT_GE(commands, 4) << doc;
  }
  // README's first lines stay the two command lines.
  const std::string readme = ReadFile(fs::path(IPOMDPC_SOURCE_DIR) / "README.md");
  EXPECT_EQ(readme.rfind("# ipomdpc\n\n```sh\nscripts/main ", 0), 0u);
}

}  // namespace
