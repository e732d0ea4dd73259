#include "operators.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace victim_search {

DriveCommand NoviceOperator::Command(const OperatorView& view) {
  if (view.time >= until_ || view.bumped) {
    heading_ = rng_.Uniform(-kPi, kPi);
    until_ = view.time + rng_.Uniform(2.0, 6.0);
  }
  const Vec2 aim{view.pose.x + std::cos(heading_), view.pose.y + std::sin(heading_)};
  return SteerTowards(robot_, view.pose, aim, robot_.cruise_speed, &turn_);
}

std::vector<int> PlanVisitingOrder(const std::vector<double>& from_start, const std::vector<double>& d,
                                   int n) {
  std::vector<int> order;
  std::vector<uint8_t> used(n, 0);
  for (int k = 0; k < n; ++k) {
    int best = -1;
    double best_d = std::numeric_limits<double>::infinity();
    for (int j = 0; j < n; ++j) {
      if (used[j]) continue;
      const double dj = order.empty() ? from_start[j] : d[order.back() * n + j];
      if (best < 0 || dj < best_d) {
        best = j;
        best_d = dj;
      }
    }
    used[best] = 1;
    order.push_back(best);
  }
  const auto dist = [&](int a, int b) { return a < 0 ? from_start[b] : d[a * n + b]; };
  // 2-opt on the open path start -> order[0] -> ... -> order[n-1]: reversing order[i..j].
  for (bool improved = true; improved;) {
    improved = false;
    for (int i = 0; i < n; ++i) {
      for (int j = i + 1; j < n; ++j) {
        const int a = i == 0 ? -1 : order[i - 1];
        const double before = dist(a, order[i]) + (j + 1 < n ? d[order[j] * n + order[j + 1]] : 0.0);
        const double after = dist(a, order[j]) + (j + 1 < n ? d[order[i] * n + order[j + 1]] : 0.0);
        if (after < before - 1e-9) {
          std::reverse(order.begin() + i, order.begin() + j + 1);
          improved = true;
        }
      }
    }
  }
  return order;
}

ExpertOperator::ExpertOperator(const World& world, const RobotConfig& robot) : world_(world), robot_(robot) {
  for (const Vec2& v : world.victims)
    to_victim_.push_back(Dijkstra(world.geo, world.blocked, world.geo.IndexAt(v.x, v.y)));
  PlanOrder(world.geo.IndexAt(world.start.x, world.start.y), std::vector<uint8_t>(world.victims.size(), 0));
}

void ExpertOperator::PlanOrder(int from_cell, const std::vector<uint8_t>& found) {
  std::vector<int> left;
  for (size_t v = 0; v < world_.victims.size(); ++v) {
    if (!found[v]) left.push_back(static_cast<int>(v));
  }
  const int n = static_cast<int>(left.size());
  std::vector<double> from(n), d(static_cast<size_t>(n) * n);
  for (int i = 0; i < n; ++i) {
    from[i] = to_victim_[left[i]].dist[from_cell];
    for (int j = 0; j < n; ++j) {
      const Vec2& vj = world_.victims[left[j]];
      d[i * n + j] = to_victim_[left[i]].dist[world_.geo.IndexAt(vj.x, vj.y)];
    }
  }
  order_.clear();
  for (int k : PlanVisitingOrder(from, d, n)) order_.push_back(left[k]);
  target_ = order_.empty() ? -1 : order_.front();
}

DriveCommand ExpertOperator::Command(const OperatorView& view) {
  int c = world_.geo.IndexAt(view.pose.x, view.pose.y);
  // Someone else drove the robot (it held the initiative): the old order was planned from
  // another place, so plan again from here once control comes back.
  if (driven_by_robot_ && !view.robot_in_control) replan_ = true;
  driven_by_robot_ = view.robot_in_control;
  if (replan_ || target_ < 0 || (*view.found)[target_]) PlanOrder(c, *view.found);
  replan_ = false;
  if (target_ < 0) return {};
  const Vec2 goal = world_.victims[target_];
  const double to_goal = std::hypot(goal.x - view.pose.x, goal.y - view.pose.y);
  const DistanceField& field = to_victim_[target_];
  if (to_goal < 1.5 || c < 0 || field.parent[c] < 0)
    return SteerTowards(robot_, view.pose, goal, 0.2, &turn_);
  // Walk the shortest-path tree towards the victim for a 1.5 m lookahead, which cuts corners
  // (a bump slides the robot along them). When the safety initiative has just refused to drive
  // into an obstacle, steer at the next cell of the path for a while instead: rounding the corner
  // the way the path does rather than pushing at it again.
  if (view.safety_override) careful_until_ = view.time + 3.0;
  const int lookahead = view.time < careful_until_ ? 1 : 3;
  for (int k = 0; k < lookahead && field.parent[c] >= 0; ++k) c = field.parent[c];
  return SteerTowards(robot_, view.pose, world_.geo.Center(c), robot_.cruise_speed, &turn_);
}

IntermediateOperator::IntermediateOperator(const World& world, const RobotConfig& robot, uint64_t seed,
                                           double min_block, double max_block)
    : novice_(robot, DeriveSeed(seed, 1)),
      expert_(world, robot),
      rng_(DeriveSeed(seed, 2)),
      min_block_(min_block),
      max_block_(max_block) {
  expert_now_ = rng_.Bernoulli(0.5);
}

DriveCommand IntermediateOperator::Command(const OperatorView& view) {
  if (until_ < 0) {
    until_ = rng_.Uniform(min_block_, max_block_);
  } else if (view.time >= until_) {
    expert_now_ = !expert_now_;
    if (expert_now_) expert_.ReplanNext();
    until_ = view.time + rng_.Uniform(min_block_, max_block_);
  }
  // Both run every tick so each keeps its own state; only one drives.
  const DriveCommand n = novice_.Command(view);
  const DriveCommand e = expert_.Command(view);
  return expert_now_ ? e : n;
}

std::unique_ptr<Operator> MakeOperator(OperatorKind kind, const World& world, const RobotConfig& robot,
                                       uint64_t seed, const OperatorConfig& config) {
  switch (kind) {
    case OperatorKind::kNovice:
      return std::make_unique<NoviceOperator>(robot, DeriveSeed(seed, 1));
    case OperatorKind::kExpert:
      return std::make_unique<ExpertOperator>(world, robot);
    case OperatorKind::kIntermediate:
      break;
  }
  return std::make_unique<IntermediateOperator>(world, robot, seed, config.block_min, config.block_max);
}

}  // namespace victim_search
