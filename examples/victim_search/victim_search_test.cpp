// Unit tests of the simulated world, sensors, planner, estimators, operators, mission loop and
// statistics. Reference values are hand-derived (noted at each test) or from R.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "calibration.hpp"
#include "estimators.hpp"
#include "experiment.hpp"
#include "frontier.hpp"
#include "frontier_explorer.hpp"
#include "mission.hpp"
#include "operators.hpp"
#include "path_planner.hpp"
#include "safety.hpp"
#include "sensors.hpp"
#include "welch_t_test.hpp"
#include "world.hpp"

namespace victim_search {
namespace {

constexpr double kSqrt2 = 1.4142135623730951;

// ---- Welch's t-test ---------------------------------------------------------------------------
TEST(WelchTTest, MatchesR) {
  // R 4.x: t.test(c(11,9,10,11,10,12,9,11,12,9), c(11,13,10,13,12,9,11,12,12,11))
  //   Welch Two Sample t-test: t = -1.8325, df = 17.9, p-value = 0.08356
  const WelchResult r =
      WelchTTest({11, 9, 10, 11, 10, 12, 9, 11, 12, 9}, {11, 13, 10, 13, 12, 9, 11, 12, 12, 11});
  EXPECT_NEAR(r.t, -1.8325, 5e-5);
  EXPECT_NEAR(r.df, 17.9, 0.05);
  EXPECT_NEAR(r.p, 0.08356, 5e-6);
  EXPECT_DOUBLE_EQ(r.mean_a, 10.4);
  EXPECT_DOUBLE_EQ(r.mean_b, 11.4);
}

TEST(WelchTTest, HandComputedDf) {
  // a = {1,2,3}: mean 2, s^2 = 1; b = {2,4,6,8}: mean 5, s^2 = 20/3.
  // se^2 = 1/3 + 5/3 = 2, t = -3/sqrt(2); df = 4 / ((1/9)/2 + (25/9)/3) = 4 / (1/18 + 50/54) = 4.0755...
  const WelchResult r = WelchTTest({1, 2, 3}, {2, 4, 6, 8});
  EXPECT_NEAR(r.t, -3 / std::sqrt(2.0), 1e-12);
  EXPECT_NEAR(r.df, 4.0 / (1.0 / 18 + 50.0 / 54), 1e-12);
  EXPECT_GT(r.p, 0.05);
  EXPECT_LT(r.p, 0.2);
}

TEST(WelchTTest, ZeroVariance) {
  EXPECT_EQ(WelchTTest({10, 10, 10}, {10, 10}).p, 1.0);
  const WelchResult r = WelchTTest({10, 10, 10}, {9, 9});
  EXPECT_EQ(r.p, 0.0);
  EXPECT_TRUE(std::isinf(r.t));
}

// ---- Path planner -----------------------------------------------------------------------------
std::vector<uint8_t> BlockedFromAscii(const std::vector<const char*>& rows, GridGeometry& geo) {
  const World w = WorldFromAscii(rows, 1.0, 0);
  geo = w.geo;
  return w.occupied;
}

TEST(PathPlanner, OpenGridIsOctileDistance) {
  GridGeometry geo{6, 4, 1.0};
  const std::vector<uint8_t> free(geo.size(), 0);
  // (0,0) -> (5,3): 3 diagonal + 2 straight moves.
  const auto path = AStar(geo, free, geo.Index(0, 0), geo.Index(5, 3));
  ASSERT_FALSE(path.empty());
  EXPECT_EQ(path.front(), geo.Index(0, 0));
  EXPECT_EQ(path.back(), geo.Index(5, 3));
  EXPECT_NEAR(PathLength(geo, path), 3 * kSqrt2 + 2, 1e-12);
}

TEST(PathPlanner, WallWithGapAndNoCornerCutting) {
  // A wall at x = 2 (y = 0..2) with its gap at the top row; start (0,0), goal (4,0).
  GridGeometry geo;
  const auto b = BlockedFromAscii({".....",   // y = 3
                                   "..#..",   // y = 2
                                   "..#..",   // y = 1
                                   "..#.."},  // y = 0
                                  geo);
  const auto path = AStar(geo, b, geo.Index(0, 0), geo.Index(4, 0));
  ASSERT_FALSE(path.empty());
  // Hand-derived optimum: (0,0) to (1,3) is 1 diagonal + 2 straight; the diagonal (1,2)->(2,3)
  // would cut the wall corner (2,2), so the gap (2,3) is entered straight: (1,3)->(2,3)->(3,3);
  // (3,3) to (4,0) is 1 diagonal + 2 straight. Total 2 sqrt(2) + 6.
  EXPECT_NEAR(PathLength(geo, path), 2 * kSqrt2 + 6, 1e-12);
  for (int c : path) EXPECT_FALSE(b[c]);
  for (size_t i = 1; i < path.size(); ++i) {
    const int dx = geo.CellX(path[i]) - geo.CellX(path[i - 1]),
              dy = geo.CellY(path[i]) - geo.CellY(path[i - 1]);
    ASSERT_LE(std::abs(dx) + std::abs(dy), 2);
    if (dx != 0 && dy != 0) {  // no corner cutting
      EXPECT_FALSE(b[geo.Index(geo.CellX(path[i - 1]) + dx, geo.CellY(path[i - 1]))]);
      EXPECT_FALSE(b[geo.Index(geo.CellX(path[i - 1]), geo.CellY(path[i - 1]) + dy)]);
    }
  }
}

TEST(PathPlanner, UnreachableIsEmpty) {
  GridGeometry geo;
  const auto b = BlockedFromAscii({"..#..", "..#..", "..#.."}, geo);
  EXPECT_TRUE(AStar(geo, b, geo.Index(0, 0), geo.Index(4, 0)).empty());
  EXPECT_TRUE(std::isinf(Dijkstra(geo, b, geo.Index(0, 0)).dist[geo.Index(4, 0)]));
}

// Bellman-Ford relaxation written independently of the planner: the same move rules.
std::vector<double> BellmanFord(const GridGeometry& geo, const std::vector<uint8_t>& b, int src) {
  std::vector<double> d(geo.size(), std::numeric_limits<double>::infinity());
  d[src] = 0;
  for (bool changed = true; changed;) {
    changed = false;
    for (int c = 0; c < geo.size(); ++c) {
      if (b[c] || std::isinf(d[c])) continue;
      for (int dy = -1; dy <= 1; ++dy) {
        for (int dx = -1; dx <= 1; ++dx) {
          const int x = geo.CellX(c) + dx, y = geo.CellY(c) + dy;
          if ((!dx && !dy) || !geo.InBounds(x, y) || b[geo.Index(x, y)]) continue;
          if (dx && dy && (b[geo.Index(x, geo.CellY(c))] || b[geo.Index(geo.CellX(c), y)])) continue;
          const double nd = d[c] + (dx && dy ? kSqrt2 : 1.0) * geo.resolution;
          if (nd < d[geo.Index(x, y)] - 1e-12) {
            d[geo.Index(x, y)] = nd;
            changed = true;
          }
        }
      }
    }
  }
  return d;
}

TEST(PathPlanner, AStarAndDijkstraAgreeWithBellmanFordOnRandomGrids) {
  std::mt19937 gen(5);
  for (int trial = 0; trial < 20; ++trial) {
    GridGeometry geo{12, 9, 0.5};
    std::vector<uint8_t> b(geo.size());
    for (auto& c : b) c = gen() % 100 < 28;
    b[0] = 0;
    const auto bf = BellmanFord(geo, b, 0);
    const auto dj = Dijkstra(geo, b, 0);
    for (int g = 0; g < geo.size(); ++g) {
      if (b[g]) continue;
      if (std::isinf(bf[g])) {
        EXPECT_TRUE(AStar(geo, b, 0, g).empty());
        continue;
      }
      EXPECT_NEAR(dj.dist[g], bf[g], 1e-9);
      EXPECT_NEAR(PathLength(geo, AStar(geo, b, 0, g)), bf[g], 1e-9) << "trial " << trial << " goal " << g;
      EXPECT_NEAR(PathLength(geo, PathTo(dj, g)), bf[g], 1e-9);
    }
  }
}

TEST(PathPlanner, NearestGoalPathStopsAtClosestGoal) {
  GridGeometry geo{10, 1, 1.0};
  std::vector<uint8_t> free(geo.size(), 0), goal(geo.size(), 0);
  goal[2] = goal[9] = 1;
  const auto p = NearestGoalPath(geo, free, 5, goal);
  ASSERT_FALSE(p.empty());
  EXPECT_EQ(p.back(), 2);  // 3 away, the other is 4 away
  EXPECT_EQ(p.size(), 4u);
}

// ---- Sensors ----------------------------------------------------------------------------------
// 1 m cells; the robot at S (cell (1,2)) faces +x.
const std::vector<const char*> kRoom = {"############",   // y = 4
                                        "#..........#",   // y = 3
                                        "#S...#..V..#",   // y = 2
                                        "#..........#",   // y = 1
                                        "############"};  // y = 0

TEST(Sensors, WallBlocksCameraLineOfSight) {
  const World w = WorldFromAscii(kRoom, 1.0, 0);
  CameraConfig cam;
  cam.range = 10;
  ASSERT_EQ(w.victims.size(), 1u);
  EXPECT_FALSE(CameraSees(w, w.start, cam, w.victims[0]));  // the '#' at (5,2) is in between
  World open = w;
  open.occupied[open.geo.Index(5, 2)] = 0;
  EXPECT_TRUE(CameraSees(open, open.start, cam, open.victims[0]));
  Pose away = open.start;
  away.theta = kPi;  // facing away: outside the 60 degree field of view
  EXPECT_FALSE(CameraSees(open, away, cam, open.victims[0]));
  cam.range = 5;  // the victim is 7 m away
  EXPECT_FALSE(CameraSees(open, open.start, cam, open.victims[0]));
}

TEST(Sensors, CameraMarksNothingBehindAWall) {
  const World w = WorldFromAscii(kRoom, 1.0, 0);
  CameraConfig cam;
  cam.range = 10;
  cam.fov = Deg(10);
  std::vector<uint8_t> seen(w.geo.size(), 0);
  MarkCameraView(w, w.start, cam, seen);
  EXPECT_TRUE(seen[w.geo.Index(3, 2)]);
  EXPECT_TRUE(seen[w.geo.Index(5, 2)]);   // the wall itself is seen
  EXPECT_FALSE(seen[w.geo.Index(6, 2)]);  // behind it is not
  EXPECT_FALSE(seen[w.geo.Index(8, 2)]);
}

TEST(Sensors, LaserMarksFreeAndOccupied) {
  const World w = WorldFromAscii(kRoom, 1.0, 0);
  LaserConfig laser;
  laser.range = 10;
  std::vector<Occupancy> map(w.geo.size(), Occupancy::kUnknown);
  LaserScan(w, w.start, laser, map);
  EXPECT_EQ(map[w.geo.Index(3, 2)], Occupancy::kFree);
  EXPECT_EQ(map[w.geo.Index(5, 2)], Occupancy::kOccupied);
  EXPECT_EQ(map[w.geo.Index(6, 2)], Occupancy::kUnknown);  // the beam along y = 2.5 stops at the wall
  EXPECT_EQ(map[w.geo.Index(0, 2)], Occupancy::kUnknown);  // behind the robot (180 degree scan)
}

// ---- Frontiers and estimators -----------------------------------------------------------------
TEST(Frontier, ClustersOfTheExploredBoundary) {
  GridGeometry geo{6, 3, 1.0};
  std::vector<uint8_t> seen(geo.size(), 0);
  std::vector<Occupancy> map(geo.size(), Occupancy::kFree);
  for (int y = 0; y < 3; ++y) seen[geo.Index(0, y)] = seen[geo.Index(1, y)] = 1;  // columns 0-1 seen
  const auto f = FindFrontiers(geo, seen, map, 1);
  ASSERT_EQ(f.size(), 1u);
  EXPECT_EQ(f[0].cells, (std::vector<int>{geo.Index(1, 0), geo.Index(1, 1), geo.Index(1, 2)}));
  map[geo.Index(2, 1)] = Occupancy::kOccupied;  // an obstacle is not unexplored space
  EXPECT_FALSE(IsFrontierCell(geo, seen, map, geo.Index(1, 1)));
  EXPECT_EQ(FindFrontiers(geo, seen, map, 1).size(), 2u);  // (1,0) and (1,2) are not 8-adjacent
}

TEST(Frontier, ChoiceLargestNearestUtility) {
  // A 30 m x 10 m open floor, all seen but two pockets: a small one 1 m from the robot (a 2x2
  // cell hole: a frontier of 8 cells) and a large one about 20.5 m away (6x6: 24 cells).
  GridGeometry geo{60, 20, 0.5};
  std::vector<uint8_t> seen(geo.size(), 1);
  const std::vector<Occupancy> map(geo.size(), Occupancy::kFree);
  for (int y = 9; y <= 10; ++y)
    for (int x = 7; x <= 8; ++x) seen[geo.Index(x, y)] = 0;
  for (int y = 7; y <= 12; ++y)
    for (int x = 46; x <= 51; ++x) seen[geo.Index(x, y)] = 0;
  ASSERT_EQ(FindFrontiers(geo, seen, map, 4).size(), 2u);
  const Pose pose{2.0, 5.0, 0.0};
  const auto goal_x = [&](FrontierChoice choice, double scale) {
    ExplorerConfig config;
    config.choice = choice;
    config.distance_scale = scale;
    FrontierExplorer explorer(geo, config, RobotConfig{});
    explorer.Command(pose, map, seen, 0.0);
    return explorer.goal() < 0 ? -1 : geo.CellX(explorer.goal());
  };
  EXPECT_GE(goal_x(FrontierChoice::kLargest, 10), 45);  // 24 cells
  EXPECT_LE(goal_x(FrontierChoice::kNearest, 10), 9);   // 1 m
  // utility = cells / (1 + d / scale): 10 m gives 8 / 1.1 = 7.3 near, 24 / 3.05 = 7.9 far;
  // 2 m gives 8 / 1.5 = 5.3 near, 24 / 11.3 = 2.1 far.
  EXPECT_GE(goal_x(FrontierChoice::kUtility, 10), 45);
  EXPECT_LE(goal_x(FrontierChoice::kUtility, 2), 9);
}

TEST(Estimators, ExplorationLevel) {
  GridGeometry geo{20, 20, 0.5};
  std::vector<uint8_t> seen(geo.size(), 0);
  std::vector<Occupancy> map(geo.size(), Occupancy::kFree);
  TaskStateConfig task;
  task.radius = 2.0;
  const Vec2 centre{5.0, 5.0};
  EXPECT_EQ(ExplorationLevel(geo, seen, map, centre, task), 0);
  // Left half seen (cells with centre x < 5): the disc of radius 2 m around a cell corner holds
  // 13 cell centres per quadrant (hand count), 26 + 26 = 52, so exactly half: level 5.
  for (int i = 0; i < geo.size(); ++i) seen[i] = geo.Center(i).x < 5.0;
  EXPECT_EQ(ExplorationLevel(geo, seen, map, centre, task), 5);
  for (auto& s : seen) s = 1;
  EXPECT_EQ(ExplorationLevel(geo, seen, map, centre, task), 9);  // 10 levels: 100 % is level 9
}

TEST(Estimators, HumanActionFromJoystick) {
  const RobotConfig robot;
  HumanActionEstimatorConfig cfg;
  const double dt = 0.2;
  HumanActionEstimator e(cfg, dt, robot);
  EXPECT_EQ(e.Estimate(), HumanAction::kExploit);        // no commands: not exploring
  for (int i = 0; i < 50; ++i) e.Push({0.5, 0.0}, 0.3);  // straight on, heading fixed
  EXPECT_EQ(e.Estimate(), HumanAction::kExplore);
  EXPECT_NEAR(e.Consistency(), 1.0, 1e-12);
  // Spinning in place while the robot turns: the stick points left of a turning heading.
  double heading = 0;
  for (int i = 0; i < 50; ++i) {
    e.Push({0.0, robot.max_turn}, heading);
    heading += robot.max_turn * dt;
  }
  EXPECT_EQ(e.Estimate(), HumanAction::kExploit);
  e.Reset();
  for (int i = 0; i < 50; ++i) e.Push({0.0, 0.0}, 0.0);  // hands off
  EXPECT_EQ(e.Estimate(), HumanAction::kExploit);
  // Alternating opposite directions every second: inconsistent.
  for (int i = 0; i < 50; ++i) e.Push({0.5, 0.0}, (i / 5) % 2 ? 0.0 : kPi);
  EXPECT_EQ(e.Estimate(), HumanAction::kExploit);
  EXPECT_LT(e.Consistency(), 0.1);
}

// ---- Mission loop -----------------------------------------------------------------------------
TEST(Mission, DeterministicPerSeed) {
  MissionConfig m;
  m.mission_time = 120;
  for (OperatorKind kind : {OperatorKind::kNovice, OperatorKind::kIntermediate, OperatorKind::kExpert}) {
    AlwaysSeize p1, p2;
    m.record_trajectory = true;
    const MissionResult a = RunMission(m, kind, p1, 42);
    const MissionResult b = RunMission(m, kind, p2, 42);
    EXPECT_EQ(a.find_times, b.find_times);
    EXPECT_EQ(a.find_order, b.find_order);
    ASSERT_EQ(a.trajectory.size(), b.trajectory.size());
    EXPECT_EQ(a.trajectory.back().x, b.trajectory.back().x);
    EXPECT_EQ(a.trajectory.back().y, b.trajectory.back().y);
  }
  const World w1 = GenerateWorld(m.world, 7), w2 = GenerateWorld(m.world, 7), w3 = GenerateWorld(m.world, 8);
  EXPECT_EQ(w1.occupied, w2.occupied);
  EXPECT_NE(w1.occupied, w3.occupied);
}

TEST(Mission, WorldIsThePapersSiteWithReachableVictims) {
  const WorldConfig cfg;
  const World w = GenerateWorld(cfg, 3);
  EXPECT_DOUBLE_EQ(w.geo.width * w.geo.resolution, 60.0);
  EXPECT_EQ(w.victims.size(), 10u);
  for (const Vec2& v : w.victims) EXPECT_TRUE(w.reachable[w.geo.IndexAt(v.x, v.y)]);
  EXPECT_FALSE(w.Blocked(w.start.x, w.start.y));
}

TEST(Mission, RobotNeverEntersAnObstacle) {
  MissionConfig m;
  m.mission_time = 200;
  m.record_trajectory = true;
  const World w = GenerateWorld(m.world, 11);
  for (OperatorKind kind : {OperatorKind::kNovice, OperatorKind::kExpert}) {
    AlwaysSeize seize;
    AlwaysFollow follow;
    for (Policy* p : {static_cast<Policy*>(&seize), static_cast<Policy*>(&follow)}) {
      const MissionResult r = RunMission(m, kind, *p, 11);
      for (const TrajectoryPoint& t : r.trajectory) ASSERT_FALSE(w.Occupied(t.x, t.y));
    }
  }
}

TEST(Mission, ExpertFindsAllVictimsAndSeizuresAreCounted) {
  MissionConfig m;
  AlwaysFollow follow;
  const MissionResult r = RunMission(m, OperatorKind::kExpert, follow, 5);
  EXPECT_EQ(r.found(), 10);  // knows where they are and has 600 s
  EXPECT_EQ(r.seizures, 0);
  EXPECT_EQ(r.seized_time, 0);
  AlwaysSeize seize;
  const MissionResult s = RunMission(m, OperatorKind::kNovice, seize, 5);
  EXPECT_EQ(s.seizures, 1);  // seized at the first decision and never gave it back
  EXPECT_GT(s.found(), 0);   // frontier exploration finds someone in 10 minutes
}

TEST(Operators, ExpertReplansWhenItTakesTheRobotBack) {
  // The expert's tour is planned from where the robot is. After the robot held the initiative
  // and drove elsewhere, the expert must plan again from the new place: its order is then the
  // one a fresh expert starting there plans (same victims left).
  MissionConfig m;
  World w = GenerateWorld(m.world, 21);
  ExpertOperator expert(w, m.robot);
  const std::vector<uint8_t> found(w.victims.size(), 0);
  const std::vector<int> from_start = expert.order();
  // Somewhere far from the start, on reachable floor: the last victim of the start's tour.
  const Vec2 far = w.victims[from_start.back()];
  const Pose there{far.x, far.y, 0};
  OperatorView view{there, 1.0, &found, false, /*robot_in_control=*/true};
  expert.Command(view);
  EXPECT_EQ(expert.order(), from_start);  // while the robot drives, the plan stands
  view.robot_in_control = false;
  view.time = 1.2;
  expert.Command(view);
  World moved = w;
  moved.start = there;
  const ExpertOperator fresh(moved, m.robot);
  EXPECT_EQ(expert.order(), fresh.order());
  EXPECT_NE(expert.order(), from_start);  // the test means something: the tours differ
}

TEST(Operators, OracleSeizesExactlyOutsideTheExpertBlocks) {
  MissionConfig m;
  m.mission_time = 400;  // several 60-120 s blocks
  const World w = GenerateWorld(m.world, 4);
  IntermediateOperator op(w, m.robot, 99);
  OraclePolicy oracle;
  Mission mission(m, w, op, oracle);
  int decisions = 0, seized = 0, expert_decisions = 0;
  mission.set_hook([&](const DecisionRecord& d) {
    ++decisions;
    expert_decisions += op.expert_now();
    seized += d.a_r == RobotAction::kSeize;
    ASSERT_EQ(d.a_r == RobotAction::kSeize, !op.expert_now()) << "t=" << d.t;
  });
  while (mission.Step()) {
  }
  EXPECT_GT(expert_decisions, 0);
  EXPECT_LT(expert_decisions, decisions);  // both kinds of block occurred
  EXPECT_EQ(seized, decisions - expert_decisions);
}

// ---- The safety initiative's estimators (hand-derived) ------------------------------------------
TEST(Safety, DriveDirectionIsTheDominantStickPush) {
  const RobotConfig r;                                                         // 0.7 m/s, 140 deg/s
  EXPECT_EQ(ReadDriveDirection({0.5, Deg(50)}, r), DriveDirection::kForward);  // 0.71 > 0.36
  EXPECT_EQ(ReadDriveDirection({-0.5, 0.0}, r), DriveDirection::kBackward);
  EXPECT_EQ(ReadDriveDirection({0.2, Deg(100)}, r), DriveDirection::kLeft);  // 0.29 < 0.71
  EXPECT_EQ(ReadDriveDirection({0.2, -Deg(100)}, r), DriveDirection::kRight);
}

TEST(Safety, ClearanceLevelAndBearingOfTheNearestBlockedCell) {
  // Levels are the clearance to the nearest cell the robot's centre cannot enter: a known
  // obstacle grown by one cell (as the world grows the true ones), i.e. a 1.5 m square around an
  // obstacle cell's centre. < 0.1 m contact, < 0.25, < 0.5, else clear.
  const GridGeometry geo{20, 20, 0.5};
  const RobotConfig r;
  const SafetyConfig c;
  const Pose pose{5.25, 5.25, 0.0};  // the centre of cell (10, 10), facing +x
  const auto at = [&](std::vector<std::pair<int, int>> cells, Pose p = {5.25, 5.25, 0.0}, DriveCommand u = {}) {
    std::vector<Occupancy> map(geo.size(), Occupancy::kFree);
    for (auto [x, y] : cells) map[geo.Index(x, y)] = Occupancy::kOccupied;
    return EstimateSafety(u, p, geo, map, r, c);
  };
  EXPECT_EQ(at({}).distance, 3);  // nothing on the map
  // Cell (13, 10), centre x = 6.75: its square starts at 6.0, 0.75 m ahead: clear, but ahead.
  EXPECT_EQ(at({{13, 10}}).distance, 3);
  EXPECT_EQ(at({{13, 10}}).obstacle, ObstacleBearing::kAhead);
  // Cell (12, 10): the square starts at 5.5, 0.25 m ahead: level 2 (not < 0.25).
  EXPECT_EQ(at({{12, 10}}).distance, 2);
  // 0.1 m closer: 0.15 m, level 1; 0.2 m closer: 0.05 m, contact.
  EXPECT_EQ(at({{12, 10}}, {5.35, 5.25, 0.0}).distance, 1);
  EXPECT_EQ(at({{12, 10}}, {5.45, 5.25, 0.0}).distance, 0);
  // Cell (11, 10), the next cell: the robot's centre is inside its square: contact, ahead.
  SafetyObservation z = at({{11, 10}}, pose, {0.5, 0.0});
  EXPECT_EQ(z.distance, 0);
  EXPECT_EQ(z.obstacle, ObstacleBearing::kAhead);
  EXPECT_EQ(z.command, DriveDirection::kForward);
  // Behind: cell (8, 10), square up to x = 5.0: 0.25 m behind.
  z = at({{8, 10}}, pose, {-0.3, 0.0});
  EXPECT_EQ(z.distance, 2);
  EXPECT_EQ(z.obstacle, ObstacleBearing::kBehind);
  EXPECT_EQ(z.command, DriveDirection::kBackward);
  // Facing +y, the obstacle at +x is on the right.
  EXPECT_EQ(at({{12, 10}}, {5.25, 5.25, Deg(90)}).obstacle, ObstacleBearing::kRightSide);
  // Cell (12, 13): the closest point of its square is (5.5, 6.0), 0.79 m at 72 degrees left.
  z = at({{12, 13}});
  EXPECT_EQ(z.distance, 3);
  EXPECT_EQ(z.obstacle, ObstacleBearing::kLeftSide);
  // The nearest counts: with (12, 13) and (8, 10) the one behind (0.25 m) wins.
  EXPECT_EQ(at({{12, 13}, {8, 10}}).obstacle, ObstacleBearing::kBehind);
}

TEST(Safety, AvoidingKeepsTheOperatorsTurnAndBacksOff) {
  const RobotConfig r;
  const SafetyConfig c;
  const DriveCommand op{0.5, 0.4};
  const DriveCommand ahead = AvoidCommand(op, ObstacleBearing::kAhead, r, c);
  EXPECT_LT(ahead.v, 0.0);
  EXPECT_DOUBLE_EQ(ahead.w, 0.4);
  EXPECT_GT(AvoidCommand(op, ObstacleBearing::kBehind, r, c).v, 0.0);
  EXPECT_LT(AvoidCommand(op, ObstacleBearing::kLeftSide, r, c).w, 0.0);  // turns away, right
  EXPECT_GT(AvoidCommand(op, ObstacleBearing::kRightSide, r, c).w, 0.0);
}

TEST(Safety, CalibrationCountsConsecutiveOperatorTicks) {
  using D = DriveDirection;
  using B = ObstacleBearing;
  MissionResult r;
  // tick, {command, bearing, level}, avoid, bumped
  r.safety_log = {{0, {D::kForward, B::kAhead, 1}, false, false},    // towards, near: falls to 0
                  {1, {D::kForward, B::kAhead, 0}, false, true},     // contact, towards: bumps
                  {2, {D::kForward, B::kAhead, 0}, true, false},     // steering away: rises to 1
                  {3, {D::kForward, B::kLeftSide, 1}, false, false},  // the search initiative drives
                  {5, {D::kForward, B::kLeftSide, 1}, false, false},  // other, near: stays
                  {6, {D::kLeft, B::kLeftSide, 1}, false, false}};
  const SafetyCalibration c = CalibrateSafety({r});
  EXPECT_DOUBLE_EQ(c.command_persist, 3.0 / 4);  // pairs (0,1) (1,2) (2,3) (5,6); not (3,5)
  EXPECT_DOUBLE_EQ(c.approach, 1.0);
  EXPECT_DOUBLE_EQ(c.retreat, 1.0);
  EXPECT_DOUBLE_EQ(c.drift, 0.0);
  EXPECT_EQ(c.steps_towards, 1);
  EXPECT_EQ(c.steps_avoid, 1);
  EXPECT_EQ(c.steps_other, 1);
  EXPECT_DOUBLE_EQ(c.bump_towards, 1.0);
  EXPECT_DOUBLE_EQ(c.bump_seize, 0.0);
  EXPECT_DOUBLE_EQ(c.bearing_change, 4.0 / 3 * (1.0 / 4));  // ahead -> left side once in 4 pairs
}

TEST(Safety, MissionConsultsTheSafetyPolicyOnlyWhileFollowing) {
  struct AlwaysAvoid final : SafetyPolicy {
    void Reset() override {}
    bool Avoid(const SafetyObservation&) override { return true; }
  } avoid;
  MissionConfig m;
  m.mission_time = 20;
  AlwaysFollow follow;
  const MissionResult r = RunMission(m, OperatorKind::kExpert, follow, 3, {}, &avoid);
  EXPECT_EQ(r.avoidances, 1);  // took over at the first tick and kept it
  EXPECT_NEAR(r.avoid_time, 20.0, 1e-9);
  AlwaysSeize seize;  // the search initiative holds the robot: safety is not asked
  const MissionResult s = RunMission(m, OperatorKind::kExpert, seize, 3, {}, &avoid);
  EXPECT_EQ(s.avoidances, 0);
  EXPECT_EQ(s.avoid_time, 0.0);
}

TEST(Experiment, ResultsDoNotDependOnThreadCount) {
  ExperimentConfig c;
  c.runs = 3;
  c.mission.mission_time = 60;
  c.conditions = {{"teleoperation", [] { return std::make_unique<AlwaysFollow>(); }},
                  {"autonomy", [] { return std::make_unique<AlwaysSeize>(); }}};
  c.threads = 1;
  const ExperimentResults one = RunExperiment(c);
  c.threads = 3;
  const ExperimentResults three = RunExperiment(c);
  for (size_t o = 0; o < c.operators.size(); ++o) {
    for (size_t k = 0; k < c.conditions.size(); ++k) {
      for (int r = 0; r < c.runs; ++r) {
        EXPECT_EQ(one.results[o][k][r].find_times, three.results[o][k][r].find_times);
        EXPECT_EQ(one.results[o][k][r].seizures, three.results[o][k][r].seizures);
        EXPECT_EQ(one.results[o][k][r].seed, RunSeed(c.seed, r));
      }
    }
  }
}

}  // namespace
}  // namespace victim_search
