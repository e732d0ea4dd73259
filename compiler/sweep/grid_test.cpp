// The grid: dimension specs, the product's numbering, and errors.
#include "sweep/grid.hpp"

#include <gtest/gtest.h>

namespace ipomdpc::sweep {
namespace {

TEST(SweepGrid, ListsAndRanges) {
  auto a = ParseDimension("gamma=0.9,0.95");
  ASSERT_TRUE(a) << a.error().message;
  EXPECT_EQ(a->name, "gamma");
  EXPECT_EQ(a->values, (std::vector<std::string>{"0.9", "0.95"}));
  auto r = ParseDimension("cost=0:1:5");
  ASSERT_TRUE(r) << r.error().message;
  EXPECT_EQ(r->values, (std::vector<std::string>{"0", "0.25", "0.5", "0.75", "1"}));
  auto one = ParseDimension("levels=3:9:1");
  ASSERT_TRUE(one);
  EXPECT_EQ(one->values, (std::vector<std::string>{"3"}));
  // 0.1 steps are not exact in binary: the shortest round-trip text of each computed point.
  auto tenth = ParseDimension("p=0:0.3:4");
  ASSERT_TRUE(tenth);
  EXPECT_EQ(tenth->values, (std::vector<std::string>{"0", "0.1", "0.2", "0.3"}));
}

TEST(SweepGrid, LastDimensionVariesFastest) {
  auto g = ParseGrid({"a=1,2", "b=x,y,z"});
  ASSERT_TRUE(g) << g.error().message;
  ASSERT_EQ(g->size(), 6u);
  EXPECT_EQ(g->Key(0), "a=1 b=x");
  EXPECT_EQ(g->Key(1), "a=1 b=y");
  EXPECT_EQ(g->Key(3), "a=2 b=x");
  EXPECT_EQ(g->Values(5), (std::vector<std::string>{"2", "z"}));
  auto empty = ParseGrid({});
  ASSERT_TRUE(empty);
  EXPECT_EQ(empty->size(), 1u);
  EXPECT_EQ(empty->Key(0), "");
}

TEST(SweepGrid, BadSpecsAreErrorsNamingTheSpec) {
  for (const char* bad : {"gamma", "=1,2", "gamma=", "gamma=1,,2", "c=a:1:3", "c=0:1:0", "c=0:1:2.5", "c=0:1",
                          "c=1:2:3:4"}) {
    auto d = ParseDimension(bad);
    ASSERT_FALSE(d) << bad;
    EXPECT_NE(d.error().message.find(bad), std::string::npos) << d.error().message;
  }
  auto twice = ParseGrid({"a=1,2", "a=3,4"});
  ASSERT_FALSE(twice);
  EXPECT_NE(twice.error().message.find("'a' is given twice"), std::string::npos);
}

}  // namespace
}  // namespace ipomdpc::sweep
