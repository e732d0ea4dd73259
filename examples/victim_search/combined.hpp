#pragma once
// Both initiatives from one policy (models/search_and_safety.ipomdp, the --combined condition):
// every control tick the robot reads z = {a_H, S_e, S_v, the joystick's command, the nearest
// obstacle's bearing and clearance level}, with the two estimators of the separate policies
// (estimateHumanAction() and estimateTaskState() of Algorithm 1, and EstimateSafety()), and the
// policy answers follow (the operator's command), seize (frontier exploration takes the search)
// or avoid (steer away from the obstacle while the operator keeps the search: AvoidCommand).

#include <memory>

#include "policy.hpp"
#include "safety.hpp"

namespace victim_search {

enum class CombinedAction { kFollow = 0, kSeize = 1, kAvoid = 2 };

inline const char* Name(CombinedAction a) {
  return a == CombinedAction::kFollow ? "follow" : a == CombinedAction::kSeize ? "seize" : "avoid";
}

/// The combined model's observation: the search part (a_H, S_e, S_v since the last tick) and
/// the safety part.
struct CombinedObservation {
  Observation search;
  SafetyObservation safety;
};

class CombinedPolicy {
 public:
  virtual ~CombinedPolicy() = default;
  virtual void Reset() = 0;
  virtual CombinedAction Decide(const CombinedObservation& z) = 0;
};

/// The policy compiled from models/search_and_safety.ipomdp (compiled_combined_policy.cpp).
std::unique_ptr<CombinedPolicy> MakeCompiledCombinedPolicy();

}  // namespace victim_search
