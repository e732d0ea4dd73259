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

}  // namespace victim_search
