// Tests of the Cassandra front end: every shared benchmark with the sizes and values of
// ../shared/benchmarks/README.md and entries read off the files by hand, then each form of the
// format on small inline models.
#include "parse/cassandra/parser.hpp"

#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <sstream>

namespace ipomdpc::parse {
namespace {

const std::string kDir = std::string(IPOMDPC_BENCHMARKS_DIR) + "/pomdp/";

ir::Model Load(const std::string& file) {
  diag::Sink sink;
  auto m = ParseCassandraFile(kDir + file, {}, sink);
  if (!m) ADD_FAILURE() << diag::Render(m.error());
  return m ? std::move(*m) : ir::Model{};
}

diag::Expected<ir::Model> ParseText(const std::string& text, const CassandraOptions& opts = {},
                                    diag::Sink* out = nullptr) {
  diag::Sink sink;
  auto r = ParseCassandra(std::make_shared<diag::SourceFile>("m.POMDP", text), opts, out ? *out : sink);
  return r;
}
ir::Model Parse(const std::string& text) {
  auto m = ParseText(text);
  if (!m) ADD_FAILURE() << diag::Render(m.error());
  return m ? std::move(*m) : ir::Model{};
}
std::string ErrorOf(const std::string& text) {
  auto m = ParseText(text);
  if (m) return "(no error)";
  return diag::Render(m.error());
}

int Index(const std::vector<std::string>& names, const std::string& n) {
  for (size_t i = 0; i < names.size(); ++i)
    if (names[i] == n) return static_cast<int>(i);
  ADD_FAILURE() << "no name " << n;
  return 0;
}

struct Sizes {
  const char* file;
  int S, A, Z;
  double discount;
};

// S/A/O and discount from the table in ../shared/benchmarks/README.md.
TEST(CassandraBenchmarks, SizesAndDiscountMatchTheReadme) {
  const Sizes kSizes[] = {
      {"tiger.95.POMDP", 2, 3, 2, 0.95},     {"4x3.95.POMDP", 11, 4, 6, 0.95},
      {"cheese.95.POMDP", 11, 4, 7, 0.95},   {"shuttle.95.POMDP", 8, 3, 5, 0.95},
      {"network.POMDP", 7, 4, 2, 0.95},      {"mini-hall2.POMDP", 13, 3, 9, 0.95},
      {"hallway.POMDP", 60, 5, 21, 0.95},    {"1d.POMDP", 4, 2, 2, 0.75},
      {"parr95.95.POMDP", 7, 3, 6, 0.95},    {"paint.95.POMDP", 4, 4, 2, 0.95},
      {"RockSample_4_4.pomdp", 257, 9, 2, 0.95},
  };
  for (const auto& s : kSizes) {
    SCOPED_TRACE(s.file);
    ir::Model m = Load(s.file);
    EXPECT_EQ(m.num_states(), s.S);
    EXPECT_EQ(m.num_actions(), s.A);
    EXPECT_EQ(m.num_observations(), s.Z);
    EXPECT_EQ(m.discount, s.discount);
    EXPECT_EQ(m.values, ir::Values::kReward);
    EXPECT_EQ(m.format, "pomdp");
  }
}

TEST(CassandraBenchmarks, Tiger) {
  ir::Model m = Load("tiger.95.POMDP");
  EXPECT_EQ(m.name, "tiger.95");
  EXPECT_EQ(m.states, (std::vector<std::string>{"tiger-left", "tiger-right"}));
  EXPECT_EQ(m.actions, (std::vector<std::string>{"listen", "open-left", "open-right"}));
  EXPECT_EQ(m.start(0), 0.5);
  EXPECT_EQ(m.start(1), 0.5);
  // T:listen identity; T:open-left uniform.
  EXPECT_EQ(m.T[0].coeff(0, 0), 1.0);
  EXPECT_EQ(m.T[0].coeff(0, 1), 0.0);
  EXPECT_EQ(m.T[0].nonZeros(), 2);
  EXPECT_EQ(m.T[1].coeff(1, 0), 0.5);
  // O:listen 0.85 0.15 / 0.15 0.85; O:open-left uniform.
  EXPECT_EQ(m.O[0].coeff(0, 0), 0.85);
  EXPECT_EQ(m.O[0].coeff(0, 1), 0.15);
  EXPECT_EQ(m.O[0].coeff(1, 0), 0.15);
  EXPECT_EQ(m.O[2].coeff(1, 1), 0.5);
  // R:listen : * : * : * -1, R:open-left : tiger-left : * : * -100, ... : tiger-right 10.
  EXPECT_EQ(m.R(0, 0), -1.0);
  EXPECT_EQ(m.R(1, 0), -1.0);
  EXPECT_EQ(m.R(0, 1), -100.0);
  EXPECT_EQ(m.R(1, 1), 10.0);
  EXPECT_EQ(m.R(0, 2), 10.0);
  EXPECT_EQ(m.R(1, 2), -100.0);
}

TEST(CassandraBenchmarks, OneDObservationDependentReward) {
  // R: * : * : goal : goal 1.0, so R(s,a) = T(goal | s, a) * O(goal | goal, a) * 1.0. By hand from
  // the matrices in 1d.POMDP: w0 takes right -> goal (1.0), e0 takes middle -> goal (1.0), and
  // from goal T moves to left/middle/right only, so nothing else earns a reward.
  ir::Model m = Load("1d.POMDP");
  const int left = Index(m.states, "left"), middle = Index(m.states, "middle"), right = Index(m.states, "right"),
            goal = Index(m.states, "goal");
  const int w0 = Index(m.actions, "w0"), e0 = Index(m.actions, "e0");
  EXPECT_EQ(m.R(right, w0), 1.0);
  EXPECT_EQ(m.R(middle, e0), 1.0);
  EXPECT_EQ(m.R(left, w0), 0.0);
  EXPECT_EQ(m.R(middle, w0), 0.0);
  EXPECT_EQ(m.R(left, e0), 0.0);
  EXPECT_EQ(m.R(right, e0), 0.0);
  EXPECT_EQ(m.R(goal, w0), 0.0);
  EXPECT_EQ(m.R(goal, e0), 0.0);
  // No start: line, so uniform.
  for (int s = 0; s < 4; ++s) EXPECT_EQ(m.start(s), 0.25);
  EXPECT_EQ(m.T[w0].coeff(goal, left), 0.333333);
}

TEST(CassandraBenchmarks, ShuttleRewardsOnTransitions) {
  // R: GoForward : 1 : 1 : * -3, R: GoForward : 6 : 6 : * -3, R: Backup : 3 : 0 : * 10;
  // T: Backup row 3 is 0.7 0 0 0.3 ..., T: GoForward rows 1 and 6 stay put with 1.0.
  ir::Model m = Load("shuttle.95.POMDP");
  const int go = Index(m.actions, "GoForward"), back = Index(m.actions, "Backup");
  EXPECT_EQ(m.R(1, go), -3.0);
  EXPECT_EQ(m.R(6, go), -3.0);
  EXPECT_NEAR(m.R(3, back), 7.0, 1e-12);
  EXPECT_EQ(m.R(2, go), 0.0);
  EXPECT_EQ(m.start(7), 1.0);
  EXPECT_EQ(m.T[back].coeff(1, 2), 0.3);
  EXPECT_EQ(m.O[0].coeff(2, 1), 0.7);  // O: * matrix, row 2
  EXPECT_EQ(m.O[2].coeff(2, 3), 0.3);
}

TEST(CassandraBenchmarks, NetworkDefaultsToUniformStart) {
  ir::Model m = Load("network.POMDP");
  for (int s = 0; s < 7; ++s) EXPECT_EQ(m.start(s), 1.0 / 7);
  EXPECT_EQ(m.R(Index(m.states, "s000"), Index(m.actions, "unrestrict")), -20.0);
  EXPECT_EQ(m.R(Index(m.states, "crash"), Index(m.actions, "reboot")), -40.0);
  EXPECT_EQ(m.O[0].coeff(Index(m.states, "s080"), Index(m.observations, "up")), 0.7);
}

TEST(CassandraBenchmarks, StartVectors) {
  ir::Model mh = Load("mini-hall2.POMDP");
  EXPECT_EQ(mh.start(0), 0.083337);
  EXPECT_EQ(mh.start(1), 0.083333);
  EXPECT_EQ(mh.start(12), 0.0);
  ir::Model c = Load("cheese.95.POMDP");
  EXPECT_EQ(c.start(10), 0.0);
  EXPECT_EQ(c.start(0), 0.1);
  ir::Model g = Load("4x3.95.POMDP");
  EXPECT_EQ(g.start(3), 0.0);
  EXPECT_EQ(g.start(7), 0.111112);
}

TEST(CassandraBenchmarks, Parr95StartInclude) {
  ir::Model m = Load("parr95.95.POMDP");
  const int I = Index(m.states, "I");
  for (int s = 0; s < 7; ++s) EXPECT_EQ(m.start(s), s == I ? 1.0 : 0.0);
  EXPECT_EQ(m.T[0].coeff(I, Index(m.states, "hi-A")), 0.5);  // T : * : I : hi-A 0.5
  EXPECT_EQ(m.T[2].coeff(I, Index(m.states, "lo-A")), 0.5);
  for (int a = 0; a < 3; ++a) {
    EXPECT_EQ(m.R(Index(m.states, "plus1"), a), 2.0);
    EXPECT_EQ(m.R(Index(m.states, "minus1"), a), 0.0);
  }
}

TEST(CassandraBenchmarks, PaintRowsAndOverrides) {
  ir::Model m = Load("paint.95.POMDP");
  const int reject = Index(m.actions, "reject"), ship = Index(m.actions, "ship"), paint = Index(m.actions, "paint");
  for (int s = 0; s < 4; ++s) {  // T: reject : * then 0.5 0.0 0.0 0.5
    EXPECT_EQ(m.T[reject].coeff(s, 0), 0.5);
    EXPECT_EQ(m.T[reject].coeff(s, 3), 0.5);
    EXPECT_EQ(m.O[paint].coeff(s, 0), 1.0);  // O: paint : * : NBL 1.0
  }
  EXPECT_EQ(m.R(Index(m.states, "NFL-NBL-PA"), ship), 1.0);
  EXPECT_EQ(m.R(Index(m.states, "NFL-NBL-NPA"), ship), -1.0);
  EXPECT_EQ(m.R(Index(m.states, "FL-BL-NPA"), reject), 1.0);
  EXPECT_EQ(m.start(0), 0.5);
  EXPECT_EQ(m.start(3), 0.5);
}

TEST(CassandraBenchmarks, HallwayResetRowsAndGoalReward) {
  ir::Model m = Load("hallway.POMDP");
  for (int a = 0; a < 5; ++a) EXPECT_EQ(m.T[a].coeff(56, 0), 0.017865);  // T: * : 56 row
  EXPECT_EQ(m.T[4].coeff(55, 54), 0.7);
  EXPECT_EQ(m.start(0), 0.017865);
  // R: * : * : 5x : * 1.0 for the goal states 56..59: T: 1 : 32 : 56 0.025 and : 58 0.025.
  EXPECT_NEAR(m.R(32, 1), 0.05, 1e-9);
  EXPECT_NEAR(m.R(34, 1), 0.8, 1e-9);  // T: 1 : 34 : 58 0.8
  EXPECT_EQ(m.R(44, 0), 0.0);          // T: 0 : 44 : 44 1.0
}

TEST(CassandraBenchmarks, RockSampleStatesLastAndSingleEntries) {
  ir::Model m = Load("RockSample_4_4.pomdp");
  EXPECT_EQ(m.states.back(), "st");
  // 2313 single T: lines (each a distinct cell, all 1.0 or a positive probability) and 3337 O:
  // lines of which 64 give 0.000000 (counted with grep).
  EXPECT_EQ(m.TransitionNonzeros(), 2313);
  EXPECT_EQ(m.ObservationNonzeros(), 3337 - 64);
  EXPECT_EQ(m.R(Index(m.states, "s000000"), Index(m.actions, "ams")), -100.0);  // line 29
  EXPECT_EQ(m.T[Index(m.actions, "ams")].coeff(Index(m.states, "s000000"), Index(m.states, "st")), 1.0);
}

TEST(CassandraBenchmarks, StreamingAndInMemoryAgree) {
  for (const char* f : {"hallway.POMDP", "RockSample_4_4.pomdp", "1d.POMDP"}) {
    ir::Model a = Load(f);
    std::ifstream in(kDir + f, std::ios::binary);
    std::stringstream ss;
    ss << in.rdbuf();
    diag::Sink sink;
    auto b = ParseCassandra(std::make_shared<diag::SourceFile>(f, ss.str()), {}, sink);
    ASSERT_TRUE(b.ok());
    EXPECT_EQ(ir::ModelHash(a), ir::ModelHash(*b)) << f;
  }
}

// ---- the forms of the format, on small inline models --------------------------------------

const char* kHead =
    "discount: 0.9\nvalues: reward\nstates: a b c\nactions: x y\nobservations: o p\n";

TEST(CassandraForms, PreambleInAnyOrderAndCounts) {
  ir::Model m = Parse("observations: 2\nstates: 3\nactions: 1\nvalues: cost\ndiscount: 1\n"
                      "T: 0 identity\nO: 0 uniform\nR: 0 : 1 : * : * 4\n");
  EXPECT_EQ(m.num_states(), 3);
  EXPECT_EQ(m.states[2], "2");
  EXPECT_EQ(m.values, ir::Values::kCost);
  EXPECT_EQ(m.R(1, 0), -4.0);  // costs are stored negated
  EXPECT_EQ(m.discount, 1.0);
}

TEST(CassandraForms, NumberNotations) {
  ir::Model m = Parse(std::string(kHead) +
                      "start: 1. 0e0 0\nT: * identity\nO: * : * : o 1\n"
                      "R: x : a : * : * 2.5E+2\nR: y : a : * : * -1e-3\nR: x : b : * : * +7\n");
  EXPECT_EQ(m.start(0), 1.0);
  EXPECT_EQ(m.R(0, 0), 250.0);
  EXPECT_EQ(m.R(0, 1), -0.001);
  EXPECT_EQ(m.R(1, 0), 7.0);
}

TEST(CassandraForms, CommentsAndCrlfAndNoSpaces) {
  ir::Model m = Parse("discount:0.5\r\nvalues:reward # trailing comment\r\n# whole line\r\nstates:2\r\n"
                      "actions:1\r\nobservations:1\r\nT:0:0:1 1#x\r\nT:0:1:1 1\r\nO:0 uniform\r\n");
  EXPECT_EQ(m.T[0].coeff(0, 1), 1.0);
  EXPECT_EQ(m.discount, 0.5);
}

TEST(CassandraForms, StartForms) {
  auto start = [](const std::string& line) {
    return Parse(std::string(kHead) + line + "\nT: * identity\nO: * uniform\n").start;
  };
  EXPECT_EQ(start("start: uniform")(2), 1.0 / 3);
  EXPECT_EQ(start("start: b")(1), 1.0);
  EXPECT_EQ(start("start: b")(0), 0.0);
  EXPECT_EQ(start("start include: a 2")(0), 0.5);
  EXPECT_EQ(start("start include: a 2")(1), 0.0);
  EXPECT_EQ(start("start exclude: a")(1), 0.5);
  EXPECT_EQ(start("start exclude: a")(0), 0.0);
  EXPECT_EQ(start("start: 0.2 0.3 0.5")(2), 0.5);
  EXPECT_EQ(start("")(0), 1.0 / 3);
  diag::Sink sink;
  auto m = ParseText(std::string(kHead) + "start: 2\nT: * identity\nO: * uniform\nR: * : * : * : * 0\n", {}, &sink);
  ASSERT_TRUE(m.ok());
  EXPECT_EQ(m->start(2), 1.0);
  ASSERT_EQ(sink.diagnostics().size(), 1u);
  EXPECT_EQ(sink.diagnostics()[0].warning_name, "start-state-index");
}

TEST(CassandraForms, TransitionFormsAndOverrides) {
  ir::Model m = Parse(std::string(kHead) +
                      "T: * uniform\n"               // everything 1/3
                      "T: x : a 0 1 0\n"             // a row replaces the row
                      "T: x : b : * 0\n"             // a wildcard zero clears a row ...
                      "T: x : b : c 1\n"             // ... and a single entry refills it
                      "T: y identity\n"              // a whole matrix replaces everything
                      "T: y : c reset\n"             // reset = the start (uniform here)
                      "T: * : a : a 0.5\nT: * : a : b 0.5\nT: y : a : c 0\n"
                      "O: * uniform\n");
  EXPECT_EQ(m.T[0].coeff(0, 0), 0.5);
  EXPECT_EQ(m.T[0].coeff(0, 1), 0.5);
  EXPECT_EQ(m.T[0].coeff(0, 2), 0.0);
  EXPECT_EQ(m.T[0].coeff(1, 0), 0.0);
  EXPECT_EQ(m.T[0].coeff(1, 2), 1.0);
  EXPECT_EQ(m.T[0].coeff(2, 1), 1.0 / 3);
  EXPECT_EQ(m.T[1].coeff(0, 0), 0.5);
  EXPECT_EQ(m.T[1].coeff(0, 1), 0.5);
  EXPECT_EQ(m.T[1].coeff(1, 1), 1.0);
  EXPECT_EQ(m.T[1].coeff(2, 0), 1.0 / 3);
  EXPECT_EQ(m.T[0].nonZeros(), 2 + 1 + 3);  // explicit zeros are not stored
}

TEST(CassandraForms, ObservationForms) {
  ir::Model m = Parse(std::string(kHead) + "T: * identity\nO: x\n1 0\n0 1\n0.5 0.5\nO: y : * uniform\n"
                      "O: y : b 0.25 0.75\nO: y : c : o 0\nO: y : c : p 1\n");
  EXPECT_EQ(m.O[0].coeff(2, 1), 0.5);
  EXPECT_EQ(m.O[1].coeff(0, 0), 0.5);
  EXPECT_EQ(m.O[1].coeff(1, 1), 0.75);
  EXPECT_EQ(m.O[1].coeff(2, 0), 0.0);
  EXPECT_EQ(m.O[1].coeff(2, 1), 1.0);
}

TEST(CassandraForms, RewardLastMatchingPatternWins) {
  // T: x moves a -> b (0.5) and a -> c (0.5); O: x in b gives o/p half each, in c always o.
  ir::Model m = Parse(std::string(kHead) +
                      "T: * identity\nT: x : a 0 0.5 0.5\n"
                      "O: * uniform\nO: x : c 1 0\n"
                      "R: * : * : * : * 1\n"       // everything 1 ...
                      "R: x : a : b : p 10\n"      // ... except (x, a, b, p)
                      "R: x : a : c : * 4\n"       // ... and (x, a, c, *)
                      "R: y : * : * : * 2\n"
                      "R: y : b : * : * 3\n"
                      "R: y : * : * : * 5\n"       // later wildcard overrides the specific line
                      "R: x : b\n7 8\n9 9\n0 0\n"  // matrix form: rows s', columns o
                      "R: x : c : c 6 6\n");      // row form: one per observation
  // R(a, x) = 0.5 * (0.5 * 1 + 0.5 * 10) + 0.5 * (1.0 * 4) = 2.75 + 2 = 4.75
  EXPECT_DOUBLE_EQ(m.R(0, 0), 4.75);
  EXPECT_EQ(m.R(1, 0), 9.0);  // b stays in b under x: O uniform, R(x,b,b,*) = 9 9
  EXPECT_EQ(m.R(2, 0), 6.0);
  EXPECT_EQ(m.R(0, 1), 5.0);
  EXPECT_EQ(m.R(1, 1), 5.0);
}

TEST(CassandraForms, MdpFiles) {
  ir::Model m = Parse("discount: 0.9\nvalues: reward\nstates: 2\nactions: 2\n"
                      "T: 0 identity\nT: 1 uniform\nR: 0 : 0 : 0 3\nR: 1 : 1 4 6\nR: 0\n0 0\n1 1\n"
                      "R: 1 : 0 : 1 3\n");
  EXPECT_EQ(m.num_observations(), 1);
  EXPECT_EQ(m.O[0].coeff(1, 0), 1.0);
  EXPECT_EQ(m.R(0, 0), 0.0);  // the later R: 0 matrix overrides R: 0 : 0 : 0 3
  EXPECT_EQ(m.R(1, 0), 1.0);  // R: 0 matrix row 1: T(1|1,0) = 1 -> 1
  EXPECT_EQ(m.R(0, 1), 1.5);  // T(1|0,1) = 0.5 times 3
  EXPECT_EQ(m.R(1, 1), 5.0);  // 0.5 * 4 + 0.5 * 6
}

TEST(CassandraForms, ZmdpTerminalLineIsAcceptedWithAWarning) {
  diag::Sink sink;
  auto m = ParseText(std::string(kHead) + "T: * identity\nO: * uniform\nR: * : * : * : * 0\nE: c\n", {}, &sink);
  ASSERT_TRUE(m.ok());
  ASSERT_EQ(sink.diagnostics().size(), 1u);
  EXPECT_EQ(diag::Render(sink.diagnostics()[0]),
            "m.POMDP:9:1: warning: ignored zmdp's 'E:' line (terminal states): pomdp-solve does not accept it "
            "[-Wzmdp-extension]\nE: c\n^\n");
}

TEST(CassandraForms, ToleranceAndRenormalize) {
  const std::string text = std::string(kHead) + "T: * identity\nT: x : a 0.999 0 0\nO: * uniform\nR: * : * : * : * 0\n";
  EXPECT_EQ(ErrorOf(text), "m.POMDP:7:1: error: T: action 'x' from state 'a' sums to 0.999\nT: x : a 0.999 0 0\n^\n");
  CassandraOptions loose;
  loose.tolerance = 1e-2;
  EXPECT_TRUE(ParseText(text, loose).ok());
  CassandraOptions renorm;
  renorm.renormalize = true;
  diag::Sink sink;
  auto m = ParseText(text, renorm, &sink);
  ASSERT_TRUE(m.ok());
  EXPECT_EQ(m->T[0].coeff(0, 0), 1.0);
  ASSERT_EQ(sink.diagnostics().size(), 1u);
  EXPECT_EQ(diag::Render(sink.diagnostics()[0]),
            "m.POMDP:7:1: warning: T: action 'x' from state 'a' sums to 0.999; renormalized [-Wrenormalized]\n"
            "T: x : a 0.999 0 0\n^\n");
}

TEST(CassandraForms, ValidationPointsAtTheEntryThatLastWroteTheRow) {
  EXPECT_EQ(ErrorOf(std::string(kHead) + "T: * identity\nO: * uniform\nO: y : b : p 0.2\n"),
            "m.POMDP:8:1: error: O: action 'y' in state 'b' sums to 0.7\nO: y : b : p 0.2\n^\n");
  // A row no entry wrote points at 'states:'.
  EXPECT_EQ(ErrorOf(std::string(kHead) + "T: x identity\nO: * uniform\n"),
            "m.POMDP:3:1: error: T: action 'y' from state 'a' sums to 0\nstates: a b c\n^\n");
}

TEST(CassandraForms, HugeWildcardIsAnErrorNotACrash) {
  std::string err = ErrorOf("discount: 0.9\nvalues: reward\nstates: 40000\nactions: 1\nobservations: 1\n"
                            "T: 0 uniform\n");
  EXPECT_NE(err.find("the model is too large"), std::string::npos) << err;
}

}  // namespace
}  // namespace ipomdpc::parse
