#include "safety.hpp"

#include <algorithm>
#include <cmath>

namespace victim_search {

DriveDirection ReadDriveDirection(DriveCommand command, const RobotConfig& robot) {
  const double forward = command.v / robot.max_speed, left = command.w / robot.max_turn;
  if (std::abs(forward) >= std::abs(left))
    return forward >= 0 ? DriveDirection::kForward : DriveDirection::kBackward;
  return left > 0 ? DriveDirection::kLeft : DriveDirection::kRight;
}

SafetyObservation EstimateSafety(DriveCommand command, const Pose& pose, const GridGeometry& geo,
                                 const std::vector<Occupancy>& map, const RobotConfig& robot,
                                 const SafetyConfig& config) {
  SafetyObservation z;
  z.command = ReadDriveDirection(command, robot);
  // Each obstacle cell blocks the square of (2 inflate + 1) cells around it; the clearance is the
  // distance from the robot's centre to the closest such square.
  const double half = (config.inflate_cells + 0.5) * geo.resolution;
  const double range = std::max(config.far, config.bearing_range);
  const int r = static_cast<int>(std::ceil((range + half) / geo.resolution)) + 1;
  const int cx = static_cast<int>(std::floor(pose.x / geo.resolution));
  const int cy = static_cast<int>(std::floor(pose.y / geo.resolution));
  double best = range;
  double bearing = 0;
  for (int y = cy - r; y <= cy + r; ++y) {  // row-major: ties keep the first cell, deterministically
    for (int x = cx - r; x <= cx + r; ++x) {
      if (!geo.InBounds(x, y) || map[geo.Index(x, y)] != Occupancy::kOccupied) continue;
      const Vec2 c = geo.Center(geo.Index(x, y));
      // The closest point of the blocked square to the robot.
      const Vec2 q{std::clamp(pose.x, c.x - half, c.x + half), std::clamp(pose.y, c.y - half, c.y + half)};
      const double d = std::hypot(q.x - pose.x, q.y - pose.y);
      if (d >= best) continue;
      best = d;
      // Inside the square (clearance 0) the direction to its centre stands for the obstacle's.
      const Vec2 to = d > 1e-9 ? q : c;
      bearing = std::remainder(std::atan2(to.y - pose.y, to.x - pose.x) - pose.theta, 2 * kPi);
    }
  }
  z.distance = best < config.contact ? 0 : best < config.near ? 1 : best < config.far ? 2 : 3;
  const double a = std::abs(bearing);
  z.obstacle = a <= kPi / 4       ? ObstacleBearing::kAhead
               : a >= 3 * kPi / 4 ? ObstacleBearing::kBehind
               : bearing > 0      ? ObstacleBearing::kLeftSide
                                  : ObstacleBearing::kRightSide;
  return z;
}

DriveCommand AvoidCommand(DriveCommand operator_command, ObstacleBearing obstacle, const RobotConfig& robot,
                          const SafetyConfig& config) {
  const double w = std::clamp(operator_command.w, -robot.max_turn, robot.max_turn);
  switch (obstacle) {
    case ObstacleBearing::kAhead:
      return {-config.avoid_speed, w};
    case ObstacleBearing::kBehind:
      return {config.avoid_speed, w};
    case ObstacleBearing::kLeftSide:
      return {config.avoid_speed * 0.5, -robot.max_turn * 0.5};
    case ObstacleBearing::kRightSide:
      break;
  }
  return {config.avoid_speed * 0.5, robot.max_turn * 0.5};
}

}  // namespace victim_search
