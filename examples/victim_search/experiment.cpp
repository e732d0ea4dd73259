#include "experiment.hpp"

#include <atomic>
#include <thread>

namespace victim_search {

ExperimentResults RunExperiment(const ExperimentConfig& config) {
  const size_t no = config.operators.size(), nc = config.conditions.size(),
               nr = static_cast<size_t>(config.runs);
  ExperimentResults out;
  out.results.assign(no, std::vector<std::vector<MissionResult>>(nc, std::vector<MissionResult>(nr)));
  const size_t jobs = no * nc * nr;
  std::atomic<size_t> next{0};
  const auto worker = [&] {
    for (size_t j = next++; j < jobs; j = next++) {
      const size_t o = j / (nc * nr), c = (j / nr) % nc, r = j % nr;
      std::unique_ptr<Policy> policy = config.conditions[c].make_policy();
      std::unique_ptr<SafetyPolicy> safety =
          config.conditions[c].make_safety ? config.conditions[c].make_safety() : nullptr;
      std::unique_ptr<CombinedPolicy> combined =
          config.conditions[c].make_combined ? config.conditions[c].make_combined() : nullptr;
      out.results[o][c][r] = RunMission(config.mission, config.operators[o], *policy,
                                        RunSeed(config.seed, static_cast<int>(r)), {}, safety.get(), combined.get());
    }
  };
  const int threads = std::max(1, config.threads);
  std::vector<std::thread> pool;
  for (int t = 1; t < threads; ++t) pool.emplace_back(worker);
  worker();
  for (std::thread& t : pool) t.join();
  return out;
}

}  // namespace victim_search
