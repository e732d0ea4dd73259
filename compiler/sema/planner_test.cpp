// Planner (intentional) models of the human: the policy lowering writes into the interactive
// state is the softmax of Q from a value iteration written here, independently of the compiler's;
// rationality 0 is uniform and a large one the deterministic optimum; bad planners are located
// errors.
#include "sema/planner.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cmath>

#include "parse/ipomdp/parser.hpp"
#include "sema/lower.hpp"

namespace ipomdpc::sema {
namespace {

diag::Expected<ir::Model> LowerText(const std::string& text, std::vector<Define> defines = {}) {
  auto file = parse::ipomdp::Parse(std::make_shared<const diag::SourceFile>("m.ipomdp", text));
  if (!file) return file.take_error();
  LowerOptions opts;
  opts.defines = std::move(defines);
  diag::Sink sink;
  return Lower(*file, opts, sink);
}

std::string ErrorOf(const std::string& text) {
  auto m = LowerText(text);
  EXPECT_FALSE(m.ok());
  return m.ok() ? "" : diag::Render(m.error());
}

// A light the human can switch on (press) or leave (rest); the human likes resting while it is
// lit. The robot's `toggle` flips it, but the human assumes the robot waits.
const std::string kLight = R"(model light
discount 0.9
param rationality = 2.0
state lit : bool
agent robot { actions wait, toggle }
agent human {
  actions press, rest
  model careful plans {
    reward {
      when lit and human == rest -> 1
      otherwise -> 0
    }
    rationality rationality
    assume robot wait
    discount 0.8
  }
}
transition lit {
  when robot == toggle -> {true: if(lit, 0, 1), false: if(lit, 1, 0)}
  when robot == wait and human == press -> {true: 0.9, false: 0.1}
  otherwise -> {true: if(lit, 0.8, 0.1), false: if(lit, 0.2, 0.9)}
}
observe human, lit
reward r {
  when lit -> 1
}
start lit = false
start human = uniform
)";

// The human's MDP of kLight by hand: states lit in {false, true}, actions press (0), rest (1).
// Q(s, a) = R(s, a) + 0.8 * sum_s' T(s' | s, a) V(s'), V(s) = max_a Q(s, a).
std::array<std::array<double, 2>, 2> LightQ() {
  const auto p_lit = [](int s, int a) { return a == 0 ? 0.9 : (s ? 0.8 : 0.1); };
  const auto reward = [](int s, int a) { return s == 1 && a == 1 ? 1.0 : 0.0; };
  std::array<double, 2> V{0, 0};
  std::array<std::array<double, 2>, 2> Q{};
  for (int it = 0; it < 2000; ++it) {
    for (int s = 0; s < 2; ++s)
      for (int a = 0; a < 2; ++a)
        Q[s][a] = reward(s, a) + 0.8 * (p_lit(s, a) * V[1] + (1 - p_lit(s, a)) * V[0]);
    for (int s = 0; s < 2; ++s) V[s] = std::max(Q[s][0], Q[s][1]);
  }
  return Q;
}

// P(human' = a' | state x) from the IR: the mass of T[robot action](x, .) on states whose
// human action is a'. States are named "<human>/lit<0|1>".
double HumanNext(const ir::Model& m, int robot_action, int x, const std::string& a) {
  double p = 0;
  for (ir::SparseMatrix::InnerIterator it(m.T[robot_action], x); it; ++it)
    if (m.states[it.col()].rfind(a + "/", 0) == 0) p += it.value();
  return p;
}

int StateNamed(const ir::Model& m, const std::string& human, bool lit) {
  for (int s = 0; s < m.num_states(); ++s)
    if (m.states[s] == human + (lit ? "/lit1" : "/lit0")) return s;
  ADD_FAILURE() << "no state " << human << " lit=" << lit;
  return 0;
}

TEST(Planner, HumanPolicyIsTheSoftmaxOfAnIndependentValueIteration) {
  const auto Q = LightQ();
  for (double beta : {0.5, 2.0, 7.0}) {
    auto m = LowerText(kLight, {{"rationality", std::to_string(beta)}});
    ASSERT_TRUE(m.ok()) << diag::Render(m.error());
    for (int lit = 0; lit < 2; ++lit) {
      const double e0 = std::exp(beta * Q[lit][0]), e1 = std::exp(beta * Q[lit][1]);
      const double press = e0 / (e0 + e1);
      for (const char* now : {"press", "rest"})
        for (int r = 0; r < 2; ++r) {  // the policy does not depend on the robot's actual action
          const int x = StateNamed(*m, now, lit);
          EXPECT_NEAR(HumanNext(*m, r, x, "press"), press, 1e-9) << "beta " << beta << " lit " << lit << " " << now;
          EXPECT_NEAR(HumanNext(*m, r, x, "rest"), 1 - press, 1e-9);
        }
    }
  }
}

TEST(Planner, RationalityZeroIsUniformAndLargeIsTheOptimum) {
  const auto Q = LightQ();
  auto uniform = LowerText(kLight, {{"rationality", "0"}});
  ASSERT_TRUE(uniform.ok()) << diag::Render(uniform.error());
  auto sharp = LowerText(kLight, {{"rationality", "1000"}});
  ASSERT_TRUE(sharp.ok());
  for (int lit = 0; lit < 2; ++lit) {
    const int x = StateNamed(*uniform, "rest", lit);
    EXPECT_NEAR(HumanNext(*uniform, 0, x, "press"), 0.5, 1e-12);
    const double best_press = Q[lit][0] > Q[lit][1] ? 1.0 : 0.0;
    ASSERT_GT(std::fabs(Q[lit][0] - Q[lit][1]), 1e-3);  // no tie in this model
    EXPECT_NEAR(HumanNext(*sharp, 0, StateNamed(*sharp, "rest", lit), "press"), best_press, 1e-12);
  }
  EXPECT_EQ(Softmax({1.0, 3.0, 3.0}, INFINITY), (std::vector<double>{0.0, 0.5, 0.5}));
  EXPECT_EQ(Softmax({1.0, 3.0}, 0.0), (std::vector<double>{0.5, 0.5}));
}

TEST(Planner, TheAssumedRobotActionDrivesTheHumansPlan) {
  // Assuming the robot toggles: pressing is pointless (toggle decides the light), so the human's
  // two actions have the same Q, and its policy is uniform at any rationality.
  std::string text = kLight;
  text.replace(text.find("assume robot wait"), 17, "assume robot toggle");
  auto m = LowerText(text, {{"rationality", "5"}});
  ASSERT_TRUE(m.ok()) << diag::Render(m.error());
  // Lit now: the toggle turns it off, and rest is worth 1 now; press 0. Not lit: both 0 now.
  const double e = std::exp(5.0 * 1.0);
  EXPECT_NEAR(HumanNext(*m, 0, StateNamed(*m, "rest", true), "rest"), e / (e + 1), 1e-9);
  EXPECT_NEAR(HumanNext(*m, 0, StateNamed(*m, "rest", false), "rest"), 0.5, 1e-9);
}

TEST(Planner, BadPlannersAreLocatedErrors) {
  const auto with = [](const std::string& from, const std::string& to) {
    std::string t = kLight;
    t.replace(t.find(from), from.size(), to);
    return t;
  };
  EXPECT_EQ(ErrorOf(with("rationality rationality", "rationality -1")),
            "m.ipomdp:13:17: error: the rationality -1 must be finite and at least 0 (0: actions at random; larger: "
            "closer to the optimum)\n    rationality -1\n                ^\n");
  EXPECT_NE(ErrorOf(with("when lit and human == rest -> 1", "when lit and robot == wait -> 1"))
                .find("m.ipomdp:10:20: error: the reward of planner model 'careful' reads 'robot'"),
            std::string::npos);
  EXPECT_NE(ErrorOf(with("discount 0.8", "discount 0.8\n    observe lamp")).find("error: unknown state factor 'lamp'"),
            std::string::npos);
  EXPECT_NE(ErrorOf(with("discount 0.8", "discount 0.8\n    observe lit"))
                .find("error: a planner that sees only part of the state is not supported yet"),
            std::string::npos);
  EXPECT_NE(ErrorOf(with("discount 0.8", "discount 1")).find("a planner's discount must be in [0, 1)"),
            std::string::npos);
  EXPECT_NE(ErrorOf(with("assume robot wait", "assume human press")).find("'assume' names the planning agent"),
            std::string::npos);
  EXPECT_NE(ErrorOf(with("assume robot wait", "assume robot {wait: 0.5, toggle: 0.4}")).find("sum to 0.9, not 1"),
            std::string::npos);
  EXPECT_NE(ErrorOf(with("assume robot wait\n", "")).find("has no 'assume robot ...'"), std::string::npos);
  EXPECT_NE(ErrorOf(with("rationality rationality\n", "")).find("has no 'rationality'"), std::string::npos);
  EXPECT_NE(ErrorOf(with("    discount 0.8\n", "    discount 0.8\n    discount 0.7\n")).find("duplicate 'discount'"),
            std::string::npos);
}

}  // namespace
}  // namespace ipomdpc::sema
