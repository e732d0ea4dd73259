#include "core/visits.hpp"

namespace ipomdpc::core {

bool Visits::NodeVisited(int n) const {
  const int64_t base = static_cast<int64_t>(n) * num_states;
  for (int s = 0; s < num_states; ++s)
    if (index[base + s] >= 0) return true;
  return false;
}

Visits VisitedPairs(const ir::Model& m, const PolicyGraph& g, int64_t max_pairs) {
  const int S = m.num_states(), Z = m.num_observations(), N = g.num_nodes();
  Visits v;
  v.num_states = S;
  v.index.assign(static_cast<size_t>(N) * S, -1);
  v.edge_taken.assign(static_cast<size_t>(N) * Z, 0);
  auto visit = [&](int n, int s) {
    int32_t& k = v.index[static_cast<size_t>(n) * S + s];
    if (k >= 0) return;
    k = static_cast<int32_t>(v.pairs.size());
    v.pairs.emplace_back(n, s);
  };
  for (int s = 0; s < S; ++s)
    if (m.start[s] > 0) visit(g.start, s);
  for (size_t i = 0; i < v.pairs.size(); ++i) {
    if (max_pairs > 0 && static_cast<int64_t>(v.pairs.size()) > max_pairs) {
      v.index.clear();
      v.pairs.clear();
      v.edge_taken.clear();
      return v;
    }
    const auto [n, s] = v.pairs[i];
    const int a = g.action[n];
    const auto& T = m.T[a];
    const auto& O = m.O[a];
    for (int j = T.outerIndexPtr()[s]; j < T.outerIndexPtr()[s + 1]; ++j) {
      if (!(T.valuePtr()[j] > 0)) continue;
      const int s2 = T.innerIndexPtr()[j];
      for (int k = O.outerIndexPtr()[s2]; k < O.outerIndexPtr()[s2 + 1]; ++k) {
        if (!(O.valuePtr()[k] > 0)) continue;
        const int z = O.innerIndexPtr()[k];
        v.edge_taken[static_cast<size_t>(n) * Z + z] = 1;
        visit(g.Next(n, z), s2);
      }
    }
  }
  return v;
}

PolicyGraph PruneUnvisited(const ir::Model& m, const PolicyGraph& g, const Visits& visits, Visits* pruned) {
  if (visits.index.empty()) {
    if (pruned) *pruned = visits;
    return g;
  }
  const int Z = m.num_observations(), S = m.num_states(), N = g.num_nodes();
  auto taken = [&](int n, int z) { return visits.edge_taken[static_cast<size_t>(n) * Z + z] != 0; };
  // Breadth-first from the start over the edges taken (successors in observation order), as
  // RemoveUnreachable numbers nodes: the result is canonical.
  std::vector<int> order{g.start}, renumber(N, -1);
  renumber[g.start] = 0;
  for (size_t i = 0; i < order.size(); ++i)
    for (int z = 0; z < Z; ++z) {
      if (!taken(order[i], z)) continue;
      const int nx = g.Next(order[i], z);
      if (renumber[nx] < 0) {
        renumber[nx] = static_cast<int>(order.size());
        order.push_back(nx);
      }
    }
  PolicyGraph p;
  p.num_observations = Z;
  p.start = 0;
  const bool has_values = g.values.size() == static_cast<size_t>(N);
  for (int n : order) {
    p.action.push_back(g.action[n]);
    for (int z = 0; z < Z; ++z) p.next.push_back(taken(n, z) ? renumber[g.Next(n, z)] : 0);
    if (has_values) p.values.push_back(g.values[n]);
  }
  if (pruned) {
    const int M = p.num_nodes();
    pruned->num_states = S;
    pruned->pairs = visits.pairs;
    pruned->index.assign(static_cast<size_t>(M) * S, -1);
    pruned->edge_taken.assign(static_cast<size_t>(M) * Z, 0);
    for (auto& pr : pruned->pairs) {
      const int32_t k = visits.index[static_cast<size_t>(pr.first) * S + pr.second];
      pr.first = renumber[pr.first];
      pruned->index[static_cast<size_t>(pr.first) * S + pr.second] = k;
    }
    for (int i = 0; i < M; ++i)
      for (int z = 0; z < Z; ++z) pruned->edge_taken[static_cast<size_t>(i) * Z + z] = taken(order[i], z);
  }
  return p;
}

}  // namespace ipomdpc::core
