#pragma once
// The policy graph (finite-state controller): what ships to the robot. One type used by every
// solver's output, by minimization, by exact evaluation and by the emitters.

#include <Eigen/Core>
#include <cstdint>
#include <optional>
#include <vector>

namespace ipomdpc::core {

struct PolicyGraph {
  int num_observations = 0;
  int start = 0;            ///< node for the model's start belief
  std::vector<int> action;  ///< per node
  /// node * num_observations + z -> successor node; always a valid node index (an observation
  /// that cannot occur after the node's action still names some node, usually the start).
  std::vector<int> next;
  /// Optional per-node value vector over states (alpha vector or exact controller value).
  std::vector<Eigen::VectorXd> values;

  int num_nodes() const { return static_cast<int>(action.size()); }
  int Next(int node, int z) const { return next[static_cast<size_t>(node) * num_observations + z]; }
};

}  // namespace ipomdpc::core
