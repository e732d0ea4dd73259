// AlphaSet's bookkeeping against a plain list: pointwise-dominance pruning on insertion (with
// its shortcuts: the sums and the witness entries compared first), Retain (compacted in place),
// and the transposed copy read by Value (in blocks, rounded to float and screened in float
// arithmetic: the answer must still be the exact scan's, to the bit, with either kernel).
#include "solve/point/alpha_set.hpp"

#include <gtest/gtest.h>

#include <cstdint>
#include <limits>
#include <utility>
#include <vector>

#include "support/lcg.hpp"

namespace ipomdpc::solve::point {
namespace {

using testing::Lcg;

bool Geq(const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
  for (Eigen::Index i = 0; i < a.size(); ++i)
    if (a[i] < b[i]) return false;
  return true;
}

// Vectors that agree on most states (as RockSample's do) and differ on a few, some by exactly
// nothing, so that dominance both ways and ties occur.
Alpha RandomAlpha(Lcg& rng, int S) {
  Alpha a;
  a.v = Eigen::VectorXd::Constant(S, 1.0);
  for (int k = 0; k < 4; ++k) a.v[rng.Below(S)] = static_cast<double>(rng.Below(5));
  a.action = rng.Below(3);
  const int s = rng.Below(S);
  a.witness.idx = {static_cast<int32_t>(s)};
  a.witness.val = {1.0};
  return a;
}

double BruteValue(const std::vector<Eigen::VectorXd>& kept, const SparseBelief& b) {
  double best = -std::numeric_limits<double>::infinity();
  for (const auto& v : kept) best = std::max(best, b.Dot(v));
  return best;
}

TEST(AlphaSet, AddRetainAndValueAgreeWithAPlainList) {
  const int S = 40;
  Lcg rng;
  AlphaSet set;
  std::vector<Eigen::VectorXd> kept;  // the reference, in insertion order
  int dominated = 0, removals = 0, retains = 0;
  for (int step = 0; step < 3000; ++step) {
    if (step % 97 == 96 && !kept.empty()) {
      // Keep a random part: sometimes most (compacted in place), sometimes very little (rebuilt).
      const double share = (step / 97) % 2 ? 0.9 : 0.1;
      std::vector<char> keep(kept.size());
      std::vector<Eigen::VectorXd> next;
      for (size_t i = 0; i < kept.size(); ++i) {
        keep[i] = rng.Uniform() < share;
        if (keep[i]) next.push_back(kept[i]);
      }
      set.Retain(keep);
      kept = std::move(next);
      ++retains;
    } else {
      Alpha a = RandomAlpha(rng, S);
      bool is_dominated = false;
      for (const auto& v : kept) is_dominated = is_dominated || Geq(v, a.v);
      const Eigen::VectorXd v = a.v;
      ASSERT_EQ(set.Add(std::move(a)), !is_dominated) << "step " << step;
      if (is_dominated) {
        ++dominated;
      } else {
        std::vector<Eigen::VectorXd> next;
        for (const auto& old : kept)
          if (!Geq(v, old)) next.push_back(old);
        removals += static_cast<int>(kept.size() - next.size());
        next.push_back(v);
        kept = std::move(next);
      }
    }
    ASSERT_EQ(set.size(), kept.size()) << "step " << step;
    for (size_t i = 0; i < kept.size(); ++i) ASSERT_EQ(set.alphas()[i].v, kept[i]) << "step " << step;
    if (step % 10 == 0) {
      SparseBelief b;
      for (int s = 0; s < S; s += 1 + rng.Below(6)) {
        b.idx.push_back(s);
        b.val.push_back(rng.Uniform());
      }
      ASSERT_NEAR(set.Value(b), BruteValue(kept, b), 1e-12) << "step " << step;
    }
  }
  // The cases the shortcuts must get right did occur.
  EXPECT_GT(dominated, 100);
  EXPECT_GT(removals, 100);
  EXPECT_GT(retains, 20);
}

// The exact scan Value must reproduce: each vector's products summed in the order of b's
// entries, the largest sum, the lowest position on ties.
std::pair<double, int> ExactBest(const AlphaSet& set, const SparseBelief& b) {
  double best = -std::numeric_limits<double>::infinity();
  int pos = -1;
  for (size_t j = 0; j < set.size(); ++j) {
    const double t = b.Dot(set.alphas()[j].v);
    if (t > best) {
      best = t;
      pos = static_cast<int>(j);
    }
  }
  return {best, pos};
}

// Vectors whose values differ far below float's resolution (1e-11 of values near `scale`, where
// a float keeps 6e-8), some exactly equal on the belief's support, others ahead by more: the
// float screening cannot tell most of them apart, and the exact sums must decide, bit for bit,
// through the cache too. From 1e36 on the floats could overflow: exact scans only.
void CheckScreening() {
  size_t largest = 0;
  for (const double scale : {10.0, -3e5, 1e37, 1e300}) {
    const int S = 300;
    Lcg rng;
    AlphaSet set;
    std::vector<BestCache> caches(20);
    std::vector<SparseBelief> beliefs(20);
    for (size_t i = 0; i < beliefs.size(); ++i) {  // half of them on the first 150 states only
      SparseBelief& b = beliefs[i];
      for (int s = rng.Below(4); s < (i % 2 ? 150 : S); s += 1 + rng.Below(9)) {
        b.idx.push_back(s);
        b.val.push_back(rng.Uniform());
      }
    }
    int ties = 0;
    for (int step = 0; step < 700; ++step) {
      Alpha a;
      a.v.resize(S);
      // 0: near ties; 1: ahead by more; 2: the best vector at beliefs[1] on the first 150 states
      // (where beliefs[1] lives: a tie), ahead on the others (not dominated).
      const int kind = rng.Below(3);
      for (int s = 0; s < S; ++s)
        a.v[s] = scale * (1 + 1e-11 * (rng.Uniform() - 0.5) + (kind ? 1e-6 * rng.Uniform() : 0.0));
      if (kind == 2 && set.size() > 0) {
        const int best = ExactBest(set, beliefs[1]).second;
        for (int s = 0; s < 150; ++s) a.v[s] = set.alphas()[static_cast<size_t>(best)].v[s];
      }
      a.witness.idx = {static_cast<int32_t>(rng.Below(S))};
      a.witness.val = {1.0};
      set.Add(std::move(a));
      largest = std::max(largest, set.size());
      if (step % 7 == 3) {
        std::vector<char> keep(set.size());
        for (auto& k : keep) k = rng.Uniform() < 0.97;
        set.Retain(keep);
        if (set.size() == 0) continue;
      }
      for (size_t i = 0; i < beliefs.size(); ++i) {
        const auto [value, pos] = ExactBest(set, beliefs[i]);
        int got_pos = -2;
        ASSERT_EQ(set.Value(beliefs[i], &got_pos), value) << "scale " << scale << " step " << step;
        ASSERT_EQ(got_pos, pos) << "scale " << scale << " step " << step;
        ASSERT_EQ(set.Value(beliefs[i], &caches[i]), value) << "scale " << scale << " step " << step;
        for (size_t j = 0; j < set.size(); ++j)
          ties += static_cast<int>(j) != pos && beliefs[i].Dot(set.alphas()[j].v) == value;
      }
    }
    if (scale == 10.0) {
      EXPECT_GT(ties, 0);  // exact ties occurred (the lowest position won them)
    }
  }
  EXPECT_GT(largest, 130u);  // the copy's columns spanned three blocks, and Retain moved them across
}

TEST(AlphaSet, ScreenedValueIsTheExactScanToTheBit) {
  CheckScreening();  // with the vector unit's kernel where the machine has one
  AlphaSet::UsePortableScreening(true);
  CheckScreening();
  AlphaSet::UsePortableScreening(false);
}

}  // namespace
}  // namespace ipomdpc::solve::point
