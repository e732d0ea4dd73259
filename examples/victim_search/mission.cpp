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
    result_.find_times.push_back(time_);
    result_.find_order.push_back(static_cast<int>(v));
  }
}

bool Mission::Step() {
  if (time_ >= config_.mission_time - 1e-9 || result_.found() == result_.victims) return false;
  const OperatorView view{state_.pose, time_, &found_, bumped_, seizing_, avoiding_};
  const DriveCommand human = op_.Command(view);
  human_.Push(human, state_.pose.theta);
  if (tick_ % ticks_per_decision_ == 0) {
    // Algorithm 1.
    DecisionRecord d;
    d.t = time_;
    d.z.a_h = human_.Estimate();
    d.z.s_e = ExplorationLevel(world_.geo, seen_, map_, {state_.pose.x, state_.pose.y}, config_.task);
    d.z.s_v = found_since_decision_;
    d.a_r = policy_.Decide(d.z);
    found_since_decision_ = false;
    const bool seize = d.a_r == RobotAction::kSeize;
    if (seize && !seizing_) {
      ++result_.seizures;
      explorer_.Reset();
    }
    seizing_ = seize;
    ++result_.decisions;
    last_ = d;
    if (config_.record_trajectory) result_.decision_log.push_back(d);
    if (hook_) hook_(d);
  }
  DriveCommand command = seizing_ ? explorer_.Command(state_.pose, map_, seen_, time_) : human;
  // The safety initiative backs up an operator who keeps the search: z = {command, obstacle,
  // distance} every tick; seize = steer away from the obstacle.
  bool avoid = false;
  SafetyObservation z;
  if (!seizing_ && (safety_ || config_.record_trajectory)) {
    z = EstimateSafety(human, state_.pose, world_.geo, map_, config_.robot, config_.safety);
    avoid = safety_ && safety_->Avoid(z);
    if (avoid) {
      result_.avoidances += avoiding_ ? 0 : 1;
      result_.avoid_time += config_.dt;
      command = AvoidCommand(human, z.obstacle, config_.robot, config_.safety);
    }
  }
  avoiding_ = avoid;
  bumped_ = StepRobot(world_, config_.robot, command, config_.dt, state_);
  result_.bumps += bumped_ ? 1 : 0;
  result_.operator_bumps += bumped_ && !seizing_ ? 1 : 0;
  if (!seizing_ && config_.record_trajectory) result_.safety_log.push_back({tick_, z, avoid, bumped_});
  if (seizing_) result_.seized_time += config_.dt;
  ++tick_;
  time_ = tick_ * config_.dt;
  Sense();
  if (config_.record_trajectory)
    result_.trajectory.push_back({time_, state_.pose.x, state_.pose.y, seizing_});
  return true;
}

void Mission::set_safety(SafetyPolicy* safety) {
  safety_ = safety;
  avoiding_ = false;
  if (safety_) safety_->Reset();
}

MissionResult RunMission(const MissionConfig& config, OperatorKind kind, Policy& policy, uint64_t seed,
                         const DecisionHook& hook, SafetyPolicy* safety) {
  const World world = GenerateWorld(config.world, seed);
  std::unique_ptr<Operator> op = MakeOperator(kind, world, config.robot, DeriveSeed(seed, 0x0e));
  Mission mission(config, world, *op, policy);
  mission.set_hook(hook);
  mission.set_safety(safety);
  while (mission.Step()) {
  }
  MissionResult r = mission.result();
  r.seed = seed;
  return r;
}

}  // namespace victim_search
