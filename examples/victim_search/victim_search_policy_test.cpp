// The robot queries the policy that ipomdpc compiled from models/victim_search.ipomdp at build
// time: the adapter's decisions are the generated tables' actions, a mission's decisions replay
// exactly through the generated runtime, and the compiled policy is the one an independent value
// iteration of the same model gives.
#include <gtest/gtest.h>

#include "combined.hpp"
#include "mission.hpp"
#include "policy_registry.hpp"
#include "safety.hpp"
#include "victim_search.hpp"  // generated into the build tree (namespace vs_policy_paper)

namespace victim_search {
namespace {

namespace gen = vs_policy_paper;

gen::Observation Encode(const Observation& z) {
  return gen::encode_observation(
      static_cast<gen::observation_factors::human>(z.a_h),
      static_cast<gen::observation_factors::explored>(z.s_e),
      z.s_v ? gen::observation_factors::victim::victim1 : gen::observation_factors::victim::victim0);
}

std::vector<Observation> AllObservations() {
  std::vector<Observation> out;
  for (HumanAction a : {HumanAction::kExploit, HumanAction::kExplore}) {
    for (int e = 0; e < 10; ++e) {
      for (bool v : {false, true}) out.push_back({e, v, a});
    }
  }
  return out;
}

TEST(CompiledPolicy, IsRegisteredAndStampedWithTheModel) {
  ASSERT_NE(FindPolicy("paper"), nullptr);
  EXPECT_EQ(gen::kNumObservations, 40u);
  EXPECT_EQ(gen::kNumActions, 2u);
  // The encoding is mixed radix over (human, explored, victim), the first factor most significant.
  EXPECT_EQ(static_cast<unsigned>(Encode({3, true, HumanAction::kExplore})), 1u * 20 + 3 * 2 + 1);
}

TEST(CompiledPolicy, AdapterDecidesWhatTheGeneratedTableSays) {
  int seize = 0;
  for (const Observation& z : AllObservations()) {
    std::unique_ptr<Policy> p = FindPolicy("paper")->make();
    p->Reset();
    gen::Runtime r;
    r.reset();
    const bool table_seizes = r.step(Encode(z)) == gen::Action::seize;
    EXPECT_EQ(p->Decide(z) == RobotAction::kSeize, table_seizes)
        << Name(z.a_h) << " s_e=" << z.s_e << " s_v=" << z.s_v;
    seize += table_seizes;
  }
  EXPECT_GT(seize, 0);   // the policy does seize somewhere
  EXPECT_LT(seize, 40);  // and follows somewhere
}

TEST(CompiledPolicy, MatchesIndependentValueIteration) {
  // Value iteration of the calibrated model (40 states, observation = state, discount 0.95), run
  // separately in Python from the model's text (bench/victim_search/value_iteration.py with the
  // calibration of CMakeLists.txt): seize iff the operator exploits and S_e >= 3, for either S_v.
  // The policy graph after any first observation must act the same.
  for (const Observation& z : AllObservations()) {
    gen::Runtime r;
    r.reset();
    const bool expected = z.a_h == HumanAction::kExploit && z.s_e >= 3;
    EXPECT_EQ(r.step(Encode(z)) == gen::Action::seize, expected)
        << Name(z.a_h) << " s_e=" << z.s_e << " s_v=" << z.s_v;
  }
}

TEST(CompiledPolicy, MissionDecisionsReplayThroughTheGeneratedRuntime) {
  MissionConfig m;
  m.mission_time = 300;
  m.record_trajectory = true;
  std::unique_ptr<Policy> policy = FindPolicy("paper")->make();
  const MissionResult r = RunMission(m, OperatorKind::kNovice, *policy, 1000);
  ASSERT_FALSE(r.decision_log.empty());
  gen::Runtime rt;
  rt.reset();
  int seized = 0, switches = 0;
  bool prev = false;
  for (const DecisionRecord& d : r.decision_log) {
    const bool table = rt.step(Encode(d.z)) == gen::Action::seize;
    ASSERT_EQ(d.a_r == RobotAction::kSeize, table) << "t=" << d.t;
    seized += table;
    switches += table && !prev;
    prev = table;
  }
  EXPECT_GT(seized, 0);  // a novice gets seized from
  EXPECT_EQ(r.seizures, switches);
}

// The latent-operator-type variant (models/victim_search_operators.ipomdp, SARSOP): a belief-
// tracking graph. It used to follow forever: its model started at S_e = 0 and moved S_e one way
// per action, so the simulator's first observation (S_e = 2) was impossible and sent the graph
// back to its start node every time. These check what it does, not its bytes.
RobotAction DecideAfter(Policy& p, const std::vector<Observation>& history) {
  p.Reset();
  RobotAction a = RobotAction::kFollow;
  for (const Observation& z : history) a = p.Decide(z);
  return a;
}

TEST(LatentTypePolicy, SeizesFromAnOperatorWhoKeepsExploitingASeenArea) {
  ASSERT_NE(FindPolicy("latent_type"), nullptr);
  std::unique_ptr<Policy> p = FindPolicy("latent_type")->make();
  const HumanAction kExploit = HumanAction::kExploit, kExplore = HumanAction::kExplore;
  // The simulator's start: S_e = 2 at the first decision, then an operator working the area.
  std::vector<Observation> exploiting;
  for (int e : {2, 2, 3, 3, 4, 4, 5, 5, 6}) exploiting.push_back({e, false, kExploit});
  EXPECT_EQ(DecideAfter(*p, exploiting), RobotAction::kSeize);
  // Moves the model's dynamics make rare (S_e falling while exploiting, a jump of 4 levels).
  EXPECT_EQ(DecideAfter(*p, {{2, false, kExploit}, {1, false, kExploit}, {5, false, kExploit},
                             {6, false, kExploit}, {6, false, kExploit}}),
            RobotAction::kSeize);
  // An operator heading on into new ground is followed, whatever the area's coverage.
  std::vector<Observation> exploring;
  for (int e : {2, 3, 4, 5, 6, 7, 8, 9, 9}) {
    exploring.push_back({e, false, kExplore});
    EXPECT_EQ(DecideAfter(*p, exploring), RobotAction::kFollow) << "S_e " << e;
  }
  // And in a fresh area an exploiting operator is followed too (exploitation finds most there).
  EXPECT_EQ(DecideAfter(*p, {{2, false, kExploit}, {1, false, kExploit}, {0, false, kExploit}}),
            RobotAction::kFollow);
}

TEST(LatentTypePolicy, InSimulatedMissionsSeizesMostFromTheNoviceAndLeastFromTheExpert) {
  MissionConfig m;
  m.mission_time = 300;
  double seized[3] = {0, 0, 0};
  for (OperatorKind k : {OperatorKind::kNovice, OperatorKind::kIntermediate, OperatorKind::kExpert}) {
    for (uint64_t seed = 5000; seed < 5004; ++seed) {
      std::unique_ptr<Policy> p = FindPolicy("latent_type")->make();
      seized[static_cast<int>(k)] += RunMission(m, k, *p, seed).seized_time;
    }
  }
  const double total = 4 * m.mission_time;
  EXPECT_GT(seized[0], 0.5 * total);  // the novice mostly wanders in seen ground
  EXPECT_GT(seized[0], seized[1]);
  EXPECT_GT(seized[1], seized[2]);
  EXPECT_LT(seized[2], 0.25 * total);  // the expert mostly heads for its next victim
}

// The safety initiative (models/safety_initiative.ipomdp, calibrated, safety.hpp): what its
// compiled policy does, and that it does its job in the simulator.
TEST(SafetyInitiative, StepsInOnlyWhenTheCommandHeadsIntoANearObstacle) {
  std::unique_ptr<SafetyPolicy> p = MakeCompiledSafetyPolicy();
  const auto avoid = [&](DriveDirection d, ObstacleBearing b, int level) {
    p->Reset();
    return p->Avoid({d, b, level});
  };
  using D = DriveDirection;
  using B = ObstacleBearing;
  EXPECT_TRUE(avoid(D::kForward, B::kAhead, 1));  // driving at rubble within 0.25 m
  EXPECT_TRUE(avoid(D::kForward, B::kAhead, 0));
  EXPECT_TRUE(avoid(D::kBackward, B::kBehind, 1));
  EXPECT_FALSE(avoid(D::kForward, B::kAhead, 3));      // not yet close
  EXPECT_FALSE(avoid(D::kForward, B::kLeftSide, 1));   // passing along a wall
  EXPECT_FALSE(avoid(D::kBackward, B::kAhead, 0));     // already backing off
  EXPECT_FALSE(avoid(D::kForward, B::kBehind, 1));     // driving away
}

TEST(SafetyInitiative, PreventsTheOperatorsCollisionsWithoutStoppingTheExpert) {
  MissionConfig m;
  m.mission_time = 200;
  int bumps[2] = {0, 0}, expert_found[2] = {0, 0};
  for (int with = 0; with < 2; ++with) {
    for (uint64_t seed = 5000; seed < 5003; ++seed) {
      AlwaysFollow teleoperation;
      std::unique_ptr<SafetyPolicy> safety = with ? MakeCompiledSafetyPolicy() : nullptr;
      bumps[with] += RunMission(m, OperatorKind::kNovice, teleoperation, seed, {}, safety.get()).operator_bumps;
      if (safety) safety->Reset();
      expert_found[with] += RunMission(m, OperatorKind::kExpert, teleoperation, seed, {}, safety.get()).found();
    }
  }
  EXPECT_GT(bumps[0], 30);  // the novice drives into rubble (62 times per 600 s in the experiment)
  EXPECT_LT(bumps[1], bumps[0] / 5) << bumps[0] << " without, " << bumps[1] << " with";
  EXPECT_GE(expert_found[1], expert_found[0] - 2) << expert_found[0] << " without";  // 3 x 200 s
}

// The combined policy (models/search_and_safety.ipomdp, --solver mdp): memoryless, so every
// decision depends only on the observation; the search part as the search policy (seize an
// exploiting operator once the area is half seen, follow an explorer), the safety part as the
// safety policy (steer away when the command heads into an obstacle within 0.25 m, or at contact
// unless it leads away).
TEST(CombinedPolicy, SeizesTheSearchAndAvoidsObstaclesFromOneTable) {
  std::unique_ptr<CombinedPolicy> p = MakeCompiledCombinedPolicy();
  using D = DriveDirection;
  using B = ObstacleBearing;
  using H = HumanAction;
  const auto decide = [&](H h, int s_e, D d, B b, int level) {
    CombinedObservation z;
    z.search = {s_e, false, h};
    z.safety = {d, b, level};
    return p->Decide(z);
  };
  const CombinedAction follow = CombinedAction::kFollow, seize = CombinedAction::kSeize,
                       avoid = CombinedAction::kAvoid;
  for (int s_e = 0; s_e < 10; ++s_e) {
    EXPECT_EQ(decide(H::kExplore, s_e, D::kForward, B::kAhead, 3), follow) << s_e;
    EXPECT_EQ(decide(H::kExploit, s_e, D::kLeft, B::kAhead, 3), s_e >= 5 ? seize : follow) << s_e;
  }
  EXPECT_EQ(decide(H::kExplore, 2, D::kForward, B::kAhead, 1), avoid);  // driving at rubble within 0.25 m
  EXPECT_EQ(decide(H::kExplore, 2, D::kLeft, B::kAhead, 0), avoid);     // in contact
  EXPECT_EQ(decide(H::kExplore, 2, D::kForward, B::kLeftSide, 1), follow);  // passing along a wall
  EXPECT_EQ(decide(H::kExplore, 2, D::kBackward, B::kAhead, 0), follow);    // already backing off
  EXPECT_EQ(decide(H::kExplore, 2, D::kForward, B::kBehind, 1), follow);    // driving away
  // An observation sequence the model calls impossible (S_e up by 7 in a tick) changes nothing.
  p->Reset();
  EXPECT_EQ(decide(H::kExploit, 0, D::kLeft, B::kAhead, 3), follow);
  EXPECT_EQ(decide(H::kExploit, 7, D::kLeft, B::kAhead, 3), seize);
  EXPECT_EQ(decide(H::kExploit, 7, D::kForward, B::kAhead, 1), seize);  // the search's own driving steers away too
}

TEST(CombinedPolicy, InMissionsPreventsCollisionsAndKeepsTheExpertsVictims) {
  MissionConfig m;
  m.mission_time = 200;
  int bumps[2] = {0, 0}, operator_bumps[2] = {0, 0}, expert_found[2] = {0, 0}, novice_found[2] = {0, 0};
  for (int with = 0; with < 2; ++with) {
    for (uint64_t seed = 5000; seed < 5003; ++seed) {
      AlwaysFollow teleoperation;
      std::unique_ptr<CombinedPolicy> combined = with ? MakeCompiledCombinedPolicy() : nullptr;
      const MissionResult novice = RunMission(m, OperatorKind::kNovice, teleoperation, seed, {}, nullptr, combined.get());
      bumps[with] += novice.bumps;
      operator_bumps[with] += novice.operator_bumps;
      novice_found[with] += novice.found();
      MissionConfig whole = m;  // the expert over a whole mission: slower with the robot's takeovers, not fewer
      whole.mission_time = 600;
      expert_found[with] +=
          RunMission(whole, OperatorKind::kExpert, teleoperation, seed, {}, nullptr, combined.get()).found();
    }
  }
  // The novice drives into rubble; with the combined policy it bumps only while the robot's own
  // search drives (the frontier explorer is not under the safety initiative).
  EXPECT_GT(bumps[0], 30);
  EXPECT_LT(operator_bumps[1], operator_bumps[0] / 5) << operator_bumps[0] << " without, " << operator_bumps[1] << " with";
  EXPECT_LT(bumps[1], bumps[0]) << bumps[0] << " without, " << bumps[1] << " with";
  EXPECT_GE(expert_found[1], expert_found[0] - 1) << expert_found[0] << " without, " << expert_found[1] << " with";
  EXPECT_GE(novice_found[1], novice_found[0]) << novice_found[0] << " without, " << novice_found[1] << " with";
}

}  // namespace
}  // namespace victim_search
