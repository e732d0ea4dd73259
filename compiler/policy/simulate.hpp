#pragma once
// Monte Carlo simulation of a policy on a model: the discounted return over a fixed number of
// steps, with a 95% confidence interval (Student's t). Runs are independent; run i draws from its
// own random stream seeded from (root seed, i), so results are the same for every thread count.

#include <cstdint>

#include "diag/diagnostic.hpp"
#include "ir/model.hpp"
#include "core/policy_graph.hpp"
#include "core/value_function.hpp"

namespace ipomdpc::policy {

struct SimulateOptions {
  int runs = 1000;
  int steps = 100;
  uint64_t seed = 1;
  int threads = 0;  ///< 0 = hardware concurrency
};

struct SimulationResult {
  int runs = 0, steps = 0;
  double mean = 0, stddev = 0;     ///< of the per-run discounted return
  double ci_low = 0, ci_high = 0;  ///< 95% confidence interval for the mean
};

/// A policy graph: act per node, move along the observed edge.
diag::Expected<SimulationResult> Simulate(const ir::Model& m, const core::PolicyGraph& g,
                                          const SimulateOptions& opts);

/// An alpha-vector policy: track the belief, act as the best vector at it.
diag::Expected<SimulationResult> Simulate(const ir::Model& m, const core::ValueFunction& vf,
                                          const SimulateOptions& opts);

/// The seed of run `run` given the root seed (SplitMix64 of both).
uint64_t RunSeed(uint64_t root, uint64_t run);

}  // namespace ipomdpc::policy
