#include "policy/graph_json.hpp"

#include <gtest/gtest.h>

#include <utility>
#include <vector>

#include "policy/pomdp_solve_files.hpp"
#include "support/models.hpp"

namespace ipomdpc::policy {
namespace {

std::shared_ptr<const diag::SourceFile> File(std::string name, std::string text) {
  return std::make_shared<diag::SourceFile>(std::move(name), std::move(text));
}

TEST(GraphJson, RoundTripsExactly) {
  auto m = support::Tiger95();
  core::PolicyGraph g;
  g.num_observations = 2;
  g.action = {0, 2, 1};
  g.next = {1, 2, 0, 0, 0, 0};
  g.start = 0;
  g.values = {Eigen::Vector2d(0.1, 1.0 / 3), Eigen::Vector2d(-73.58974358974359, 2e-300),
              Eigen::Vector2d(1, 2)};
  std::string text = WritePolicyGraphJson(m, g, "ipomdpc test");
  EXPECT_EQ(text, WritePolicyGraphJson(m, g, "ipomdpc test"));
  auto back = ReadPolicyJson(File("g.json", text), m);
  ASSERT_TRUE(back.ok()) << back.error().message;
  ASSERT_TRUE(back->is_graph);
  EXPECT_EQ(back->graph.action, g.action);
  EXPECT_EQ(back->graph.next, g.next);
  ASSERT_EQ(back->graph.values.size(), 3u);
  for (int i = 0; i < 3; ++i) EXPECT_EQ(back->graph.values[i], g.values[i]);  // bit-exact
}

TEST(GraphJson, ActionNamesAndErrors) {
  auto m = support::Tiger95();
  auto ok = ReadPolicyJson(File("a.json", R"({"format":"ipomdpc-policy-graph","version":1,"start":0,
                        "nodes":[{"action":"listen","next":[0,0]}]})"),
                           m);
  ASSERT_TRUE(ok.ok()) << ok.error().message;
  EXPECT_EQ(ok->graph.action[0], 0);
  EXPECT_FALSE(
      ReadPolicyJson(
          File("b.json", R"({"format":"ipomdpc-policy-graph","nodes":[{"action":"jump","next":[0,0]}]})"), m)
          .ok());
  EXPECT_FALSE(
      ReadPolicyJson(
          File("c.json", R"({"format":"ipomdpc-policy-graph","nodes":[{"action":0,"next":[0,5]}]})"), m)
          .ok());
  // Indices that are not ints (a float, one past int's range) are errors, not conversions (the
  // fuzzer's finding: nlohmann's get<int> of 2.3e51 is undefined behaviour).
  for (const auto& [text, says] : std::vector<std::pair<const char*, const char*>>{
           {R"({"format":"ipomdpc-policy-graph","nodes":[{"action":0,"next":[0,2.5e51]}]})", "successor"},
           {R"({"format":"ipomdpc-policy-graph","nodes":[{"action":0,"next":[0,0.5]}]})", "successor"},
           {R"({"format":"ipomdpc-policy-graph","start":1e40,"nodes":[{"action":0,"next":[0,0]}]})", "\"start\""},
           {R"({"format":"ipomdpc-policy-graph","nodes":[{"action":4294967296,"next":[0,0]}]})", "action"}}) {
    auto r = ReadPolicyJson(File("e.json", text), m);
    ASSERT_FALSE(r.ok()) << text;
    EXPECT_NE(r.error().message.find(says), std::string::npos) << r.error().message;
  }
  auto bad = ReadPolicyJson(File("d.json", "{\n  \"format\": \n}"), m);
  ASSERT_FALSE(bad.ok());
  EXPECT_TRUE(bad.error().loc.valid());
  auto line = bad.error().loc.file->LineCol(bad.error().loc.offset).first;
  EXPECT_EQ(line, 3u);
}

TEST(PomdpSolveFiles, ReadsAlphaAndPg) {
  auto m = support::Tiger95();
  auto vf = ReadAlphaFile(File("t.alpha", "0\n-20 -20\n\n2\n-59.9 -169.9\n"), m);
  ASSERT_TRUE(vf.ok()) << vf.error().message;
  ASSERT_EQ(vf->vectors.size(), 2u);
  EXPECT_EQ(vf->vectors[1].action, 2);
  EXPECT_EQ(vf->vectors[1].values[1], -169.9);
  auto err = ReadPgFile(File("t.pg", "0 0 0 1\n1 2 - 0\n"), m, &*vf);
  ASSERT_FALSE(err) << err->message;
  EXPECT_TRUE(vf->closed);
  EXPECT_EQ(vf->vectors[1].successor, (std::vector<int>{-1, 0}));
  EXPECT_TRUE(ReadPgFile(File("u.pg", "0 1 0 1\n1 2 0 0\n"), m, &*vf).has_value());  // action mismatch
  EXPECT_FALSE(ReadAlphaFile(File("v.alpha", "0\n1\n"), m).ok());
}

}  // namespace
}  // namespace ipomdpc::policy

#include <cstdio>
#include <fstream>

#include "policy/policy_file.hpp"

namespace ipomdpc::policy {
namespace {

// A pomdp-solve .alpha/.pg pair on disk (always-listen plus an unreachable open-right node) read
// through ReadPolicyFile: the .pg becomes a graph, the .alpha alone an alpha-vector policy.
TEST(PolicyFile, ReadsPgWithItsAlphaAndJson) {
  auto m = support::Tiger95();
  const std::string dir = ::testing::TempDir();
  {
    std::ofstream(dir + "/h7_t.alpha") << "0\n-20 -20\n\n2\n-59 -169\n";
    std::ofstream(dir + "/h7_t.pg") << "0 0 0 0\n1 2 0 0\n";
  }
  auto pg = ReadPolicyFile(dir + "/h7_t.pg", m);
  ASSERT_TRUE(pg.ok()) << pg.error().message;
  ASSERT_TRUE(pg->is_graph);
  EXPECT_EQ(pg->graph.num_nodes(), 1);  // node 1 is unreachable from the start (vector 0 is best)
  auto alpha = ReadPolicyFile(dir + "/h7_t.alpha", m);
  ASSERT_TRUE(alpha.ok());
  EXPECT_FALSE(alpha->is_graph);
  EXPECT_EQ(alpha->vectors.vectors.size(), 2u);
  EXPECT_FALSE(ReadPolicyFile(dir + "/h7_missing.pg", m).ok());
  EXPECT_FALSE(ReadPolicyFile(dir + "/h7_t.txt", m).ok());
  std::remove((dir + "/h7_t.alpha").c_str());
  std::remove((dir + "/h7_t.pg").c_str());
}

}  // namespace
}  // namespace ipomdpc::policy
