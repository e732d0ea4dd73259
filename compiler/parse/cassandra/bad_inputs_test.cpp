// Every bad model in tests/bad/pomdp/<case>.POMDP must fail with exactly the diagnostic in
// <case>.expected (whole message, source line and caret), both streamed and in memory.
// IPOMDPC_UPDATE_GOLDENS=1 rewrites the .expected files (review the diff before committing).
// Also: no input may crash or hang (random bytes, every truncation of every benchmark).
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <random>

#include "parse/cassandra/parser.hpp"
#include "support/files.hpp"

namespace ipomdpc::parse {
namespace {

namespace fs = std::filesystem;

std::string ReadAll(const fs::path& p) { return support::ReadFile(p); }

// All diagnostics (warnings first, as they arise), then the error.
std::string Outcome(diag::Sink& sink, const diag::Expected<ir::Model>& m) {
  std::string out;
  for (const auto& d : sink.diagnostics()) out += diag::Render(d);
  out += m.ok() ? "(parsed without error)\n" : diag::Render(m.error());
  return out;
}

TEST(BadInputs, EachCaseGivesExactlyItsExpectedMessage) {
  ASSERT_EQ(::chdir(IPOMDPC_SOURCE_DIR), 0);
  const fs::path dir = "tests/bad/pomdp";
  std::vector<fs::path> cases;
  for (const auto& e : fs::directory_iterator(dir))
    if (e.path().extension() == ".POMDP") cases.push_back(e.path());
  std::sort(cases.begin(), cases.end());
  ASSERT_GE(cases.size(), 20u);
  for (const auto& path : cases) {
    SCOPED_TRACE(path.string());
    diag::Sink sink;
    auto m = ParseCassandraFile(path.string(), {}, sink);
    const std::string got = Outcome(sink, m);
    EXPECT_FALSE(m.ok());
    if (!support::ExpectAsRecorded(path, got)) continue;
    // The same from memory.
    diag::Sink sink2;
    auto m2 = ParseCassandra(std::make_shared<diag::SourceFile>(path.string(), ReadAll(path)), {}, sink2);
    EXPECT_EQ(Outcome(sink2, m2), got);
  }
}

// Parses `text` and checks only that it returns (an error must have a location in the file).
void MustNotCrash(const std::string& name, const std::string& text) {
  diag::Sink sink;
  auto m = ParseCassandra(std::make_shared<diag::SourceFile>(name, text), {}, sink);
  if (!m.ok()) {
    EXPECT_FALSE(m.error().message.empty());
    std::string rendered = diag::Render(m.error());
    EXPECT_NE(rendered.find(": error: "), std::string::npos);
  }
}

TEST(BadInputs, EveryTruncationOfEveryBenchmarkFailsCleanly) {
  for (const auto& e : fs::directory_iterator(std::string(IPOMDPC_BENCHMARKS_DIR) + "/pomdp")) {
    const std::string text = ReadAll(e.path());
    // Every cut for small files, ~400 evenly spread cuts for big ones.
    const size_t step = std::max<size_t>(1, text.size() / 400);
    for (size_t cut = 0; cut < text.size(); cut += step) MustNotCrash(e.path().filename().string(), text.substr(0, cut));
  }
}

TEST(BadInputs, RandomBytesAndRandomEditsFailCleanly) {
  std::mt19937 rng(12345);
  for (int i = 0; i < 300; ++i) {
    std::string junk(rng() % 400, '\0');
    for (char& c : junk) c = static_cast<char>(rng());
    MustNotCrash("junk", junk);
  }
  // Random single-token damage to tiger: swap bytes, insert punctuation, delete spans.
  const std::string tiger = ReadAll(std::string(IPOMDPC_BENCHMARKS_DIR) + "/pomdp/tiger.95.POMDP");
  const char kNoise[] = ":*+-.#0123456789eE \nTORx";
  for (int i = 0; i < 2000; ++i) {
    std::string t = tiger;
    for (int k = 0; k < 3; ++k) {
      size_t at = rng() % t.size();
      switch (rng() % 3) {
        case 0: t[at] = kNoise[rng() % (sizeof kNoise - 1)]; break;
        case 1: t.insert(at, 1, kNoise[rng() % (sizeof kNoise - 1)]); break;
        default: t.erase(at, std::min<size_t>(rng() % 8, t.size() - at)); break;
      }
    }
    MustNotCrash("tiger-edit", t);
  }
}

}  // namespace
}  // namespace ipomdpc::parse
