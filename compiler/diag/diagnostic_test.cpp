#include "diag/diagnostic.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <regex>
#include <set>
#include <sstream>

namespace ipomdpc::diag {
namespace {

Location At(const std::shared_ptr<const SourceFile>& f, std::string_view needle) {
  return Location{f, f->text().find(needle)};
}

TEST(Diagnostic, RendersLocationSourceLineAndCaret) {
  auto f = std::make_shared<const SourceFile>("m.pomdp", "discount: 0.95\nvalues: rewrd\nstates: 2\n");
  EXPECT_EQ(Render(Error(At(f, "rewrd"), "expected 'reward' or 'cost'")),
            "m.pomdp:2:9: error: expected 'reward' or 'cost'\n"
            "values: rewrd\n"
            "        ^\n");
}

TEST(Diagnostic, KeepsTabsSoTheCaretLinesUp) {
  auto f = std::make_shared<const SourceFile>("t", "\tT: x\n");
  EXPECT_EQ(Render(Error(At(f, "x"), "m")), "t:1:5: error: m\n\tT: x\n\t   ^\n");
}

TEST(Diagnostic, ErrorAtEndOfFileWithoutNewline) {
  auto f = std::make_shared<const SourceFile>("t", "a\nstates:");
  EXPECT_EQ(Render(Error(Location{f, f->text().size()}, "unexpected end of file")),
            "t:2:8: error: unexpected end of file\nstates:\n       ^\n");
}

TEST(Diagnostic, ErrorOnAnEmptyLastLine) {
  auto f = std::make_shared<const SourceFile>("t", "a\n");
  EXPECT_EQ(Render(Error(Location{f, 2}, "eof")), "t:2:1: error: eof\n\n^\n");
}

TEST(Diagnostic, NoLocationUsesTheProgramName) {
  EXPECT_EQ(Render(Error("no input")), "ipomdpc: error: no input\n");
}

TEST(Diagnostic, WarningsCarryTheirName) {
  auto f = std::make_shared<const SourceFile>("t", "x\n");
  EXPECT_EQ(Render(Warning(Location{f, 0}, "unused-parameter", "p is unused")),
            "t:1:1: warning: p is unused [-Wunused-parameter]\nx\n^\n");
}

TEST(Diagnostic, BinaryBytesPrintAsQuestionMarks) {
  auto f = std::make_shared<const SourceFile>("b", std::string("\x01\xff" "a", 3));
  EXPECT_EQ(Render(Error(Location{f, 2}, "m")), "b:1:3: error: m\n??a\n  ^\n");
}

TEST(Diagnostic, DidYouMean) {
  std::vector<std::string> names{"listen", "open-left", "open-right"};
  EXPECT_EQ(DidYouMean("lisen", names), "did you mean 'listen'?");
  EXPECT_EQ(DidYouMean("open-rigth", names), "did you mean 'open-right'?");
  EXPECT_EQ(DidYouMean("zzzzzz", names), "");
}

// A transposition of two adjacent letters is one edit: "hlep" is 1 from "help" (Levenshtein: 2,
// over the limit of max(1, 4/3) = 1), "humna" 1 from "human".
TEST(Diagnostic, DidYouMeanCountsTranspositionsAsOneEdit) {
  EXPECT_EQ(DidYouMean("hlep", {"help", "idle"}), "did you mean 'help'?");
  EXPECT_EQ(DidYouMean("humna", {"human", "robot"}), "did you mean 'human'?");
  EXPECT_EQ(DidYouMean("slove", {"solve", "check"}), "did you mean 'solve'?");
  EXPECT_EQ(DidYouMean("ab", {"ba"}), "did you mean 'ba'?");
  EXPECT_EQ(DidYouMean("abc", {"cab"}), "");  // two edits
}

TEST(Diagnostic, UsageErrorsAreMarked) {
  EXPECT_TRUE(UsageError("bad -D").usage);
  EXPECT_FALSE(Error("bad model").usage);
}

// Every warning name the compiler's sources report (diag::Warning(loc, "NAME", ...)) is in
// WarningNames(), which -Wno-NAME and -Werror=NAME are checked against, and nothing else is.
TEST(Diagnostic, WarningNamesListEveryWarningOfTheSources) {
  namespace fs = std::filesystem;
  std::set<std::string> used;
  const std::regex call(R"re(Warning\(([^;"]*)"([a-z]+(-[a-z]+)*)")re");
  for (const auto& e : fs::recursive_directory_iterator(fs::path(IPOMDPC_SOURCE_DIR) / "compiler")) {
    const std::string name = e.path().filename().string();
    if (e.path().extension() != ".cpp" || name.find("_test.cpp") != std::string::npos) continue;
    std::ifstream in(e.path());
    std::stringstream text;
    text << in.rdbuf();
    const std::string src = text.str();
    for (std::sregex_iterator it(src.begin(), src.end(), call), end; it != end; ++it) used.insert((*it)[2]);
  }
  const std::set<std::string> listed(WarningNames().begin(), WarningNames().end());
  EXPECT_EQ(used, listed);
}

TEST(Diagnostic, SinkPromotesAndIgnoresWarnings) {
  Sink s;
  s.PromoteWarning("a");
  s.IgnoreWarning("b");
  s.Report(Warning({}, "b", "dropped"));
  EXPECT_FALSE(s.has_errors());
  EXPECT_TRUE(s.diagnostics().empty());
  s.Report(Warning({}, "a", "now an error"));
  EXPECT_TRUE(s.has_errors());
}

}  // namespace
}  // namespace ipomdpc::diag
