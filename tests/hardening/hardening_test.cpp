// Hardening checks on the `ipomdpc` executable (tests/hardening/):
// - resource limits: a model declaring 10^12 states (either format) fails in milliseconds of CPU
//   time, without allocating, with an error naming the sizes; --time-limit and Ctrl-C (SIGINT)
//   stop every solver (`solve`, `compile`, `pareto`) within 1 s of overshoot with a valid
//   best-so-far result (in the optimised build; under the sanitizers within a generous guard,
//   see ExpectStopsWithin), and --time-limit bounds a whole `compile`;
// - determinism: every model compiles to byte-identical output with 1 and 2 threads and from
//   different working directories;
// - degenerate models (tests/hardening/degenerate/): each either compiles or fails with a clear
//   error, and no output ever holds a NaN or an infinity; discount 1 with --horizon is evaluated
//   over the horizon.
#include <gtest/gtest.h>

#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "support/cli.hpp"
#include "support/sanitizer.hpp"

namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

const std::string kExe = IPOMDPC_EXE;
const std::string kBench = IPOMDPC_BENCHMARKS_DIR;
const std::string kSource = IPOMDPC_SOURCE_DIR;

// Sanitized builds run ipomdpc several times slower: CPU-time bounds are scaled by kSlowdown there.
constexpr double kSlowdown = ipomdpc::support::kSanitizerSlowdown;

using RunResult = ipomdpc::support::CliRun;

// Runs ipomdpc with `args` in `cwd`; after `sigint_after` seconds (when >= 0) sends SIGINT. A run
// still going after `kill_after` seconds is killed (the test then fails instead of hanging).
// At `deadline` seconds (when >= 0), or when SIGINT is sent, the process tree's CPU time is
// sampled for ExpectStopsWithin.
RunResult RunIpomdpc(const std::vector<std::string>& args, const fs::path& cwd, double sigint_after = -1,
                     double kill_after = 120, double deadline = -1) {
  return ipomdpc::support::RunProgram(kExe, args, {cwd, sigint_after, kill_after, deadline});
}

// A time limit or Ctrl-C is honoured within kOvershoot, asserted in the optimised build, where
// the figure means something. Worst measure (below) over 20 repetitions of ResourceLimits.* in the
// release build at load 9-12 on 2 cores (four other builds running): 0.21 s (pareto, SIGINT),
// 0.04 s (compile --solver hsvi2 --time-limit 2), every --time-limit run on search_and_safety
// below 0 (its whole run took at most 0.70 CPU s at a 1-s limit); worst wall-clock overshoot
// 2.5 s (incprune on search_and_safety, waiting for a core). The bound is 1 s, 5x that worst.
// `compile hallway --solver pbvi --time-limit 2` once measured above it (a fresh clone's first
// CTest run; 0.73 on the second: 2.73 CPU s in all) because the policy evaluation went on past
// the limit (an iterative solve's first chunk was not polled) with its caller spinning for a
// helper thread that waited for a core; both fixed, 20 runs beside a looping CTest -j2 (load
// 5-7): at most 1.54 CPU s in all and 0.15 s of wall clock past the limit (before: 1.91 CPU s,
// 1.2-1.9 s of wall clock past it), so its measure stays below 0; over 4 repetitions of this
// test and the huge-model one at the same load the worst wall-clock figure was 0.29 s.
constexpr double kOvershoot = 1.0;

// Under the sanitizers (ASan+UBSan, about 6x slower: search_and_safety with bpi at a 1-s limit
// takes 3.2 CPU s where the release build takes 0.56) the overshoot is the sanitizer's cost of the
// work before the first complete result, not the solver's: those runs assert that the process
// stopped by itself and said so, within a generous guard. Worst measure over 20 repetitions under
// ASan at load 8 (ResourceLimits.TimeLimitStopsPointAndControllerSolversOnAHugeModel's runs):
// 4.9 s (incprune),
// 4.3 (witness), 4.2 (nlp), 4.0 (enum), 3.9 (sarsop), 2.9 (bpi); the guard is 12 s, 2.4x the worst.
constexpr double kSanitizedGuard = 12.0;
constexpr bool kSanitized = ipomdpc::support::kSanitized;

// Checks that a run stopped in time after its deadline (RunIpomdpc's `deadline`, or the moment
// SIGINT was sent). On an idle machine that is its wall-clock time. On a loaded one (CTest runs
// tests in parallel; CI's sanitizer stage ran at load 9 on 2 cores) a process waits for a core and
// its wall-clock overshoot says little, so the overshoot is also measured by the process's own
// progress, its CPU time (with its Ipopt child's), and the smallest measure counts:
//  - CPU seconds used after the deadline (sampled from /proc at that moment): exact for SIGINT;
//  - for a --time-limit, CPU seconds beyond the limit in all, i.e. the limit read off the
//    process's CPU clock: a process starved before the deadline must still do its first
//    complete result's work after it, which on an idle machine happens before it.
// On an idle machine all equal the wall-clock overshoot; none hides a real regression there, and
// at any load an uninterruptible step of N CPU seconds past the deadline counts about N (Ipopt's
// 30-s factorization on hallway, 8 nodes, counted about 30). A gross wall-clock bound (30 s past;
// 120 s under the sanitizers) catches a process that hangs without using CPU. The figures are
// printed (overshoot-figure lines) so that a CI log shows how close each run came.
void ExpectStopsWithin(const RunResult& r, const std::string& what) {
  ASSERT_GE(r.deadline, 0) << what << ": RunIpomdpc was given no deadline (or sent no SIGINT)";
  const double wall_after = r.seconds - r.deadline;
  const double cpu_after = r.cpu_at_deadline >= 0 ? r.cpu_seconds - r.cpu_at_deadline : wall_after;
  double overshoot = std::min(wall_after, cpu_after);
  if (r.sigint_at < 0) overshoot = std::min(overshoot, r.cpu_seconds - r.deadline);
  std::fprintf(stderr, "overshoot-figure %s | wall_after %.3f cpu_after %.3f cpu %.3f measure %.3f\n",
               what.c_str(), wall_after, cpu_after, r.cpu_seconds, overshoot);
  EXPECT_LE(overshoot, kSanitized ? kSanitizedGuard : kOvershoot)
      << what << ": stopped " << r.seconds << " s after its start (deadline " << r.deadline << " s) with "
      << r.cpu_seconds << " s of CPU time, " << cpu_after << " of them after the deadline\n"
      << r.err;
  EXPECT_LE(wall_after, kSanitized ? 120.0 : 30.0) << what << ": a hang";
}

std::string ReadAll(const fs::path& p) { return ipomdpc::support::ReadFile(p); }

fs::path TempDir(const std::string& name) {
  fs::path d = fs::temp_directory_path() / ("ipomdpc_hardening_" + std::to_string(::getpid())) / name;
  fs::create_directories(d);
  return d;
}

// No NaN, infinity or JSON null (what a NaN becomes) anywhere in an output file.
void ExpectFinite(const std::string& text, const std::string& what) {
  static const std::regex bad(R"((^|[^A-Za-z_])(-?nan|NaN|-?inf|Infinity|INFINITY|NAN|null)([^A-Za-z_]|$))");
  std::smatch m;
  EXPECT_FALSE(std::regex_search(text, m, bad)) << what << " holds '" << m.str(2) << "'";
}

// "Fails in milliseconds": measured in CPU time (0.01 s for .POMDP, 0.11 s for .ipomdp here;
// 0.04 and 0.48 s under ASan), so a loaded machine does not fail it (2.06 s of wall clock under
// ASan at load 9), and bounded at 0.5 s (x kSlowdown), which a solver-sized allocation or a loop
// over the declared states would exceed. The peak memory (12 and 73 MB; 36 and 180 MB under ASan)
// must stay far below what even one vector over 10^12 states would take.
void ExpectFastAndSmall(const RunResult& r) {
  EXPECT_LT(r.cpu_seconds, 0.5 * kSlowdown) << "CPU seconds (wall " << r.seconds << " s)";
  EXPECT_LT(r.max_rss_kb, 512L * 1024) << "peak RSS in KiB";
}

TEST(ResourceLimits, TeraStateCassandraModelFailsInMilliseconds) {
  const fs::path dir = TempDir("tera");
  std::ofstream(dir / "big.POMDP")
      << "discount: 0.9\nvalues: reward\nstates: 1000000000000\nactions: 2\nobservations: 2\n";
  RunResult r = RunIpomdpc({"check", "big.POMDP"}, dir);
  EXPECT_NE(r.code, 0);
  ExpectFastAndSmall(r);
  EXPECT_NE(r.err.find("big.POMDP:3:9: error: "), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("states"), std::string::npos) << r.err;
}

TEST(ResourceLimits, TeraStateIpomdpModelFailsInMilliseconds) {
  const fs::path dir = TempDir("tera2");
  std::ofstream(dir / "big.ipomdp") << "model big\ndiscount 0.9\nstate s : 0..999999\nstate t : 0..999999\n"
                                       "agent robot {\n  actions go\n}\nreward r {\n  otherwise -> 1\n}\n"
                                       "transition s {\n  otherwise -> s\n}\nstart s = uniform\n";
  RunResult r = RunIpomdpc({"check", "big.ipomdp"}, dir);
  EXPECT_NE(r.code, 0);
  ExpectFastAndSmall(r);
  EXPECT_NE(r.err.find("big.ipomdp:4:"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find(": error: "), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("s(1000000) x t(1000000) = 1000000000000 states"), std::string::npos)
      << "the error names the sizes: " << r.err;
}

TEST(ResourceLimits, MaxMemoryRejectsAModelBeforeAllocating) {
  const fs::path dir = TempDir("maxmem");
  // hallway: 60 states x 5 actions x 21 observations; 4 KB is far too little, 1 GB enough.
  RunResult small = RunIpomdpc({"check", kBench + "/pomdp/hallway.POMDP", "--max-memory", "4KB"}, dir);
  EXPECT_NE(small.code, 0);
  EXPECT_NE(small.err.find("60 states x 5 actions x 21 observations need at least"), std::string::npos)
      << small.err;
  EXPECT_NE(small.err.find("more than --max-memory"), std::string::npos) << small.err;
  RunResult big = RunIpomdpc({"check", kBench + "/pomdp/hallway.POMDP", "--max-memory", "1GB"}, dir);
  EXPECT_EQ(big.code, 0) << big.err;
  const fs::path model = fs::path(kSource) / "models/victim_search.ipomdp";
  RunResult lang = RunIpomdpc({"check", model.string(), "--max-memory", "1KB"}, dir);
  EXPECT_NE(lang.code, 0);
  EXPECT_NE(lang.err.find("the model is too large: "), std::string::npos) << lang.err;
  EXPECT_NE(lang.err.find("more than --max-memory 1.0 KiB"), std::string::npos) << lang.err;
}

// `solve -o out` wrote out.json with a finite value at the start belief (other fields may be null
// after a cut: e.g. policy_graph_reachable when the graph could not be evaluated in time).
void ExpectFiniteValueAtStart(const std::string& json, const std::string& err) {
  std::smatch m;
  ASSERT_TRUE(std::regex_search(json, m, std::regex(R"re("value_at_start": ([^,\n]+))re"))) << err;
  const std::string v = m.str(1);
  char* end = nullptr;
  const double x = std::strtod(v.c_str(), &end);
  EXPECT_TRUE(end != v.c_str() && std::isfinite(x)) << "value_at_start: " << v;
}

// A model no solver finishes in seconds: hallway (60 states, 21 observations); for enum, which
// refuses hallway at once (more than 2*10^7 vectors in an epoch), 4x3.95.
std::string HardModelFor(const std::string& solver) {
  return kBench + (solver == "enum" ? "/pomdp/4x3.95.POMDP" : "/pomdp/hallway.POMDP");
}

const std::vector<std::string> kAllSolvers = {"enum",  "witness", "incprune", "pbvi", "perseus",
                                              "hsvi2", "sarsop",  "bpi",      "nlp"};

// --time-limit 1 stops every solver of `ipomdpc solve` within 1 s of overshoot with its best
// complete result (the policy stage included: solve certifies the graph like compile).
TEST(ResourceLimits, TimeLimitStopsAHardSolveWithAResult) {
  const fs::path dir = TempDir("timelimit");
  for (const std::string& solver : kAllSolvers) {
    SCOPED_TRACE(solver);
    fs::remove(dir / "out.json");
    RunResult r = RunIpomdpc(
        {"solve", HardModelFor(solver), "--solver", solver, "--time-limit", "1", "--write-partial", "-o", "out"}, dir,
        -1, 120, /*deadline=*/1.0);
    ExpectStopsWithin(r, "solve --solver " + solver + " --time-limit 1");
    EXPECT_EQ(r.code, 3) << r.err;  // cut by the limit: exit 3, the files written as asked
    EXPECT_NE(r.out.find("(time limit)"), std::string::npos) << "the solve must have been cut: " << r.out;
    ExpectFiniteValueAtStart(ReadAll(dir / "out.json"), r.err);
  }
}

// The controller NLP with 8 nodes on hallway (7240 variables): one factorization of Ipopt's KKT
// system takes 30 s and cannot be interrupted between iterations; Ipopt runs in a child process
// killed at the limit (solve/controller/nlp_controller.cpp). Before: 42.9 s at a 2-s limit.
TEST(ResourceLimits, TimeLimitStopsALongIpoptIteration) {
  const fs::path dir = TempDir("timelimit_nlp");
  RunResult r = RunIpomdpc({"solve", kBench + "/pomdp/hallway.POMDP", "--solver", "nlp", "--max-nodes", "8",
                            "--time-limit", "2", "--write-partial", "-o", "out"},
                           dir, -1, 120, /*deadline=*/2.0);
  ExpectStopsWithin(r, "solve --solver nlp --max-nodes 8 --time-limit 2");
  EXPECT_EQ(r.code, 3) << r.err;
  ExpectFiniteValueAtStart(ReadAll(dir / "out.json"), r.err);
}

// search_and_safety (1920 states, 1920 observations) is where single steps are long: one sweep
// of the FIB upper bound (every point-based solver's initialization), one LP of bounded policy
// iteration, the NLP's structure, the exact solvers' first backup (the simplex corners of 3,840
// projections). Before they polled the limit: sarsop 5.9 s, bpi and nlp over 40 s at a 2-s limit;
// enum 10 s, witness 45 s, incprune 8.4 s at a 1-s limit.
TEST(ResourceLimits, TimeLimitStopsPointAndControllerSolversOnAHugeModel) {
  const fs::path dir = TempDir("timelimit_huge");
  for (const std::string solver : {"sarsop", "bpi", "nlp", "enum", "witness", "incprune"}) {
    SCOPED_TRACE(solver);
    fs::remove(dir / "out.json");
    RunResult r = RunIpomdpc({"solve", kSource + "/models/search_and_safety.ipomdp", "--solver", solver,
                              "--time-limit", "1", "--write-partial", "-o", "out"},
                             dir, -1, 120, /*deadline=*/1.0);
    ExpectStopsWithin(r, "solve search_and_safety --solver " + solver + " --time-limit 1");
    EXPECT_EQ(r.code, 3) << r.err;
    const std::string json = ReadAll(dir / "out.json");
    ExpectFiniteValueAtStart(json, r.err);
    EXPECT_NE(json.find("\"timed_out\": true"), std::string::npos) << "the run must say it was cut";
  }
}

// `bounds --time-limit` stops the sweeps with bounds that are valid, not converged, and says so
// (exit 3, "timed_out"): the 10,240-state member of search_and_safety's family with the flat
// kernels takes about 4 s for its bounds, with the factored ones well under one; the cut bounds
// must contain the converged ones.
TEST(ResourceLimits, TimeLimitStopsTheBoundsWithValidBounds) {
  const fs::path dir = TempDir("timelimit_bounds");
  const std::vector<std::string> member = {"bounds", kSource + "/models/search_and_safety.ipomdp", "-D", "levels=20",
                                           "-D",     "distances=4", "-D", "types=2", "--json"};
  auto number = [](const std::string& json, const std::string& key) {
    std::smatch m;
    EXPECT_TRUE(std::regex_search(json, m, std::regex("\"" + key + "\": ([-0-9.e+]+)"))) << key << " in " << json;
    return m.empty() ? std::nan("") : std::strtod(m.str(1).c_str(), nullptr);
  };
  RunResult full = RunIpomdpc(member, dir);
  ASSERT_EQ(full.code, 0) << full.err;
  std::vector<std::string> cut_args = member;
  for (const char* a : {"--kernels", "flat", "--time-limit", "1"}) cut_args.push_back(a);
  RunResult cut = RunIpomdpc(cut_args, dir, -1, 120, /*deadline=*/1.0);
  ExpectStopsWithin(cut, "bounds --kernels flat --time-limit 1");
  EXPECT_EQ(cut.code, 3) << cut.err;
  EXPECT_NE(cut.out.find("\"timed_out\": true"), std::string::npos) << cut.out;
  EXPECT_NE(cut.err.find("bounds cut by --time-limit 1"), std::string::npos) << cut.err;
  EXPECT_NE(full.out.find("\"timed_out\": false"), std::string::npos) << full.out;
  EXPECT_GE(number(cut.out, "fib"), number(full.out, "fib") - 1e-9);
  EXPECT_LE(number(cut.out, "blind"), number(full.out, "blind") + 1e-9);
  EXPECT_GT(number(cut.out, "fib"), number(full.out, "fib") + 1e-6);  // the cut came before the FIB converged
}

// The same limit bounds the whole `compile`: the solver stops early enough for extraction,
// minimization, exact evaluation and emission, which themselves stop at the limit (a large graph
// is then emitted without a certified value, with a warning). Every solver, hallway's
// point-based graphs being the large ones (a 3500-unknown evaluation took 3-6 s by LU).
TEST(ResourceLimits, TimeLimitBoundsTheWholeCompile) {
  const fs::path dir = TempDir("timelimit_compile");
  const auto out_is_partial = [](const fs::path& f) {
    return ReadAll(f).find("\"run_complete\": false") != std::string::npos;
  };
  for (const std::string& solver : kAllSolvers) {
    // 2 s for the point-based solvers, whose graphs are large enough for the evaluation to be cut,
    // 5 s too where the graphs grow with time (SARSOP: 98 nodes x 60 states after 10 s); 1 s for
    // the exact and controller solvers (small graphs), to keep the test short.
    const bool point = solver == "pbvi" || solver == "perseus" || solver == "hsvi2" || solver == "sarsop";
    for (const std::string limit : {"1", "2", "5"}) {
      if ((limit == "1") == point || (limit == "5" && solver != "sarsop")) continue;
      SCOPED_TRACE(solver + " --time-limit " + limit);
      fs::remove(dir / "out.json");
      RunResult r = RunIpomdpc({"compile", HardModelFor(solver), "--solver", solver, "--time-limit", limit,
                                "--quiet", "--format", "json", "--write-partial", "-o", "out.json"},
                               dir, -1, 120, /*deadline=*/std::stod(limit));
      ExpectStopsWithin(r, "compile --solver " + solver + " --time-limit " + limit);
      EXPECT_TRUE(r.code == 0 || r.code == 3) << r.code << ": " << r.err;  // 3 when cut (written as asked)
      EXPECT_EQ(out_is_partial(dir / "out.json"), r.code == 3) << r.err;
      const std::string out = ReadAll(dir / "out.json");
      EXPECT_NE(out.find("\"format\": \"ipomdpc-policy-graph\""), std::string::npos) << r.err;
      ExpectFinite(out, "output");
    }
  }
}

// `pareto --time-limit S` is a limit per node budget. Budget 8 on hallway is the one that took
// 93.6 s at a 10-s limit (BPI stops at half the limit; the NLP then sat in one uninterruptible
// Ipopt factorization); at 2 s the NLP starts after about 1 s.
TEST(ResourceLimits, TimeLimitBoundsAParetoBudget) {
  const fs::path dir = TempDir("timelimit_pareto");
  RunResult r = RunIpomdpc(
      {"pareto", kBench + "/pomdp/hallway.POMDP", "--max-nodes", "8", "--time-limit", "2", "--json"}, dir, -1,
      120, /*deadline=*/2.0);
  ExpectStopsWithin(r, "pareto --max-nodes 8 --time-limit 2");
  // 3 when the limit cut BPI or the NLP (said on stderr), 0 when they ended within it.
  EXPECT_TRUE(r.code == 0 || r.code == 3) << r.code << r.err;
  EXPECT_EQ(r.code == 3, r.err.find("the time limit (--time-limit 2) cut budget 8") != std::string::npos) << r.err;
  ExpectFinite(r.out, "pareto output");
  EXPECT_NE(r.out.find("\"max_nodes\": 8,"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("\"value\": "), std::string::npos) << r.out;
}

TEST(ResourceLimits, CtrlCStopsAHardExactSolveWithAResult) {
  const fs::path dir = TempDir("sigint");
  RunResult r = RunIpomdpc({"compile", kBench + "/pomdp/hallway.POMDP", "--solver", "incprune", "--quiet",
                            "--format", "json", "--write-partial", "-o", "out.json"},
                           dir, /*sigint_after=*/1.5);
  ASSERT_GE(r.sigint_at, 0) << "finished before the SIGINT: " << r.err;
  ExpectStopsWithin(r, "compile --solver incprune, SIGINT");
  EXPECT_EQ(r.code, 130) << r.err;
  const std::string out = ReadAll(dir / "out.json");
  EXPECT_NE(out.find("\"format\": \"ipomdpc-policy-graph\""), std::string::npos) << r.err;
  ExpectFinite(out, "output after SIGINT");
}

// Ctrl-C on `ipomdpc solve` with a point-based solver and both controller solvers, and on
// `pareto`: a clean exit within 1 s with the best result written. The NLP (8 nodes; with
// --time-limit 2 its Ipopt run starts after about 1 s) sits in an uninterruptible Ipopt
// factorization when the SIGINT comes at 1.3 s; the report must say "interrupted", not "time
// limit", so the limit is not what stopped it. `pareto` stops after the interrupted budget and
// exits 130.
TEST(ResourceLimits, CtrlCStopsPointBasedControllerAndParetoWithAResult) {
  const fs::path dir = TempDir("sigint_families");
  const std::string hallway = kBench + "/pomdp/hallway.POMDP";
  struct Case {
    std::vector<std::string> extra;
    double sigint_after;
  };
  for (const Case& c : {Case{{"--solver", "sarsop"}, 1.0}, Case{{"--solver", "bpi"}, 1.0},
                        Case{{"--solver", "nlp", "--max-nodes", "8", "--time-limit", "2"}, 1.3}}) {
    SCOPED_TRACE(c.extra[1]);
    fs::remove(dir / "out.json");
    std::vector<std::string> args = {"solve", hallway, "--write-partial", "-o", "out"};
    args.insert(args.end(), c.extra.begin(), c.extra.end());
    RunResult r = RunIpomdpc(args, dir, c.sigint_after);
    ASSERT_GE(r.sigint_at, 0) << "finished before the SIGINT: " << r.err;
    ExpectStopsWithin(r, "solve --solver " + c.extra[1] + ", SIGINT");
    EXPECT_EQ(r.code, 130) << r.err;
    EXPECT_NE(r.out.find("(interrupted)"), std::string::npos) << r.out;
    ExpectFiniteValueAtStart(ReadAll(dir / "out.json"), r.err);
  }
  RunResult p = RunIpomdpc({"pareto", hallway, "--max-nodes", "8,16", "--time-limit", "2", "--json"}, dir,
                           /*sigint_after=*/1.3);
  ASSERT_GE(p.sigint_at, 0) << "finished before the SIGINT: " << p.err;
  ExpectStopsWithin(p, "pareto, SIGINT");
  EXPECT_EQ(p.code, 130) << p.err;
  EXPECT_NE(p.out.find("\"max_nodes\": 8,"), std::string::npos)
      << "the interrupted budget's point: " << p.out;
  EXPECT_EQ(p.out.find("\"max_nodes\": 16,"), std::string::npos)
      << "no budget after the interrupt: " << p.out;
  ExpectFinite(p.out, "pareto output after SIGINT");
}

// Every model in models/ and five shared benchmarks, compiled with 1 and with 2 threads from two
// different working directories (one through a relative path): the same bytes. A short horizon
// with the exact solver keeps the solves fast; the determinism of extraction, minimization and
// emission does not depend on it. search_and_safety (1920 states and observations; one exact
// backup takes 15 s and every point-based or controller solver spends minutes in its bound
// initialization) is compiled at horizon 0: its front end, lowering, extraction, evaluation and
// its 1920-observation tables, with no solver work.
TEST(Determinism, OneAndTwoThreadsDifferentDirectoriesSameBytes) {
  std::vector<std::string> models;
  for (const auto& e : fs::directory_iterator(kSource + "/models"))
    if (e.path().extension() == ".ipomdp") models.push_back(e.path().string());
  ASSERT_GE(models.size(), 7u);
  for (const char* b : {"tiger.95.POMDP", "1d.POMDP", "cheese.95.POMDP", "4x3.95.POMDP", "shuttle.95.POMDP"})
    models.push_back(kBench + "/pomdp/" + b);
  std::sort(models.begin(), models.end());
  const fs::path a = TempDir("det_a"), b = TempDir("det_b") / "deeper";
  fs::create_directories(b);
  for (const auto& model : models) {
    const std::string horizon = fs::path(model).stem() == "search_and_safety" ? "0" : "3";
    for (const std::string format : {"cpp", "json"}) {
      SCOPED_TRACE(model + " " + format);
      const std::string out = "out." + format;
      RunResult r1 = RunIpomdpc({"compile", model, "--solver", "incprune", "--horizon", horizon, "--threads",
                                 "1", "--quiet", "--format", format, "-o", out},
                                a);
      ASSERT_EQ(r1.code, 0) << r1.err;
      const std::string rel = fs::relative(model, b).string();
      RunResult r2 = RunIpomdpc({"compile", rel, "--solver", "incprune", "--horizon", horizon, "--threads",
                                 "2", "--quiet", "--format", format, "-o", out},
                                b);
      ASSERT_EQ(r2.code, 0) << r2.err;
      const std::string x = ReadAll(a / out), y = ReadAll(b / out);
      EXPECT_FALSE(x.empty());
      EXPECT_EQ(x, y);
      ExpectFinite(x, "output");
    }
  }
}

// Discount 1 with --horizon: the graph is evaluated over the horizon (not "cannot evaluate ...
// discount 1 and no horizon"), and its certified value is what the same graph earns over 10 steps
// in a Monte Carlo simulation (`ipomdpc simulate`, sampling instead of linear algebra), and no
// more than the finite-horizon optimum that `solve` reports.
TEST(Degenerate, DiscountOneWithAHorizonIsEvaluatedOverTheHorizon) {
  const fs::path dir = TempDir("discount_one");
  const std::string model = kSource + "/tests/hardening/degenerate/discount-one.POMDP";
  RunResult c =
      RunIpomdpc({"compile", model, "--horizon", "10", "--quiet", "--format", "json", "-o", "g.json"}, dir);
  ASSERT_EQ(c.code, 0) << c.err;
  EXPECT_EQ(c.err.find("cannot evaluate"), std::string::npos) << c.err;
  const std::string graph = ReadAll(dir / "g.json");
  std::smatch m;
  ASSERT_TRUE(std::regex_search(graph, m, std::regex(R"("certified_value": (-?[0-9.eE+-]+))"))) << graph;
  const double certified = std::stod(m.str(1));

  // simulate and solve --json print to stdout: through the shell into a file.
  const fs::path sim = dir / "sim.json";
  ASSERT_EQ(std::system(("cd " + dir.string() + " && " + kExe + " simulate " + model +
                         " --policy g.json --runs 40000 --steps 10 --json > " + sim.string())
                            .c_str()),
            0);
  const std::string st = ReadAll(sim);
  ASSERT_TRUE(std::regex_search(st, m, std::regex(R"("mean": (-?[0-9.eE+-]+))"))) << st;
  const double mean = std::stod(m.str(1));
  ASSERT_TRUE(std::regex_search(st, m, std::regex(R"("stddev": (-?[0-9.eE+-]+))"))) << st;
  const double stderr_of_mean = std::stod(m.str(1)) / std::sqrt(40000.0);
  EXPECT_NEAR(certified, mean, 4 * stderr_of_mean);

  const fs::path sol = dir / "solve.json";
  ASSERT_EQ(std::system(("cd " + dir.string() + " && " + kExe + " solve " + model +
                         " --horizon 10 --solver incprune --quiet --json > " + sol.string() + " 2>/dev/null")
                            .c_str()),
            0);
  const std::string so = ReadAll(sol);
  ASSERT_TRUE(std::regex_search(so, m, std::regex(R"("value_at_start": (-?[0-9.eE+-]+))"))) << so;
  EXPECT_LE(certified, std::stod(m.str(1)) + 1e-9);
}

// Degenerate models: a finite horizon (discount 1 needs one) and, when discounted, also a
// point-based solve to convergence or a 3 s limit. Each run either succeeds with finite output
// or fails with a located error; never a crash or a NaN.
TEST(Degenerate, EachSolvesOrFailsClearlyNeverNaN) {
  const fs::path dir = TempDir("degenerate");
  std::vector<fs::path> models;
  for (const auto& e : fs::directory_iterator(kSource + "/tests/hardening/degenerate"))
    models.push_back(e.path());
  std::sort(models.begin(), models.end());
  ASSERT_GE(models.size(), 9u);
  for (const auto& model : models) {
    std::vector<std::vector<std::string>> runs = {{"--horizon", "10"}};
    if (model.filename() != "discount-one.POMDP")
      runs.push_back({"--solver", "perseus", "--time-limit", "3", "--write-partial"});
    for (auto args : runs) {
      SCOPED_TRACE(model.filename().string() + " " + args[1]);
      for (const std::string format : {"json", "cpp"}) {
        fs::remove(dir / "out");
        std::vector<std::string> cmd = {"compile", model.string(), "--quiet", "--format",
                                        format,    "-o",           "out"};
        cmd.insert(cmd.end(), args.begin(), args.end());
        RunResult r = RunIpomdpc(cmd, dir);
        ASSERT_GE(r.code, 0) << "killed by signal " << -r.code << "\n" << r.err;
        ExpectFinite(r.err, "stderr");
        if (r.code == 0 || r.code == 3) {  // 3: cut by the limit, written as asked
          ExpectFinite(ReadAll(dir / "out"), "output");
        } else {
          EXPECT_NE(r.err.find(": error: "), std::string::npos) << r.err;
          EXPECT_FALSE(fs::exists(dir / "out"));
        }
      }
    }
  }
}

}  // namespace
