#pragma once
// The Monte Carlo experiment: operators x conditions x runs, the same seeds across conditions,
// spread over worker threads; results land in a fixed slot per run, so they never depend on the
// thread count.

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "mission.hpp"
#include "policy.hpp"

namespace victim_search {

struct Condition {
  std::string name;  // "teleoperation", "mixed-initiative", ...
  std::function<std::unique_ptr<Policy>()> make_policy;
  /// The safety initiative beside the search policy (empty: none).
  std::function<std::unique_ptr<SafetyPolicy>()> make_safety = {};
  /// One policy for both initiatives, instead of make_policy and make_safety (empty: none).
  std::function<std::unique_ptr<CombinedPolicy>()> make_combined = {};
};

struct ExperimentConfig {
  MissionConfig mission;
  std::vector<OperatorKind> operators{OperatorKind::kNovice, OperatorKind::kIntermediate,
                                      OperatorKind::kExpert};
  std::vector<Condition> conditions;
  int runs = 30;
  uint64_t seed = 1;
  int threads = 2;
};

struct ExperimentResults {
  // results[o][c][r]: operator o, condition c, run r (seed = RunSeed(config.seed, r)).
  std::vector<std::vector<std::vector<MissionResult>>> results;
};

inline uint64_t RunSeed(uint64_t root, int run) { return root * 1000 + static_cast<uint64_t>(run); }

ExperimentResults RunExperiment(const ExperimentConfig& config);

}  // namespace victim_search
