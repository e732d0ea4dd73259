// The POMDPX half of the bad-input corpus: every tests/bad/pomdpx/<case>.pomdpx must fail with
// exactly the diagnostics in <case>.expected (warnings first, then the error: whole message,
// source line and caret), as `ipomdpc check` reads it. Malformed XML (the XML library's byte
// offset mapped to line:col) and bad tables both. IPOMDPC_UPDATE_GOLDENS=1 rewrites the
// .expected files (review the diff before committing).
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <ctime>
#include <filesystem>

#include "parse/pomdpx/reader.hpp"
#include "support/files.hpp"

namespace ipomdpc {
namespace {

namespace fs = std::filesystem;

TEST(BadPomdpx, EachCaseGivesExactlyItsExpectedMessage) {
  ASSERT_EQ(::chdir(IPOMDPC_SOURCE_DIR), 0);
  std::vector<fs::path> cases;
  for (const auto& e : fs::directory_iterator("tests/bad/pomdpx"))
    if (e.path().extension() == ".pomdpx") cases.push_back(e.path());
  std::sort(cases.begin(), cases.end());
  ASSERT_GE(cases.size(), 50u);
  for (const auto& path : cases) {
    SCOPED_TRACE(path.string());
    const std::clock_t start = std::clock();
    diag::Sink sink;
    auto m = parse::ParsePomdpxFile(path.string(), {}, sink);
    const double seconds = static_cast<double>(std::clock() - start) / CLOCKS_PER_SEC;
    std::string got;
    for (const auto& d : sink.diagnostics()) got += diag::Render(d);
    got += m.ok() ? "(read without error)\n" : diag::Render(m.error());
    EXPECT_FALSE(m.ok()) << got;
    EXPECT_LT(seconds, 1.0) << "CPU seconds: a bad model must be rejected quickly";
    support::ExpectAsRecorded(path, got);
  }
}

}  // namespace
}  // namespace ipomdpc
