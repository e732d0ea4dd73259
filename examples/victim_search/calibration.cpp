#include "calibration.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cstdlib>

#include "rng.hpp"

namespace victim_search {

namespace {
std::string Define(const char* name, double v) {
  return fmt::format("-D{}={:.4g}", name, std::clamp(v, 0.0, 1.0));
}
}  // namespace

std::vector<std::string> Calibration::LatentDefines() const {
  return {Define("exploit_loss", exploit_loss), Define("explore_gain", explore_gain),
          Define("frontier_gain", frontier_gain), Define("jump", jump)};
}

std::vector<std::string> Calibration::Defines() const {
  const auto d = Define;
  return {d("persist", persist),
          d("exploit_gain", exploit_gain),
          d("explore_loss", explore_loss),
          d("frontier_loss", frontier_loss),
          d("find_exploit", find_exploit),
          d("find_explore", find_explore),
          d("find_frontier", find_frontier)};
}

Calibration Calibrate(const std::vector<MissionResult>& runs, int levels) {
  long same = 0, pairs = 0, up = 0, down_explore = 0, down_seize = 0;
  long down_exploit = 0, up_explore = 0, up_seize = 0, jumps = 0;
  long found_exploit = 0, found_explore = 0, found_seize = 0;
  double exposure = 0;
  Calibration c;
  for (const MissionResult& r : runs) {
    const auto& log = r.decision_log;
    for (size_t k = 0; k + 1 < log.size(); ++k) {
      const DecisionRecord& a = log[k];
      const DecisionRecord& b = log[k + 1];
      ++pairs;
      same += a.z.a_h == b.z.a_h;
      jumps += std::abs(b.z.s_e - a.z.s_e) >= 2;
      if (a.a_r == RobotAction::kSeize) {
        ++c.steps_seize;
        down_seize += b.z.s_e < a.z.s_e;
        up_seize += b.z.s_e > a.z.s_e;
        found_seize += b.z.s_v;
      } else if (a.z.a_h == HumanAction::kExploit) {
        ++c.steps_exploit;
        up += b.z.s_e > a.z.s_e;
        down_exploit += b.z.s_e < a.z.s_e;
        found_exploit += b.z.s_v;
        exposure += static_cast<double>(levels - a.z.s_e) / levels;
      } else {
        ++c.steps_explore;
        down_explore += b.z.s_e < a.z.s_e;
        up_explore += b.z.s_e > a.z.s_e;
        found_explore += b.z.s_v;
      }
    }
  }
  const auto ratio = [](double n, double d) { return d > 0 ? n / d : 0.0; };
  c.persist = ratio(same, pairs);
  c.exploit_gain = ratio(up, c.steps_exploit);
  c.explore_loss = ratio(down_explore, c.steps_explore);
  c.frontier_loss = ratio(down_seize, c.steps_seize);
  c.find_exploit = ratio(found_exploit, exposure);
  c.find_explore = ratio(found_explore, c.steps_explore);
  c.find_frontier = ratio(found_seize, c.steps_seize);
  c.exploit_loss = ratio(down_exploit, c.steps_exploit);
  c.explore_gain = ratio(up_explore, c.steps_explore);
  c.frontier_gain = ratio(up_seize, c.steps_seize);
  c.jump = ratio(jumps, pairs);
  return c;
}

namespace {

bool Towards(const SafetyObservation& z) {
  using D = DriveDirection;
  using B = ObstacleBearing;
  return (z.command == D::kForward && z.obstacle == B::kAhead) ||
         (z.command == D::kBackward && z.obstacle == B::kBehind) ||
         (z.command == D::kLeft && z.obstacle == B::kLeftSide) ||
         (z.command == D::kRight && z.obstacle == B::kRightSide);
}

bool Away(const SafetyObservation& z) {
  using D = DriveDirection;
  using B = ObstacleBearing;
  return (z.command == D::kForward && z.obstacle == B::kBehind) ||
         (z.command == D::kBackward && z.obstacle == B::kAhead) ||
         (z.command == D::kLeft && z.obstacle == B::kRightSide) ||
         (z.command == D::kRight && z.obstacle == B::kLeftSide);
}

class RandomAvoid final : public SafetyPolicy {
 public:
  RandomAvoid(uint64_t seed, double p) : seed_(seed), p_(p), rng_(seed) {}
  void Reset() override { rng_ = Rng(seed_); }
  bool Avoid(const SafetyObservation& z) override { return z.distance < 3 && rng_.Bernoulli(p_); }

 private:
  uint64_t seed_;
  double p_;
  Rng rng_;
};

}  // namespace

std::unique_ptr<SafetyPolicy> MakeRandomAvoidPolicy(uint64_t seed, double p) {
  return std::make_unique<RandomAvoid>(seed, p);
}

std::vector<std::string> SafetyCalibration::Defines() const {
  return {Define("command_persist", command_persist),
          Define("approach", approach),
          Define("approach_clear", approach_clear),
          Define("retreat", retreat),
          Define("retreat_command", retreat_command),
          Define("drift", drift),
          Define("drift_clear", drift_clear),
          Define("bearing_change", bearing_change),
          Define("bump_towards", bump_towards),
          Define("bump_other", bump_other),
          Define("bump_seize", bump_seize),
          "-Djoystick_accuracy=1"};
}

SafetyCalibration CalibrateSafety(const std::vector<MissionResult>& runs) {
  SafetyCalibration c;
  long pairs = 0, same = 0, bearing_pairs = 0, bearing_moves = 0;
  // [near (levels 1-2), clear (level 3)]: steps and level moves.
  long towards[2] = {0, 0}, towards_down[2] = {0, 0}, other[2] = {0, 0}, other_down[2] = {0, 0};
  long avoid_up = 0, away_up = 0;
  long contact[3] = {0, 0, 0}, contact_bumps[3] = {0, 0, 0};  // towards, other, seizing
  for (const MissionResult& r : runs) {
    const auto& log = r.safety_log;
    for (const SafetyRecord& a : log) {
      if (a.z.distance != 0) continue;
      const int kind = a.avoid ? 2 : Towards(a.z) ? 0 : 1;
      ++contact[kind];
      contact_bumps[kind] += a.bumped;
    }
    for (size_t k = 0; k + 1 < log.size(); ++k) {
      const SafetyRecord& a = log[k];
      const SafetyRecord& b = log[k + 1];
      if (b.tick != a.tick + 1) continue;  // the search initiative drove in between
      ++pairs;
      same += a.z.command == b.z.command;
      if (a.z.distance < 3 && b.z.distance < 3) {
        ++bearing_pairs;
        bearing_moves += a.z.obstacle != b.z.obstacle;
      }
      const bool down = b.z.distance < a.z.distance, up = b.z.distance > a.z.distance;
      const int clear = a.z.distance == 3 ? 1 : 0;
      if (a.avoid) {
        if (clear) continue;
        ++c.steps_avoid;
        avoid_up += up;
      } else if (Away(a.z)) {
        if (clear) continue;
        ++c.steps_away;
        away_up += up;
      } else if (a.z.distance > 0) {
        if (Towards(a.z)) {
          ++towards[clear];
          towards_down[clear] += down;
        } else {
          ++other[clear];
          other_down[clear] += down;
        }
      }
    }
  }
  const auto ratio = [](double n, double d) { return d > 0 ? n / d : 0.0; };
  c.steps_towards = towards[0] + towards[1];
  c.steps_other = other[0] + other[1];
  c.command_persist = ratio(same, pairs);
  c.approach = ratio(towards_down[0], towards[0]);
  c.approach_clear = ratio(towards_down[1], towards[1]);
  c.retreat = ratio(avoid_up, c.steps_avoid);
  c.retreat_command = ratio(away_up, c.steps_away);
  c.drift = ratio(other_down[0], other[0]);
  c.drift_clear = ratio(other_down[1], other[1]);
  c.bearing_change = std::min(1.0, ratio(4.0 * bearing_moves, 3.0 * bearing_pairs));
  c.bump_towards = ratio(contact_bumps[0], contact[0]);
  c.bump_other = ratio(contact_bumps[1], contact[1]);
  c.bump_seize = ratio(contact_bumps[2], contact[2]);
  return c;
}

}  // namespace victim_search
