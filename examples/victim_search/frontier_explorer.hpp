#pragma once
// The robot's own behaviour when it seizes the initiative: frontier-based exploration towards
// a frontier of the camera-explored area (the largest, the nearest, or the best size for its
// distance: ExplorerConfig::choice), on a path planned over the laser occupancy
// grid (known obstacles inflated by the robot's half-width, unknown cells assumed free).
// Replans when the goal stops being a frontier, the path ahead turns out blocked, the goal is
// reached, or every `replan_period` seconds; gives up a goal it makes no progress towards.

#include <cstdint>
#include <vector>

#include "frontier.hpp"
#include "geometry.hpp"
#include "robot.hpp"

namespace victim_search {

/// Which frontier cluster the robot heads for. `d` is the length of the shortest path on the
/// laser map (known obstacles inflated, unknown cells free) from the robot to the cluster's
/// nearest reachable cell.
///   largest: the cluster with the most cells (Yamauchi 1997; the paper's "frontier-based
///            exploration"), kept while no other is `stickiness` times larger;
///   nearest: the cluster with the smallest d (Yamauchi's nearest-frontier variant); no stickiness;
///   utility: the largest cells / (1 + d / distance_scale), with stickiness (an information-gain
///            over travel-cost trade-off, as in Gonzalez-Banos and Latombe 2002).
enum class FrontierChoice { kLargest, kNearest, kUtility };
const char* Name(FrontierChoice c);

struct ExplorerConfig {
  FrontierChoice choice = FrontierChoice::kLargest;
  int min_frontier_cells = 4;
  double replan_period = 4.0;  // seconds
  double lookahead = 1.2;      // metres, pure pursuit
  double stuck_time = 6.0;     // seconds without moving along the path before a goal is dropped
  int inflate_cells = 1;
  double distance_scale = 10.0;  // metres, `utility` only: a cluster this far away counts half
  double stickiness = 3.0;      // score factor for the frontier already being approached
};

class FrontierExplorer {
 public:
  FrontierExplorer(const GridGeometry& geo, ExplorerConfig config, RobotConfig robot)
      : geo_(geo), config_(config), robot_(robot) {}

  /// Replan at the next command (called when the robot takes over); the last goal's frontier
  /// is still preferred.
  void Reset();
  DriveCommand Command(const Pose& pose, const std::vector<Occupancy>& map,
                       const std::vector<uint8_t>& explored, double time);
  int goal() const { return goal_; }
  const std::vector<int>& path() const { return path_; }

 private:
  bool Plan(const Pose& pose, const std::vector<Occupancy>& map, const std::vector<uint8_t>& explored,
            double time);

  GridGeometry geo_;
  ExplorerConfig config_;
  RobotConfig robot_;
  std::vector<int> path_;
  size_t progress_ = 0;
  int goal_ = -1;
  int previous_goal_ = -1;  // kept across seizures, so a new seizure resumes the same frontier
  double planned_at_ = -1e9;
  size_t best_progress_ = 0;
  double best_since_ = 0;
  std::vector<int> given_up_;  // goals dropped as unreachable in practice
  std::vector<uint8_t> blocked_;
};

}  // namespace victim_search
