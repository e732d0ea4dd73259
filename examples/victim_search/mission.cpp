#include "mission.hpp"

#include <cmath>

namespace victim_search {

Mission::Mission(const MissionConfig& config, const World& world, Operator& op, Policy& policy)
    : config_(config),
      world_(world),
      op_(op),
      policy_(policy),
      explorer_(world.geo, config.explorer, config.robot),
      human_(config.human, config.dt, config.robot) {
  state_.pose = world.start;
  map_.assign(world.geo.size(), Occupancy::kUnknown);
  seen_.assign(world.geo.size(), 0);
  found_.assign(world.victims.size(), 0);
  ticks_per_decision_ = std::max(1, static_cast<int>(std::lround(config.decision_period / config.dt)));
  result_.victims = static_cast<int>(world.victims.size());
  policy_.Reset();
  policy_.Attach(op);
  Sense();
}

void Mission::Sense() {
  LaserScan(world_, state_.pose, config_.laser, map_);
  MarkCameraView(world_, state_.pose, config_.camera, seen_);
  for (size_t v = 0; v < world_.victims.size(); ++v) {
    if (found_[v] || !CameraSees(world_, state_.pose, config_.camera, world_.victims[v])) continue;
    found_[v] = 1;
    found_since_decision_ = true;
    found_since_tick_ = true;
    result_.find_times.push_back(time_);
    result_.find_order.push_back(static_cast<int>(v));
  }
}

CombinedObservation Mission::Observe(DriveCommand human) const {
  CombinedObservation z;
  z.search.a_h = human_.Estimate();
  z.search.s_e = ExplorationLevel(world_.geo, seen_, map_, {state_.pose.x, state_.pose.y}, config_.task);
  z.search.s_v = found_since_tick_;
  z.safety = EstimateSafety(human, state_.pose, world_.geo, map_, config_.robot, config_.safety);
  return z;
}

bool Mission::Step() {
  if (time_ >= config_.mission_time - 1e-9 || result_.found() == result_.victims) return false;
  const OperatorView view{state_.pose, time_, &found_, bumped_, seizing_, avoiding_};
  const DriveCommand human = op_.Command(view);
  human_.Push(human, state_.pose.theta);
  // What the combined model observes this tick (with a combined policy, or for its calibration).
  CombinedObservation tick_z;
  if (combined_ || config_.record_trajectory) tick_z = Observe(human);
  found_since_tick_ = false;
  const bool avoid = combined_ ? DecideCombined(tick_z) : DecideSeparate(human, tick_z);
  if (avoid && !avoiding_) ++result_.avoidances;
  avoiding_ = avoid;
  const DriveCommand command = seizing_ ? explorer_.Command(state_.pose, map_, seen_, time_)
                               : avoid  ? AvoidCommand(human, tick_z.safety.obstacle, config_.robot, config_.safety)
                                        : human;
  if (avoid) result_.avoid_time += config_.dt;
  bumped_ = StepRobot(world_, config_.robot, command, config_.dt, state_);
  result_.bumps += bumped_ ? 1 : 0;
  result_.operator_bumps += bumped_ && !seizing_ ? 1 : 0;
  if (config_.record_trajectory) {
    if (!seizing_) result_.safety_log.push_back({tick_, tick_z.safety, avoid, bumped_});
    const CombinedAction done = seizing_ ? CombinedAction::kSeize
                                : avoid  ? CombinedAction::kAvoid
                                         : CombinedAction::kFollow;
    result_.tick_log.push_back({tick_, tick_z, done, bumped_});
  }
  if (seizing_) result_.seized_time += config_.dt;
  ++tick_;
  time_ = tick_ * config_.dt;
  Sense();
  if (config_.record_trajectory)
    result_.trajectory.push_back({time_, state_.pose.x, state_.pose.y, seizing_});
  return true;
}

void Mission::TakeSearch(bool seize, bool new_seizure) {
  if (seize && new_seizure) {
    ++result_.seizures;
    explorer_.Reset();
  }
  seizing_ = seize;
}

void Mission::Decided(const DecisionRecord& d) {
  ++result_.decisions;
  last_ = d;
  if (config_.record_trajectory) result_.decision_log.push_back(d);
  if (hook_) hook_(d);
}

bool Mission::DecideSeparate(DriveCommand human, CombinedObservation& tick_z) {
  if (tick_ % ticks_per_decision_ == 0) {
    // Algorithm 1.
    DecisionRecord d;
    d.t = time_;
    d.z.a_h = human_.Estimate();
    d.z.s_e = ExplorationLevel(world_.geo, seen_, map_, {state_.pose.x, state_.pose.y}, config_.task);
    d.z.s_v = found_since_decision_;
    d.a_r = policy_.Decide(d.z);
    found_since_decision_ = false;
    TakeSearch(d.a_r == RobotAction::kSeize, !seizing_);
    Decided(d);
  }
  // The safety initiative backs up an operator who keeps the search: z = {command, obstacle,
  // distance} every tick; seize = steer away from the obstacle.
  if (seizing_ || !safety_) return false;
  if (!config_.record_trajectory)  // otherwise Observe has read it
    tick_z.safety = EstimateSafety(human, state_.pose, world_.geo, map_, config_.robot, config_.safety);
  return safety_->Avoid(tick_z.safety);
}

bool Mission::DecideCombined(const CombinedObservation& tick_z) {
  // Both initiatives from one policy, asked every tick: follow, seize the search, or avoid. At the
  // rates of the separate policies: steering away takes effect at once (the safety initiative's
  // tick), the search changes hands only at Algorithm 1's decision ticks (every second) and is
  // otherwise held; a decision tick that steers away keeps the search where it was, and a
  // seizure interrupted by steering away resumes as it was (no new seizure, the explorer keeps
  // its frontier). (Taking the search every tick, the robot can toggle at a corner whose nearest
  // obstacle flips between two bearings: 500 seizures in one 600 s expert run, seed 5002.)
  const CombinedAction a = combined_->Decide(tick_z);
  const bool avoid = a == CombinedAction::kAvoid;
  if (tick_ % ticks_per_decision_ == 0 && !avoid) search_held_ = a == CombinedAction::kSeize;
  const bool seize = search_held_ && !avoid;
  TakeSearch(seize, !seizing_ && !resume_search_);
  resume_search_ = search_held_ && avoid;
  if (tick_ % ticks_per_decision_ == 0)  // the decision log keeps Algorithm 1's rate
    Decided({time_, tick_z.search, search_held_ ? RobotAction::kSeize : RobotAction::kFollow});
  return avoid;
}

void Mission::set_safety(SafetyPolicy* safety) {
  safety_ = safety;
  avoiding_ = false;
  if (safety_) safety_->Reset();
}

void Mission::set_combined(CombinedPolicy* combined) {
  combined_ = combined;
  avoiding_ = false;
  search_held_ = false;
  resume_search_ = false;
  if (combined_) combined_->Reset();
}

MissionResult RunMission(const MissionConfig& config, OperatorKind kind, Policy& policy, uint64_t seed,
                         const DecisionHook& hook, SafetyPolicy* safety, CombinedPolicy* combined) {
  const World world = GenerateWorld(config.world, seed);
  std::unique_ptr<Operator> op = MakeOperator(kind, world, config.robot, DeriveSeed(seed, 0x0e), config.operators);
  Mission mission(config, world, *op, policy);
  mission.set_hook(hook);
  mission.set_safety(safety);
  mission.set_combined(combined);
  while (mission.Step()) {
  }
  MissionResult r = mission.result();
  r.seed = seed;
  return r;
}

}  // namespace victim_search
