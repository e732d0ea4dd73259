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

namespace {

double Ratio(double n, double d) { return d > 0 ? n / d : 0.0; }

// The search model's counts over consecutive decisions (or ticks) (k, k+1): z(k), z(k+1) and
// whether the robot held the search at k.
struct SearchCounts {
  Calibration c;
  long pairs = 0, same = 0, up = 0, down_explore = 0, down_seize = 0;
  long down_exploit = 0, up_explore = 0, up_seize = 0, jumps = 0;
  long found_exploit = 0, found_explore = 0, found_seize = 0;
  double exposure = 0;
  int levels = 10;

  void Add(const Observation& a, const Observation& b, bool seized) {
    ++pairs;
    same += a.a_h == b.a_h;
    jumps += std::abs(b.s_e - a.s_e) >= 2;
    if (seized) {
      ++c.steps_seize;
      down_seize += b.s_e < a.s_e;
      up_seize += b.s_e > a.s_e;
      found_seize += b.s_v;
    } else if (a.a_h == HumanAction::kExploit) {
      ++c.steps_exploit;
      up += b.s_e > a.s_e;
      down_exploit += b.s_e < a.s_e;
      found_exploit += b.s_v;
      exposure += static_cast<double>(levels - a.s_e) / levels;
    } else {
      ++c.steps_explore;
      down_explore += b.s_e < a.s_e;
      up_explore += b.s_e > a.s_e;
      found_explore += b.s_v;
    }
  }
  Calibration Result() const {
    Calibration r = c;
    r.persist = Ratio(same, pairs);
    r.exploit_gain = Ratio(up, c.steps_exploit);
    r.explore_loss = Ratio(down_explore, c.steps_explore);
    r.frontier_loss = Ratio(down_seize, c.steps_seize);
    r.find_exploit = Ratio(found_exploit, exposure);
    r.find_explore = Ratio(found_explore, c.steps_explore);
    r.find_frontier = Ratio(found_seize, c.steps_seize);
    r.exploit_loss = Ratio(down_exploit, c.steps_exploit);
    r.explore_gain = Ratio(up_explore, c.steps_explore);
    r.frontier_gain = Ratio(up_seize, c.steps_seize);
    r.jump = Ratio(jumps, pairs);
    return r;
  }
};

}  // namespace

Calibration Calibrate(const std::vector<MissionResult>& runs, int levels) {
  SearchCounts n;
  n.levels = levels;
  for (const MissionResult& r : runs) {
    const auto& log = r.decision_log;
    for (size_t k = 0; k + 1 < log.size(); ++k) n.Add(log[k].z, log[k + 1].z, log[k].a_r == RobotAction::kSeize);
  }
  return n.Result();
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

// The safety model's counts over consecutive ticks (k, k+1) (SafetyCalibration's definitions).
struct SafetyCounts {
  SafetyCalibration c;
  long pairs = 0, same = 0, bearing_pairs = 0, bearing_moves = 0;
  // [near (levels 1-2), clear (level 3)]: steps and level moves.
  long towards[2] = {0, 0}, towards_down[2] = {0, 0}, other[2] = {0, 0}, other_down[2] = {0, 0};
  long avoid_up = 0, away_up = 0;
  long contact[3] = {0, 0, 0}, contact_bumps[3] = {0, 0, 0};  // towards, other, steering away

  /// Every pair: the command's and the nearest obstacle's persistence.
  void Persistence(const SafetyObservation& a, const SafetyObservation& b) {
    ++pairs;
    same += a.command == b.command;
    if (a.distance < 3 && b.distance < 3) {
      ++bearing_pairs;
      bearing_moves += a.obstacle != b.obstacle;
    }
  }
  /// A pair whose first tick followed the operator's command or steered away from the obstacle.
  void Motion(const SafetyObservation& a, const SafetyObservation& b, bool avoid) {
    const bool down = b.distance < a.distance, up = b.distance > a.distance;
    const int clear = a.distance == 3 ? 1 : 0;
    if (avoid) {
      if (clear) return;
      ++c.steps_avoid;
      avoid_up += up;
    } else if (Away(a)) {
      if (clear) return;
      ++c.steps_away;
      away_up += up;
    } else if (a.distance > 0) {
      if (Towards(a)) {
        ++towards[clear];
        towards_down[clear] += down;
      } else {
        ++other[clear];
        other_down[clear] += down;
      }
    }
  }
  /// A tick in contact (level 0), following or steering away, and whether it bumped.
  void Contact(const SafetyObservation& z, bool avoid, bool bumped) {
    if (z.distance != 0) return;
    const int kind = avoid ? 2 : Towards(z) ? 0 : 1;
    ++contact[kind];
    contact_bumps[kind] += bumped;
  }
  SafetyCalibration Result() const {
    SafetyCalibration r = c;
    r.steps_towards = towards[0] + towards[1];
    r.steps_other = other[0] + other[1];
    r.command_persist = Ratio(same, pairs);
    r.approach = Ratio(towards_down[0], towards[0]);
    r.approach_clear = Ratio(towards_down[1], towards[1]);
    r.retreat = Ratio(avoid_up, c.steps_avoid);
    r.retreat_command = Ratio(away_up, c.steps_away);
    r.drift = Ratio(other_down[0], other[0]);
    r.drift_clear = Ratio(other_down[1], other[1]);
    r.bearing_change = std::min(1.0, Ratio(4.0 * bearing_moves, 3.0 * bearing_pairs));
    r.bump_towards = Ratio(contact_bumps[0], contact[0]);
    r.bump_other = Ratio(contact_bumps[1], contact[1]);
    r.bump_seize = Ratio(contact_bumps[2], contact[2]);
    return r;
  }
};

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

std::vector<std::string> CombinedCalibration::Defines() const {
  std::vector<std::string> out = search.Defines();
  for (const auto& [name, v] :
       {std::pair<const char*, double>{"command_persist", safety.command_persist}, {"approach", safety.approach},
        {"approach_clear", safety.approach_clear}, {"retreat", safety.retreat},
        {"retreat_command", safety.retreat_command}, {"retreat_seize", retreat_seize},
        {"approach_seize", approach_seize}, {"drift", safety.drift}, {"drift_clear", safety.drift_clear},
        {"bearing_change", safety.bearing_change}, {"bump_towards", safety.bump_towards},
        {"bump_other", safety.bump_other}, {"bump_avoid", bump_avoid}, {"bump_seize", safety.bump_seize}})
    out.push_back(Define(name, v));
  out.push_back("-Djoystick_accuracy=1");
  return out;
}

CombinedCalibration CalibrateCombined(const std::vector<MissionResult>& runs, int levels) {
  SearchCounts search;
  search.levels = levels;
  SafetyCounts safety;
  long seize_low = 0, seize_up = 0, seize_high = 0, seize_down = 0, seize_contact = 0, seize_bumps = 0;
  for (const MissionResult& r : runs) {
    const auto& log = r.tick_log;
    for (const TickRecord& a : log) {
      if (a.action != CombinedAction::kSeize) {
        safety.Contact(a.z.safety, a.action == CombinedAction::kAvoid, a.bumped);
      } else if (a.z.safety.distance == 0) {
        ++seize_contact;
        seize_bumps += a.bumped;
      }
    }
    for (size_t k = 0; k + 1 < log.size(); ++k) {
      const TickRecord& a = log[k];
      const TickRecord& b = log[k + 1];
      if (b.tick != a.tick + 1) continue;
      const bool seized = a.action == CombinedAction::kSeize;
      search.Add(a.z.search, b.z.search, seized);  // avoiding keeps the operator's search mode
      safety.Persistence(a.z.safety, b.z.safety);
      if (!seized) {
        safety.Motion(a.z.safety, b.z.safety, a.action == CombinedAction::kAvoid);
        continue;
      }
      const int d = a.z.safety.distance, d2 = b.z.safety.distance;
      if (d < 3) ++seize_low, seize_up += d2 > d;
      if (d > 0) ++seize_high, seize_down += d2 < d;
    }
  }
  CombinedCalibration c;
  c.search = search.Result();
  c.safety = safety.Result();
  c.ticks = safety.pairs;
  c.bump_avoid = c.safety.bump_seize;  // the safety model's "seize" is steering away
  c.safety.bump_seize = Ratio(seize_bumps, seize_contact);
  c.retreat_seize = Ratio(seize_up, seize_low);
  c.approach_seize = Ratio(seize_down, seize_high);
  return c;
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
  SafetyCounts n;
  for (const MissionResult& r : runs) {
    const auto& log = r.safety_log;
    for (const SafetyRecord& a : log) n.Contact(a.z, a.avoid, a.bumped);
    for (size_t k = 0; k + 1 < log.size(); ++k) {
      const SafetyRecord& a = log[k];
      const SafetyRecord& b = log[k + 1];
      if (b.tick != a.tick + 1) continue;  // the search initiative drove in between
      n.Persistence(a.z, b.z);
      n.Motion(a.z, b.z, a.avoid);
    }
  }
  return n.Result();
}

}  // namespace victim_search
