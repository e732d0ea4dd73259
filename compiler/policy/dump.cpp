#include "policy/dump.hpp"

#include <map>
#include <vector>

namespace ipomdpc::policy {

std::string DumpPolicy(const ir::Model& m, const Certified& c) {
  const core::PolicyGraph& g = c.graph;
  std::string out = "ipomdpc-policy 1\n";
  out += "nodes " + std::to_string(g.num_nodes()) + " (extracted " + std::to_string(c.extracted_nodes) +
         ", minimized " + std::to_string(c.minimized_nodes) + ")\n";
  out += "start " + std::to_string(g.start) + "\n";
  if (c.certified_value)
    out += "certified value " + ir::FormatDouble(*c.certified_value) + "\n";
  else if (c.value_bounds)
    out += "certified value in [" + ir::FormatDouble(c.value_bounds->first) + ", " +
           ir::FormatDouble(c.value_bounds->second) + "]\n";
  else
    out += "certified value none\n";
  if (c.value_lost) out += "value lost by merging " + ir::FormatDouble(*c.value_lost) + "\n";
  const bool has_values = g.values.size() == static_cast<size_t>(g.num_nodes());
  for (int n = 0; n < g.num_nodes(); ++n) {
    out += "node " + std::to_string(n) + " " + m.actions[static_cast<size_t>(g.action[static_cast<size_t>(n)])] + "\n";
    std::vector<int> order;                  // targets by first observation
    std::map<int, std::vector<int>> by_target;  // target -> observations
    for (int z = 0; z < g.num_observations; ++z) {
      auto& zs = by_target[g.Next(n, z)];
      if (zs.empty()) order.push_back(g.Next(n, z));
      zs.push_back(z);
    }
    for (int target : order) {
      const auto& zs = by_target[target];
      std::string on;
      if (zs.size() == static_cast<size_t>(g.num_observations)) {
        on = "every observation";
      } else {
        for (size_t i = 0; i < zs.size(); ++i) on += (i ? ", " : "") + m.observations[static_cast<size_t>(zs[i])];
      }
      out += "  -> " + std::to_string(target) + " on " + on + "\n";
    }
    if (has_values) {
      std::string line;
      const auto& v = g.values[static_cast<size_t>(n)];
      for (Eigen::Index s = 0; s < v.size(); ++s)
        line += (s ? ", " : "") + m.states[static_cast<size_t>(s)] + " " + ir::FormatDouble(v[s]);
      out += "  values " + line + "\n";
    }
  }
  return out;
}

}  // namespace ipomdpc::policy
