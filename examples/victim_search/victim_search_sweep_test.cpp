// Tests of the experiment over a grid of simulator choices (sweep_study.hpp): the settings, the
// cells' results against a direct RunExperiment, the bytes of sweep_cells.csv for 1 and 2
// threads and after a resumed run, Holm's correction against a hand-computed example, and the
// errors of a bad --sweep spec.
#include <gtest/gtest.h>

#include <atomic>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <unistd.h>

#include "policy_registry.hpp"
#include "sweep_study.hpp"

namespace victim_search {
namespace {

ExperimentConfig Base(int runs = 2, double mission_time = 60) {
  ExperimentConfig c;
  c.runs = runs;
  c.seed = 3;
  c.threads = 1;
  c.mission.mission_time = mission_time;
  c.conditions = {{"teleoperation", [] { return std::make_unique<AlwaysFollow>(); }},
                  {"mixed-initiative", FindPolicy("paper")->make}};
  return c;
}

std::string Slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string TempDir(const std::string& name) {
  const std::string dir = (std::filesystem::temp_directory_path() /
                           ("victim_search_sweep_test_" + std::to_string(::getpid()) + "_" + name))
                              .string();
  std::filesystem::remove_all(dir);
  return dir;
}

const std::vector<std::string> kSmallGrid = {"camera_range=4,6", "frontier=largest,nearest"};

// ---- Holm-Bonferroni --------------------------------------------------------------------------
TEST(Holm, HandComputedExample) {
  // p = (0.01, 0.04, 0.03, 0.005), m = 4. Ascending: 0.005 (x4 = 0.02), 0.01 (x3 = 0.03),
  // 0.03 (x2 = 0.06), 0.04 (x1 = 0.04, raised to the running maximum 0.06).
  const std::vector<double> adj = HolmAdjust({0.01, 0.04, 0.03, 0.005});
  ASSERT_EQ(adj.size(), 4u);
  EXPECT_DOUBLE_EQ(adj[0], 0.03);
  EXPECT_DOUBLE_EQ(adj[1], 0.06);
  EXPECT_DOUBLE_EQ(adj[2], 0.06);
  EXPECT_DOUBLE_EQ(adj[3], 0.02);
  // At alpha 0.05 Holm rejects the two smallest; Bonferroni (x4) only the smallest.
  // Capped at 1, and ties keep the input order: (0.5, 0.5, 0.9) -> (1, 1, 1).
  EXPECT_EQ(HolmAdjust({0.5, 0.5, 0.9}), (std::vector<double>{1, 1, 1}));
  EXPECT_EQ(HolmAdjust({0.2}), (std::vector<double>{0.2}));
  EXPECT_TRUE(HolmAdjust({}).empty());
}

// ---- Settings ---------------------------------------------------------------------------------
TEST(SweepSettings, EachNameSetsItsField) {
  ExperimentConfig c = Base();
  EXPECT_FALSE(ApplySetting("camera_range", "7.5", c));
  EXPECT_EQ(c.mission.camera.range, 7.5);
  EXPECT_FALSE(ApplySetting("block", "0.5", c));
  EXPECT_EQ(c.mission.operators.block_min, 30);
  EXPECT_EQ(c.mission.operators.block_max, 60);
  EXPECT_FALSE(ApplySetting("block_max", "200", c));
  EXPECT_EQ(c.mission.operators.block_max, 200);
  EXPECT_FALSE(ApplySetting("mission_time", "300", c));
  EXPECT_EQ(c.mission.mission_time, 300);
  EXPECT_FALSE(ApplySetting("decision_period", "2", c));
  EXPECT_EQ(c.mission.decision_period, 2);
  EXPECT_FALSE(ApplySetting("frontier", "utility", c));
  EXPECT_EQ(c.mission.explorer.choice, FrontierChoice::kUtility);
  EXPECT_FALSE(ApplySetting("speed", "0.6", c));
  EXPECT_EQ(c.mission.robot.cruise_speed, 0.6);
}

TEST(SweepSettings, TheDefaultValuesAreTodaysSimulator) {
  // Setting every name to its documented default changes no mission.
  ExperimentConfig c = Base(2, 120);
  for (const auto& [name, value] : std::vector<std::pair<std::string, std::string>>{
           {"camera_range", "5"}, {"block_min", "60"}, {"block_max", "120"}, {"block", "1"},
           {"mission_time", "120"}, {"decision_period", "1"}, {"frontier", "largest"}, {"speed", "0.5"},
           {"policy", "paper"}}) {
    ASSERT_FALSE(ApplySetting(name, value, c)) << name;
  }
  const ExperimentConfig d = Base(2, 120);
  for (OperatorKind k : {OperatorKind::kNovice, OperatorKind::kIntermediate, OperatorKind::kExpert}) {
    std::unique_ptr<Policy> p1 = c.conditions[1].make_policy(), p2 = d.conditions[1].make_policy();
    const MissionResult a = RunMission(c.mission, k, *p1, 1000);
    const MissionResult b = RunMission(d.mission, k, *p2, 1000);
    EXPECT_EQ(a.find_times, b.find_times);
    EXPECT_EQ(a.seizures, b.seizures);
  }
}

TEST(SweepSettings, BadSpecsAreUsageErrorsThatSayWhy) {
  const auto error = [](const std::vector<std::string>& specs) {
    auto plan = PlanSweep(specs, Base());
    EXPECT_FALSE(plan.ok());
    if (plan.ok()) return std::string();
    EXPECT_TRUE(plan.error().usage);
    return plan.error().message;
  };
  EXPECT_NE(error({"camera_rang=4,5"}).find("unknown sweep name 'camera_rang'"), std::string::npos);
  EXPECT_NE(error({"camera_rang=4,5"}).find("camera_range"), std::string::npos);  // did you mean / known
  EXPECT_NE(error({"frontier=closest"}).find("frontier=closest: expected largest, nearest or utility"),
            std::string::npos);
  EXPECT_NE(error({"camera_range=4,x"}).find("camera_range=x: expected a positive number"), std::string::npos);
  EXPECT_NE(error({"decision_period=0.5"}).find("multiple of the 0.2 s control tick"), std::string::npos);
  EXPECT_NE(error({"block_min=150"}).find("block_min 150 is above block_max 120"), std::string::npos);
  EXPECT_NE(error({"speed=2"}).find("above the robot's top speed"), std::string::npos);
  EXPECT_NE(error({"policy=nope"}).find("policy=nope: no such policy"), std::string::npos);
  // Through the command: exit status 2 and nothing run.
  SweepCommand cmd;
  cmd.specs = {"frontier=closest"};
  cmd.base = Base();
  cmd.out_dir = TempDir("bad");
  cmd.quiet = true;
  cmd.plots = false;
  EXPECT_EQ(RunSweepCommand(cmd), 2);
  EXPECT_FALSE(std::filesystem::exists(cmd.out_dir + "/sweep_cells.csv"));
}

// ---- Runs ---------------------------------------------------------------------------------------
TEST(SweepRun, MissionFieldsReadBackToTheSameBits) {
  MissionConfig m;
  m.mission_time = 120;
  std::unique_ptr<Policy> p = FindPolicy("paper")->make();
  const MissionResult r = RunMission(m, OperatorKind::kIntermediate, *p, 1004);
  ASSERT_GT(r.found(), 0);
  const std::optional<MissionResult> back = MissionFromFields(MissionToFields(r));
  ASSERT_TRUE(back);
  EXPECT_EQ(back->find_times, r.find_times);
  EXPECT_EQ(back->find_order, r.find_order);
  EXPECT_EQ(back->seized_time, r.seized_time);
  EXPECT_EQ(back->seizures, r.seizures);
  EXPECT_EQ(back->seed, r.seed);
  EXPECT_EQ(MissionToFields(*back), MissionToFields(r));
  EXPECT_FALSE(MissionFromFields({"1", "2"}));
}

TEST(SweepRun, ACellIsADirectRunExperimentOfItsConfiguration) {
  auto plan = PlanSweep(kSmallGrid, Base());
  ASSERT_TRUE(plan.ok());
  ASSERT_EQ(plan->cells.size(), 4u);
  ipomdpc::sweep::RunOptions options;
  options.threads = 2;
  auto run = RunCells(plan->cells, plan->grid.Keys(), options);
  ASSERT_TRUE(run.ok()) << run.error().message;
  ASSERT_TRUE(run->report.root);
  // Cell 3 is camera_range=6 frontier=nearest: the same as setting those by hand.
  ExperimentConfig direct = Base();
  direct.mission.camera.range = 6;
  direct.mission.explorer.choice = FrontierChoice::kNearest;
  direct.threads = 2;
  const ExperimentResults want = RunExperiment(direct);
  ASSERT_TRUE(run->complete[3]);
  const ExperimentResults& got = run->results[3];
  int differ_from_cell0 = 0;
  for (size_t o = 0; o < 3; ++o) {
    for (size_t c = 0; c < 2; ++c) {
      for (int r = 0; r < direct.runs; ++r) {
        EXPECT_EQ(got.results[o][c][r].find_times, want.results[o][c][r].find_times);
        EXPECT_EQ(got.results[o][c][r].seizures, want.results[o][c][r].seizures);
        EXPECT_EQ(got.results[o][c][r].seized_time, want.results[o][c][r].seized_time);
        EXPECT_EQ(got.results[o][c][r].seed, RunSeed(direct.seed, r));
        differ_from_cell0 += run->results[0].results[o][c][r].find_times != got.results[o][c][r].find_times;
      }
    }
  }
  EXPECT_GT(differ_from_cell0, 0);  // the settings reached the missions
}

SweepCommand SmallCommand(const std::string& dir, int threads) {
  SweepCommand cmd;
  cmd.specs = kSmallGrid;
  cmd.base = Base();
  cmd.base.threads = threads;
  cmd.out_dir = dir;
  cmd.quiet = true;
  cmd.plots = false;
  return cmd;
}

TEST(SweepRun, CellsCsvIsTheSameForOneAndTwoThreadsAndAfterResuming) {
  const std::string one = TempDir("one"), two = TempDir("two");
  ASSERT_EQ(RunSweepCommand(SmallCommand(one, 1)), 0);
  ASSERT_EQ(RunSweepCommand(SmallCommand(two, 2)), 0);
  const std::string csv = Slurp(one + "/sweep_cells.csv");
  ASSERT_FALSE(csv.empty());
  EXPECT_EQ(csv.substr(0, csv.find('\n')),
            "cell,camera_range,frontier,novice_teleop,novice_mi,novice_t,novice_df,novice_p,novice_p_holm,"
            "novice_holds,intermediate_teleop,intermediate_mi,intermediate_t,intermediate_df,intermediate_p,"
            "intermediate_p_holm,intermediate_holds,expert_teleop,expert_mi,expert_t,expert_df,expert_p,"
            "expert_p_holm,expert_holds");
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 5);
  EXPECT_EQ(csv, Slurp(two + "/sweep_cells.csv"));
  EXPECT_EQ(Slurp(one + "/map_intermediate.dat"), Slurp(two + "/map_intermediate.dat"));
  EXPECT_EQ(Slurp(one + "/sweep_summary.txt"), Slurp(two + "/sweep_summary.txt"));

  // A run stopped after some missions, then resumed from its journal, writes the same bytes.
  const std::string part = TempDir("part");
  std::filesystem::create_directories(part);
  auto plan = PlanSweep(kSmallGrid, Base());
  ASSERT_TRUE(plan.ok());
  ipomdpc::sweep::RunOptions options;
  options.threads = 1;
  options.journal = part + "/sweep_journal.jsonl";
  SweepCommand cmd = SmallCommand(part, 2);
  options.fingerprint = SweepFingerprint("--sweep", cmd.specs, cmd.base, {cmd.policy});
  std::atomic<int> polls{0};
  options.should_stop = [&] { return ++polls > 10; };
  auto stopped = RunCells(plan->cells, plan->grid.Keys(), options);
  ASSERT_TRUE(stopped.ok()) << stopped.error().message;
  EXPECT_TRUE(stopped->report.stopped);
  EXPECT_FALSE(stopped->complete[3]);
  ASSERT_EQ(RunSweepCommand(cmd), 0);
  EXPECT_EQ(Slurp(part + "/sweep_cells.csv"), csv);
  // A journal of another sweep is refused (exit 2), and --fresh starts again.
  SweepCommand other = SmallCommand(part, 2);
  other.specs = {"camera_range=4,6"};
  EXPECT_EQ(RunSweepCommand(other), 2);
  other.fresh = true;
  EXPECT_EQ(RunSweepCommand(other), 0);
  for (const std::string& d : {one, two, part}) std::filesystem::remove_all(d);
}

TEST(SweepRun, FindingsPerCell) {
  // A hand-made run: the novice gains in both cells, the intermediate in neither, the expert is
  // the same in one cell and loses in the other.
  auto plan = PlanSweep({"camera_range=4,6"}, Base(4));
  ASSERT_TRUE(plan.ok());
  CellsRun run;
  run.complete = {true, true};
  run.results.resize(2);
  const auto cell = [](std::vector<int> tn, std::vector<int> mn, std::vector<int> ti, std::vector<int> mi,
                       std::vector<int> te, std::vector<int> me) {
    ExperimentResults r;
    r.results.assign(3, std::vector<std::vector<MissionResult>>(2));
    const std::vector<std::vector<int>> counts = {tn, mn, ti, mi, te, me};
    for (size_t k = 0; k < 6; ++k) {
      for (int found : counts[k]) {
        MissionResult m;
        m.find_times.assign(found, 1.0);
        r.results[k / 2][k % 2].push_back(m);
      }
    }
    return r;
  };
  run.results[0] = cell({0, 1, 0, 1}, {4, 5, 4, 5}, {9, 9, 8, 9}, {7, 6, 7, 6}, {10, 10, 10, 10}, {10, 10, 10, 10});
  run.results[1] = cell({1, 0, 1, 0}, {5, 4, 6, 5}, {9, 9, 9, 8}, {9, 9, 8, 9}, {10, 10, 10, 10}, {6, 5, 6, 5});
  const auto tests = TestFindings(*plan, run, 0.05);
  ASSERT_EQ(tests.size(), 2u);
  EXPECT_TRUE(tests[0][0].holds && tests[1][0].holds);     // novice gains
  EXPECT_FALSE(tests[0][1].holds || tests[1][1].holds);    // intermediate: loses, equal
  EXPECT_GT(tests[0][1].p, 0.99);                          // one-sided p of a loss is near 1
  EXPECT_NEAR(tests[1][1].p, 0.5, 1e-12);                  // equal means: t = 0
  EXPECT_TRUE(tests[0][2].holds);                          // expert: the same
  EXPECT_FALSE(tests[1][2].holds);                         // expert: a difference (p_holm < 0.05)
  EXPECT_EQ(tests[0][2].p, 1.0);
  // The Holm-adjusted p of a finding is its p times the number of cells for the smallest.
  const double a = tests[0][0].p, b = tests[1][0].p;
  EXPECT_DOUBLE_EQ(std::min(tests[0][0].p_holm, tests[1][0].p_holm), std::min(1.0, 2 * std::min(a, b)));
}

}  // namespace
}  // namespace victim_search
