#include "policy/minimize.hpp"

#include <algorithm>
#include <cmath>
#include <deque>

namespace ipomdpc::policy {

namespace {

// Nodes reachable from g.start, in breadth-first order (successors in observation order).
std::vector<int> ReachableBfs(const core::PolicyGraph& g) {
  std::vector<int> order;
  std::vector<char> seen(g.num_nodes(), 0);
  order.push_back(g.start);
  seen[g.start] = 1;
  for (size_t i = 0; i < order.size(); ++i) {
    for (int z = 0; z < g.num_observations; ++z) {
      int nx = g.Next(order[i], z);
      if (nx >= 0 && nx < g.num_nodes() && !seen[nx]) {
        seen[nx] = 1;
        order.push_back(nx);
      }
    }
  }
  return order;
}

// The quotient of g by `cls` (class per node, -1 for dropped nodes): each class takes the action,
// successors and values of its representative `rep[c]`, successors mapped to classes.
core::PolicyGraph Quotient(const core::PolicyGraph& g, const std::vector<int>& cls, const std::vector<int>& rep) {
  core::PolicyGraph q;
  q.num_observations = g.num_observations;
  const int k = static_cast<int>(rep.size());
  q.action.resize(k);
  q.next.resize(static_cast<size_t>(k) * g.num_observations);
  const bool has_values = g.values.size() == static_cast<size_t>(g.num_nodes());
  if (has_values) q.values.resize(k);
  for (int c = 0; c < k; ++c) {
    q.action[c] = g.action[rep[c]];
    for (int z = 0; z < g.num_observations; ++z)
      q.next[static_cast<size_t>(c) * g.num_observations + z] = cls[g.Next(rep[c], z)];
    if (has_values) q.values[c] = g.values[rep[c]];
  }
  q.start = cls[g.start];
  return q;
}

// Restricts g to its reachable nodes, renumbered in breadth-first order from the start (start = 0).
core::PolicyGraph CanonicalReachable(const core::PolicyGraph& g) {
  std::vector<int> order = ReachableBfs(g);
  std::vector<int> cls(g.num_nodes(), -1);
  for (size_t i = 0; i < order.size(); ++i) cls[order[i]] = static_cast<int>(i);
  return Quotient(g, cls, order);
}

// Hopcroft partition refinement on a complete, reachable graph. Returns a block id per node,
// with the coarsest partition in which nodes of one block have the same action and, for every
// observation, successors in the same block.
std::vector<int> CoarsestPartition(const core::PolicyGraph& g) {
  const int n = g.num_nodes(), Z = g.num_observations;
  // Inverse transitions, CSR per observation: preds of q under z.
  std::vector<std::vector<int>> inv_start(Z, std::vector<int>(n + 1, 0)), inv(Z, std::vector<int>(n));
  for (int z = 0; z < Z; ++z) {
    for (int p = 0; p < n; ++p) ++inv_start[z][g.Next(p, z) + 1];
    for (int q = 0; q < n; ++q) inv_start[z][q + 1] += inv_start[z][q];
    std::vector<int> fill(inv_start[z].begin(), inv_start[z].end() - 1);
    for (int p = 0; p < n; ++p) inv[z][fill[g.Next(p, z)]++] = p;
  }
  // Partition data: elems grouped by block; block b holds elems[first[b], last[b]).
  std::vector<int> elems(n), pos(n), block(n), first, last, marked;
  {
    std::vector<int> by_action(n);
    for (int i = 0; i < n; ++i) by_action[i] = i;
    std::stable_sort(by_action.begin(), by_action.end(),
                     [&](int x, int y) { return g.action[x] < g.action[y]; });
    for (int i = 0; i < n; ++i) {
      int v = by_action[i];
      if (i == 0 || g.action[v] != g.action[by_action[i - 1]]) {
        first.push_back(i);
        last.push_back(i);
        marked.push_back(0);
      }
      elems[i] = v;
      pos[v] = i;
      block[v] = static_cast<int>(first.size()) - 1;
      ++last.back();
    }
  }
  std::vector<char> in_work(first.size(), 1);
  std::deque<int> work;
  for (size_t b = 0; b < first.size(); ++b) work.push_back(static_cast<int>(b));
  std::vector<int> touched, splitter;
  while (!work.empty()) {
    const int c = work.front();
    work.pop_front();
    in_work[c] = 0;
    splitter.assign(elems.begin() + first[c], elems.begin() + last[c]);
    for (int z = 0; z < Z; ++z) {
      touched.clear();
      for (int q : splitter) {
        for (int k = inv_start[z][q]; k < inv_start[z][q + 1]; ++k) {
          const int p = inv[z][k];
          const int b = block[p];
          const int target = first[b] + marked[b];
          if (pos[p] < target) continue;  // already marked
          if (marked[b] == 0) touched.push_back(b);
          const int other = elems[target];
          std::swap(elems[pos[p]], elems[target]);
          pos[other] = pos[p];
          pos[p] = target;
          ++marked[b];
        }
      }
      std::sort(touched.begin(), touched.end());  // deterministic block numbering
      for (int b : touched) {
        const int m = marked[b];
        marked[b] = 0;
        if (m == last[b] - first[b]) continue;
        // Split: the marked prefix becomes a new block.
        const int nb = static_cast<int>(first.size());
        first.push_back(first[b]);
        last.push_back(first[b] + m);
        marked.push_back(0);
        in_work.push_back(0);
        first[b] += m;
        for (int i = first[nb]; i < last[nb]; ++i) block[elems[i]] = nb;
        if (in_work[b]) {
          in_work[nb] = 1;
          work.push_back(nb);
        } else {
          const int smaller = (last[nb] - first[nb]) <= (last[b] - first[b]) ? nb : b;
          in_work[smaller] = 1;
          work.push_back(smaller);
        }
      }
    }
  }
  return block;
}

// max_s |a(s) - b(s)| <= tol, stopping at the first entry past it (no temporary: on
// search_and_safety's 10,297-node graph the difference vectors took 48 s).
bool WithinTolerance(const Eigen::VectorXd& a, const Eigen::VectorXd& b, double tol) {
  const double* pa = a.data();
  const double* pb = b.data();
  for (Eigen::Index i = 0, n = a.size(); i < n; ++i)
    if (!(std::abs(pa[i] - pb[i]) <= tol)) return false;
  return true;
}

}  // namespace

core::PolicyGraph RemoveUnreachable(const core::PolicyGraph& g) { return CanonicalReachable(g); }

core::PolicyGraph Minimize(const core::PolicyGraph& g0, const MinimizeOptions& opts) {
  core::PolicyGraph g = CanonicalReachable(g0);
  const int n = g.num_nodes();
  if (opts.merge_tolerance && g.values.size() == static_cast<size_t>(n)) {
    // Greedy clustering in canonical order: a node joins the first earlier representative with the
    // same action whose value vector is within the tolerance (max norm), else starts a cluster.
    const double tol = *opts.merge_tolerance;
    std::vector<int> cls(n, -1), rep;
    bool cut = false;
    int64_t compared = 0;  // value vectors compared since the last poll of the clock
    for (int v = 0; v < n && !cut; ++v) {
      if (opts.stop && compared > 4096) {
        compared = 0;
        cut = opts.stop->ShouldStop();
      }
      compared += static_cast<int64_t>(rep.size());
      for (size_t c = 0; c < rep.size(); ++c) {
        const int r = rep[c];
        if (g.action[r] == g.action[v] && g.values[r].size() == g.values[v].size() &&
            WithinTolerance(g.values[r], g.values[v], tol)) {
          cls[v] = static_cast<int>(c);
          break;
        }
      }
      if (cls[v] < 0) {
        cls[v] = static_cast<int>(rep.size());
        rep.push_back(v);
      }
    }
    if (cut) {
      if (opts.merge_cut) *opts.merge_cut = true;
    } else {
      g = CanonicalReachable(Quotient(g, cls, rep));
    }
  }
  // Exact minimization: blocks of the coarsest stable partition; representative = lowest node
  // in canonical order; then renumber canonically.
  std::vector<int> block = CoarsestPartition(g);
  std::vector<int> cls(g.num_nodes(), -1), rep, block_class(g.num_nodes(), -1);
  for (int v = 0; v < g.num_nodes(); ++v) {
    if (block_class[block[v]] < 0) {
      block_class[block[v]] = static_cast<int>(rep.size());
      rep.push_back(v);
    }
    cls[v] = block_class[block[v]];
  }
  return CanonicalReachable(Quotient(g, cls, rep));
}

}  // namespace ipomdpc::policy
