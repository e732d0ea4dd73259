#include "solve/point/improve.hpp"

#include <cmath>
#include <queue>
#include <unordered_map>
#include <utility>
#include <vector>

#include "solve/point/alpha_set.hpp"
#include "solve/point/belief.hpp"

namespace ipomdpc::solve::point {

namespace {

// True when a >= b pointwise.
bool Dominates(const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
  for (Eigen::Index i = 0, n = a.size(); i < n; ++i)
    if (a[i] < b[i]) return false;
  return true;
}

// The seed as plans in a fresh AlphaSet. AlphaSet::Add refuses a vector that a stored one
// dominates, so the dominated seed vectors (and all but the first of equal ones) are left out
// and the plans that name them name a dominating vector instead: still a lower bound on what
// the plan is worth. The vectors kept dominate none of each other, so each Add succeeds and
// the i-th kept vector gets id i.
void Seed(const ValueFunction& seed, int num_observations, AlphaSet* set) {
  const int n = static_cast<int>(seed.vectors.size());
  std::vector<int> rep(static_cast<size_t>(n));
  for (int i = 0; i < n; ++i) {
    rep[static_cast<size_t>(i)] = i;
    const Eigen::VectorXd& vi = seed.vectors[static_cast<size_t>(i)].values;
    for (int j = 0; j < n; ++j) {
      if (j == i) continue;
      const Eigen::VectorXd& vj = seed.vectors[static_cast<size_t>(j)].values;
      if (Dominates(vj, vi) && (j < i || !Dominates(vi, vj))) {
        rep[static_cast<size_t>(i)] = j;
        break;
      }
    }
  }
  // Domination with ties broken by index is a strict order: the chains end.
  auto resolve = [&](int i) {
    while (rep[static_cast<size_t>(i)] != i) i = rep[static_cast<size_t>(i)];
    return i;
  };
  std::vector<int64_t> id(static_cast<size_t>(n), -1);
  int64_t next_id = 0;
  for (int i = 0; i < n; ++i)
    if (rep[static_cast<size_t>(i)] == i) id[static_cast<size_t>(i)] = next_id++;
  for (int i = 0; i < n; ++i) {
    if (rep[static_cast<size_t>(i)] != i) continue;
    const AlphaVector& v = seed.vectors[static_cast<size_t>(i)];
    Alpha a;
    a.v = v.values;
    a.action = v.action;
    // The fallback: the successor most observations take (the others are listed).
    std::unordered_map<int64_t, int> count;
    std::vector<int64_t> target(static_cast<size_t>(num_observations), -1);
    for (int z = 0; z < num_observations; ++z) {
      const int s = z < static_cast<int>(v.successor.size()) ? v.successor[static_cast<size_t>(z)] : -1;
      if (s < 0) continue;
      target[static_cast<size_t>(z)] = id[static_cast<size_t>(resolve(s))];
      ++count[target[static_cast<size_t>(z)]];
    }
    a.fallback = id[static_cast<size_t>(i)];
    int most = 0;
    for (int z = 0; z < num_observations; ++z) {
      const int64_t t = target[static_cast<size_t>(z)];
      if (t >= 0 && (count[t] > most || (count[t] == most && t < a.fallback))) {
        most = count[t];
        a.fallback = t;
      }
    }
    for (int z = 0; z < num_observations; ++z) {
      const int64_t t = target[static_cast<size_t>(z)];
      if (t >= 0 && t != a.fallback) a.next.emplace_back(z, t);
    }
    set->Add(std::move(a));
  }
}

}  // namespace

ValueFunction ImproveAtBeliefs(const ir::Model& m, const ValueFunction& seed, const ValueFunction& guide,
                               const ImproveOptions& opts, ImproveReport* report) {
  PointModel pm(m, 1);
  const int A = pm.num_actions();
  AlphaSet set;
  Seed(seed, m.num_observations(), &set);

  // The beliefs, best first by discounted reach probability under the guide's policy.
  struct Item {
    double weight;
    int64_t seq;
    SparseBelief b;
  };
  auto later = [](const Item& x, const Item& y) { return x.weight != y.weight ? x.weight < y.weight : x.seq > y.seq; };
  std::priority_queue<Item, std::vector<Item>, decltype(later)> queue(later);
  std::vector<SparseBelief> beliefs;
  std::vector<std::vector<std::vector<Successor>>> succ;
  std::unordered_map<uint64_t, std::vector<int>> index;
  int64_t seq = 0, nonzeros = 0;
  queue.push({1.0, seq++, SparseBelief::FromDense(m.start)});
  while (!queue.empty() && static_cast<int>(beliefs.size()) < opts.max_beliefs &&
         nonzeros < opts.max_belief_nonzeros && !(opts.stop && opts.stop->ShouldStop())) {
    Item it = queue.top();
    queue.pop();
    auto& bucket = index[it.b.Hash()];
    bool seen = false;
    for (int i : bucket) seen = seen || beliefs[static_cast<size_t>(i)] == it.b;
    if (seen) continue;
    bucket.push_back(static_cast<int>(beliefs.size()));
    std::vector<std::vector<Successor>> s(static_cast<size_t>(A));
    for (int a = 0; a < A; ++a) {
      pm.Successors(it.b, a, &s[static_cast<size_t>(a)]);
      for (const auto& x : s[static_cast<size_t>(a)]) nonzeros += static_cast<int64_t>(x.b.nnz());
    }
    const int best = guide.BestAt(it.b);
    if (best >= 0)
      for (const auto& x : s[static_cast<size_t>(guide.vectors[static_cast<size_t>(best)].action)])
        queue.push({it.weight * x.p * pm.discount(), seq++, x.b});
    beliefs.push_back(std::move(it.b));
    succ.push_back(std::move(s));
  }

  ImproveReport r;
  r.beliefs = static_cast<int>(beliefs.size());
  r.start_value = set.Value(beliefs.front());
  // Every successor keeps its best-vector cache, so a backup compares only the vectors added
  // since it last looked.
  std::vector<std::vector<std::vector<BestCache>>> caches(succ.size());
  std::vector<std::vector<std::vector<SuccessorRef>>> refs(succ.size());
  for (size_t i = 0; i < succ.size(); ++i) {
    caches[i].resize(succ[i].size());
    refs[i].resize(succ[i].size());
    for (size_t a = 0; a < succ[i].size(); ++a) {
      caches[i][a].resize(succ[i][a].size());
      for (size_t k = 0; k < succ[i][a].size(); ++k) {
        const Successor& x = succ[i][a][k];
        refs[i][a].push_back({x.z, x.p, &x.b, &caches[i][a][k]});
      }
    }
  }
  std::vector<BestCache> cache(beliefs.size());
  while (r.sweeps < opts.max_sweeps && set.size() < opts.max_vectors && !(opts.stop && opts.stop->ShouldStop())) {
    double change = 0;
    for (size_t i = beliefs.size(); i-- > 0;) {
      const double old = set.Value(beliefs[i], &cache[i]);
      BackupResult b = set.Backup(pm, beliefs[i], refs[i], &cache[i]);
      const double gain = (b.value - old) / (1 + std::abs(old));
      if (gain > opts.tolerance) {
        change = std::max(change, gain);
        set.Add(std::move(b.alpha));
        ++r.vectors_added;
      }
      if (opts.stop && opts.stop->ShouldStop()) break;
    }
    ++r.sweeps;
    if (change <= opts.tolerance || set.Value(beliefs.front()) >= opts.target) break;
  }
  r.value = set.Value(beliefs.front());
  if (report) *report = r;
  // Only what the plans reach from the best vector at b0: the policy stage extracts and
  // evaluates every vector it is given.
  ValueFunction all = std::move(set).Export(pm.num_states(), pm.num_observations());
  const int root = all.BestAt(m.start);
  std::vector<int> position(all.vectors.size(), -1), order{root};
  position[static_cast<size_t>(root)] = 0;
  for (size_t k = 0; k < order.size(); ++k)
    for (int j : all.vectors[static_cast<size_t>(order[k])].successor)
      if (j >= 0 && position[static_cast<size_t>(j)] < 0) {
        position[static_cast<size_t>(j)] = static_cast<int>(order.size());
        order.push_back(j);
      }
  ValueFunction out;
  out.closed = all.closed;
  out.rooted = all.rooted;
  for (int i : order) {
    AlphaVector v = std::move(all.vectors[static_cast<size_t>(i)]);
    for (int& j : v.successor) j = j >= 0 ? position[static_cast<size_t>(j)] : -1;
    out.vectors.push_back(std::move(v));
  }
  return out;
}

}  // namespace ipomdpc::solve::point
