#include "calibration.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cstdlib>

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

}  // namespace victim_search
