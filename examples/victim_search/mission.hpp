#pragma once
// One mission: a world from the seed, an operator driving with the joystick, and the robot
// running Algorithm 1 every decision tick:
//   a_H = estimateHumanAction(); s = estimateTaskState(); z = {s, a_H}; a_R = pi(z);
//   seize -> frontier exploration; follow -> the operator's command.
// Everything is a function of (config, operator, policy, seed): the same inputs give the same
// result on any thread.

#include <cstdint>
#include <functional>
#include <memory>
#include <vector>

#include "combined.hpp"
#include "estimators.hpp"
#include "frontier_explorer.hpp"
#include "operators.hpp"
#include "policy.hpp"
#include "robot.hpp"
#include "safety.hpp"
#include "sensors.hpp"
#include "world.hpp"

namespace victim_search {

struct MissionConfig {
  WorldConfig world;
  RobotConfig robot;
  CameraConfig camera;
  LaserConfig laser;
  ExplorerConfig explorer;
  HumanActionEstimatorConfig human;
  TaskStateConfig task;
  SafetyConfig safety;
  OperatorConfig operators;
  double dt = 0.2;               // control tick, seconds (sensors, operator, motion)
  double decision_period = 1.0;  // Algorithm 1 runs every this many seconds (the model's step)
  double mission_time = 600.0;   // seconds (the paper does not state it; docs/victim_search.md)
  bool record_trajectory = false;
};

struct TrajectoryPoint {
  double t, x, y;
  bool seized;
};

struct DecisionRecord {
  double t;
  Observation z;
  RobotAction a_r;
};

/// One tick on which the operator held the initiative (recorded with record_trajectory): the
/// safety initiative's observation, whether it steered away, and whether the robot bumped.
struct SafetyRecord {
  long tick;
  SafetyObservation z;
  bool avoid;
  bool bumped;
};

/// Every tick (recorded with record_trajectory): what the combined model would observe (the search
/// part with S_v = a victim found in the previous tick), what the robot did and whether it bumped.
/// The combined model's calibration reads these (calibration.hpp).
struct TickRecord {
  long tick;
  CombinedObservation z;
  CombinedAction action;
  bool bumped;
};

struct MissionResult {
  uint64_t seed = 0;
  std::vector<double> find_times;  // seconds, in order of finding
  std::vector<int> find_order;     // victim indices, in order of finding
  int seizures = 0;                // follow -> seize switches
  double seized_time = 0;          // seconds under robot control
  int decisions = 0;
  int bumps = 0;          // ticks on which the robot ran into an obstacle
  int operator_bumps = 0;  // of them, while the operator held the initiative (safety may steer)
  int avoidances = 0;     // safety initiative: switches to avoid (with a safety or a combined policy)
  double avoid_time = 0;  // seconds spent avoiding
  int victims = 0;
  std::vector<TrajectoryPoint> trajectory;   // when recorded
  std::vector<DecisionRecord> decision_log;  // when recorded
  std::vector<SafetyRecord> safety_log;      // when recorded
  std::vector<TickRecord> tick_log;          // when recorded
  int found() const { return static_cast<int>(find_times.size()); }
};

/// Observes one tick's decision (for the terminal mode and tests); may be empty.
using DecisionHook = std::function<void(const DecisionRecord&)>;

/// `safety` (optional): the low-level safety initiative, consulted every tick the robot follows.
/// `combined` (optional): one policy for both initiatives, consulted every tick instead of
/// `policy` and `safety` (Mission::set_combined).
MissionResult RunMission(const MissionConfig& config, OperatorKind kind, Policy& policy, uint64_t seed,
                         const DecisionHook& hook = {}, SafetyPolicy* safety = nullptr,
                         CombinedPolicy* combined = nullptr);

/// The lower-level loop for callers that bring their own world and operator (tests, terminal).
class Mission {
 public:
  Mission(const MissionConfig& config, const World& world, Operator& op, Policy& policy);
  /// Advances one control tick; false once the mission is over.
  bool Step();
  const MissionResult& result() const { return result_; }
  const RobotState& robot() const { return state_; }
  const std::vector<Occupancy>& map() const { return map_; }
  const std::vector<uint8_t>& seen() const { return seen_; }
  const std::vector<uint8_t>& found() const { return found_; }
  double time() const { return time_; }
  bool seizing() const { return seizing_; }
  const DecisionRecord& last_decision() const { return last_; }
  const HumanActionEstimator& human_estimator() const { return human_; }
  void set_hook(DecisionHook hook) { hook_ = std::move(hook); }
  /// Adds the safety initiative (reset here); null removes it.
  void set_safety(SafetyPolicy* safety);
  bool avoiding() const { return avoiding_; }
  /// Both initiatives from one policy, every tick (reset here); the search policy and the safety
  /// initiative are then not consulted. Null removes it.
  void set_combined(CombinedPolicy* combined);

 private:
  void Sense();
  CombinedObservation Observe(DriveCommand human) const;
  /// This tick's decisions: who drives (seizing_) and whether to steer away (the return value).
  /// DecideSeparate reads the safety part of tick_z when the safety initiative needs it.
  bool DecideSeparate(DriveCommand human, CombinedObservation& tick_z);
  bool DecideCombined(const CombinedObservation& tick_z);
  /// Who drives: the robot's search (a new seizure resets the explorer and counts) or not.
  void TakeSearch(bool seize, bool new_seizure);
  /// A decision tick of Algorithm 1's period: the decision count and log, the hook.
  void Decided(const DecisionRecord& d);
  MissionConfig config_;
  const World& world_;
  Operator& op_;
  Policy& policy_;
  FrontierExplorer explorer_;
  HumanActionEstimator human_;
  RobotState state_;
  std::vector<Occupancy> map_;
  std::vector<uint8_t> seen_;
  std::vector<uint8_t> found_;
  double time_ = 0;
  long tick_ = 0;
  int ticks_per_decision_ = 1;
  bool seizing_ = false;
  bool found_since_decision_ = false;
  bool found_since_tick_ = false;
  bool bumped_ = false;
  DecisionRecord last_{};
  MissionResult result_;
  DecisionHook hook_;
  SafetyPolicy* safety_ = nullptr;
  CombinedPolicy* combined_ = nullptr;
  bool search_held_ = false;   ///< combined policy: the robot holds the search (decided at Algorithm 1's ticks)
  bool resume_search_ = false;  ///< combined policy: steering away interrupted the robot's search
  bool avoiding_ = false;
};

}  // namespace victim_search
