// Planner (intentional) models of the human: the policy lowering writes into the interactive
// state is the softmax of Q from a value iteration written here, independently of the compiler's;
// rationality 0 is uniform and a large one the deterministic optimum; bad planners are located
// errors.
#include "sema/planner.hpp"

#include <gtest/gtest.h>

#include <algorithm>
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

TEST(Planner, APlannerThatObservesEveryFactorIsTheFullyObservedOne) {
  std::string text = kLight;
  text.replace(text.find("discount 0.8"), 12, "discount 0.8\n    observe lit");
  auto seeing = LowerText(text), plain = LowerText(kLight);
  ASSERT_TRUE(seeing.ok()) << diag::Render(seeing.error());
  ASSERT_TRUE(plain.ok());
  EXPECT_EQ(ir::ModelHash(*seeing), ir::ModelHash(*plain));
}

// A door the human cannot see: it opens (false -> true) with probability 0.3 a step and stays
// open with 0.9, whatever anyone does. The human sees a bell that rings (true) with probability
// 0.8 when the door is open and 0.2 when it is shut, drawn from the door's value before the
// step. Opening pays 1 on an open door and -1 on a shut one; with discount 0 the human's
// Q(b, open) = 2 P_b(door) - 1 and Q(b, hold) = 0, whatever the solver's vectors.
const std::string kDoor = R"(model door
discount 0.9
param rationality = 3.0
state door : bool
state bell : bool
agent robot { actions wait, act }
agent human {
  actions open, hold
  model guesser plans {
    observe bell
    reward {
      when human == open and door -> 1
      when human == open and not door -> -1
      otherwise -> 0
    }
    rationality rationality
    assume robot wait
    discount 0
  }
}
transition door {
  when door -> {true: 0.9, false: 0.1}
  otherwise -> {true: 0.3, false: 0.7}
}
transition bell {
  when door -> {true: 0.8, false: 0.2}
  otherwise -> {true: 0.2, false: 0.8}
}
observe human, door, bell
reward r {
  when door -> 1
}
start door = false
start bell = false
start human = hold
)";

diag::Expected<ir::Model> LowerWithSolver(const std::string& text, ir::Model* pomdp) {
  auto file = parse::ipomdp::Parse(std::make_shared<const diag::SourceFile>("m.ipomdp", text));
  if (!file) return file.take_error();
  LowerOptions opts;
  opts.solve_planner = [pomdp](const ir::Model& h, const std::string&) -> diag::Expected<PlannerSolution> {
    *pomdp = h;
    PlannerSolution s;
    s.vectors.push_back(Eigen::VectorXd::Zero(h.num_states()));
    s.solver = "a test's";
    return s;
  };
  diag::Sink sink;
  return Lower(*file, opts, sink);
}

int StateNamed(const ir::Model& m, const std::string& name) {
  for (int s = 0; s < m.num_states(); ++s)
    if (m.states[s] == name) return s;
  ADD_FAILURE() << "no state " << name;
  return 0;
}

TEST(Planner, APartiallyObservedHumansControllerNodeTracksItsBelief) {
  ir::Model pomdp;
  auto m = LowerWithSolver(kDoor, &pomdp);
  ASSERT_TRUE(m.ok()) << diag::Render(m.error());
  // The human's own POMDP: task states (door, bell), door-major; it sees the bell.
  ASSERT_EQ(pomdp.num_states(), 4);
  ASSERT_EQ(pomdp.num_observations(), 2);
  EXPECT_NEAR(pomdp.T[0].coeff(0, 3), 0.3 * 0.2, 1e-15);  // shut, quiet -> open, ringing
  EXPECT_NEAR(pomdp.T[1].coeff(2, 1), 0.1 * 0.8, 1e-15);  // open, quiet -> shut, ringing
  // The human's belief over (door, bell) by hand: the step, then what it sees.
  const double p_door[2] = {0.3, 0.9}, p_bell[2] = {0.2, 0.8};
  std::array<double, 4> b{1, 0, 0, 0};  // the start: shut and quiet
  const auto update = [&](int seen_bell) {
    std::array<double, 4> n{};
    for (int d = 0; d < 2; ++d)
      for (int bl = 0; bl < 2; ++bl)
        for (int d2 = 0; d2 < 2; ++d2) {
          const double pd = d2 ? p_door[d] : 1 - p_door[d];
          const double pb = seen_bell ? p_bell[d] : 1 - p_bell[d];
          n[d2 * 2 + seen_bell] += b[d * 2 + bl] * pd * pb;
        }
    const double sum = n[0] + n[1] + n[2] + n[3];
    for (double& x : n) x /= sum;
    b = n;
  };
  const double beta = 3.0;
  // A walk through the interactive state: at each step the door and bell of the next state.
  // Breadth first, the beliefs of 5 steps (1 + 2 + ... + 32 of them) fit in kMaxControllerNodes.
  static_assert(kMaxControllerNodes >= 63, "the walk's beliefs must have nodes of their own");
  const int walk[][2] = {{1, 1}, {1, 0}, {0, 0}, {1, 1}, {0, 1}};
  int x = StateNamed(*m, "hold/n0/door0/bell0");
  int bell = 0;
  std::vector<std::string> nodes{"n0"};
  for (const auto& [door2, bell2] : walk) {
    update(bell);  // the human sees the current bell, then picks its next action
    const double q_open = 2 * (b[2] + b[3]) - 1;
    const double expected = std::exp(beta * q_open) / (std::exp(beta * q_open) + 1.0);
    double open = 0, total = 0;
    std::string next_node;
    for (ir::SparseMatrix::InnerIterator it(m->T[0], x); it; ++it) {
      total += it.value();
      const std::string& name = m->states[it.col()];
      if (name.rfind("open/", 0) == 0) open += it.value();
      const std::string node = name.substr(name.find('/') + 1, name.find('/', name.find('/') + 1) - name.find('/') - 1);
      if (next_node.empty()) next_node = node;
      EXPECT_EQ(node, next_node) << "the next node is one, whatever the next state";
    }
    EXPECT_NEAR(total, 1.0, 1e-12);
    EXPECT_NEAR(open, expected, 1e-12) << "after " << nodes.size() << " steps, P(door) " << b[2] + b[3];
    nodes.push_back(next_node);
    x = StateNamed(*m, "hold/" + next_node + "/door" + std::to_string(door2) + "/bell" + std::to_string(bell2));
    bell = bell2;
  }
  // Every belief of the walk is a new one: a new node each step.
  std::sort(nodes.begin(), nodes.end());
  EXPECT_EQ(std::unique(nodes.begin(), nodes.end()), nodes.end());
}

// The resolved program with its planners solved (PlannerModel's statistics).
Program Planned(const std::string& text, std::vector<Define> defines = {}) {
  auto file = parse::ipomdp::Parse(std::make_shared<const diag::SourceFile>("m.ipomdp", text));
  EXPECT_TRUE(file.ok());
  diag::Sink sink;
  auto p = Resolve(*file, defines, sink);
  EXPECT_TRUE(p.ok());
  NameRangeValues(*p);
  EXPECT_FALSE(PlanHumanModels(*p).has_value());
  return std::move(*p);
}

TEST(Planner, TheHumansPolicyValueIsAnExactEvaluationOfItsSoftmax) {
  // V_pi of kLight's softmax policy by hand, from the start (not lit), against the optimum.
  const auto Q = LightQ();
  const auto p_lit = [](int s, int a) { return a == 0 ? 0.9 : (s ? 0.8 : 0.1); };
  for (double beta : {0.5, 4.0, 1000.0}) {
    std::array<double, 2> press{}, V{0, 0};
    for (int s = 0; s < 2; ++s) press[s] = Softmax({Q[s][0], Q[s][1]}, beta)[0];
    for (int it = 0; it < 3000; ++it) {
      std::array<double, 2> n{};
      for (int s = 0; s < 2; ++s)
        for (int a = 0; a < 2; ++a)
          n[s] += (a == 0 ? press[s] : 1 - press[s]) *
                  ((s == 1 && a == 1 ? 1.0 : 0.0) + 0.8 * (p_lit(s, a) * V[1] + (1 - p_lit(s, a)) * V[0]));
      V = n;
    }
    const Program p = Planned(kLight, {{"rationality", std::to_string(beta)}});
    const PlannerModel& pm = *p.planners[0];
    EXPECT_NEAR(pm.policy_value, V[0], 1e-9) << beta;
    EXPECT_NEAR(pm.optimal_value, std::max(Q[0][0], Q[0][1]), 1e-9);
    EXPECT_LE(pm.policy_value, pm.optimal_value + 1e-12);
  }
  // The door's human, discount 0: one step from the start (shut, quiet), where opening costs 1.
  const Program door = Planned(kDoor);
  const double open = std::exp(-3.0) / (std::exp(-3.0) + 1.0);
  EXPECT_NEAR(door.planners[0]->policy_value, -open, 1e-12);
}

TEST(Planner, EquivalentControllerNodesAreMerged) {
  // At rationality 0 every node acts uniformly, so all are equivalent: one node is left, and the
  // interactive state has no node factor to speak of.
  const Program uniform = Planned(kDoor, {{"rationality", "0"}});
  EXPECT_GT(uniform.planners[0]->nodes_before_merging, 1);
  EXPECT_EQ(uniform.planners[0]->nodes, 1);
  EXPECT_EQ(uniform.comps[uniform.node_comp].size(), 1);
  // At rationality 3 the walk's beliefs act differently (the walk test): nothing merges there.
  const Program sharp = Planned(kDoor);
  EXPECT_GE(sharp.planners[0]->nodes, 6);
}

TEST(Planner, WithoutASolverAPartiallyObservedHumanPlansOnQmdpVectors) {
  // sema alone cannot run the compiler's POMDP solvers (the pipeline hands it one); the
  // controller then reads the QMDP vectors, and info says so. With discount 0 they are R itself.
  auto m = LowerText(kDoor);
  ASSERT_TRUE(m.ok()) << diag::Render(m.error());
  bool said = false;
  for (const auto& note : m->structure->notes) said = said || note.find("QMDP vectors") != std::string::npos;
  EXPECT_TRUE(said);
  ir::Model pomdp;
  auto with_solver = LowerWithSolver(kDoor, &pomdp);
  ASSERT_TRUE(with_solver.ok());
  EXPECT_TRUE(m->T[0].isApprox(with_solver->T[0], 0.0));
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
  EXPECT_NE(ErrorOf(with("discount 0.8", "discount 0.8\n    observe lit, lit")).find("'lit' is observed twice"),
            std::string::npos);
  EXPECT_NE(ErrorOf(with("discount 0.8", "discount 0.8\n    observe human")).find("a planner knows its own action"),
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
