#include "sema/lower.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <map>

#include "parse/ipomdp/parser.hpp"

namespace ipomdpc::sema {
namespace {

const std::string kModels = std::string(IPOMDPC_SOURCE_DIR) + "/models/";

diag::Expected<ir::Model> LowerText(const std::string& text, diag::Sink& sink,
                                    std::vector<Define> defines = {}) {
  auto file = parse::ipomdp::Parse(std::make_shared<const diag::SourceFile>("m.ipomdp", text));
  if (!file) return file.take_error();
  LowerOptions opts;
  opts.defines = std::move(defines);
  return Lower(*file, opts, sink);
}

// The whole rendered error of a model that must not lower.
std::string ErrorOf(const std::string& text, std::vector<Define> defines = {}) {
  diag::Sink sink;
  auto m = LowerText(text, sink, std::move(defines));
  EXPECT_FALSE(m.ok());
  return m.ok() ? "" : diag::Render(m.error());
}

std::string Warnings(const diag::Sink& sink) {
  std::string out;
  for (const auto& d : sink.diagnostics()) out += diag::Render(d);
  return out;
}

ir::Model Load(const std::string& name, std::vector<Define> defines = {}) {
  diag::Sink sink;
  LowerOptions opts;
  opts.defines = std::move(defines);
  auto m = LoadIpomdpFile(kModels + name, opts, sink);
  EXPECT_TRUE(m.ok()) << (m.ok() ? "" : diag::Render(m.error()));
  EXPECT_EQ(Warnings(sink), "") << name;
  if (!m.ok()) return {};
  diag::Sink vsink;
  EXPECT_TRUE(ir::Validate(*m, ir::ValidateOptions{}, vsink)) << Warnings(vsink);
  return std::move(m).value();
}

int Index(const std::vector<std::string>& names, const std::string& n) {
  auto it = std::find(names.begin(), names.end(), n);
  EXPECT_NE(it, names.end()) << n;
  return static_cast<int>(it - names.begin());
}

double T(const ir::Model& m, const std::string& a, const std::string& s, const std::string& s2) {
  return m.T[Index(m.actions, a)].coeff(Index(m.states, s), Index(m.states, s2));
}
double O(const ir::Model& m, const std::string& a, const std::string& s2, const std::string& z) {
  return m.O[Index(m.actions, a)].coeff(Index(m.states, s2), Index(m.observations, z));
}

// A small but complete model that the error tests below break one line at a time.
const char* kBase =
    "model small\n"
    "discount 0.9\n"
    "param p = 0.6 in [0, 1]\n"
    "state level : 0..2 label \"l\"\n"
    "agent robot { actions go, stop }\n"
    "agent human { actions up, down\n"
    "  model m { when human == up -> {up: p, down: 1 - p} otherwise -> {down: p, up: 1 - p} } }\n"
    "transition level {\n"
    "  when robot == go -> {clamp(level + 1): p, level: 1 - p}\n"
    "  when robot == stop -> level\n"
    "}\n"
    "observe human, level\n"
    "reward top { when level == 2 -> 1 }\n"
    "start human = uniform\n"
    "start level = 0\n";

std::string Replace(std::string text, const std::string& from, const std::string& to) {
  size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

// ---- The shipped models -----------------------------------------------------------------------

TEST(Models, VictimSearchIsSection31) {
  ir::Model m = Load("victim_search.ipomdp");
  ASSERT_EQ(m.num_states(), 40);  // IS = S x A_H = (10 levels x 2) x 2
  ASSERT_EQ(m.num_actions(), 2);
  ASSERT_EQ(m.num_observations(), 40);
  EXPECT_EQ(m.actions, (std::vector<std::string>{"follow", "seize"}));
  EXPECT_EQ(m.states[0], "exploit/level0/victim0");
  EXPECT_EQ(m.states[7], "exploit/level3/victim1");
  EXPECT_EQ(m.states[39], "explore/level9/victim1");
  EXPECT_EQ(m.observations, m.states);  // z = {s, a_H}
  EXPECT_DOUBLE_EQ(m.discount, 0.95);
  // The numbers of the file, by hand: persist 0.8, exploit_gain 0.6, find_exploit 0.4 scaled by
  // (10 - S_e) / 10, explore_loss 0.5, find_explore 0.1, frontier_loss 0.5, find_frontier 0.08.
  EXPECT_NEAR(T(m, "follow", "exploit/level3/victim0", "exploit/level4/victim1"), 0.8 * 0.6 * 0.28, 1e-12);
  EXPECT_NEAR(T(m, "follow", "exploit/level3/victim1", "explore/level3/victim0"), 0.2 * 0.4 * 0.72, 1e-12);
  EXPECT_NEAR(T(m, "follow", "explore/level3/victim0", "explore/level2/victim1"), 0.8 * 0.5 * 0.1, 1e-12);
  EXPECT_NEAR(T(m, "seize", "exploit/level9/victim0", "exploit/level8/victim0"), 0.8 * 0.5 * 0.92, 1e-12);
  // Saturation: exploiting at the top level stays there.
  EXPECT_NEAR(T(m, "follow", "exploit/level9/victim0", "exploit/level9/victim1"), 0.8 * 1.0 * 0.04, 1e-12);
  // S_e changes by at most one level per step, under every action.
  for (int a = 0; a < m.num_actions(); ++a)
    for (int s = 0; s < m.num_states(); ++s)
      for (ir::SparseMatrix::InnerIterator it(m.T[a], s); it; ++it) {
        int from = (s / 2) % 10, to = (static_cast<int>(it.col()) / 2) % 10;
        EXPECT_LE(std::abs(from - to), 1) << m.states[s] << " -> " << m.states[it.col()];
      }
  // Exploitation finds more than exploration in a fresh area, and less in an exhausted one.
  auto find = [&](const std::string& s) {
    double p = 0;
    for (const char* mode : {"exploit", "explore"})
      for (int l = 0; l < 10; ++l)
        p += T(m, "follow", s, std::string(mode) + "/level" + std::to_string(l) + "/victim1");
    return p;
  };
  EXPECT_GT(find("exploit/level0/victim0"), find("explore/level0/victim0"));
  EXPECT_LT(find("exploit/level9/victim0"), find("explore/level9/victim0"));
  // R(S_v = 1) = 10, whatever the robot does.
  for (int s = 0; s < 40; ++s)
    for (int a = 0; a < 2; ++a) EXPECT_EQ(m.R(s, a), s % 2 == 1 ? 10.0 : 0.0);
  EXPECT_EQ(O(m, "seize", "explore/level5/victim1", "explore/level5/victim1"), 1.0);
  EXPECT_EQ(m.start(Index(m.states, "exploit/level0/victim0")), 0.5);
  EXPECT_EQ(m.start(Index(m.states, "explore/level0/victim0")), 0.5);
  ASSERT_TRUE(m.structure);
  ASSERT_EQ(m.structure->state_factors.size(), 3u);
  EXPECT_EQ(m.structure->state_factors[0].name, "human");
  EXPECT_EQ(m.structure->state_factors[1].values[3], "level3");
}

// The robot sees the whole interactive state (z = {s, a_H}), so the optimal policy is that of
// the underlying MDP. Value iteration here, independent of the solvers: the paper's point is
// that the robot should seize when the operator keeps exploiting an exhausted area, and follow
// an operator who exploits a fresh one.
TEST(Models, VictimSearchOptimalPolicySeizesInAnExhaustedArea) {
  ir::Model m = Load("victim_search.ipomdp");
  const int S = m.num_states(), A = m.num_actions();
  Eigen::VectorXd v = Eigen::VectorXd::Zero(S);
  Eigen::MatrixXd q(S, A);
  for (int it = 0; it < 2000; ++it) {
    for (int a = 0; a < A; ++a) q.col(a) = m.R.col(a) + m.discount * (m.T[a] * v);
    Eigen::VectorXd next = q.rowwise().maxCoeff();
    double diff = (next - v).cwiseAbs().maxCoeff();
    v = next;
    if (diff < 1e-12) break;
  }
  auto best = [&](const std::string& s) {
    int i = Index(m.states, s);
    return q(i, 1) > q(i, 0) + 1e-9 ? "seize" : "follow";
  };
  EXPECT_STREQ(best("exploit/level0/victim0"), "follow");
  EXPECT_STREQ(best("exploit/level1/victim0"), "follow");
  EXPECT_STREQ(best("exploit/level9/victim0"), "seize");
  EXPECT_STREQ(best("exploit/level9/victim1"), "seize");
  // Seizing never pays while the operator explores (the robot finds fewer victims).
  for (int l = 0; l < 10; ++l) EXPECT_STREQ(best("explore/level" + std::to_string(l) + "/victim0"), "follow");
  // The switch happens once along S_e: follow below some level, seize above it.
  bool seized = false;
  for (int l = 0; l < 10; ++l) {
    bool s = std::string(best("exploit/level" + std::to_string(l) + "/victim0")) == "seize";
    EXPECT_TRUE(!seized || s) << "level " << l;
    seized = seized || s;
  }
}

TEST(Models, Variants) {
  ir::Model noisy = Load("victim_search_noisy.ipomdp");
  EXPECT_EQ(noisy.num_states(), 40);
  EXPECT_EQ(noisy.num_observations(), 40);
  EXPECT_NEAR(O(noisy, "follow", "exploit/level2/victim0", "exploit/level2/victim0"), 0.9, 1e-12);
  EXPECT_NEAR(O(noisy, "follow", "exploit/level2/victim0", "explore/level2/victim0"), 0.1, 1e-12);

  ir::Model cost = Load("victim_search_cost.ipomdp");
  ir::Model plain = Load("victim_search.ipomdp");
  for (int s = 0; s < 40; ++s) {
    EXPECT_DOUBLE_EQ(cost.R(s, 0), plain.R(s, 0));
    EXPECT_DOUBLE_EQ(cost.R(s, 1), plain.R(s, 1) - 0.5);
  }

  ir::Model ops = Load("victim_search_operators.ipomdp");
  EXPECT_EQ(ops.num_states(), 120);  // x 3 operator types
  EXPECT_EQ(ops.num_observations(), 40);
  EXPECT_EQ(ops.states[0], "novice/exploit/level0/victim0");
  // The type never changes, and is never observed directly.
  EXPECT_EQ(T(ops, "follow", "expert/exploit/level7/victim0", "novice/exploit/level7/victim0"), 0.0);
  // The expert switches to exploring from level 4 on with probability expert_skill = 0.9. S_e
  // falls with frontier_loss = 0.5 of the 1 - jump = 0.99 that is not a jump, plus the jump's
  // floor 0.01 / 10 on every level.
  const double floor = 0.01 / 10;
  EXPECT_NEAR(T(ops, "seize", "expert/exploit/level4/victim0", "expert/explore/level3/victim0"),
              0.9 * (0.99 * 0.5 + floor) * 0.92, 1e-12);
  EXPECT_NEAR(T(ops, "seize", "expert/exploit/level3/victim0", "expert/exploit/level2/victim0"),
              0.9 * (0.99 * 0.5 + floor) * 0.92, 1e-12);
  // The intermediate is half novice (0.5) and half expert (0.1 at level 6).
  EXPECT_NEAR(T(ops, "seize", "intermediate/exploit/level6/victim0", "intermediate/exploit/level5/victim0"),
              (0.5 * 0.5 + 0.5 * 0.1) * (0.99 * 0.5 + floor) * 0.92, 1e-12);
  // S_e also moves against the mode (exploit_loss = 0.05; find 0.4 x 5/10 at level 5) and jumps.
  EXPECT_NEAR(T(ops, "follow", "novice/exploit/level5/victim0", "novice/exploit/level4/victim0"),
              0.5 * (0.99 * 0.05 + floor) * (1 - 0.2), 1e-12);
  EXPECT_NEAR(T(ops, "follow", "expert/explore/level0/victim0", "expert/explore/level9/victim0"),
              0.1 * floor * 0.9, 1e-12);
  // The start: type 1/3, action 1/2, S_e uniform over 10 levels.
  EXPECT_NEAR(ops.start(Index(ops.states, "expert/explore/level0/victim0")), 1.0 / 60, 1e-12);
}

TEST(Models, SafetyAndCombined) {
  ir::Model safety = Load("safety_initiative.ipomdp");
  EXPECT_EQ(safety.num_states(), 64);
  EXPECT_EQ(safety.num_actions(), 2);
  EXPECT_EQ(safety.num_observations(), 64);
  // A slip of the joystick reads a neighbouring direction, never the opposite one.
  EXPECT_EQ(O(safety, "follow", "forward/ahead/dist2", "backward/ahead/dist2"), 0.0);
  EXPECT_NEAR(O(safety, "follow", "forward/ahead/dist2", "left/ahead/dist2"), 0.1, 1e-12);
  EXPECT_EQ(safety.R(Index(safety.states, "left/behind/dist0"), 0), -20.0);
  EXPECT_EQ(safety.R(Index(safety.states, "left/behind/dist1"), 0), 1.0);
  EXPECT_EQ(safety.R(Index(safety.states, "left/behind/dist1"), 1), -0.5);

  ir::Model both = Load("search_and_safety.ipomdp");
  EXPECT_EQ(both.num_states(), 1920);
  EXPECT_EQ(both.num_actions(), 3);
  EXPECT_EQ(both.num_observations(), 1920);
}

TEST(Models, Tiger) {
  ir::Model m = Load("tiger.ipomdp");
  EXPECT_EQ(m.states, (std::vector<std::string>{"tiger-left", "tiger-right"}));
  EXPECT_EQ(m.actions, (std::vector<std::string>{"listen", "open-left", "open-right"}));
  EXPECT_EQ(m.observations, (std::vector<std::string>{"tiger-left", "tiger-right"}));
  EXPECT_EQ(O(m, "listen", "tiger-left", "tiger-left"), 0.85);
  EXPECT_EQ(O(m, "listen", "tiger-left", "tiger-right"), 0.15);
  EXPECT_EQ(T(m, "open-left", "tiger-left", "tiger-right"), 0.5);
  EXPECT_EQ(m.R(0, 0), -1.0);
  EXPECT_EQ(m.R(0, 1), -100.0);
  EXPECT_EQ(m.R(1, 1), 10.0);
}

// ---- -D overrides ---------------------------------------------------------------------------------

TEST(Defines, OverrideParameters) {
  ir::Model m = Load("victim_search.ipomdp", {{"persist", "0.5"}, {"victim_reward", "3"}});
  EXPECT_NEAR(T(m, "follow", "exploit/level3/victim0", "explore/level4/victim1"), 0.5 * 0.6 * 0.28, 1e-12);
  EXPECT_EQ(m.R(1, 0), 3.0);
  // Domains follow parameters too: 5 levels of S_e.
  ir::Model small = Load("victim_search.ipomdp", {{"levels", "5"}});
  EXPECT_EQ(small.num_states(), 20);
  // The last -D wins.
  ir::Model last = Load("victim_search.ipomdp", {{"levels", "5"}, {"levels", "4"}});
  EXPECT_EQ(last.num_states(), 16);
}

TEST(Defines, Errors) {
  EXPECT_EQ(ErrorOf(kBase, {{"q", "1"}}),
            "ipomdpc: error: -D q=1: the model has no parameter 'q'; did you mean 'p'?\n");
  EXPECT_EQ(ErrorOf(kBase, {{"p", "abc"}}), "ipomdpc: error: -D p=abc: 'abc' is not a number\n");
  EXPECT_EQ(ErrorOf(kBase, {{"p", "1.5"}}),
            "m.ipomdp:3:7: error: parameter 'p' = 1.5 (set by -D) is outside its range [0, 1]\n"
            "param p = 0.6 in [0, 1]\n"
            "      ^\n");
  EXPECT_EQ(ErrorOf(Replace(kBase, "param p = 0.6", "param n = 2\nparam p = 0.6") + "start x = n\n",
                    {{"n", "2.5"}}),
            "ipomdpc: error: -D n=2.5: parameter 'n' is an integer\n");
  auto d = ParseDefine("x=1=2");
  ASSERT_TRUE(d.ok());
  EXPECT_EQ(d->name, "x");
  EXPECT_EQ(d->value, "1=2");
  EXPECT_FALSE(ParseDefine("=1").ok());
}

// ---- One test per check, with the whole message ------------------------------------------------

TEST(Checks, BaseModelIsClean) {
  diag::Sink sink;
  auto m = LowerText(kBase, sink);
  ASSERT_TRUE(m.ok()) << diag::Render(m.error());
  EXPECT_EQ(Warnings(sink), "");
  EXPECT_EQ(m->num_states(), 6);
  EXPECT_EQ(m->states[5], "down/l2");
}

TEST(Checks, UnknownNames) {
  EXPECT_EQ(ErrorOf(Replace(kBase, "when level == 2", "when levl == 2")),
            "m.ipomdp:13:19: error: unknown name 'levl'; did you mean 'level'?\n"
            "reward top { when levl == 2 -> 1 }\n"
            "                  ^\n");
  EXPECT_EQ(ErrorOf(Replace(kBase, "transition level {", "transition lvel {")),
            "m.ipomdp:8:12: error: unknown state factor 'lvel'; did you mean 'level'?\n"
            "transition lvel {\n"
            "           ^\n");
  EXPECT_EQ(ErrorOf(Replace(kBase, "clamp(level + 1)", "clamb(level + 1)")),
            "m.ipomdp:9:24: error: unknown function 'clamb'; did you mean 'clamp'?\n"
            "  when robot == go -> {clamb(level + 1): p, level: 1 - p}\n"
            "                       ^\n");
}

TEST(Checks, TypeErrors) {
  EXPECT_EQ(ErrorOf(Replace(kBase, "when robot == stop", "when robot == up")),
            "m.ipomdp:10:14: error: cannot compare 'robot' (action of robot) with 'up' (action of human)\n"
            "  when robot == up -> level\n"
            "             ^\n");
  EXPECT_EQ(ErrorOf(Replace(kBase, "when level == 2 -> 1", "when level -> 1")),
            "m.ipomdp:13:19: error: a condition must be a bool, not int\n"
            "reward top { when level -> 1 }\n"
            "                  ^\n");
  EXPECT_EQ(ErrorOf(Replace(kBase, "when robot == stop -> level", "when robot == stop -> up")),
            "m.ipomdp:10:25: error: 'level' takes an integer, not action of human ('up')\n"
            "  when robot == stop -> up\n"
            "                        ^\n");
  EXPECT_EQ(ErrorOf(std::string(kBase) + "transition level = level\n"),
            "m.ipomdp:16:1: error: a second transition for 'level'\n"
            "transition level = level\n"
            "^\n"
            "m.ipomdp:8:1: note: the first one is here\n"
            "transition level {\n"
            "^\n");
  EXPECT_EQ(ErrorOf(Replace(kBase, "when robot == stop -> level", "when robot == stop -> level'")),
            "m.ipomdp:10:25: error: 'level'' (the value after the transition) can only be used in a reward "
            "or cost\n"
            "  when robot == stop -> level'\n"
            "                        ^\n");
  EXPECT_EQ(ErrorOf(Replace(kBase, "start level = 0", "start level = level")),
            "m.ipomdp:15:15: error: 'level' changes with the state; a constant cannot depend on it\n"
            "start level = level\n"
            "              ^\n");
}

TEST(Checks, ValueOutsideDomainNamesRuleAndState) {
  EXPECT_EQ(
      ErrorOf(Replace(kBase, "clamp(level + 1)", "level + 1")),
      "m.ipomdp:9:24: error: the value 3 is outside the domain 0..2 of 'level' in the transition of 'level', "
      "case 'robot == go', e.g. in state 'up/l2' with action 'go'; write clamp(...) to saturate\n"
      "  when robot == go -> {level + 1: p, level: 1 - p}\n"
      "                       ^\n");
}

// A start value is a constant, not an outcome to saturate: its error names the domain and does not
// suggest clamp(...), which would hide the typo.
TEST(Checks, StartValueOutsideDomainNamesTheDomainOnly) {
  EXPECT_EQ(ErrorOf(Replace(kBase, "start level = 0", "start level = 7")),
            "m.ipomdp:15:15: error: the value 7 is outside the domain 0..2 of 'level' in the start distribution "
            "of 'level'\n"
            "start level = 7\n"
            "              ^\n");
}

TEST(Checks, DistributionMustSumToOne) {
  EXPECT_EQ(ErrorOf(Replace(kBase, "{up: p, down: 1 - p}", "{up: p, down: 0.3}")),
            "m.ipomdp:7:33: error: the probabilities sum to 0.9, not 1, in model 'm' of 'human', case "
            "'human == up', e.g. in state 'up/l0' with action 'go'\n"
            "  model m { when human == up -> {up: p, down: 0.3} otherwise -> {down: p, up: 1 - p} } }\n"
            "                                ^\n");
  EXPECT_EQ(
      ErrorOf(Replace(kBase, "start level = 0", "start level = {0: 0.5, 1: 0.6}")),
      "m.ipomdp:15:15: error: the probabilities sum to 1.1, not 1, in the start distribution of 'level'\n"
      "start level = {0: 0.5, 1: 0.6}\n"
      "              ^\n");
  EXPECT_EQ(ErrorOf(Replace(kBase, "level: 1 - p}", "level: -0.1}")),
            "m.ipomdp:9:52: error: the probability -0.1 is not in [0, 1] in the transition of 'level', case "
            "'robot == go', e.g. in state 'up/l0' with action 'go'\n"
            "  when robot == go -> {clamp(level + 1): p, level: -0.1}\n"
            "                                                   ^\n");
}

TEST(Checks, ObservationErrorsNameTheStateEntered) {
  EXPECT_EQ(
      ErrorOf(Replace(kBase, "observe human, level",
                      "observe seen of level { when level == 2 -> {2: 0.5, 1: 0.4} otherwise -> level }")),
      "m.ipomdp:12:44: error: the probabilities sum to 0.9, not 1, in observation 'seen', case 'level == 2', "
      "e.g. on entering state 'up/l2' after action 'go'\n"
      "observe seen of level { when level == 2 -> {2: 0.5, 1: 0.4} otherwise -> level }\n"
      "                                           ^\n");
  EXPECT_EQ(ErrorOf(Replace(kBase, "observe human, level", "observe human, levels")),
            "m.ipomdp:12:16: error: unknown state factor or agent 'levels'; did you mean 'level'?\n"
            "observe human, levels\n"
            "               ^\n");
}

TEST(Checks, OverlappingAndMissingCases) {
  EXPECT_EQ(
      ErrorOf(Replace(kBase, "when robot == stop -> level", "when level >= 1 -> level")),
      "m.ipomdp:10:3: error: this case overlaps an earlier one: both 'robot == go' and 'level >= 1' apply "
      "in the transition of 'level', e.g. in state 'up/l1' with action 'go'\n"
      "  when level >= 1 -> level\n"
      "  ^\n"
      "m.ipomdp:9:3: note: the earlier case is here\n"
      "  when robot == go -> {clamp(level + 1): p, level: 1 - p}\n"
      "  ^\n");
  EXPECT_EQ(
      ErrorOf(Replace(kBase, "when robot == stop -> level", "when robot == stop and level < 2 -> level")),
      "m.ipomdp:8:18: error: no case applies in the transition of 'level', e.g. in state 'up/l2' with action "
      "'stop'; add a case or 'otherwise'\n"
      "transition level {\n"
      "                 ^\n");
  EXPECT_EQ(
      ErrorOf(
          Replace(kBase, "otherwise -> {down: p, up: 1 - p}", "otherwise -> up when human == down -> down")),
      "m.ipomdp:7:70: error: a case after 'otherwise' can never apply\n"
      "  model m { when human == up -> {up: p, down: 1 - p} otherwise -> up when human == down -> down } }\n"
      "                                                                     ^\n"
      "m.ipomdp:7:54: note: 'otherwise' is here\n"
      "  model m { when human == up -> {up: p, down: 1 - p} otherwise -> up when human == down -> down } }\n"
      "                                                     ^\n");
}

TEST(Checks, ParametersAndDeclarations) {
  EXPECT_EQ(ErrorOf(Replace(kBase, "param p = 0.6", "param p = 1.6")),
            "m.ipomdp:3:11: error: parameter 'p' = 1.6 is outside its range [0, 1]\n"
            "param p = 1.6 in [0, 1]\n"
            "          ^\n");
  EXPECT_EQ(ErrorOf(Replace(kBase, "discount 0.9", "discount 1.5")),
            "m.ipomdp:2:10: error: discount 1.5 is outside (0, 1]\n"
            "discount 1.5\n"
            "         ^\n");
  EXPECT_EQ(ErrorOf(Replace(kBase, "state level", "state p")),
            "m.ipomdp:4:7: error: 'p' is already declared\n"
            "state p : 0..2 label \"l\"\n"
            "      ^\n"
            "m.ipomdp:3:7: note: previous declaration is here\n"
            "param p = 0.6 in [0, 1]\n"
            "      ^\n");
  EXPECT_EQ(ErrorOf(Replace(kBase, "start level = 0\n", "")),
            "m.ipomdp:4:1: error: no start distribution for 'level'; add e.g. 'start level = uniform'\n"
            "state level : 0..2 label \"l\"\n"
            "^\n");
  EXPECT_EQ(ErrorOf(Replace(kBase, "state level : 0..2", "state level : 2..0")),
            "m.ipomdp:4:15: error: the range 2..0 of 'level' is empty\n"
            "state level : 2..0 label \"l\"\n"
            "              ^\n");
  EXPECT_EQ(ErrorOf(Replace(kBase, "agent robot { actions go, stop }",
                            "agent robot { actions go, stop }\nagent r2 { actions x }")),
            "m.ipomdp:6:7: error: agent 'r2' has no models, but 'robot' is already the planning agent; give "
            "the other "
            "agent at least one model (its policy)\n"
            "agent r2 { actions x }\n"
            "      ^\n"
            "m.ipomdp:5:7: note: the planning agent is declared here\n"
            "agent robot { actions go, stop }\n"
            "      ^\n");
  EXPECT_EQ(ErrorOf(Replace(kBase, "state level : 0..2 label \"l\"",
                            "state level : 0..2 label \"l\"\nstate t : {a, up}") +
                    "start t = uniform\nreward amb { when up == up -> 1 }\n"),
            "m.ipomdp:18:19: error: 'up' is ambiguous: a value of 't' and a action of human; compare it with "
            "a factor "
            "to say which\n"
            "reward amb { when up == up -> 1 }\n"
            "                  ^\n");
}

TEST(Checks, Warnings) {
  // An unused parameter, states that cannot be reached, observations that never occur.
  std::string text = Replace(kBase, "param p = 0.6 in [0, 1]", "param p = 0.6 in [0, 1]\nparam unused = 3");
  text = Replace(text, "when robot == go -> {clamp(level + 1): p, level: 1 - p}",
                 "when robot == go -> clamp(level - 1)");
  diag::Sink sink;
  auto m = LowerText(text, sink);
  ASSERT_TRUE(m.ok()) << diag::Render(m.error());
  EXPECT_EQ(
      Warnings(sink),
      "m.ipomdp:4:7: warning: parameter 'unused' is never used [-Wunused-parameter]\n"
      "param unused = 3\n"
      "      ^\n"
      "m.ipomdp:1:7: warning: 4 of 6 interactive states cannot be reached from the start distribution, e.g. "
      "'up/l1' [-Wunreachable-state]\n"
      "model small\n"
      "      ^\n"
      "m.ipomdp:13:9: warning: 4 of 6 observations can never occur, e.g. 'up/l1' [-Wnever-observed]\n"
      "observe human, level\n"
      "        ^\n");
  // -Werror=unused-parameter
  diag::Sink strict;
  strict.PromoteWarning("unused-parameter");
  auto m2 = LowerText(text, strict);
  EXPECT_TRUE(strict.has_errors());
}

TEST(Checks, SaturatingArithmeticAndDeterminism) {
  diag::Sink s1, s2;
  auto a = LowerText(kBase, s1);
  auto b = LowerText(kBase, s2);
  ASSERT_TRUE(a.ok() && b.ok());
  EXPECT_EQ(ir::ModelHash(*a), ir::ModelHash(*b));
  // clamp(level + 1) at the top level: all of p stays at level 2.
  EXPECT_NEAR(a->T[0].coeff(2, 2), 0.6, 1e-12);  // up/l2 -(go)-> up/l2: P(up|up) = p, and level stays
  EXPECT_NEAR(a->T[0].coeff(2, 2) + a->T[0].coeff(2, 5), 1.0, 1e-12);
}

TEST(Semantics, TransitionRewardsHorizonAndFunctions) {
  // A reward on the state after the transition is its expectation over T: going up from l1
  // reaches l2 with probability p = 0.6, so R(l1, go) = 0.6 * 5 (+ the step cost).
  std::string text = Replace(kBase, "reward top { when level == 2 -> 1 }",
                             "reward arrive { when level' == 2 and level < 2 -> 5 }\n"
                             "cost step = if(robot == go, max(1, min(3, 2)), abs(-0.5))\n"
                             "horizon 2 + 3");
  diag::Sink sink;
  auto m = LowerText(text, sink);
  ASSERT_TRUE(m.ok()) << diag::Render(m.error());
  EXPECT_EQ(Warnings(sink), "");
  EXPECT_EQ(m->horizon, 5);
  int l1 = Index(m->states, "up/l1"), l2 = Index(m->states, "up/l2");
  EXPECT_NEAR(m->R(l1, 0), 0.6 * 5 - 2, 1e-12);
  EXPECT_NEAR(m->R(l1, 1), -0.5, 1e-12);  // stop: the level stays at 1
  EXPECT_NEAR(m->R(l2, 0), -2, 1e-12);    // already there: no arrival
}

TEST(Semantics, LatentModelsAndNoisyObservations) {
  std::string text = Replace(
      kBase, "  model m { when human == up -> {up: p, down: 1 - p} otherwise -> {down: p, up: 1 - p} } }",
      "  model stubborn prior 0.25 = human\n  model random prior 0.75 = uniform }");
  text = Replace(text, "observe human, level",
                 "observe seen of human { when level == 0 -> uniform otherwise -> human }\nobserve level");
  diag::Sink sink;
  auto m = LowerText(text, sink);
  ASSERT_TRUE(m.ok()) << diag::Render(m.error());
  EXPECT_EQ(m->num_states(), 12);
  EXPECT_EQ(m->states[0], "stubborn/up/l0");
  EXPECT_EQ(m->observations,
            (std::vector<std::string>{"up/l0", "up/l1", "up/l2", "down/l0", "down/l1", "down/l2"}));
  EXPECT_NEAR(m->start(Index(m->states, "random/down/l0")), 0.75 * 0.5, 1e-12);
  EXPECT_EQ(T(*m, "stop", "stubborn/up/l1", "stubborn/up/l1"), 1.0);
  EXPECT_EQ(T(*m, "stop", "random/up/l1", "random/down/l1"), 0.5);
  EXPECT_EQ(O(*m, "go", "stubborn/down/l0", "up/l0"), 0.5);
  EXPECT_EQ(O(*m, "go", "stubborn/down/l1", "down/l1"), 1.0);
  ASSERT_TRUE(m->structure);
  EXPECT_EQ(m->structure->state_factors[0].name, "human_model");
  EXPECT_EQ(m->structure->observation_factors[0].name, "seen");
}

TEST(Semantics, ConstantFactorsLeaveNamesAndStructure) {
  // A factor whose size parameter collapses it to one value is a constant: the same IR (names
  // and matrices) as the model without it, and no entry in the structure.
  std::string text = Replace(kBase, "state level : 0..2 label \"l\"",
                             "param kinds = 1 in [1, 3]\nstate kind : 0..kinds - 1 label \"k\"\n"
                             "state level : 0..2 label \"l\"");
  text = Replace(text, "observe human, level", "observe human, kind, level");
  text = Replace(text, "start level = 0", "start level = 0\nstart kind = uniform");
  diag::Sink s0, s1, s2;
  auto base = LowerText(kBase, s0);
  auto one = LowerText(text, s1);
  ASSERT_TRUE(base.ok() && one.ok()) << (one.ok() ? "" : diag::Render(one.error()));
  EXPECT_EQ(ir::ModelHash(*one), ir::ModelHash(*base));
  ASSERT_TRUE(one->structure);
  EXPECT_EQ(one->structure->state_factors.size(), base->structure->state_factors.size());
  EXPECT_EQ(one->structure->observation_factors.size(), base->structure->observation_factors.size());
  auto two = LowerText(text, s2, {{"kinds", "2"}});
  ASSERT_TRUE(two.ok()) << diag::Render(two.error());
  EXPECT_EQ(two->num_states(), 12);
  EXPECT_EQ(two->states[0], "up/k0/l0");
  EXPECT_EQ(two->observations[1], "up/k0/l1");
  EXPECT_EQ(two->structure->state_factors[1].name, "kind");
  // A model whose every factor is constant keeps its names.
  diag::Sink s3;
  auto lone = LowerText("model one\ndiscount 0.9\nstate x : 0..0\nagent robot { actions go }\nstart x = 0\n", s3);
  ASSERT_TRUE(lone.ok()) << diag::Render(lone.error());
  EXPECT_EQ(lone->states, std::vector<std::string>{"x0"});
}

// The IR is validated as the Cassandra front end validates it, and a row that fails points into
// the source: the transition's definition. 0.7 + 0.2 + 0.1 is 1 - 2^-53 in doubles, which lowering
// accepts (1e-9) but a validation tolerance below that does not.
TEST(Validation, FailingRowsPointAtTheirDeclaration) {
  const std::string text =
      "model m\ndiscount 0.9\nstate x : {a, b, c}\nagent robot { actions go }\n"
      "transition x {\n  otherwise -> {a: 0.7, b: 0.2, c: 0.1}\n}\nstart x = a\n";
  auto file = parse::ipomdp::Parse(std::make_shared<const diag::SourceFile>("m.ipomdp", text));
  ASSERT_TRUE(file.ok());
  LowerOptions opts;
  diag::Sink sink;
  ASSERT_TRUE(Lower(*file, opts, sink).ok());
  opts.validate.tolerance = 1e-17;
  auto m = Lower(*file, opts, sink);
  ASSERT_FALSE(m.ok());
  EXPECT_EQ(diag::Render(m.error()),
            "m.ipomdp:5:14: error: T: action 'go' from state 'a' sums to 1\n"
            "transition x {\n"
            "             ^\n");
}

}  // namespace
}  // namespace ipomdpc::sema
