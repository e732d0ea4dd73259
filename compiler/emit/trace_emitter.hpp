#pragma once
// A replay trace: observation sequences sampled by simulating the model under the policy graph,
// with the action the graph prescribes after each observation, as the compiler computes it from
// its own graph (PolicyGraph::Next). Generated headers, the firmware example and the golden
// tests replay the observations through the runtime and must reproduce the actions.
//
// Format (text, one tick per line):
//   # comment lines
//   start <action index>                   the start node's action
//   <observation index> <action index>     after each tick
//   reset <action index>                   a new episode (runtime.reset())
// Every `bad_every`-th tick uses an out-of-range observation index (>= |Z|): the expected action
// is then the safe action and the node is kept (the runtime's documented fallback).

#include <cstdint>
#include <string>

#include "diag/diagnostic.hpp"
#include "ir/model.hpp"
#include "core/policy_graph.hpp"

namespace ipomdpc::emit {

struct TraceOptions {
  int episodes = 4;
  int steps = 50;      ///< per episode
  uint64_t seed = 1;
  int bad_every = 17;  ///< 0: no out-of-range observations
  int safe_action = 0;
};

diag::Expected<std::string> EmitTrace(const ir::Model& m, const core::PolicyGraph& g, const TraceOptions& opts);

}  // namespace ipomdpc::emit
