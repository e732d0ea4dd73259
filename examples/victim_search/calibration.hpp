#pragma once
// Estimates the victim_search model's parameters (models/victim_search.ipomdp) from simulated
// decision logs, so the policy the compiler solves for describes this simulator: the operators'
// persistence, how S_e moves under exploit / explore / seize, and how often victims are found.
// Maximum-likelihood counts over consecutive decision ticks (k, k+1):
//   persist       = P(a_H(k+1) = a_H(k))
//   exploit_gain  = P(S_e up   | exploit, follow)     explore_loss = P(S_e down | explore, follow)
//   frontier_loss = P(S_e down | seize)
//   find_exploit  = finds / sum over exploit steps of (levels - S_e) / levels  (the model's scaling)
//   find_explore  = P(found | explore, follow)        find_frontier = P(found | seize)
// and, for the latent-type model (models/victim_search_operators.ipomdp), the moves against the
// mode and the multi-level jumps:
//   exploit_loss  = P(S_e down | exploit, follow)     explore_gain = P(S_e up | explore, follow)
//   frontier_gain = P(S_e up | seize)                 jump = P(|S_e change| >= 2), all steps

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "mission.hpp"

namespace victim_search {

struct Calibration {
  double persist = 0, exploit_gain = 0, explore_loss = 0, frontier_loss = 0;
  double find_exploit = 0, find_explore = 0, find_frontier = 0;
  double exploit_loss = 0, explore_gain = 0, frontier_gain = 0, jump = 0;
  long steps_exploit = 0, steps_explore = 0, steps_seize = 0;
  /// "-D name=value" flags for `ipomdpc compile`, %.4g, in a fixed order.
  std::vector<std::string> Defines() const;
  /// The latent-type model's extra flags (exploit_loss, explore_gain, frontier_gain, jump), %.4g.
  std::vector<std::string> LatentDefines() const;
};

/// From the decision logs of recorded missions (MissionConfig::record_trajectory).
Calibration Calibrate(const std::vector<MissionResult>& runs, int levels = 10);

// The safety initiative's model (models/safety_initiative.ipomdp) from the per-tick safety logs
// (MissionResult::safety_log, consecutive ticks k, k+1 on which the operator held the robot):
//   command_persist = P(command(k+1) = command(k))
//   approach        = P(level down | follow, command towards the obstacle, level 1 or 2)
//   approach_clear  = the same from level 3
//   retreat         = P(level up | steering away, level < 3)
//   retreat_command = P(level up | follow, a command away from the obstacle, level < 3)
//   drift           = P(level down | follow, any other command, level 1 or 2)
//   drift_clear     = the same from level 3
//   bearing_change  = 4/3 P(bearing(k+1) != bearing(k) | both levels < 3)  (the model moves
//                     to each of the 3 other bearings with bearing_change / 4)
//   bump_towards, bump_other, bump_seize = P(the tick bumps | level 0, following a command
//                     towards the obstacle / following any other / steering away)
// joystick_accuracy is 1: the simulator reads the command exactly (ReadDriveDirection).
struct SafetyCalibration {
  double command_persist = 0, approach = 0, approach_clear = 0, retreat = 0, retreat_command = 0, drift = 0,
         drift_clear = 0, bearing_change = 0, bump_towards = 0, bump_other = 0, bump_seize = 0;
  long steps_towards = 0, steps_away = 0, steps_avoid = 0, steps_other = 0;
  std::vector<std::string> Defines() const;
};
SafetyCalibration CalibrateSafety(const std::vector<MissionResult>& runs);

// The combined model (models/search_and_safety.ipomdp, -D distances=4) per 0.2 s control tick,
// from the tick logs (MissionResult::tick_log, consecutive ticks k, k+1, whoever held the robot):
// the search numbers as Calibrate's (persist, exploit_gain, explore_loss, frontier_loss and the
// find rates, per tick; avoiding keeps the operator's search mode, as in the model), and the
// safety numbers as CalibrateSafety's (command_persist from every tick; approach, approach_clear,
// drift, drift_clear and retreat_command while following; retreat while avoiding; bump_towards,
// bump_other, bump_avoid), plus what the robot's own search does near obstacles:
//   retreat_seize  = P(level up | seized, level < 3)   approach_seize = P(level down | seized, level > 0)
//   bump_seize     = P(the tick bumps | seized, level 0)
struct CombinedCalibration {
  Calibration search;
  SafetyCalibration safety;
  double retreat_seize = 0, approach_seize = 0, bump_avoid = 0;
  long ticks = 0;
  std::vector<std::string> Defines() const;
};
CombinedCalibration CalibrateCombined(const std::vector<MissionResult>& runs, int levels = 10);

/// Steers away at random (probability p per tick) when something is within the levels (< 3):
/// the exploration policy whose logs show what steering away does.
std::unique_ptr<SafetyPolicy> MakeRandomAvoidPolicy(uint64_t seed, double p = 0.5);

}  // namespace victim_search
