#pragma once
// The low-level safety initiative (models/safety_initiative.ipomdp), a second policy beside the
// search initiative: every control tick while the robot follows the operator, it reads
// z = {the drive command from the joystick, the bearing of the nearest obstacle on the laser
// map, its distance} and either follows the command or seizes it to steer away from the
// obstacle. The search initiative, when it holds the robot, drives around obstacles itself.

#include <memory>
#include <vector>

#include "geometry.hpp"
#include "robot.hpp"

namespace victim_search {

enum class DriveDirection { kForward = 0, kBackward = 1, kLeft = 2, kRight = 3 };
enum class ObstacleBearing { kAhead = 0, kBehind = 1, kLeftSide = 2, kRightSide = 3 };

/// The safety model's observation; the enumerations follow the model's value order.
struct SafetyObservation {
  DriveDirection command = DriveDirection::kForward;
  ObstacleBearing obstacle = ObstacleBearing::kAhead;
  int distance = 3;  // 0 = contact .. 3 = clear
};

struct SafetyConfig {
  // The distance levels measure the robot's clearance: how far its centre is from the nearest
  // cell it cannot enter, i.e. a known obstacle (laser map) grown by `inflate_cells` as the
  // world grows the true one (the robot is 0.5 m wide). A tick's move into such a cell is a
  // bump, so clearance 0 is contact. Level 0 (contact) below `contact`: one 0.2 s tick at the
  // 0.5 m/s cruise speed can bump; levels 1 and 2 below `near` and `far`; beyond is 3, clear.
  // (Distances to obstacle cells' centres, as before, never came below 0.75 m, the nearest a
  // robot centre gets to one, so level 0 was never observed.)
  double contact = 0.1, near = 0.25, far = 0.5;
  // The bearing is of the closest blocked cell within this clearance, also when it is clear
  // (level 3), so that "towards" means something before the robot is close; ahead when none.
  double bearing_range = 2.0;
  int inflate_cells = 1;
  double avoid_speed = 0.3;  // m/s when steering away
};

/// The joystick's dominant push (forward/backward against left/right, relative to the limits).
DriveDirection ReadDriveDirection(DriveCommand command, const RobotConfig& robot);

/// The nearest cell the robot cannot enter (a known obstacle, grown by config.inflate_cells) on the
/// laser map: the bearing of its closest point and the clearance level.
SafetyObservation EstimateSafety(DriveCommand command, const Pose& pose, const GridGeometry& geo,
                                 const std::vector<Occupancy>& map, const RobotConfig& robot,
                                 const SafetyConfig& config);

/// Seize = steer away from the obstacle: back off from one ahead and drive on from one behind,
/// keeping the operator's turn (turning moves no closer, and lets an operator who is rounding a
/// corner finish the turn instead of being pushed back into the same approach), or turn away
/// from one at the side while creeping forward.
DriveCommand AvoidCommand(DriveCommand operator_command, ObstacleBearing obstacle, const RobotConfig& robot,
                          const SafetyConfig& config);

class SafetyPolicy {
 public:
  virtual ~SafetyPolicy() = default;
  virtual void Reset() = 0;
  /// true: seize (avoid the obstacle) this tick.
  virtual bool Avoid(const SafetyObservation& z) = 0;
};

/// The policy compiled from models/safety_initiative.ipomdp (compiled_safety_policy.cpp).
std::unique_ptr<SafetyPolicy> MakeCompiledSafetyPolicy();

}  // namespace victim_search
