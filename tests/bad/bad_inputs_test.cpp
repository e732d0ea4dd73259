// The bad-input corpus of the .ipomdp language: every tests/bad/ipomdp/<case>.ipomdp must fail
// with exactly the diagnostics in <case>.expected (warnings first, then the error: whole message,
// source line and caret), the way `ipomdpc check` loads a model (parse, check and lower,
// validate). The .POMDP half of the corpus (tests/bad/pomdp/) is checked by
// compiler/parse/cassandra/bad_inputs_test.cpp. IPOMDPC_UPDATE_GOLDENS=1 rewrites the .expected
// files (review the diff before committing).
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <ctime>
#include <filesystem>

#include "ir/model.hpp"
#include "sema/lower.hpp"
#include "support/files.hpp"

namespace ipomdpc {
namespace {

namespace fs = std::filesystem;


std::string Outcome(const std::string& path, bool* failed) {
  diag::Sink sink;
  auto m = sema::LoadIpomdpFile(path, {}, sink);
  std::string out;
  for (const auto& d : sink.diagnostics()) out += diag::Render(d);
  *failed = true;
  if (!m.ok()) return out + diag::Render(m.error());
  diag::Sink vsink;
  const bool ok = ir::Validate(*m, {}, vsink);
  for (const auto& d : vsink.diagnostics()) out += diag::Render(d);
  *failed = !ok;
  return out + (ok ? "(lowered without error)\n" : "");
}

TEST(BadIpomdp, EachCaseGivesExactlyItsExpectedMessage) {
  ASSERT_EQ(::chdir(IPOMDPC_SOURCE_DIR), 0);
  std::vector<fs::path> cases;
  for (const auto& e : fs::directory_iterator("tests/bad/ipomdp"))
    if (e.path().extension() == ".ipomdp") cases.push_back(e.path());
  std::sort(cases.begin(), cases.end());
  ASSERT_GE(cases.size(), 30u);
  for (const auto& path : cases) {
    SCOPED_TRACE(path.string());
    // CPU time of this process (the front end is single-threaded), not wall clock: a loaded
    // machine (CTest in parallel, the sanitizer stage) must not fail it, an allocation or a loop
    // over an enormous declared size still does.
    const std::clock_t start = std::clock();
    bool failed = false;
    const std::string got = Outcome(path.string(), &failed);
    const double seconds = static_cast<double>(std::clock() - start) / CLOCKS_PER_SEC;
    EXPECT_TRUE(failed) << got;
    EXPECT_LT(seconds, 2.0)
        << "CPU seconds: a bad model must be rejected quickly (enormous sizes are estimated, not allocated)";
    EXPECT_NE(got.find(": error: "), std::string::npos) << got;
    support::ExpectAsRecorded(path, got);
  }
}

}  // namespace
}  // namespace ipomdpc
