// The POMDPX reader and writer against things we did not write: the shared Tiger.pomdpx against
// tiger.95.POMDP, APPL's POMDPX files against their .POMDP versions (IPOMDPC_PEER_MODELS, e.g.
// /work/peers/models with pomdp/ and pomdpx/; skipped without it), and export --format pomdpx
// read back to the same model hash for every model in models/, the shared benchmarks and
// tests/pomdpx/, then accepted by APPL's pomdpsol when SARSOP_POMDPSOL names it; and the
// POMDPX files APPL's pomdpconvert writes from .POMDP files (SARSOP_POMDPCONVERT).
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>

#include "emit/pomdpx_writer.hpp"
#include "parse/cassandra/parser.hpp"
#include "parse/pomdpx/reader.hpp"
#include "sema/lower.hpp"
#include "solve/point/bounds.hpp"
#include "solve/solver.hpp"

namespace ipomdpc {
namespace {

namespace fs = std::filesystem;
const std::string kBench = IPOMDPC_BENCHMARKS_DIR;
const std::string kSource = IPOMDPC_SOURCE_DIR;

ir::Model Load(const std::string& path) {
  diag::Sink sink;
  std::string ext = fs::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  diag::Expected<ir::Model> m = diag::Error("unknown extension");
  if (ext == ".pomdpx") {
    m = parse::ParsePomdpxFile(path, {}, sink);
  } else if (ext == ".ipomdp") {
    m = sema::LoadIpomdpFile(path, {}, sink);
    if (m.ok()) {
      diag::Sink v;
      EXPECT_TRUE(ir::Validate(*m, {}, v)) << path;
    }
  } else {
    m = parse::ParseCassandraFile(path, {}, sink);
  }
  EXPECT_TRUE(m.ok()) << path << ": " << (m.ok() ? "" : diag::Render(m.error()));
  return m.ok() ? std::move(*m) : ir::Model{};
}

void ExpectSameBounds(const ir::Model& a, const ir::Model& b, double tol) {
  const auto x = solve::point::ComputeInitialBounds(a), y = solve::point::ComputeInitialBounds(b);
  EXPECT_NEAR(x.mdp, y.mdp, tol);
  EXPECT_NEAR(x.qmdp, y.qmdp, tol);
  EXPECT_NEAR(x.fib, y.fib, tol);
  EXPECT_NEAR(x.blind, y.blind, tol);
}

double ExactValue(const ir::Model& m) {
  solve::SolverOptions o;
  o.solver = "incprune";
  auto solver = solve::MakeSolver(o);
  EXPECT_TRUE(solver.ok());
  solve::StopControl stop(60.0);
  auto r = (**solver)(m, stop);
  EXPECT_TRUE(r.ok()) << (r.ok() ? "" : r.error().message);
  EXPECT_TRUE(r->stats.converged);
  return r->value_function.ValueAt(m.start);
}

TEST(Pomdpx, SharedTigerHasTheBoundsAndTheExactValueOfTiger95) {
  const ir::Model x = Load(kBench + "/pomdpx/Tiger.pomdpx");
  const ir::Model p = Load(kBench + "/pomdp/tiger.95.POMDP");
  ASSERT_EQ(x.num_states(), 2);
  ExpectSameBounds(x, p, 1e-9);
  EXPECT_NEAR(ExactValue(x), ExactValue(p), 1e-9);
  EXPECT_EQ(x.actions, p.actions);
}

TEST(Pomdpx, OurConstructFilesHaveTheBoundsOfTheirHandWrittenPomdp) {
  const ir::Model p = Load(kSource + "/tests/pomdpx/rover.POMDP");
  for (const char* f : {"rover.pomdpx", "rover_dd.pomdpx"}) {
    SCOPED_TRACE(f);
    const ir::Model x = Load(kSource + "/tests/pomdpx/" + f);
    ExpectSameBounds(x, p, 1e-9);
    EXPECT_NEAR(ExactValue(x), ExactValue(p), 1e-9);
  }
}

// APPL's POMDPX files of the classic models against their .POMDP versions. APPL's
// RockSample_7_8.pomdp (18.9 MB) is not in the stored mirror of its tree (the blob is missing):
// bench/point/gen_rocksample.py 7 8 writes the same model in its own layout (16.2 MB, not the
// same bytes), whose bounds agree with APPL's RockSample_7_8.pomdpx to ~2e-12.
TEST(Pomdpx, ApplFilesHaveTheBoundsOfTheirPomdpVersions) {
  const char* dir = std::getenv("IPOMDPC_PEER_MODELS");
  if (!dir || !fs::is_directory(std::string(dir) + "/pomdpx")) GTEST_SKIP() << "IPOMDPC_PEER_MODELS is not set";
  const std::string d = dir;
  std::vector<std::pair<std::string, std::string>> pairs = {{"Tiger", "Tiger"}, {"Hallway", "Hallway"},
                                                            {"Hallway2", "Hallway2"}};
  const fs::path rs = fs::temp_directory_path() / ("ipomdpc_rs78_" + std::to_string(::getpid()) + ".pomdp");
  const std::string gen = "python3 " + kSource + "/bench/point/gen_rocksample.py 7 8 " + rs.string() + " >/dev/null 2>&1";
  const bool have_rs = std::system(gen.c_str()) == 0 && fs::exists(rs);
  for (const auto& [x, p] : pairs) {
    SCOPED_TRACE(x);
    if (!fs::exists(d + "/pomdpx/" + x + ".pomdpx") || !fs::exists(d + "/pomdp/" + p + ".pomdp")) continue;
    ExpectSameBounds(Load(d + "/pomdpx/" + x + ".pomdpx"), Load(d + "/pomdp/" + p + ".pomdp"), 1e-9);
  }
  // APPL's two TagAvoid files are not the same model: the target's moves in TagAvoid.pomdp
  // hold 1/6, 1/4 and 1/2 in a few rows (5 per action), which no <ProbTable> of TagAvoid.pomdpx
  // has (pomdpsol's own first upper bound differs too: 1.58393 on the .pomdpx, 1.58576 on the
  // .pomdp). Rewards agree, and the bounds agree to 1%. pomdpconvert's POMDPX of TagAvoid.pomdp
  // has its bounds to 1e-9 (PomdpconvertFilesHaveTheBoundsOfTheirPomdp).
  if (fs::exists(d + "/pomdpx/TagAvoid.pomdpx") && fs::exists(d + "/pomdp/TagAvoid.pomdp")) {
    SCOPED_TRACE("TagAvoid");
    const ir::Model x = Load(d + "/pomdpx/TagAvoid.pomdpx"), p = Load(d + "/pomdp/TagAvoid.pomdp");
    const auto bx = solve::point::ComputeInitialBounds(x), bp = solve::point::ComputeInitialBounds(p);
    for (auto [u, v] : {std::pair{bx.mdp, bp.mdp}, {bx.qmdp, bp.qmdp}, {bx.fib, bp.fib}, {bx.blind, bp.blind}})
      EXPECT_NEAR(u, v, 0.01 * std::max(1.0, std::abs(v)));
    std::vector<double> rx(x.R.data(), x.R.data() + x.R.size()), rp(p.R.data(), p.R.data() + p.R.size());
    std::sort(rx.begin(), rx.end());
    std::sort(rp.begin(), rp.end());
    EXPECT_EQ(rx, rp);
  }
  if (have_rs && fs::exists(d + "/pomdpx/RockSample_7_8.pomdpx")) {
    SCOPED_TRACE("RockSample_7_8");
    const auto t0 = std::chrono::steady_clock::now();
    const ir::Model x = Load(d + "/pomdpx/RockSample_7_8.pomdpx");
    const double read_x = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const auto t1 = std::chrono::steady_clock::now();
    const ir::Model p = Load(rs.string());
    const double read_p = std::chrono::duration<double>(std::chrono::steady_clock::now() - t1).count();
    EXPECT_EQ(x.num_states(), 12800);
    EXPECT_EQ(p.num_states(), 12545);
    ExpectSameBounds(x, p, 1e-9);
    // The figure: the POMDPX file reads at most as slowly as the 18.9 MB .POMDP (with
    // room for a loaded machine: both are timed here, in the same process).
    EXPECT_LE(read_x, 1.5 * read_p + 0.05) << "POMDPX " << read_x << " s, .POMDP " << read_p << " s";
  }
  std::error_code ec;
  fs::remove(rs, ec);
}

// POMDPX files that APPL itself writes: pomdpconvert (SARSOP_POMDPCONVERT names it; skipped
// without) turns each .POMDP of the shared benchmarks and of IPOMDPC_PEER_MODELS (Hallway2, and
// TagAvoid, whose factored TagAvoid.pomdpx is another model, above) into NAME.POMDPx (one state variable,
// <NumValues>, full <ProbTable>s and `-` instances), whose bounds must be the .POMDP's to 1e-9.
// network.POMDP starts uniform over 7 states, which pomdpconvert prints as 0.142857 (6 digits):
// 1e-3 there.
TEST(Pomdpx, PomdpconvertFilesHaveTheBoundsOfTheirPomdp) {
  const char* conv = std::getenv("SARSOP_POMDPCONVERT");
  if (!conv || !fs::exists(conv)) GTEST_SKIP() << "SARSOP_POMDPCONVERT is not set";
  std::vector<std::string> models;
  for (const auto& e : fs::directory_iterator(kBench + "/pomdp")) models.push_back(e.path().string());
  if (const char* dir = std::getenv("IPOMDPC_PEER_MODELS"))
    for (const char* name : {"Hallway2", "TagAvoid"})
      if (fs::exists(std::string(dir) + "/pomdp/" + name + ".pomdp")) models.push_back(std::string(dir) + "/pomdp/" + name + ".pomdp");
  std::sort(models.begin(), models.end());
  const fs::path dir = fs::temp_directory_path() / ("ipomdpc_pomdpconvert_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  int n = 0;
  for (const std::string& path : models) {
    SCOPED_TRACE(path);
    const fs::path copy = dir / fs::path(path).filename();
    fs::copy_file(path, copy, fs::copy_options::overwrite_existing);
    const std::string cmd = "cd " + dir.string() + " && " + conv + " " + copy.filename().string() + " > log.txt 2>&1";
    ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
    const std::string x = copy.string() + "x";  // pomdpconvert appends an x to the name
    ASSERT_TRUE(fs::exists(x)) << x;
    ExpectSameBounds(Load(x), Load(path), fs::path(path).stem() == "network" ? 1e-3 : 1e-9);
    ++n;
  }
  EXPECT_GE(n, 11);
  fs::remove_all(dir);
}

// Models to round-trip: models/, the shared benchmarks, tests/pomdpx/.
std::vector<std::string> RoundTripModels() {
  std::vector<std::string> out;
  for (const std::string& dir : {kSource + "/models", kBench + "/pomdp", kBench + "/pomdpx", kSource + "/tests/pomdpx"})
    for (const auto& e : fs::directory_iterator(dir)) {
      const std::string ext = e.path().extension().string();
      if (ext == ".ipomdp" || ext == ".pomdpx" || ext == ".POMDP" || ext == ".pomdp") out.push_back(e.path().string());
    }
  std::sort(out.begin(), out.end());
  return out;
}

TEST(Pomdpx, ExportReadsBackToTheSameModelHash) {
  int factored = 0, n = 0;
  for (const std::string& path : RoundTripModels()) {
    SCOPED_TRACE(path);
    const ir::Model m = Load(path);
    const emit::PomdpxWriteResult w = emit::WritePomdpx(m);
    diag::Sink sink;
    auto back = parse::ParsePomdpx(std::make_shared<diag::SourceFile>("export.pomdpx", w.text), {}, sink);
    ASSERT_TRUE(back.ok()) << diag::Render(back.error()) << w.text.substr(0, 1000);
    EXPECT_EQ(ir::ModelHash(*back), ir::ModelHash(m));
    EXPECT_EQ(back->states, m.states);
    EXPECT_EQ(back->observations, m.observations);
    // The written file is a fixed point.
    back->name = m.name;
    EXPECT_TRUE(emit::WritePomdpx(*back).text == w.text);
    factored += w.factored;
    ++n;
  }
  EXPECT_GE(n, 20);
  EXPECT_GE(factored, 5) << "models written with their factors";
}

TEST(Pomdpx, AModelWithFactorsKeepsThemAndNamesOnlyTheParentsItUses) {
  const ir::Model m = Load(kSource + "/tests/pomdpx/rover.pomdpx");
  const emit::PomdpxWriteResult w = emit::WritePomdpx(m);
  EXPECT_TRUE(w.factored);
  EXPECT_NE(w.text.find("<StateVar vnamePrev=\"rover_0\" vnameCurr=\"rover_1\""), std::string::npos) << w.text;
  EXPECT_NE(w.text.find("<Var>rock_1</Var><Parent>action rover_0 rock_0</Parent>"), std::string::npos) << w.text;
  EXPECT_NE(w.text.find("<Var>rover_1</Var><Parent>action rover_0</Parent>"), std::string::npos) << w.text;
  const ir::Model flat = Load(kBench + "/pomdp/hallway.POMDP");
  EXPECT_FALSE(emit::WritePomdpx(flat).factored);
}

// APPL's pomdpsol must accept what we write (SARSOP_POMDPSOL names the binary; skipped without).
TEST(Pomdpx, PomdpsolAcceptsTheExportedFiles) {
  const char* sol = std::getenv("SARSOP_POMDPSOL");
  if (!sol || !fs::exists(sol)) GTEST_SKIP() << "SARSOP_POMDPSOL is not set";
  const fs::path dir = fs::temp_directory_path() / ("ipomdpc_pomdpsol_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  for (const std::string& path : {kBench + "/pomdp/tiger.95.POMDP", kBench + "/pomdp/hallway.POMDP",
                                  kSource + "/models/tiger.ipomdp", kSource + "/tests/pomdpx/rover.pomdpx",
                                  kSource + "/models/victim_search.ipomdp"}) {
    SCOPED_TRACE(path);
    const fs::path out = dir / (fs::path(path).stem().string() + ".pomdpx");
    std::ofstream(out) << emit::WritePomdpx(Load(path)).text;
    const std::string cmd = std::string(sol) + " --timeout 2 --output " + (dir / "out.policy").string() + " " +
                            out.string() + " > " + (dir / "log.txt").string() + " 2>&1";
    const int rc = std::system(cmd.c_str());
    std::ifstream log(dir / "log.txt");
    std::string text((std::istreambuf_iterator<char>(log)), std::istreambuf_iterator<char>());
    EXPECT_TRUE(WIFEXITED(rc) && WEXITSTATUS(rc) == 0) << text;
    EXPECT_TRUE(fs::exists(dir / "out.policy")) << text;
    fs::remove(dir / "out.policy");
  }
  fs::remove_all(dir);
}

}  // namespace
}  // namespace ipomdpc
