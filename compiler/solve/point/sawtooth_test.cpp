// The sawtooth bound's caches against its definition: a cached value must be what the bound
// computes from scratch, to the bit, after new points, corner changes (which raise some points'
// excess and leave the others': a cache keeps its minimum only when its point's support holds
// none of the changed corners) and removals, and both must be the formula evaluated directly.
#include "solve/point/sawtooth.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

#include "support/lcg.hpp"

namespace ipomdpc::solve::point {
namespace {

using testing::Lcg;

// A belief on a random support of 2..max_nnz states (a vertex would be a corner), entries in
// state order.
SparseBelief RandomBelief(Lcg& rng, int S, int max_nnz) {
  std::vector<double> dense(static_cast<size_t>(S), 0.0);
  const int n = 2 + rng.Below(max_nnz - 1);
  const int first = rng.Below(S);
  dense[static_cast<size_t>(first)] = 0.1 + rng.Uniform();
  dense[static_cast<size_t>((first + 1 + rng.Below(S - 1)) % S)] = 0.1 + rng.Uniform();
  for (int k = 2; k < n; ++k) dense[static_cast<size_t>(rng.Below(S))] += 0.1 + rng.Uniform();
  double sum = 0;
  for (double d : dense) sum += d;
  SparseBelief b;
  for (int s = 0; s < S; ++s)
    if (dense[static_cast<size_t>(s)] > 0) {
      b.idx.push_back(s);
      b.val.push_back(dense[static_cast<size_t>(s)] / sum);
    }
  return b;
}

struct RefPoint {
  SparseBelief b;
  double v;
};

// U(b) = c.b + min(0, min_i (v_i - c.b_i) min_{s in supp b_i} b(s) / b_i(s)), points with a
// non-negative excess left out, as the class states it.
double Formula(const Eigen::VectorXd& c, const std::vector<RefPoint>& pts, const SparseBelief& b) {
  std::vector<double> dense(static_cast<size_t>(c.size()), 0.0);
  for (size_t k = 0; k < b.idx.size(); ++k) dense[static_cast<size_t>(b.idx[k])] = b.val[k];
  double best = 0;
  for (const auto& p : pts) {
    const double excess = p.v - p.b.Dot(c);
    if (excess >= 0) continue;
    double ratio = std::numeric_limits<double>::infinity();
    for (size_t k = 0; k < p.b.idx.size(); ++k)
      ratio = std::min(ratio, dense[static_cast<size_t>(p.b.idx[k])] / p.b.val[k]);
    best = std::min(best, excess * ratio);
  }
  return b.Dot(c) + best;
}

TEST(Sawtooth, CachesStayExactThroughCornerChanges) {
  const int S = 24;
  Lcg rng{11};
  Eigen::VectorXd corners = Eigen::VectorXd::Constant(S, 10.0);
  SawtoothUpperBound ub(corners, {});
  std::vector<RefPoint> pts;  // the points the bound holds
  std::vector<SparseBelief> queries;
  for (int i = 0; i < 40; ++i) queries.push_back(RandomBelief(rng, S, 10));
  std::vector<SawtoothUpperBound::Cache> caches(queries.size());
  int corner_changes = 0, removed = 0, added = 0;
  for (int step = 0; step < 6000; ++step) {
    if (rng.Below(8) == 0) {
      // A corner goes down, now and then far enough to remove points (excess >= 0).
      const int s = rng.Below(S);
      const double v = corners[s] - (rng.Below(4) == 0 ? 4.0 : 0.05) * rng.Uniform();
      SparseBelief e;
      e.idx = {static_cast<int32_t>(s)};
      e.val = {1.0};
      ASSERT_TRUE(ub.Update(e, v));
      corners[s] = v;
      ++corner_changes;
      const size_t before = pts.size();
      pts.erase(std::remove_if(pts.begin(), pts.end(), [&](const RefPoint& p) { return p.v - p.b.Dot(corners) >= 0; }),
                pts.end());
      removed += static_cast<int>(before - pts.size());
    } else if (pts.size() < 60) {  // below Prune's threshold (64): no point leaves but by its excess
      SparseBelief b = RandomBelief(rng, S, 12);
      const double v = ub.Value(b) - 0.3 * rng.Uniform() - 1e-6;
      if (ub.Update(b, v)) {
        pts.push_back({b, v});
        ++added;
      }
    }
    ASSERT_EQ(ub.size(), pts.size()) << "step " << step;
    // Some caches are read often, some seldom (many changes in between), some only at the end.
    for (size_t q = 0; q < queries.size(); ++q) {
      if (q % 3 == 2 || (q % 3 == 1 && step % 50 != 0)) continue;
      const double cached = ub.Value(queries[q], &caches[q]);
      ASSERT_EQ(cached, ub.Value(queries[q])) << "step " << step << ", query " << q;
      ASSERT_NEAR(cached, Formula(corners, pts, queries[q]), 1e-12) << "step " << step << ", query " << q;
    }
  }
  for (size_t q = 0; q < queries.size(); ++q)
    EXPECT_EQ(ub.Value(queries[q], &caches[q]), ub.Value(queries[q]));
  // The run did what it is meant to test.
  EXPECT_GT(corner_changes, 500);
  EXPECT_GT(removed, 300);  // beyond the entries' compaction threshold (1,024 entries) several times
  EXPECT_GT(added, 600);
}

// Prune (the candidates read off a list of the points by their first entry's state) against
// its definition: each point in turn, oldest first, dropped when the points still kept give a
// bound at least as low at it.
TEST(Sawtooth, PruneDropsWhatTheOtherPointsImply) {
  const int S = 30;
  Lcg rng{5};
  Eigen::VectorXd corners = Eigen::VectorXd::Constant(S, 10.0);
  SawtoothUpperBound ub(corners, {});
  std::vector<RefPoint> pts;
  size_t pruned_size = 0;
  int prunes = 0, dropped = 0;
  for (int step = 0; step < 1500; ++step) {
    // Supports of 2..6 states out of 30: many points' supports hold others'.
    SparseBelief b = RandomBelief(rng, S, 6);
    const double v = ub.Value(b) - 0.5 * rng.Uniform() - 1e-6;
    if (!ub.Update(b, v)) continue;
    pts.push_back({b, v});
    if (pts.size() > 2 * pruned_size + 64) {  // Update's own trigger
      std::vector<RefPoint> kept = pts;
      for (size_t i = 0; i < kept.size();) {
        std::vector<RefPoint> others(kept.begin(), kept.end());
        others.erase(others.begin() + static_cast<std::ptrdiff_t>(i));
        if (Formula(corners, others, kept[i].b) <= kept[i].v + 1e-12) {
          kept.erase(kept.begin() + static_cast<std::ptrdiff_t>(i));
          ++dropped;
        } else {
          ++i;
        }
      }
      pts = kept;
      pruned_size = pts.size();
      ++prunes;
    }
    ASSERT_EQ(ub.size(), pts.size()) << "step " << step;
  }
  for (int k = 0; k < 300; ++k) {
    const SparseBelief b = RandomBelief(rng, S, 12);
    EXPECT_NEAR(ub.Value(b), Formula(corners, pts, b), 1e-12);
  }
  EXPECT_GE(prunes, 3);
  EXPECT_GT(dropped, 50);
}

}  // namespace
}  // namespace ipomdpc::solve::point
