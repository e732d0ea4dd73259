#include "policy/sarsop_policy.hpp"

#include <gtest/gtest.h>

#include "support/models.hpp"

namespace ipomdpc::policy {
namespace {

std::shared_ptr<diag::SourceFile> File(const std::string& text) {
  return std::make_shared<diag::SourceFile>("t.policy", text);
}

TEST(SarsopPolicy, WriteThenReadGivesTheSameVectors) {
  const ir::Model m = support::Tiger95();
  core::ValueFunction vf;
  vf.vectors.push_back({Eigen::Vector2d(19.371068, 19.371068), 0, {}, {}});
  vf.vectors.push_back({Eigen::Vector2d(1.0 / 3, -81.59750000000001), 2, {}, {}});
  vf.vectors.push_back({Eigen::Vector2d(-1e-300, 6.02214076e23), 1, {}, {}});
  const std::string text = WriteSarsopPolicy(vf, m);
  EXPECT_NE(text.find("<AlphaVector vectorLength=\"2\" numObsValue=\"1\" numVectors=\"3\">"), std::string::npos);
  auto back = ReadSarsopPolicy(File(text), m);
  ASSERT_TRUE(back.ok()) << diag::Render(back.error());
  ASSERT_EQ(back->vectors.size(), 3u);
  for (size_t i = 0; i < 3; ++i) {
    EXPECT_EQ(back->vectors[i].action, vf.vectors[i].action);
    EXPECT_EQ(back->vectors[i].values, vf.vectors[i].values);  // bit for bit
  }
  EXPECT_FALSE(back->closed);
}

// The way pomdpsol writes them (sparse vectors: absent entries are 0).
TEST(SarsopPolicy, ReadsPomdpsolsDenseAndSparseVectors) {
  const std::string text =
      "<?xml version=\"1.0\" encoding=\"ISO-8859-1\"?>\n"
      "<Policy version=\"0.1\" type=\"value\" model=\"tiger.95.POMDP\" "
      "xmlns:xsi=\"http://www.w3.org/2001/XMLSchema-instance\" xsi:noNamespaceSchemaLocation=\"policyx.xsd\">\n"
      "<AlphaVector vectorLength=\"2\" numObsValue=\"1\" numVectors=\"2\">\n"
      "<Vector action=\"0\" obsValue=\"0\">24.6954 3.01448 </Vector>\n"
      "<SparseVector action=\"2\" obsValue=\"0\"><Entry>1 -81.5975</Entry></SparseVector>\n"
      "</AlphaVector> </Policy>\n";
  auto vf = ReadSarsopPolicy(File(text), support::Tiger95());
  ASSERT_TRUE(vf.ok()) << diag::Render(vf.error());
  ASSERT_EQ(vf->vectors.size(), 2u);
  EXPECT_EQ(vf->vectors[0].values(1), 3.01448);
  EXPECT_EQ(vf->vectors[1].action, 2);
  EXPECT_EQ(vf->vectors[1].values(0), 0.0);
  EXPECT_EQ(vf->vectors[1].values(1), -81.5975);
}

TEST(SarsopPolicy, SizesAreCheckedAgainstTheModel) {
  auto check = [](const std::string& body, const std::string& want) {
    auto vf = ReadSarsopPolicy(File("<Policy type=\"value\">\n" + body + "\n</Policy>\n"), support::Tiger95());
    ASSERT_FALSE(vf.ok());
    EXPECT_EQ(diag::Render(vf.error()), want);
  };
  check("<AlphaVector vectorLength=\"3\" numObsValue=\"1\" numVectors=\"0\"></AlphaVector>",
        "t.policy:2:14: error: vectorLength 3 does not match the model's 2 states\n"
        "<AlphaVector vectorLength=\"3\" numObsValue=\"1\" numVectors=\"0\"></AlphaVector>\n"
        "             ^\n");
  check("<AlphaVector vectorLength=\"2\" numObsValue=\"1\" numVectors=\"1\"><Vector action=\"3\" obsValue=\"0\">1 2"
        "</Vector></AlphaVector>",
        "t.policy:2:70: error: action 3 is out of range: the model has 3 actions\n"
        "<AlphaVector vectorLength=\"2\" numObsValue=\"1\" numVectors=\"1\"><Vector action=\"3\" obsValue=\"0\">1 2</Vector></AlphaVector>\n"
        "                                                                     ^\n");
  check("<AlphaVector vectorLength=\"2\" numObsValue=\"1\" numVectors=\"1\"><Vector action=\"1\" obsValue=\"0\">1"
        "</Vector></AlphaVector>",
        "t.policy:2:94: error: this <Vector> has 1 number(s), expected vectorLength 2\n"
        "<AlphaVector vectorLength=\"2\" numObsValue=\"1\" numVectors=\"1\"><Vector action=\"1\" obsValue=\"0\">1</Vector></AlphaVector>\n"
        "                                                                                             ^\n");
  check("<AlphaVector vectorLength=\"2\" numObsValue=\"50\" numVectors=\"0\"></AlphaVector>",
        "t.policy:2:31: error: numObsValue 50: this is a MOMDP policy (of a POMDPX model with fully observable "
        "variables), which ipomdpc does not read; solve a model without fullyObs variables\n"
        "<AlphaVector vectorLength=\"2\" numObsValue=\"50\" numVectors=\"0\"></AlphaVector>\n"
        "                              ^\n");
}

}  // namespace
}  // namespace ipomdpc::policy
