#include "policy/minimize.hpp"

#include <gtest/gtest.h>

#include <map>
#include <random>

namespace ipomdpc::policy {
namespace {

// Moore-style refinement by signatures until stable: O(n^2 Z) and obviously right; the oracle
// for Hopcroft. Returns the number of classes among the nodes reachable from the start.
int NaiveClassCount(const core::PolicyGraph& g) {
  const int n = g.num_nodes();
  std::vector<char> reach(n, 0);
  std::vector<int> stack{g.start};
  reach[g.start] = 1;
  while (!stack.empty()) {
    int v = stack.back();
    stack.pop_back();
    for (int z = 0; z < g.num_observations; ++z)
      if (!reach[g.Next(v, z)]) {
        reach[g.Next(v, z)] = 1;
        stack.push_back(g.Next(v, z));
      }
  }
  std::vector<int> cls(n);
  for (int v = 0; v < n; ++v) cls[v] = g.action[v];
  for (;;) {
    std::map<std::vector<int>, int> ids;
    std::vector<int> next_cls(n);
    for (int v = 0; v < n; ++v) {
      std::vector<int> sig{cls[v]};
      for (int z = 0; z < g.num_observations; ++z) sig.push_back(cls[g.Next(v, z)]);
      next_cls[v] = ids.emplace(sig, static_cast<int>(ids.size())).first->second;
    }
    std::vector<int> a = cls, b = next_cls;
    std::sort(a.begin(), a.end());
    std::sort(b.begin(), b.end());
    bool stable = std::unique(a.begin(), a.end()) - a.begin() == std::unique(b.begin(), b.end()) - b.begin();
    cls = next_cls;
    if (stable) break;
  }
  std::vector<int> seen;
  for (int v = 0; v < n; ++v)
    if (reach[v]) seen.push_back(cls[v]);
  std::sort(seen.begin(), seen.end());
  return static_cast<int>(std::unique(seen.begin(), seen.end()) - seen.begin());
}

// Two copies of "listen, then open the opposite door" that point into each other, plus an
// unreachable node: behaviourally there are 3 nodes.
TEST(Minimize, MergesDuplicatedCyclesAndDropsUnreachable) {
  core::PolicyGraph g;
  g.num_observations = 2;
  //           0  1  2  3  4  5  6
  g.action = {0, 2, 1, 0, 2, 1, 1};
  g.next = {1, 2, /*1*/ 3, 3, /*2*/ 3, 0, /*3*/ 4, 5, /*4*/ 0, 0, /*5*/ 3, 3, /*6*/ 0, 0};
  g.start = 0;
  core::PolicyGraph m = Minimize(g);
  ASSERT_EQ(m.num_nodes(), 3);
  EXPECT_EQ(m.start, 0);
  EXPECT_EQ(m.action, (std::vector<int>{0, 2, 1}));
  EXPECT_EQ(m.next, (std::vector<int>{1, 2, 0, 0, 0, 0}));
}

TEST(Minimize, DifferentActionsStayApart) {
  core::PolicyGraph g;
  g.num_observations = 1;
  g.action = {0, 0, 1};
  g.next = {1, 2, 0};  // a chain 0 -> 1 -> 2 -> 0: 0 and 1 differ by their successors
  core::PolicyGraph m = Minimize(g);
  EXPECT_EQ(m.num_nodes(), 3);
}

TEST(Minimize, StartNotZeroIsRenumberedCanonically) {
  core::PolicyGraph g;
  g.num_observations = 2;
  g.action = {1, 0, 0};
  g.next = {0, 0, 0, 2, 0, 1};
  g.start = 2;  // 2 -> (0, 1); 1 -> (0, 2): nodes 1 and 2 are equivalent
  core::PolicyGraph m = Minimize(g);
  ASSERT_EQ(m.num_nodes(), 2);
  EXPECT_EQ(m.start, 0);
  EXPECT_EQ(m.action, (std::vector<int>{0, 1}));
  EXPECT_EQ(m.next, (std::vector<int>{1, 0, 1, 1}));  // {2,1} -> (0, {2,1}); 0 -> (0, 0)
}

TEST(Minimize, AgreesWithNaiveRefinementOnRandomGraphs) {
  std::mt19937 rng(7);
  for (int trial = 0; trial < 300; ++trial) {
    core::PolicyGraph g;
    const int n = 1 + static_cast<int>(rng() % 60);
    g.num_observations = 1 + static_cast<int>(rng() % 3);
    const int actions = 1 + static_cast<int>(rng() % 3);
    // Few distinct successors make many equivalences.
    const int span = 1 + static_cast<int>(rng() % n);
    for (int v = 0; v < n; ++v) {
      g.action.push_back(static_cast<int>(rng() % actions));
      for (int z = 0; z < g.num_observations; ++z) g.next.push_back(static_cast<int>(rng() % span));
    }
    g.start = static_cast<int>(rng() % n);
    core::PolicyGraph m = Minimize(g);
    ASSERT_EQ(m.num_nodes(), NaiveClassCount(g)) << "trial " << trial;
    // Minimal graphs are fixed points, and the result is canonical.
    core::PolicyGraph again = Minimize(m);
    EXPECT_EQ(again.action, m.action);
    EXPECT_EQ(again.next, m.next);
    EXPECT_EQ(NaiveClassCount(m), m.num_nodes());
  }
}

TEST(Minimize, MergeToleranceMergesCloseValueVectors) {
  core::PolicyGraph g;
  g.num_observations = 1;
  g.action = {0, 0, 0};
  g.next = {1, 2, 2};  // a chain into a self-loop: exact minimization already merges all (same action)
  g.values = {Eigen::Vector2d(1, 1), Eigen::Vector2d(1.05, 1), Eigen::Vector2d(3, 3)};
  EXPECT_EQ(Minimize(g).num_nodes(), 1);
  // 0 -> (1, 2), 1 -> (2, 2), 2 -> (0, 0): 0 and 1 differ on observation 0 (1 vs 2, whose actions
  // differ), so exact minimization keeps 3; a tolerance of 0.1 merges 0 and 1 (representative 0).
  g.num_observations = 2;
  g.action = {0, 0, 1};
  g.next = {1, 2, 2, 2, 0, 0};
  EXPECT_EQ(Minimize(g).num_nodes(), 3);
  MinimizeOptions o;
  o.merge_tolerance = 0.1;
  core::PolicyGraph m = Minimize(g, o);
  EXPECT_EQ(m.num_nodes(), 2);
  EXPECT_EQ(m.next, (std::vector<int>{0, 1, 0, 0}));
  o.merge_tolerance = 0.01;
  EXPECT_EQ(Minimize(g, o).num_nodes(), 3);
}

// Stopped, the merge is given up (said in merge_cut) and the graph is minimized exactly; not
// stopped, the same graph merges. A ring of 300 nodes with an aperiodic sequence of actions (no
// two equivalent), values close in pairs: the merge compares each node with the clusters so far
// (past its first poll of the clock).
TEST(Minimize, MergeStoppedGivesTheExactMinimization) {
  core::PolicyGraph g;
  g.num_observations = 1;
  const int n = 300;
  for (int v = 0; v < n; ++v) {
    g.action.push_back(static_cast<int>((static_cast<uint64_t>(v) * 2654435761u >> 7) % 2));
    g.next.push_back((v + 1) % n);
    g.values.push_back(Eigen::Vector2d(v / 2, 1e-3 * (v % 2)));
  }
  const core::PolicyGraph exact = Minimize(g);
  MinimizeOptions o;
  o.merge_tolerance = 0.5;
  bool cut = false;
  o.merge_cut = &cut;
  const core::StopControl running(std::nullopt);
  o.stop = &running;
  EXPECT_LT(Minimize(g, o).num_nodes(), exact.num_nodes());
  EXPECT_FALSE(cut);
  const core::StopControl expired(0.0);
  o.stop = &expired;
  const core::PolicyGraph m = Minimize(g, o);
  EXPECT_TRUE(cut);
  EXPECT_EQ(m.num_nodes(), exact.num_nodes());
  EXPECT_EQ(m.next, exact.next);
  EXPECT_EQ(m.action, exact.action);
}

}  // namespace
}  // namespace ipomdpc::policy
