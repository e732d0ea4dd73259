#include "frontier_explorer.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "path_planner.hpp"

namespace victim_search {

const char* Name(FrontierChoice c) {
  return c == FrontierChoice::kLargest ? "largest" : c == FrontierChoice::kNearest ? "nearest" : "utility";
}

void FrontierExplorer::Reset() {
  path_.clear();
  progress_ = 0;
  if (goal_ >= 0) previous_goal_ = goal_;
  goal_ = -1;
  planned_at_ = -1e9;
}

bool FrontierExplorer::Plan(const Pose& pose, const std::vector<Occupancy>& map,
                            const std::vector<uint8_t>& explored, double time) {
  std::vector<uint8_t> occupied(map.size());
  for (size_t i = 0; i < map.size(); ++i) occupied[i] = map[i] == Occupancy::kOccupied;
  blocked_ = Inflate(geo_, occupied, config_.inflate_cells);
  const int here = geo_.IndexAt(pose.x, pose.y);
  blocked_[here] = 0;  // the robot is where it is
  const auto near = [&](int c, int g, double r) {
    const Vec2 p = geo_.Center(c), q = geo_.Center(g);
    return std::hypot(p.x - q.x, p.y - q.y) < r;
  };
  const auto given_up = [&](int c) {
    for (int g : given_up_) {
      if (near(c, g, 2.0)) return true;
    }
    return false;
  };
  // Score (FrontierChoice): the cluster's size, or its size discounted by the path distance, or
  // minus the path distance; raised by `stickiness` for the cluster the robot is already heading
  // to (largest, utility). Ties: the order FindFrontiers returns (largest first).
  std::vector<Frontier> frontiers = FindFrontiers(geo_, explored, map, config_.min_frontier_cells);
  DistanceField from_here;
  if (config_.choice != FrontierChoice::kLargest) from_here = Dijkstra(geo_, blocked_, here);
  std::vector<std::pair<double, size_t>> order;
  for (size_t k = 0; k < frontiers.size(); ++k) {
    const Frontier& f = frontiers[k];
    bool current = false;
    double d = std::numeric_limits<double>::infinity();
    for (int c : f.cells) {
      current = current || (previous_goal_ >= 0 && near(c, previous_goal_, 1.5));
      if (config_.choice != FrontierChoice::kLargest && !blocked_[c] && !given_up(c))
        d = std::min(d, from_here.dist[c]);
    }
    double score = static_cast<double>(f.cells.size());
    if (config_.choice == FrontierChoice::kNearest) {
      order.push_back({d, k});  // ascending distance
      continue;
    }
    if (config_.choice == FrontierChoice::kUtility) score /= 1.0 + d / config_.distance_scale;
    if (current) score *= config_.stickiness;
    order.push_back({-score, k});
  }
  std::sort(order.begin(), order.end());
  if (goal_ >= 0) previous_goal_ = goal_;
  path_.clear();
  progress_ = 0;
  goal_ = -1;
  planned_at_ = time;
  std::vector<uint8_t> is_goal(geo_.size(), 0);
  for (size_t tried = 0; tried < order.size() && tried < 4; ++tried) {
    const Frontier& f = frontiers[order[tried].second];
    bool any = false;
    for (int c : f.cells) {
      if (blocked_[c] || given_up(c)) continue;
      is_goal[c] = 1;
      any = true;
    }
    if (any) path_ = NearestGoalPath(geo_, blocked_, here, is_goal);
    for (int c : f.cells) is_goal[c] = 0;
    if (path_.empty()) continue;
    goal_ = path_.back();
    previous_goal_ = goal_;
    best_progress_ = 0;
    best_since_ = time;
    return true;
  }
  return false;
}

DriveCommand FrontierExplorer::Command(const Pose& pose, const std::vector<Occupancy>& map,
                                       const std::vector<uint8_t>& explored, double time) {
  // With no goal, retry planning once a second (there may be no frontier left).
  bool replan = time - planned_at_ >= (goal_ < 0 ? 1.0 : config_.replan_period);
  if (!replan && goal_ >= 0) {
    const Vec2 g = geo_.Center(goal_);
    const double to_goal = std::hypot(g.x - pose.x, g.y - pose.y);
    if (to_goal < 0.75) replan = true;
    if (!IsFrontierCell(geo_, explored, map, goal_) && time - planned_at_ >= 0.6) replan = true;
    if (progress_ > best_progress_) {
      best_progress_ = progress_;
      best_since_ = time;
    } else if (time - best_since_ > config_.stuck_time) {
      given_up_.push_back(goal_);
      replan = true;
    }
    // A newly seen obstacle on the next stretch of the path.
    for (size_t i = progress_; !replan && i < path_.size() && i < progress_ + 12; ++i) {
      if (map[path_[i]] == Occupancy::kOccupied) replan = true;
    }
  }
  if ((replan && !Plan(pose, map, explored, time)) || goal_ < 0)
    return {0.0, robot_.max_turn * 0.5};  // nothing left: look around
  return FollowPath(geo_, robot_, pose, path_, progress_, config_.lookahead);
}

}  // namespace victim_search
