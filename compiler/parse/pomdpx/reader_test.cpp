// The POMDPX reader against models written by hand in Cassandra's format (tests/pomdpx/), and
// its diagnostics fed from memory. The bad-input corpus is tests/bad/pomdpx/ (bad_inputs_test).
#include "parse/pomdpx/reader.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <string>

#include "parse/cassandra/parser.hpp"

namespace ipomdpc::parse {
namespace {

const std::string kDir = std::string(IPOMDPC_SOURCE_DIR) + "/tests/pomdpx/";

ir::Model Read(const std::string& path) {
  diag::Sink sink;
  auto m = ParsePomdpxFile(path, {}, sink);
  EXPECT_TRUE(m.ok()) << (m.ok() ? "" : diag::Render(m.error()));
  for (const auto& d : sink.diagnostics()) ADD_FAILURE() << diag::Render(d);
  return m.ok() ? std::move(*m) : ir::Model{};
}

ir::Model ReadCassandra(const std::string& path) {
  diag::Sink sink;
  auto m = ParseCassandraFile(path, {}, sink);
  EXPECT_TRUE(m.ok()) << (m.ok() ? "" : diag::Render(m.error()));
  return m.ok() ? std::move(*m) : ir::Model{};
}

void ExpectSameModel(const ir::Model& a, const ir::Model& b) {
  ASSERT_EQ(a.num_states(), b.num_states());
  ASSERT_EQ(a.num_actions(), b.num_actions());
  ASSERT_EQ(a.num_observations(), b.num_observations());
  // .POMDP names cannot hold the '/' that joins the values of several variables.
  auto slashes = [](std::vector<std::string> v) {
    for (auto& s : v) std::replace(s.begin(), s.end(), '/', '_');
    return v;
  };
  EXPECT_EQ(slashes(a.states), b.states);
  EXPECT_EQ(a.actions, b.actions);
  EXPECT_EQ(slashes(a.observations), b.observations);
  EXPECT_DOUBLE_EQ(a.discount, b.discount);
  for (int x = 0; x < a.num_actions(); ++x) {
    SCOPED_TRACE("action " + a.actions[x]);
    EXPECT_LE((Eigen::MatrixXd(a.T[x]) - Eigen::MatrixXd(b.T[x])).cwiseAbs().maxCoeff(), 1e-12);
    EXPECT_LE((Eigen::MatrixXd(a.O[x]) - Eigen::MatrixXd(b.O[x])).cwiseAbs().maxCoeff(), 1e-12);
  }
  EXPECT_LE((a.R - b.R).cwiseAbs().maxCoeff(), 1e-12) << a.R << "\n\n" << b.R;
  EXPECT_LE((a.start - b.start).cwiseAbs().maxCoeff(), 1e-12);
}

TEST(PomdpxReader, TablesGiveTheModelWrittenByHand) {
  ir::Model x = Read(kDir + "rover.pomdpx");
  ExpectSameModel(x, ReadCassandra(kDir + "rover.POMDP"));
  EXPECT_EQ(x.format, "pomdpx");
  EXPECT_EQ(x.name, "rover");
}

TEST(PomdpxReader, DecisionDiagramsGiveTheSameModel) {
  ExpectSameModel(Read(kDir + "rover_dd.pomdpx"), ReadCassandra(kDir + "rover.POMDP"));
}

TEST(PomdpxReader, StructureNamesTheVariablesAndTheFullyObservableOnesAreObserved) {
  ir::Model m = Read(kDir + "rover.pomdpx");
  ASSERT_TRUE(m.structure.has_value());
  ASSERT_EQ(m.structure->state_factors.size(), 2u);
  EXPECT_EQ(m.structure->state_factors[0].name, "rover");
  EXPECT_EQ(m.structure->state_factors[0].values, (std::vector<std::string>{"s0", "s1", "s2"}));
  EXPECT_EQ(m.structure->state_factors[1].name, "rock");
  ASSERT_EQ(m.structure->observation_factors.size(), 2u);
  EXPECT_EQ(m.structure->observation_factors[0].name, "rover");
  EXPECT_EQ(m.structure->observation_factors[1].name, "sensor");
}

diag::Expected<ir::Model> FromText(const std::string& text, diag::Sink& sink, PomdpxOptions opts = {}) {
  return ParsePomdpx(std::make_shared<diag::SourceFile>("m.pomdpx", text), opts, sink);
}

// A one-variable model; `t` replaces the transition entries.
std::string Tiny(const std::string& t, const std::string& extra_vars = "") {
  return "<pomdpx><Discount>0.9</Discount><Variable>\n"
         "<StateVar vnamePrev=\"x0\" vnameCurr=\"x1\"><ValueEnum>a b</ValueEnum></StateVar>\n" +
         extra_vars +
         "<ActionVar vname=\"u\"><ValueEnum>go</ValueEnum></ActionVar><RewardVar vname=\"r\"/></Variable>\n"
         "<InitialStateBelief><CondProb><Var>x0</Var><Parent>null</Parent><Parameter>"
         "<Entry><Instance>-</Instance><ProbTable>uniform</ProbTable></Entry></Parameter></CondProb>"
         "</InitialStateBelief>\n"
         "<StateTransitionFunction><CondProb><Var>x1</Var><Parent>u x0</Parent><Parameter>\n" +
         t +
         "\n</Parameter></CondProb></StateTransitionFunction>\n"
         "<RewardFunction><Func><Var>r</Var><Parent>x0</Parent><Parameter>"
         "<Entry><Instance>a</Instance><ValueTable>1</ValueTable></Entry></Parameter></Func></RewardFunction>"
         "</pomdpx>\n";
}

TEST(PomdpxReader, AModelWithoutObservationsHasOneAndRewardsGoToR) {
  diag::Sink sink;
  auto m = FromText(Tiny("<Entry><Instance>go - -</Instance><ProbTable>0.25 0.75 1 0</ProbTable></Entry>"), sink);
  ASSERT_TRUE(m.ok()) << diag::Render(m.error());
  EXPECT_EQ(m->observations, (std::vector<std::string>{"none"}));
  EXPECT_EQ(m->T[0].coeff(0, 1), 0.75);
  EXPECT_EQ(m->T[0].coeff(1, 0), 1.0);
  EXPECT_EQ(m->R(0, 0), 1.0);
  EXPECT_EQ(m->R(1, 0), 0.0);
  EXPECT_EQ(m->start(1), 0.5);
}

TEST(PomdpxReader, ErrorsPointAtTheTokenWithTheSourceLine) {
  diag::Sink sink;
  auto m = FromText(Tiny("<Entry><Instance>go a c</Instance><ProbTable>1</ProbTable></Entry>"), sink);
  ASSERT_FALSE(m.ok());
  EXPECT_EQ(diag::Render(m.error()),
            "m.pomdpx:6:23: error: unknown value 'c' of 'x1'; did you mean 'a'?\n"
            "<Entry><Instance>go a c</Instance><ProbTable>1</ProbTable></Entry>\n"
            "                      ^\n");
}

TEST(PomdpxReader, ADistributionThatDoesNotSumToOneNamesItsCondition) {
  diag::Sink sink;
  auto m = FromText(Tiny("<Entry><Instance>go - -</Instance><ProbTable>0.5 0.4 1 0</ProbTable></Entry>"), sink);
  ASSERT_FALSE(m.ok());
  EXPECT_EQ(diag::Render(m.error()),
            "m.pomdpx:6:1: error: P(x1 | u = go, x0 = a) sums to 0.9\n"
            "<Entry><Instance>go - -</Instance><ProbTable>0.5 0.4 1 0</ProbTable></Entry>\n"
            "^\n");
  diag::Sink warn;
  PomdpxOptions o;
  o.renormalize = true;
  o.renormalize_bound = 0.2;
  auto r = FromText(Tiny("<Entry><Instance>go - -</Instance><ProbTable>0.5 0.4 1 0</ProbTable></Entry>"), warn, o);
  ASSERT_TRUE(r.ok()) << diag::Render(r.error());
  ASSERT_EQ(warn.diagnostics().size(), 1u);
  EXPECT_EQ(warn.diagnostics()[0].warning_name, "renormalized");
  EXPECT_DOUBLE_EQ(r->T[0].coeff(0, 0), 0.5 / 0.9);
}

TEST(PomdpxReader, MalformedXmlGivesTheLibrarysOffsetAsALineAndColumn) {
  diag::Sink sink;
  auto m = FromText("<pomdpx>\n  <Discount>0.9</Discount\n</pomdpx>\n", sink);
  ASSERT_FALSE(m.ok());
  // The library finds the missing '>' at the next tag.
  EXPECT_EQ(diag::Render(m.error()),
            "m.pomdpx:3:1: error: malformed XML: error parsing end element tag\n</pomdpx>\n^\n");
}

TEST(PomdpxReader, TheMemoryEstimateFailsBeforeFlattening) {
  std::string vars;
  for (int k = 0; k < 6; ++k)
    vars += "<StateVar vnamePrev=\"y" + std::to_string(k) + "_0\" vnameCurr=\"y" + std::to_string(k) +
            "_1\"><NumValues>10</NumValues></StateVar>\n";
  diag::Sink sink;
  PomdpxOptions o;
  o.max_memory = 16 << 20;
  auto m = FromText(Tiny("<Entry><Instance>go - -</Instance><ProbTable>identity</ProbTable></Entry>", vars), sink, o);
  ASSERT_FALSE(m.ok());
  EXPECT_NE(diag::Render(m.error()).find("too large: 2000000 states (x1(2) x y0(10)"), std::string::npos)
      << diag::Render(m.error());
}

}  // namespace
}  // namespace ipomdpc::parse
